// `tetherland sweep` and `replay` as a user runs them (issue 10): the same spec with 1
// thread, 2 threads, under `mpirun -np 3`, and killed with SIGKILL half way then resumed,
// gives the same runs table to the bit with exactly N rows; SIGINT stops cleanly; replay
// reproduces a stored run; a changed spec is refused; a malformed one is refused before
// any run, with one line and no database.
#include <signal.h>
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "cli_runner.h"
#include "runs_table.h"
#include "temp_dir.h"
#include "tl/campaign/sqlite_db.h"

extern char** environ;

namespace tl {
namespace {

using testing::CliResult;
using testing::RunCli;
using testing::TempDir;

// 120 runs of 30 s of the paper's case, a grid and a drawn value (one run ~5 ms: long
// enough that a kill lands half way).
constexpr long long kRuns = 120;
const char* kSpec =
    "base: paper\n"
    "set:\n  sim.duration_s: 30\n"
    "vary:\n"
    "  controller.h_d_m: {grid: [2.0, 2.5, 3.0]}\n"
    "  helicopter.Xu: {scale: {uniform: [0.8, 1.2]}}\n"
    "  controller.model.Xu: {same_as: helicopter.Xu}\n"
    "seeds: 40\nseed: 3\n"
    "pass:\n  max_abs_x_rel_m: 0.2\n";

const auto Dump = testing::DumpRunsTable;

long long Rows(const std::string& path) {
  try {
    SqliteDb db(path, true);
    if (!db.TableExists("runs")) return 0;
    SqliteStmt q = db.Prepare("SELECT COUNT(*) FROM runs");
    return q.Step() ? q.ColumnInt(0) : 0;
  } catch (const SqliteError&) {
    return 0;
  }
}

// Starts program (looked up on PATH) with args, stdout and stderr to /dev/null; its pid.
pid_t Spawn(const std::string& program, std::vector<std::string> args) {
  args.insert(args.begin(), program);
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = -1;
  EXPECT_EQ(posix_spawnp(&pid, program.c_str(), &fa, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&fa);
  return pid;
}

// tetherland with args.
pid_t Spawn(const std::vector<std::string>& args) { return Spawn(testing::kBinary, args); }

// Waits until the database holds at least n rows (or the process ends); false on timeout.
bool WaitForRows(const std::string& db, long long n, pid_t pid) {
  for (int i = 0; i < 6000; ++i) {
    if (Rows(db) >= n) return true;
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

class Sweep : public ::testing::Test {
 protected:
  void SetUp() override {
    spec_ = dir_.Write("spec.yaml", kSpec);
    const CliResult r = RunCli({"sweep", spec_, "--db", "ref.sqlite", "--jobs", "1"}, dir_.path());
    ASSERT_EQ(r.rc, 0) << r.err;
    ref_ = Dump(db("ref.sqlite"));
  }
  std::string db(const std::string& name) const { return (dir_.path() / name).string(); }
  TempDir dir_;
  std::string spec_, ref_;
};

TEST_F(Sweep, OneThreadTwoThreadsAndMpiGiveTheSameTable) {
  ASSERT_EQ(std::count(ref_.begin(), ref_.end(), '\n'), kRuns);
  const CliResult two = RunCli({"sweep", spec_, "--db", "two.sqlite", "--jobs", "2"}, dir_.path());
  ASSERT_EQ(two.rc, 0) << two.err;
  EXPECT_EQ(Dump(db("two.sqlite")), ref_);
  // Open MPI's launcher, as root on one machine of two cores.
  const std::string cmd = "cd " + testing::Quote(dir_.path().string()) +
                          " && mpirun --allow-run-as-root --oversubscribe -np 3 " + testing::Quote(testing::kBinary) +
                          " sweep spec.yaml --db mpi.sqlite --mpi > mpi.out 2>&1";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << testing::ReadFile(dir_.path() / "mpi.out");
  EXPECT_EQ(Dump(db("mpi.sqlite")), ref_);
}

TEST_F(Sweep, KilledHalfWayThenResumedGivesTheSameTable) {
  const std::string path = db("killed.sqlite");
  const pid_t pid = Spawn({"sweep", spec_, "--db", path, "--jobs", "2"});
  ASSERT_TRUE(WaitForRows(path, kRuns / 3, pid)) << "the sweep ended before a third of its runs";
  ASSERT_EQ(kill(pid, SIGKILL), 0);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
  const long long before = Rows(path);
  ASSERT_LT(before, kRuns) << "killed too late to test a resume";
  const CliResult r = RunCli({"sweep", spec_, "--db", path, "--jobs", "2"}, dir_.path());
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find(std::to_string(kRuns - before) + " stored now, " + std::to_string(before) + " before"),
            std::string::npos)
      << r.out;
  EXPECT_EQ(Dump(path), ref_);
}

// The rank (OMPI_COMM_WORLD_RANK) of a process started by mpirun, or -1.
int MpiRankOf(pid_t pid) {
  const std::string env = testing::ReadFile("/proc/" + std::to_string(pid) + "/environ");
  const std::string key = std::string("OMPI_COMM_WORLD_RANK=");
  for (size_t at = 0; at < env.size(); at = env.find('\0', at) + 1) {
    if (env.compare(at, key.size(), key) == 0) return std::atoi(env.c_str() + at + key.size());
    if (env.find('\0', at) == std::string::npos) break;
  }
  return -1;
}

TEST_F(Sweep, AnMpiRankThatDiesLosesOnlyItsRunInFlight) {
  const std::string path = db("rank.sqlite");
  const pid_t pid = Spawn("mpirun", {"--allow-run-as-root", "--oversubscribe", "-np", "3", testing::kBinary,
                                     "sweep", spec_, "--db", path, "--mpi"});
  ASSERT_TRUE(WaitForRows(path, kRuns / 3, pid)) << "the MPI sweep ended before a third of its runs";
  // A worker (rank 1 or 2) is killed: Open MPI then ends the job.
  pid_t worker = -1;
  for (const auto& entry : std::filesystem::directory_iterator("/proc")) {
    const std::string name = entry.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    const std::string stat = testing::ReadFile(entry.path() / "stat");
    const size_t close = stat.rfind(')');
    if (close == std::string::npos) continue;
    int ppid = 0;
    char state = 0;
    if (std::sscanf(stat.c_str() + close + 1, " %c %d", &state, &ppid) != 2 || ppid != pid) continue;
    if (MpiRankOf(std::stoi(name)) > 0) worker = std::stoi(name);
  }
  ASSERT_GT(worker, 0) << "no worker rank found among mpirun's children";
  ASSERT_EQ(kill(worker, SIGKILL), 0);
  int status = 0;
  waitpid(pid, &status, 0);
  const long long before = Rows(path);
  EXPECT_LT(before, kRuns) << "the job went on to the end without its rank";
  // The next resume (threads here) redoes what was lost; nothing is written twice.
  const CliResult r = RunCli({"sweep", spec_, "--db", path, "--jobs", "2"}, dir_.path());
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(Dump(path), ref_);
}

TEST_F(Sweep, SigintFinishesTheRunsInFlightAndResumes) {
  const std::string path = db("int.sqlite");
  const pid_t pid = Spawn({"sweep", spec_, "--db", path, "--jobs", "1"});
  ASSERT_TRUE(WaitForRows(path, 10, pid));
  ASSERT_EQ(kill(pid, SIGINT), 0);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status)) << "SIGINT must end the sweep cleanly, not by the signal";
  const long long stored = Rows(path);
  if (stored < kRuns) {
    EXPECT_EQ(WEXITSTATUS(status), 128 + SIGINT);
  }
  const CliResult r = RunCli({"sweep", spec_, "--db", path}, dir_.path());
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(Dump(path), ref_);
}

TEST_F(Sweep, ReplayReproducesAStoredRunAndADirectRun) {
  const CliResult r = RunCli({"replay", "ref.sqlite", "77", "--out", "replay"}, dir_.path());
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("stored metrics match, to the bit"), std::string::npos) << r.out;
  // The command it prints is the same run, trajectory byte for byte.
  const size_t at = r.out.find("tetherland run ");
  ASSERT_NE(at, std::string::npos);
  const std::string cmd = r.out.substr(at + 11, r.out.find('\n', at) - at - 11);
  const std::string shell = "cd " + testing::Quote(dir_.path().string()) + " && " + testing::Quote(testing::kBinary) +
                            " " + cmd + " --out direct > /dev/null";
  ASSERT_EQ(std::system(shell.c_str()), 0) << shell;
  EXPECT_EQ(testing::ReadFile(dir_.path() / "replay/trajectory.csv"),
            testing::ReadFile(dir_.path() / "direct/trajectory.csv"));
  const CliResult bad = RunCli({"replay", "ref.sqlite", "120"}, dir_.path());
  EXPECT_EQ(bad.rc, 2);
  testing::ExpectOneLine(bad.err);
}

TEST_F(Sweep, AChangedSpecIsRefusedAndTheDatabaseKept) {
  dir_.Write("spec.yaml", std::string(kSpec) + "# a comment changes nothing\n");
  EXPECT_EQ(RunCli({"sweep", spec_, "--db", "ref.sqlite"}, dir_.path()).rc, 0);
  dir_.Write("spec.yaml", std::string(kSpec).replace(std::string(kSpec).find("seed: 3"), 7, "seed: 4"));
  const CliResult r = RunCli({"sweep", spec_, "--db", "ref.sqlite"}, dir_.path());
  EXPECT_EQ(r.rc, 2);
  testing::ExpectOneLine(r.err);
  EXPECT_NE(r.err.find("holds another campaign (the spec differs"), std::string::npos) << r.err;
  EXPECT_EQ(Dump(db("ref.sqlite")), ref_);
}

TEST_F(Sweep, AMalformedSpecIsRefusedBeforeAnyRun) {
  for (const char* bad : {"vary:\n  helicopter.Xuu: {grid: [1]}\n", "vary:\n  helicopter.Xu: {uniform: [2, 1]}\n",
                          "vary:\n  helicopter.Xu: {gaussian: [0, 1]}\n", "seedz: 1\n"}) {
    dir_.Write("bad.yaml", bad);
    const CliResult r = RunCli({"sweep", "bad.yaml", "--db", "bad.sqlite"}, dir_.path());
    EXPECT_EQ(r.rc, 2) << bad;
    testing::ExpectOneLine(r.err);
    EXPECT_NE(r.err.find("bad.yaml:"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir_.path() / "bad.sqlite")) << bad;
  }
}

}  // namespace
}  // namespace tl
