#include "tl/campaign/sqlite_db.h"

#include <cmath>

#include <sqlite3.h>

namespace tl {

std::string SqlIdent(const std::string& name) {
  std::string out = "\"";
  for (char c : name) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

SqliteDb::SqliteDb(const std::string& path, bool read_only) : path_(path) {
  const int flags = read_only ? SQLITE_OPEN_READONLY : (SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  if (sqlite3_open_v2(path.c_str(), &db_, flags | SQLITE_OPEN_NOMUTEX, nullptr) != SQLITE_OK) {
    const std::string msg = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw SqliteError(path + ": cannot open the database: " + msg);
  }
  // A second process (or a resumed one after a kill) may hold the lock briefly.
  sqlite3_busy_timeout(db_, 10000);
}

SqliteDb::~SqliteDb() { sqlite3_close(db_); }

void SqliteDb::Fail(const std::string& what) const {
  throw SqliteError(path_ + ": " + what + ": " + sqlite3_errmsg(db_));
}

void SqliteDb::Exec(const std::string& sql) {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string msg = err ? err : sqlite3_errmsg(db_);
    sqlite3_free(err);
    throw SqliteError(path_ + ": " + msg);
  }
}

SqliteStmt SqliteDb::Prepare(const std::string& sql) {
  sqlite3_stmt* stmt = nullptr;
  if (sqlite3_prepare_v2(db_, sql.c_str(), -1, &stmt, nullptr) != SQLITE_OK) Fail("cannot prepare a query");
  return SqliteStmt(this, stmt);
}

bool SqliteDb::TableExists(const std::string& name) {
  SqliteStmt q = Prepare("SELECT 1 FROM sqlite_master WHERE type IN ('table','view') AND name = ?");
  q.BindText(1, name);
  return q.Step();
}

SqliteStmt::~SqliteStmt() { sqlite3_finalize(stmt_); }

void SqliteStmt::BindNull(int i) {
  if (sqlite3_bind_null(stmt_, i) != SQLITE_OK) db_->Fail("bind");
}
void SqliteStmt::BindInt(int i, std::int64_t v) {
  if (sqlite3_bind_int64(stmt_, i, v) != SQLITE_OK) db_->Fail("bind");
}
void SqliteStmt::BindDouble(int i, double v) {
  if (std::isnan(v)) return BindNull(i);
  if (sqlite3_bind_double(stmt_, i, v) != SQLITE_OK) db_->Fail("bind");
}
void SqliteStmt::BindText(int i, const std::string& v) {
  if (sqlite3_bind_text(stmt_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT) != SQLITE_OK) {
    db_->Fail("bind");
  }
}

bool SqliteStmt::Step() {
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  db_->Fail("query failed");
}

void SqliteStmt::Run() {
  while (Step()) {
  }
  Reset();
}

void SqliteStmt::Reset() {
  sqlite3_reset(stmt_);
  sqlite3_clear_bindings(stmt_);
}

int SqliteStmt::ColumnCount() const { return sqlite3_column_count(stmt_); }
std::string SqliteStmt::ColumnName(int c) const { return sqlite3_column_name(stmt_, c); }
bool SqliteStmt::IsNull(int c) const { return sqlite3_column_type(stmt_, c) == SQLITE_NULL; }
bool SqliteStmt::IsText(int c) const { return sqlite3_column_type(stmt_, c) == SQLITE_TEXT; }
std::int64_t SqliteStmt::ColumnInt(int c) const { return sqlite3_column_int64(stmt_, c); }
double SqliteStmt::ColumnDouble(int c) const { return sqlite3_column_double(stmt_, c); }
std::string SqliteStmt::ColumnText(int c) const {
  const unsigned char* t = sqlite3_column_text(stmt_, c);
  return t ? std::string(reinterpret_cast<const char*>(t), static_cast<size_t>(sqlite3_column_bytes(stmt_, c)))
           : std::string();
}

}  // namespace tl
