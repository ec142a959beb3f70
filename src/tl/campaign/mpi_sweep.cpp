// The MPI campaign (Open MPI): rank 0 owns the database and hands out run indices, two
// ahead at each worker; the other ranks run them and send each record back. A rank that
// dies loses only the runs it held, which the next resume redoes.
#include <chrono>
#include <cstdint>
#include <exception>
#include <memory>
#include <stdexcept>
#include <thread>
#include <vector>

#include <mpi.h>

#include "tl/campaign/sweep.h"

namespace tl {
namespace {

enum Tag : int { kHello = 1, kResult = 2, kWork = 3, kStop = 4 };

void SendText(const std::string& s, int dest, int tag) {
  MPI_Send(s.data(), static_cast<int>(s.size()), MPI_CHAR, dest, tag, MPI_COMM_WORLD);
}

// Waits for a message without spinning a core (Open MPI's blocking calls busy-poll, which
// would take a core from the workers), then receives it whole.
std::string ReceiveText(int source, int* tag, int* from) {
  MPI_Status st;
  for (int flag = 0;;) {
    MPI_Iprobe(source, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
    if (flag) break;
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  int n = 0;
  MPI_Get_count(&st, MPI_CHAR, &n);
  std::string s(static_cast<size_t>(n), '\0');
  MPI_Recv(s.data(), n, MPI_CHAR, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  *tag = st.MPI_TAG;
  *from = st.MPI_SOURCE;
  return s;
}

}  // namespace

MpiSession::MpiSession() {
  MPI_Init(nullptr, nullptr);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiSession::~MpiSession() { MPI_Finalize(); }

bool MpiSession::AllOk(bool ok) const {
  int mine = ok ? 1 : 0, all = 0;
  MPI_Allreduce(&mine, &all, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  return all == 1;
}

SweepOutcome RunSweepMpi(const Campaign& c, const std::string& db_path, const SweepOptions& opt) {
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  const std::string identity = c.spec_hash() + " " + c.base_hash() + " " + c.version();

  // Rank 0 opens the database; every rank learns whether it could (nobody waits forever).
  std::unique_ptr<CampaignStore> store;
  std::exception_ptr open_error;
  int opened = 1;
  if (rank == 0) {
    try {
      store = std::make_unique<CampaignStore>(db_path, c);
    } catch (...) {
      open_error = std::current_exception();
      opened = 0;
    }
  }
  MPI_Bcast(&opened, 1, MPI_INT, 0, MPI_COMM_WORLD);
  if (!opened) {
    if (rank == 0) std::rethrow_exception(open_error);
    return {};
  }

  // A worker: say which campaign it loaded, then run what it is given until told to stop.
  if (rank != 0) {
    SendText(identity, 0, kHello);
    while (true) {
      int tag = 0, from = 0;
      const std::string msg = ReceiveText(0, &tag, &from);
      if (tag != kWork) break;
      const RunRecord r = c.Execute(c.Plan(std::stoll(msg)));
      SendText(RecordToWire(r), 0, kResult);
    }
    return {};
  }

  // Rank 0: the database, and the dispatch.
  if (size == 1) return RunSweep(c, store.get(), opt);
  SweepOutcome out;
  out.total = c.total_runs();
  out.workers = size - 1;
  const std::vector<long long> todo = store->Missing(c.total_runs());
  out.skipped = out.total - static_cast<long long>(todo.size());
  ProgressLine progress(opt.progress, out.total, out.skipped);
  const double t0 = SteadySeconds();
  // Each worker holds up to kAhead runs, so the next one is there when it finishes one
  // and it never waits for rank 0's reply. A worker is told to stop once it holds none
  // and none is left (or the sweep stops); MPI keeps a pair's messages in order, so it
  // runs what it holds first.
  constexpr int kAhead = 2;
  std::vector<int> held(static_cast<size_t>(size), 0);
  std::vector<bool> stopped(static_cast<size_t>(size), false);
  size_t next = 0;
  int active = size - 1;
  std::string error;
  const auto top_up = [&](int w) {
    const bool stopping = !error.empty() || (opt.stop && opt.stop->load());
    while (!stopping && held[w] < kAhead && next < todo.size()) {
      SendText(std::to_string(todo[next++]), w, kWork);
      ++held[w];
    }
    if (held[w] == 0 && !stopped[w]) {
      SendText("", w, kStop);
      stopped[w] = true;
      --active;
    }
  };
  while (active > 0) {
    int tag = 0, from = 0;
    const std::string msg = ReceiveText(MPI_ANY_SOURCE, &tag, &from);
    if (tag == kHello && msg != identity && error.empty()) {
      error = "MPI rank " + std::to_string(from) + " loaded another campaign (its spec or base scenario differs)";
    }
    if (tag == kResult) {
      --held[from];
      if (error.empty()) {
        try {
          const RunRecord r = RecordFromWire(c, msg);
          store->Insert(r);
          out.sim_s += r.sim_wall_s;
          ++out.stored;
          if (r.status != "ok") ++out.not_ok;
        } catch (const std::exception& e) {
          error = e.what();
        }
      }
      progress.Update(out.stored, out.not_ok);
    }
    top_up(from);
  }
  progress.Update(out.stored, out.not_ok, true);
  out.wall_s = SteadySeconds() - t0;
  out.interrupted = opt.stop && opt.stop->load() && out.skipped + out.stored < out.total;
  if (!error.empty()) throw std::runtime_error(error);
  return out;
}

}  // namespace tl
