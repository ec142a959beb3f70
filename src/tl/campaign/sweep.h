// Running a campaign: the runs not yet stored, on worker threads (each with its own
// simulator and scenario; the only thing they share is the store, under a mutex) or over
// MPI ranks, each finished run committed in its own transaction as it finishes. Results
// never depend on scheduling: run i is made from (campaign seed, i) alone.
#pragma once

#include <atomic>
#include <chrono>
#include <string>

#include "tl/campaign/campaign.h"
#include "tl/campaign/store.h"

namespace tl {

struct SweepOptions {
  int jobs = 0;              // worker threads; 0: every core
  std::string keep_dir;      // non-empty: DIR/run-NNNNNN/{trajectory.csv, summary.json}
  bool progress = false;     // a progress line on stdout, redrawn in place (a terminal)
  std::atomic<bool>* stop = nullptr;  // when set (SIGINT): finish the runs in flight, return
};

// What a sweep did: runs stored now, skipped (stored before), not ok (status other than
// ok), the wall time, and the time the workers spent inside the simulation loops (summed).
struct SweepOutcome {
  long long total = 0, skipped = 0, stored = 0, not_ok = 0;
  bool interrupted = false;
  double wall_s = 0.0, sim_s = 0.0;
  int workers = 0;
  // Share of the workers' wall time spent outside the simulations: loading each run's
  // scenario, its summary and metrics, dispatch, storage and waiting.
  double overhead() const {
    return wall_s > 0 && workers > 0 ? 1.0 - sim_s / (wall_s * workers) : 0.0;
  }
};

// Runs the campaign's missing runs on opt.jobs threads, storing each. Throws
// std::runtime_error for a failure to store or to keep a trajectory (the runs stored
// before stay stored).
SweepOutcome RunSweep(const Campaign& c, CampaignStore* store, const SweepOptions& opt);

// The same over MPI (call between MPI_Init and MPI_Finalize): rank 0 owns the database
// at db_path and hands out run indices; the other ranks simulate and send results back.
// With one rank, rank 0 runs them itself on threads. Returns the outcome on rank 0.
SweepOutcome RunSweepMpi(const Campaign& c, const std::string& db_path, const SweepOptions& opt);

// MPI_Init and MPI_Finalize around an MPI sweep (the program is otherwise MPI-free).
class MpiSession {
 public:
  MpiSession();
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }
  // True on every rank when ok is true on every rank (a collective call).
  bool AllOk(bool ok) const;

 private:
  int rank_ = 0, size_ = 1;
};

// Seconds on the steady clock (a sweep's wall time and rate).
inline double SteadySeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// The progress line: "123/2000 runs  85.2 runs/s  ETA 0:22  3 not ok".
class ProgressLine {
 public:
  ProgressLine(bool enabled, long long total, long long skipped);
  void Update(long long done, long long not_ok, bool final = false);

 private:
  bool enabled_;
  long long total_, skipped_;
  double start_s_, last_s_ = -1.0;
};

// A finished run's record as an MPI worker sends it (index, status, reason, metrics), and
// made again on rank 0 (seed and values from the campaign's plan of that index).
std::string RecordToWire(const RunRecord& r);
RunRecord RecordFromWire(const Campaign& c, const std::string& wire);

}  // namespace tl
