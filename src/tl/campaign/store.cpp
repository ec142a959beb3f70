#include "tl/campaign/store.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <unordered_map>

#include <nlohmann/json.hpp>

namespace tl {
namespace {

std::string NowUtc() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string SqlNumber(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);  // reads back as the same double
  return buf;
}

std::string JsonArray(const std::vector<std::string>& v) { return nlohmann::json(v).dump(); }

// The runs table's columns after `reason`: the metrics.
std::vector<std::string> MetricColumnsOf(SqliteDb* db) {
  SqliteStmt q = db->Prepare("PRAGMA table_info(runs)");
  std::vector<std::string> cols;
  bool after = false;
  while (q.Step()) {
    const std::string name = q.ColumnText(1);
    if (after) cols.push_back(name);
    after = after || name == "reason";
  }
  return cols;
}

std::string Mismatch(const std::string& path, const std::string& what) {
  return path + ": holds another campaign (" + what +
         "); resume it with the spec it was made with, or give a new --db";
}

}  // namespace

CampaignStore::CampaignStore(const std::string& path, const Campaign& c) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw StoreMismatch(path + ": is a folder, not a database file");
  db_ = std::make_unique<SqliteDb>(path, false);
  db_->Exec("PRAGMA journal_mode=WAL; PRAGMA synchronous=NORMAL;");
  // Created in one transaction: a database is a campaign's, whole, or has no tables.
  db_->Exec("BEGIN IMMEDIATE");
  try {
    if (!db_->TableExists("campaign")) {
      SqliteStmt any = db_->Prepare("SELECT name FROM sqlite_master LIMIT 1");
      if (any.Step()) throw StoreMismatch(path + ": is a SQLite database without a campaign table (not a campaign's)");
      std::string runs = "CREATE TABLE runs (run_index INTEGER PRIMARY KEY, seed INTEGER NOT NULL";
      for (const std::string& v : c.vary_columns()) runs += ", " + SqlIdent(v);  // no type: REAL or TEXT values
      runs += ", status TEXT NOT NULL, reason TEXT";
      for (const std::string& m : c.metric_columns()) runs += ", " + SqlIdent(m) + " REAL";
      db_->Exec(runs + ")");
      db_->Exec(
          "CREATE TABLE campaign (spec_text TEXT NOT NULL, spec_hash TEXT NOT NULL, base_hash TEXT NOT NULL, "
          "version TEXT NOT NULL, created TEXT NOT NULL, total_runs INTEGER NOT NULL, base TEXT NOT NULL, "
          "vary_columns TEXT NOT NULL, metric_columns TEXT NOT NULL, pass_bounds TEXT NOT NULL)");
      nlohmann::json bounds = nlohmann::json::object();
      std::string pass = "status = 'ok'";
      for (const auto& [m, b] : c.pass_bounds()) {
        bounds[m] = b;
        pass += " AND COALESCE(" + SqlIdent(m) + " <= " + SqlNumber(b) + ", 0)";
      }
      SqliteStmt ins = db_->Prepare("INSERT INTO campaign VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
      ins.BindText(1, c.spec_text());
      ins.BindText(2, c.spec_hash());
      ins.BindText(3, c.base_hash());
      ins.BindText(4, c.version());
      ins.BindText(5, NowUtc());
      ins.BindInt(6, c.total_runs());
      ins.BindText(7, c.base());
      ins.BindText(8, JsonArray(c.vary_columns()));
      ins.BindText(9, JsonArray(c.metric_columns()));
      ins.BindText(10, bounds.dump());
      ins.Run();
      db_->Exec("CREATE VIEW runs_pass AS SELECT *, CASE WHEN " + pass + " THEN 1 ELSE 0 END AS pass FROM runs");
    } else {
      // The same campaign: the spec's content, the base scenario's text, the version.
      SqliteStmt q = db_->Prepare("SELECT spec_hash, base_hash, version FROM campaign");
      if (!q.Step()) throw StoreMismatch(path + ": its campaign table is empty");
      if (q.ColumnText(0) != c.spec_hash()) throw StoreMismatch(Mismatch(path, "the spec differs from the one stored"));
      if (q.ColumnText(1) != c.base_hash()) {
        throw StoreMismatch(Mismatch(path, "the base scenario " + c.base() + " changed since"));
      }
      if (q.ColumnText(2) != c.version()) {
        throw StoreMismatch(Mismatch(path, "made by tetherland " + q.ColumnText(2) + ", this is " + c.version()));
      }
    }
    db_->Exec("COMMIT");
  } catch (...) {
    db_->Exec("ROLLBACK");
    throw;
  }
  value_columns_ = c.vary_columns();
  metric_columns_ = MetricColumnsOf(db_.get());
  Prepare();
}

