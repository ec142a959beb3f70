// A campaign's results in SQLite (WAL mode, one transaction per finished run):
//   campaign  (one row): spec_text, spec_hash, base_hash, version, created, total_runs,
//             vary_columns, metric_columns, pass_bounds (JSON)
//   runs      run_index (primary key), seed, one column per varied value, status, reason,
//             one REAL column per numeric summary metric; no wall-clock column, so two
//             equal campaigns give equal tables
//   runs_pass runs and `pass`: 1 when status is ok and every bound of the spec's pass holds
// Opening an existing database checks that it holds the same campaign; the finished runs
// are then skipped (resume). One connection, used by one thread at a time: the sweep's
// workers under a mutex, or MPI rank 0.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "tl/campaign/campaign.h"
#include "tl/campaign/sqlite_db.h"

namespace tl {

// The database holds another campaign (or is not a campaign database); one line.
class StoreMismatch : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class CampaignStore {
 public:
  // Opens path, or creates it with the tables when it does not exist. Throws
  // StoreMismatch when it holds another campaign, SqliteError when it cannot be used.
  CampaignStore(const std::string& path, const Campaign& c);
  // The indices in [0, total_runs) not stored yet, ascending (what a sweep has left to do).
  std::vector<long long> Missing(long long total_runs);
  // Stores one finished run in its own transaction (a metric not yet a column becomes one).
  void Insert(const RunRecord& r);
  long long count();

 private:
  void Prepare();
  std::unique_ptr<SqliteDb> db_;
  std::vector<std::string> value_columns_, metric_columns_;
  std::unique_ptr<SqliteStmt> insert_;
};

// What a stored run needs for replay: the campaign's spec text, and the run's metrics.
struct StoredCampaign {
  std::string spec_text, spec_hash, base_hash, version;
};
// Reads the campaign row of a database (read only); throws StoreMismatch / SqliteError.
StoredCampaign ReadStoredCampaign(const std::string& path);
// The stored metrics of one run (NaN for NULL), and its status; false if it is not stored.
bool ReadStoredRun(const std::string& path, long long run_index, std::string* status,
                   std::vector<std::pair<std::string, double>>* metrics);

}  // namespace tl
