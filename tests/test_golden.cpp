// Outputs that a refactor must keep bit for bit: each case below is run through the
// command line and its trajectory.csv (FNV-1a 64 of the bytes) and summary.json (every
// key of the stored file, timing keys aside) are compared with tests/golden/, made from
// main before the hardening refactor of issue 9. Keys added to summary.json later are
// allowed; a changed or missing value fails. Columns added to trajectory.csv later (after
// the golden files' kGoldenColumns: the wind's, issue 12) are left out of the hash: the
// golden columns must be byte for byte the same.
//
// When a change of the outputs is intended, regenerate with
//   TL_GOLDEN_UPDATE=1 build/tests/test_golden
// and say why in the commit message.
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_runner.h"
#include "temp_dir.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const fs::path kGoldenDir = fs::path(TL_SOURCE_DIR) / "tests" / "golden";

struct GoldenCase {
  std::string name;               // file stem under tests/golden/
  std::vector<std::string> args;  // after "run"
  std::vector<std::string> files = {};  // copied from tests/golden/ to the run's folder
};

const std::vector<GoldenCase>& Cases() {
  static const std::vector<GoldenCase> k = {
      {"paper", {"paper"}},
      {"paper-literal", {"paper-literal"}},
      {"paper-long", {"paper-long"}},
      {"paper-measured", {"paper-measured"}},
      {"paper-measured-dropout",
       {"paper-measured", "--set", "sensing.cable_angles_deck.dropout_windows_s=[[10, 12]]",
        "--set", "seed=3", "--set", "sensing.noise_scale=4"}},
      {"paper-static-hlc-paper",
       {"paper", "--set", "ship.kind=static", "--set", "controller.hlc=paper", "--set",
        "sim.duration_s=10"}},
      // Added before the Autopilot component (issue 11): a slower HLC than LLC with the
      // sensors, the paper's HLC measured, a run that ends early, and an open-loop run.
      {"paper-measured-slow-hlc",
       {"paper-measured", "--set", "controller.dt_hlc_s=0.1", "--set", "sensing.body_rates.latency_s=0.02",
        "--set", "sim.duration_s=30"}},
      {"paper-literal-measured", {"paper-literal", "--set", "sensing.mode=measured", "--set", "sim.duration_s=30"}},
      // A run that ends early on a deck strike: the helicopter end's cable angles 0.16 s
      // late (0.08 s struck until the navigator paired the cable's samples of one tick and
      // fused its late tether samples as of their tick; it now completes).
      {"paper-measured-strike",
       {"paper-measured", "--set", "sensing.cable_angles_heli.latency_s=0.16", "--set", "sim.duration_s=30"}},
      {"open-loop", {"open-loop.yaml"}, {"open-loop.yaml", "open-loop.csv"}},
  };
  return k;
}

constexpr int kGoldenColumns = 46;

// csv with each line cut after its first kGoldenColumns fields.
std::string GoldenColumns(const std::string& csv) {
  std::string out;
  out.reserve(csv.size());
  int field = 0;
  bool cut = false;
  for (char ch : csv) {
    if (ch == '\n') {
      out += ch;
      field = 0;
      cut = false;
      continue;
    }
    if (ch == ',' && ++field == kGoldenColumns) cut = true;
    if (!cut) out += ch;
  }
  return out;
}

std::uint64_t Fnv1a64(const std::string& bytes) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

// summary.json without the keys that measure this machine's speed.
json Stable(json j) {
  j.erase("wall_time_s");
  j.erase("real_time_factor");
  return j;
}

// Every key of want is in got with the same value (recursively); got may hold more.
void ExpectContains(const json& want, const json& got, const std::string& path) {
  if (want.is_object() && got.is_object()) {
    for (const auto& [k, v] : want.items()) {
      if (!got.contains(k)) {
        ADD_FAILURE() << path << "." << k << ": missing";
        continue;
      }
      ExpectContains(v, got[k], path + "." + k);
    }
    return;
  }
  EXPECT_EQ(want, got) << path;
}

class Golden : public ::testing::TestWithParam<GoldenCase> {};

TEST_P(Golden, OutputsUnchanged) {
  const GoldenCase& c = GetParam();
  tl::testing::TempDir tmp;
  for (const std::string& f : c.files) fs::copy_file(kGoldenDir / f, tmp.path() / f);
  std::vector<std::string> args = {"run"};
  args.insert(args.end(), c.args.begin(), c.args.end());
  args.insert(args.end(), {"--out", (tmp.path() / "out").string()});
  const tl::testing::CliResult r = tl::testing::RunCli(args, tmp.path());
  ASSERT_EQ(r.rc, 0) << r.err;
  const std::string csv = GoldenColumns(tl::testing::ReadFile(tmp.path() / "out" / "trajectory.csv"));
  const json summary = Stable(json::parse(tl::testing::ReadFile(tmp.path() / "out" / "summary.json")));
  const std::string hash = std::to_string(Fnv1a64(csv));
  const fs::path hash_file = kGoldenDir / (c.name + ".trajectory.fnv1a64");
  const fs::path summary_file = kGoldenDir / (c.name + ".summary.json");
  if (std::getenv("TL_GOLDEN_UPDATE") != nullptr) {
    std::ofstream(hash_file) << hash << "\n";
    std::ofstream(summary_file) << summary.dump(2) << "\n";
    GTEST_SKIP() << "golden files written for " << c.name;
  }
  ASSERT_TRUE(fs::exists(hash_file)) << hash_file;
  std::string want_hash = tl::testing::ReadFile(hash_file);
  while (!want_hash.empty() && want_hash.back() == '\n') want_hash.pop_back();
  EXPECT_EQ(want_hash, hash) << c.name << ": trajectory.csv differs from the golden run";
  ExpectContains(json::parse(tl::testing::ReadFile(summary_file)), summary, c.name);
}

INSTANTIATE_TEST_SUITE_P(Cases, Golden, ::testing::ValuesIn(Cases()),
                         [](const auto& info) {
                           std::string n = info.param.name;
                           for (char& ch : n) ch = ch == '-' ? '_' : ch;
                           return n;
                         });

}  // namespace
