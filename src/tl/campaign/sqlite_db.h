// A thin RAII layer over SQLite's C API (Debian's libsqlite3): a connection and prepared
// statements that throw SqliteError with the database's file name and SQLite's message.
// Used by the campaign store (one writer) and by `tetherland stats` (readers).
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

struct sqlite3;
struct sqlite3_stmt;

namespace tl {

// A SQLite call failed; the message is one line "FILE: what: SQLite's message".
class SqliteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// SQL text of an identifier: "name" with inner quotes doubled (column names hold dots).
std::string SqlIdent(const std::string& name);

class SqliteStmt;

// One connection. Open(path, read_only): a read-only open of a missing file throws.
class SqliteDb {
 public:
  SqliteDb(const std::string& path, bool read_only);
  ~SqliteDb();
  SqliteDb(const SqliteDb&) = delete;
  SqliteDb& operator=(const SqliteDb&) = delete;
  // Runs one or more statements without results (DDL, BEGIN, COMMIT, PRAGMA ...).
  void Exec(const std::string& sql);
  SqliteStmt Prepare(const std::string& sql);
  bool TableExists(const std::string& name);
  const std::string& path() const { return path_; }
  sqlite3* handle() const { return db_; }
  // Throws SqliteError "path: what: <sqlite message>".
  [[noreturn]] void Fail(const std::string& what) const;

 private:
  std::string path_;
  sqlite3* db_ = nullptr;
};

// A prepared statement; Bind* take 1-based parameter indices, Column* 0-based columns.
class SqliteStmt {
 public:
  SqliteStmt(SqliteDb* db, sqlite3_stmt* stmt) : db_(db), stmt_(stmt) {}
  SqliteStmt(SqliteStmt&& o) noexcept : db_(o.db_), stmt_(o.stmt_) { o.stmt_ = nullptr; }
  SqliteStmt(const SqliteStmt&) = delete;
  SqliteStmt& operator=(const SqliteStmt&) = delete;
  ~SqliteStmt();
  void BindNull(int i);
  void BindInt(int i, std::int64_t v);
  void BindDouble(int i, double v);  // a NaN is stored as NULL (SQLite has no NaN)
  void BindText(int i, const std::string& v);
  // Steps once: true while a row is available; false when done.
  bool Step();
  // Steps to completion (a statement without rows) and resets for reuse.
  void Run();
  void Reset();  // also clears the bindings
  int ColumnCount() const;
  std::string ColumnName(int c) const;
  bool IsNull(int c) const;
  bool IsText(int c) const;  // the value in this row is TEXT
  std::int64_t ColumnInt(int c) const;
  double ColumnDouble(int c) const;
  std::string ColumnText(int c) const;

 private:
  SqliteDb* db_;
  sqlite3_stmt* stmt_;
};

}  // namespace tl
