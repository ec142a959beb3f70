// Fuzzing's findings as regression tests (issue 9): every seed of tests/fuzz/corpus/ and
// every found input of tests/fuzz/regressions/<harness>/ goes through the harness's own
// check (tests/fuzz/harness.h) in the normal test run. An input listed in
// tests/fuzz/known_failures.txt is a known defect still to fix: it must still fail (an
// entry that passes is an error, so the list only shrinks). An entry with a mark is
// checked by scripts/fuzz.sh in the fuzz build and not run here: "sanitizer" (it breaks
// the contract only under the sanitizers), "crash" (it kills the process, a stack
// overflow), "timeout" (it runs past libFuzzer's -timeout or -rss_limit_mb).
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "fuzz/harness.h"
#include "temp_dir.h"

namespace fs = std::filesystem;

namespace {

using tl::testing::TempDir;

const fs::path kFuzzDir = fs::path(TL_SOURCE_DIR) / "tests" / "fuzz";

std::string ReadFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The files of a folder, sorted; none when it does not exist.
std::vector<fs::path> FilesIn(const fs::path& dir) {
  std::vector<fs::path> files;
  if (fs::is_directory(dir)) {
    for (const auto& e : fs::directory_iterator(dir)) {
      if (e.is_regular_file()) files.push_back(e.path());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

// known_failures.txt: "harness/file" -> marked (sanitizer, crash, timeout: fuzz.sh checks it).
std::map<std::string, bool> KnownFailures() {
  std::map<std::string, bool> known;
  std::ifstream in(kFuzzDir / "known_failures.txt");
  for (std::string line; std::getline(in, line);) {
    if (const size_t hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream words(line);
    std::string entry, mark;
    if (!(words >> entry)) continue;
    words >> mark;
    known[entry] = !mark.empty();
  }
  return known;
}

// Runs harness `name` on data; "" when the contract held.
std::string Check(const std::string& name, const std::string& data, const std::string& base_dir) {
  if (name == "fuzz_scenario") return tl::fuzz::CheckScenario(data, base_dir);
  if (name == "fuzz_sweep_spec") return tl::fuzz::CheckSweepSpec(data, base_dir);
  return tl::fuzz::CheckInputsCsv(data);
}

class FuzzReplay : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override { tl::fuzz::WriteBaseDirFiles(dir_.path()); }
  TempDir dir_;  // base_dir of the scenario and sweep spec inputs, as the fuzz targets have one
};

}  // namespace

// Every seed meets the contract (libFuzzer refuses to start on a crashing seed), and the
// corpus is not empty.
TEST_P(FuzzReplay, SeedCorpusMeetsTheContract) {
  const std::vector<fs::path> seeds = FilesIn(kFuzzDir / "corpus" / GetParam());
  EXPECT_GE(seeds.size(), 5u) << "seed corpus of " << GetParam() << " missing";
  for (const fs::path& f : seeds) {
    EXPECT_EQ(Check(GetParam(), ReadFile(f), dir_.path().string()), "") << f;
  }
}

// Every found input meets the contract, unless it is a known failure, which must still fail.
TEST_P(FuzzReplay, FoundInputsMeetTheContractOrAreKnownFailures) {
  const std::map<std::string, bool> known = KnownFailures();
  for (const fs::path& f : FilesIn(kFuzzDir / "regressions" / GetParam())) {
    const std::string entry = GetParam() + "/" + f.filename().string();
    const auto k = known.find(entry);
    if (k != known.end() && k->second) continue;  // marked: scripts/fuzz.sh checks it
    const std::string why = Check(GetParam(), ReadFile(f), dir_.path().string());
    if (k == known.end()) {
      EXPECT_EQ(why, "") << f;
    } else {
      EXPECT_NE(why, "") << entry << " is listed in known_failures.txt but now meets the contract: "
                         << "remove it from the list";
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Harness, FuzzReplay,
                         ::testing::Values("fuzz_scenario", "fuzz_inputs_csv", "fuzz_sweep_spec"));

// Every entry of known_failures.txt names a file that exists.
TEST(FuzzKnownFailures, EveryEntryNamesARegressionFile) {
  for (const auto& [entry, marked] : KnownFailures()) {
    EXPECT_TRUE(fs::is_regular_file(kFuzzDir / "regressions" / entry)) << entry;
  }
}

// ---------------------------------------------------------------- the checks themselves

TEST(FuzzContract, ErrorLineCheckRefusesWhatBreaksTheContract) {
  const std::vector<std::string> p = {"f.yaml", "--set"};
  EXPECT_EQ(tl::fuzz::CheckErrorLine("f.yaml:3: sim.dt_s: expected a number", p), "");
  EXPECT_EQ(tl::fuzz::CheckErrorLine("--set x: expected KEY=VALUE", p), "");
  EXPECT_NE(tl::fuzz::CheckErrorLine("", p), "");
  EXPECT_NE(tl::fuzz::CheckErrorLine("f.yaml:3: two\nlines", p), "");
  EXPECT_NE(tl::fuzz::CheckErrorLine("f.yaml:3: cr\r", p), "");
  EXPECT_NE(tl::fuzz::CheckErrorLine("f.yaml:3: bell\x07", p), "");
  EXPECT_NE(tl::fuzz::CheckErrorLine("f.yaml: " + std::string(600, 'x'), p), "");
  EXPECT_NE(tl::fuzz::CheckErrorLine("other.yaml:3: names another file", p), "");
}

TEST(FuzzContract, ScenarioInputSplitsIntoYamlAndOverrides) {
  const tl::fuzz::ScenarioCase c =
      tl::fuzz::SplitScenarioInput("sim:\n--set a.b=1\n  dt_s: 0.02\n--set c=[1, 2]\r\n--set tail");
  EXPECT_EQ(c.yaml, "sim:\n  dt_s: 0.02\n");
  EXPECT_EQ(c.overrides, (std::vector<std::string>{"a.b=1", "c=[1, 2]\r", "tail"}));
}

TEST(FuzzContract, ScenarioCheckPassesAValidScenarioAndCatchesAForeignException) {
  TempDir dir;
  tl::fuzz::WriteBaseDirFiles(dir.path());
  EXPECT_EQ(tl::fuzz::CheckScenario("sim:\n  duration_s: 1\n--set ship.kind=static\n", dir.path().string()), "");
  EXPECT_EQ(tl::fuzz::CheckScenario("open_loop:\n  inputs_csv: u.csv\n", dir.path().string()), "");
  // A refused scenario meets the contract by its one-line error.
  EXPECT_EQ(tl::fuzz::CheckScenario("sim:\n  duration_s: -1\n", dir.path().string()), "");
}

TEST(FuzzContract, SweepSpecCheckPassesValidSpecsAndOneLineErrors) {
  TempDir dir;
  tl::fuzz::WriteBaseDirFiles(dir.path());
  const std::string d = dir.path().string();
  EXPECT_EQ(tl::fuzz::CheckSweepSpec("seeds: 2\nvary:\n  helicopter.Xu: {grid: [-0.1, -0.2]}\n", d), "");
  // The base scenarios of base_dir load, lists and all.
  EXPECT_EQ(tl::fuzz::CheckSweepSpec("base: s.yaml\nvary:\n  ship.multisine.roll[1].amp: {uniform: [0, 0.1]}\n", d), "");
  EXPECT_EQ(tl::fuzz::CheckSweepSpec("base: o.yaml\n", d), "");
  // Refused specs meet the contract by their one-line error, the spec's or the base's.
  EXPECT_EQ(tl::fuzz::CheckSweepSpec("seeds: 0\n", d), "");
  EXPECT_EQ(tl::fuzz::CheckSweepSpec("base: u.csv\n", d), "");
  EXPECT_EQ(tl::fuzz::CheckSweepSpec("vary: {a: [\n", d), "");
}

TEST(FuzzContract, CsvCheckPassesValidRowsAndOneLineErrors) {
  EXPECT_EQ(tl::fuzz::CheckInputsCsv("t,a,b,dcol,dped,F\n0,0,0,-1,0,50\n"), "");
  EXPECT_EQ(tl::fuzz::CheckInputsCsv(std::string("t,a,b,dcol,dped,F\n0,\n\x01\x00", 23)), "");
  EXPECT_EQ(tl::fuzz::CheckInputsCsv(std::string(5000, '\n')), "");
}

TEST(FuzzContract, SensorTickCheckRefusesImpossibleTicks) {
  tl::SensorSuiteParams p = tl::DefaultSensorSuiteParams(0.01);
  EXPECT_EQ(tl::fuzz::CheckSensorTicks(p), "");
  p.cable_length.every_ticks = 0;
  EXPECT_NE(tl::fuzz::CheckSensorTicks(p), "");
  p = tl::DefaultSensorSuiteParams(0.01);
  p.ahrs_euler.num_dropout_windows = 1;
  p.ahrs_euler.dropout_windows[0] = {0, std::numeric_limits<long long>::min()};
  EXPECT_NE(tl::fuzz::CheckSensorTicks(p), "");
}