void CampaignStore::Prepare() {
  std::string sql = "INSERT INTO runs (run_index, seed", qs = "?, ?";
  for (const std::string& v : value_columns_) sql += ", " + SqlIdent(v), qs += ", ?";
  sql += ", status, reason", qs += ", ?, ?";
  for (const std::string& m : metric_columns_) sql += ", " + SqlIdent(m), qs += ", ?";
  insert_.reset();
  insert_ = std::make_unique<SqliteStmt>(db_->Prepare(sql + ") VALUES (" + qs + ")"));
}

std::vector<long long> CampaignStore::Missing(long long total_runs) {
  std::vector<long long> missing;
  SqliteStmt q = db_->Prepare("SELECT run_index FROM runs ORDER BY run_index");
  long long next = 0;
  while (q.Step()) {
    const long long stored = q.ColumnInt(0);
    for (; next < stored && next < total_runs; ++next) missing.push_back(next);
    next = std::max(next, stored + 1);
  }
  for (; next < total_runs; ++next) missing.push_back(next);
  return missing;
}

long long CampaignStore::count() {
  SqliteStmt q = db_->Prepare("SELECT COUNT(*) FROM runs");
  return q.Step() ? q.ColumnInt(0) : 0;
}

void CampaignStore::Insert(const RunRecord& r) {
  db_->Exec("BEGIN IMMEDIATE");
  try {
    // Metrics this campaign has not seen yet (a run of another shape) become columns.
    bool aligned = r.metrics.size() == metric_columns_.size();
    for (size_t i = 0; aligned && i < r.metrics.size(); ++i) aligned = r.metrics[i].first == metric_columns_[i];
    std::unordered_map<std::string, size_t> slot;
    if (!aligned) {
      for (size_t i = 0; i < metric_columns_.size(); ++i) slot[metric_columns_[i]] = i;
      bool added = false;
      for (const auto& [name, v] : r.metrics) {
        if (slot.count(name)) continue;
        db_->Exec("ALTER TABLE runs ADD COLUMN " + SqlIdent(name) + " REAL");
        slot[name] = metric_columns_.size();
        metric_columns_.push_back(name);
        added = true;
      }
      if (added) {
        SqliteStmt u = db_->Prepare("UPDATE campaign SET metric_columns = ?");
        u.BindText(1, JsonArray(metric_columns_));
        u.Run();
        Prepare();
      }
    }
    SqliteStmt& s = *insert_;
    int p = 1;
    s.BindInt(p++, r.run_index);
    s.BindInt(p++, static_cast<std::int64_t>(r.seed));
    for (size_t i = 0; i < value_columns_.size(); ++i, ++p) {
      const ColumnValue v = i < r.values.size() ? r.values[i] : ColumnValue();
      if (v.kind == ColumnValue::Kind::kNumber) {
        s.BindDouble(p, v.number);
      } else if (v.kind == ColumnValue::Kind::kText) {
        s.BindText(p, v.text);
      } else {
        s.BindNull(p);
      }
    }
    s.BindText(p++, r.status);
    s.BindText(p++, r.reason);
    const int first_metric = p;
    for (size_t i = 0; i < metric_columns_.size(); ++i) s.BindNull(first_metric + static_cast<int>(i));
    for (size_t i = 0; i < r.metrics.size(); ++i) {
      const size_t col = aligned ? i : slot.at(r.metrics[i].first);
      s.BindDouble(first_metric + static_cast<int>(col), r.metrics[i].second);
    }
    s.Run();
    db_->Exec("COMMIT");
  } catch (...) {
    insert_->Reset();
    db_->Exec("ROLLBACK");
    throw;
  }
}

StoredCampaign ReadStoredCampaign(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw StoreMismatch(path + ": no such database file");
  SqliteDb db(path, true);
  if (!db.TableExists("campaign")) throw StoreMismatch(path + ": not a campaign database (no campaign table)");
  SqliteStmt q = db.Prepare("SELECT spec_text, spec_hash, base_hash, version FROM campaign");
  if (!q.Step()) throw StoreMismatch(path + ": its campaign table is empty");
  return {q.ColumnText(0), q.ColumnText(1), q.ColumnText(2), q.ColumnText(3)};
}

bool ReadStoredRun(const std::string& path, long long run_index, std::string* status,
                   std::vector<std::pair<std::string, double>>* metrics) {
  SqliteDb db(path, true);
  const std::vector<std::string> cols = MetricColumnsOf(&db);
  std::string sql = "SELECT status";
  for (const std::string& m : cols) sql += ", " + SqlIdent(m);
  SqliteStmt q = db.Prepare(sql + " FROM runs WHERE run_index = ?");
  q.BindInt(1, run_index);
  if (!q.Step()) return false;
  *status = q.ColumnText(0);
  metrics->clear();
  for (size_t i = 0; i < cols.size(); ++i) {
    const int c = static_cast<int>(i) + 1;
    metrics->emplace_back(cols[i], q.IsNull(c) ? std::nan("") : q.ColumnDouble(c));
  }
  return true;
}

}  // namespace tl
