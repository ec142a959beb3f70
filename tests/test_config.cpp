// Scenario loader: valid scenarios land in the struct, every kind of bad input throws one
// ConfigError line naming the file, the line (where the loader has one), the dotted key and
// the problem.
#include <atomic>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "temp_dir.h"

#include "tl/common/units.h"
#include "tl/config/builtin_scenarios.h"
#include "tl/config/inputs_csv.h"
#include "tl/config/scenario.h"
#include "tl/config/yaml_reader.h"
#include "tl/ship/ship_response.h"

namespace fs = std::filesystem;

namespace {

constexpr const char* kFile = "scen.yaml";

using tl::testing::TempDir;

bool Contains(const std::string& s, const std::string& sub) { return s.find(sub) != std::string::npos; }

// True when `key` occurs in msg as a whole dotted key: not as a prefix of a longer key
// (sim.dt inside sim.dt_s) nor as the tail of one (dt_s inside sim.dt_s).
bool NamesKey(const std::string& msg, const std::string& key) {
  auto ident = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '['; };
  for (size_t pos = msg.find(key); pos != std::string::npos; pos = msg.find(key, pos + 1)) {
    const bool left_ok = pos == 0 || !ident(msg[pos - 1]);
    const size_t end = pos + key.size();
    const bool right_ok = end == msg.size() || !ident(msg[end]);
    if (left_ok && right_ok) return true;
  }
  return false;
}

// The ConfigError message of loading yaml as kFile (base_dir for relative CSV paths), or
// "" with a test failure when it loads.
std::string LoadError(const std::string& yaml, const std::string& base_dir = "") {
  try {
    tl::LoadScenarioText(yaml, kFile, base_dir, "t");
  } catch (const tl::ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected a ConfigError for:\n" << yaml;
  return "";
}

// Checks the message: one line; names the file, at `line` when line > 0 ("file:line:"),
// the dotted key (when given), and contains `problem`.
void ExpectMessage(const std::string& msg, const std::string& file, int line,
                   const std::string& key, const std::string& problem) {
  SCOPED_TRACE("message: " + msg);
  if (msg.empty()) return;  // LoadError has reported that nothing was thrown
  EXPECT_EQ(msg.find('\n'), std::string::npos) << "message must be one line";
  EXPECT_TRUE(Contains(msg, file)) << "must name the file " << file;
  if (line > 0) {
    EXPECT_TRUE(Contains(msg, file + ":" + std::to_string(line) + ":")) << "must name line " << line;
  }
  if (!key.empty()) {
    EXPECT_TRUE(NamesKey(msg, key)) << "must name the key " << key;
  }
  EXPECT_TRUE(Contains(msg, problem)) << "must say '" << problem << "'";
}

void ExpectBad(const std::string& yaml, int line, const std::string& key, const std::string& problem) {
  SCOPED_TRACE("yaml:\n" + yaml);
  ExpectMessage(LoadError(yaml), kFile, line, key, problem);
}

std::string ReadFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

constexpr const char* kCsvHeader = "t,a,b,dcol,dped,F\n";

}  // namespace

// ---------------------------------------------------------------- valid scenarios

TEST(Builtins, PaperAndPaperLiteralExistAndMatchTheScenarioFiles) {
  bool paper = false, literal = false;
  for (const tl::BuiltinScenario& b : tl::BuiltinScenarios()) {
    if (b.name == "paper") paper = true;
    if (b.name == "paper-literal") literal = true;
    const fs::path file = fs::path(TL_SOURCE_DIR) / "scenarios" / (b.name + ".yaml");
    ASSERT_TRUE(fs::exists(file)) << file;
    EXPECT_EQ(b.yaml, ReadFile(file)) << "built-in " << b.name << " differs from " << file;
  }
  EXPECT_TRUE(paper);
  EXPECT_TRUE(literal);
}

// The integer schedule of a loaded scenario agrees with its periods.
static void ExpectConsistentSchedule(const tl::Scenario& s) {
  EXPECT_EQ(s.steps, std::llround(s.sim.duration_s / s.sim.dt_s));
  EXPECT_EQ(s.llc_every, std::llround(s.dt_llc_s / s.sim.dt_s));
  EXPECT_EQ(s.hlc_every, std::llround(s.dt_hlc_s / s.sim.dt_s));
  EXPECT_EQ(s.output_every, std::llround(1.0 / (s.output_rate_hz * s.sim.dt_s)));
  EXPECT_GE(s.llc_every, 1);
  EXPECT_GE(s.hlc_every, 1);
  EXPECT_GE(s.output_every, 1);
}

TEST(Builtins, PaperLoads) {
  const tl::Scenario s = tl::LoadScenario("paper");
  EXPECT_EQ(s.name, "paper");
  EXPECT_EQ(s.source, "builtin:paper");
  EXPECT_DOUBLE_EQ(s.sim.duration_s, 20.0);
  ExpectConsistentSchedule(s);
  EXPECT_EQ(s.ship.kind, tl::DeckKind::kPaper);
  EXPECT_EQ(s.controller.hlc.formulation, tl::HlcFormulation::kTransientAware);
  EXPECT_DOUBLE_EQ(s.controller.h_d_m, 2.0);
  EXPECT_TRUE(s.open_loop.empty());
  EXPECT_TRUE(s.open_loop_csv.empty());
}

TEST(Builtins, PaperLiteralLoads) {
  const tl::Scenario s = tl::LoadScenario("paper-literal");
  EXPECT_EQ(s.name, "paper-literal");
  EXPECT_EQ(s.source, "builtin:paper-literal");
  EXPECT_EQ(s.ship.kind, tl::DeckKind::kPaper);
  EXPECT_EQ(s.controller.hlc.formulation, tl::HlcFormulation::kPaper);
  // The paper's rates: dT_L = 0.02 s, dT_H = 0.2 s.
  EXPECT_DOUBLE_EQ(s.dt_llc_s, 0.02);
  EXPECT_DOUBLE_EQ(s.dt_hlc_s, 0.2);
  ExpectConsistentSchedule(s);
}

TEST(LoadScenario, EmptyTextGivesDefaults) {
  const tl::Scenario s = tl::LoadScenarioText("", kFile, "", "empty");
  EXPECT_EQ(s.name, "empty");
  EXPECT_EQ(s.source, kFile);
  EXPECT_DOUBLE_EQ(s.sim.duration_s, tl::SimParams{}.duration_s);
  EXPECT_DOUBLE_EQ(s.sim.dt_s, tl::SimParams{}.dt_s);
  EXPECT_FALSE(s.initial.position_given);
  // Not given: h_d above the anchor at t = 0.
  const tl::StateVec x0 = tl::InitialState(s);
  const tl::DeckState d0 = tl::DeckAt(s.ship, 0.0);
  EXPECT_NEAR(x0[2], d0.p_NS_N[2] - s.controller.h_d_m, 1e-15);
}

TEST(LoadScenario, EveryContractKeyIsReadIntoTheScenario) {
  TempDir dir;
  dir.Write("in/u.csv", std::string(kCsvHeader) + "0,0.01,0.02,-1,0.03,40\n0.5,0,0,-1.1,0,45\n");
  const std::string yaml =
      "name: everything\n"
      "description: all contract keys\n"
      "sim:\n"
      "  duration_s: 3\n"
      "  dt_s: 0.005\n"
      "  max_excursion_m: 7\n"
      "initial:\n"
      "  position_m: [0.1, -0.2, -2.5]\n"
      "  euler_rad: [0.01, -0.02, 0.03]\n"
      "  velocity_body_mps: [1, 2, 3]\n"
      "  rate_body_radps: [0.4, 0.5, 0.6]\n"
      "  r_fb: 0.07\n"
      "helicopter:\n"
      "  Xu: -0.5\n"
      "  Lb: 150\n"
      "  Nrfb: -20\n"
      "  r_hc_m: [0, 0.1, 0.4]\n"
      "ship:\n"
      "  kind: static\n"
      "controller:\n"
      "  hlc: paper\n"
      "  dt_llc_s: 0.01\n"
      "  dt_hlc_s: 0.05\n"
      "  h_d_m: 2.5\n"
      "open_loop:\n"
      "  inputs_csv: in/u.csv\n"
      "output:\n"
      "  rate_hz: 20\n"
      "metrics:\n"
      "  settle_s: 1.5\n";
  const tl::Scenario s = tl::LoadScenarioText(yaml, kFile, dir.path().string(), "t");
  EXPECT_EQ(s.name, "everything");
  EXPECT_DOUBLE_EQ(s.sim.duration_s, 3.0);
  EXPECT_DOUBLE_EQ(s.sim.dt_s, 0.005);
  EXPECT_DOUBLE_EQ(s.sim.max_excursion_m, 7.0);
  EXPECT_TRUE(s.initial.position_given);
  EXPECT_EQ(s.initial.position_m, tl::Vec3(0.1, -0.2, -2.5));
  EXPECT_EQ(s.initial.euler_rad, tl::Vec3(0.01, -0.02, 0.03));
  EXPECT_EQ(s.initial.velocity_body_mps, tl::Vec3(1, 2, 3));
  EXPECT_EQ(s.initial.rate_body_radps, tl::Vec3(0.4, 0.5, 0.6));
  EXPECT_DOUBLE_EQ(s.initial.r_fb, 0.07);
  EXPECT_DOUBLE_EQ(s.plant.heli.Xu, -0.5);
  EXPECT_DOUBLE_EQ(s.plant.heli.Lb, 150.0);
  EXPECT_DOUBLE_EQ(s.plant.heli.Nrfb, -20.0);
  EXPECT_EQ(s.plant.heli.r_HC_H, tl::Vec3(0, 0.1, 0.4));
  EXPECT_DOUBLE_EQ(s.controller.model.Lb, 150.0);  // the autopilot's model follows
  EXPECT_EQ(s.ship.kind, tl::DeckKind::kStatic);
  EXPECT_EQ(s.controller.hlc.formulation, tl::HlcFormulation::kPaper);
  EXPECT_DOUBLE_EQ(s.dt_llc_s, 0.01);
  EXPECT_DOUBLE_EQ(s.dt_hlc_s, 0.05);
  EXPECT_DOUBLE_EQ(s.controller.h_d_m, 2.5);
  EXPECT_DOUBLE_EQ(s.output_rate_hz, 20.0);
  EXPECT_DOUBLE_EQ(s.settle_s, 1.5);
  EXPECT_EQ(s.steps, 600);
  EXPECT_EQ(s.llc_every, 2);
  EXPECT_EQ(s.hlc_every, 10);
  EXPECT_EQ(s.output_every, 10);
  // The CSV path is resolved against base_dir and its rows are loaded.
  EXPECT_EQ(fs::path(s.open_loop_csv), dir.path() / "in/u.csv");
  ASSERT_EQ(s.open_loop.size(), 2u);
  EXPECT_DOUBLE_EQ(s.open_loop[1].t_s, 0.5);
  EXPECT_DOUBLE_EQ(s.open_loop[0].u.dped, 0.03);
  EXPECT_DOUBLE_EQ(s.open_loop[1].u.tension_N, 45.0);
  // The initial state is the given one.
  const tl::StateVec x0 = tl::InitialState(s);
  EXPECT_DOUBLE_EQ(x0[2], -2.5);
  EXPECT_DOUBLE_EQ(x0[3], 0.01);
  EXPECT_DOUBLE_EQ(x0[6], 1.0);
  EXPECT_DOUBLE_EQ(x0[11], 0.6);
  EXPECT_DOUBLE_EQ(x0[12], 0.07);
}

TEST(LoadScenario, EveryTableINameIsAHelicopterKey) {
  std::string yaml = "helicopter:\n";
  const auto& table = tl::HelicopterParamTable();
  // Of two names of one member (tau_f and its alias tauf) the later in the table is
  // written: giving both is an error (below).
  for (size_t i = 0; i < table.size(); ++i) {
    bool later_alias = false;
    for (size_t j = i + 1; j < table.size(); ++j) later_alias = later_alias || table[j].member == table[i].member;
    if (!later_alias) yaml += "  " + std::string(table[i].name) + ": " + std::to_string(1.25 + 0.5 * i) + "\n";
  }
  const tl::Scenario s = tl::LoadScenarioText(yaml, kFile, "", "t");
  for (size_t i = 0; i < table.size(); ++i) {
    size_t last = i;
    for (size_t j = i + 1; j < table.size(); ++j) {
      if (table[j].member == table[i].member) last = j;
    }
    EXPECT_DOUBLE_EQ(s.plant.heli.*(table[i].member), 1.25 + 0.5 * last) << table[i].name;
  }
  for (const char* name : {"Xu", "Lb", "Nrfb", "Xa", "Yb", "Ma", "Zcol", "Nped", "Kr", "Krfb"}) {
    bool found = false;
    for (const auto& np : table) found = found || np.name == name;
    EXPECT_TRUE(found) << name;
  }
}

TEST(LoadScenario, MultisineShip) {
  const tl::Scenario s = tl::LoadScenarioText(
      "ship:\n"
      "  kind: multisine\n"
      "  multisine:\n"
      "    heave:\n"
      "      - {amp: 0.3, freq_hz: 0.1, phase_rad: 0}\n"
      "      - {amp: 0.1, freq_hz: 0.25, phase_rad: 1}\n"
      "    roll:\n"
      "      - {amp: 0.05, freq_hz: 0.2}\n",
      kFile, "", "t");
  EXPECT_EQ(s.ship.kind, tl::DeckKind::kMultisine);
  ASSERT_EQ(s.ship.terms[tl::kHeave].size(), 2u);
  EXPECT_DOUBLE_EQ(s.ship.terms[tl::kHeave][1].freq_hz, 0.25);
  EXPECT_DOUBLE_EQ(s.ship.terms[tl::kHeave][1].phase_rad, 1.0);
  ASSERT_EQ(s.ship.terms[tl::kRoll].size(), 1u);
  EXPECT_TRUE(s.ship.terms[tl::kSurge].empty());
}

TEST(LoadScenario, FileNameGivesNameAndRelativeCsvResolvesAgainstTheScenarioFolder) {
  TempDir dir;
  dir.Write("sub/u.csv", std::string(kCsvHeader) + "0,0,0,-1,0,50\n");
  const std::string path = dir.Write("sub/my-case.yaml",
                                     "sim:\n  duration_s: 1\nopen_loop:\n  inputs_csv: u.csv\n");
  const tl::Scenario s = tl::LoadScenario(path);
  EXPECT_EQ(s.name, "my-case");
  EXPECT_EQ(s.source, path);
  EXPECT_EQ(fs::path(s.open_loop_csv), dir.path() / "sub" / "u.csv");
  EXPECT_EQ(s.open_loop.size(), 1u);
}

// ---------------------------------------------------------------- unknown keys

TEST(BadScenario, UnknownTopLevelKey) {
  ExpectBad("sim:\n  duration_s: 1\nsimulation:\n  dt_s: 0.01\n", 3, "simulation", "unknown key");
}

TEST(BadScenario, UnknownNestedKey) {
  ExpectBad("sim:\n  duration_s: 1\n  dt: 0.01\n", 3, "sim.dt", "unknown key");
}

TEST(BadScenario, UnknownKeyTwoLevelsDown) {
  ExpectBad("sim:\n  duration_s: 1\ncontroller:\n  limits:\n    foo: 1\n", 5, "controller.limits.foo",
            "unknown key");
}

TEST(BadScenario, UnknownKeysInEverySection) {
  ExpectBad("initial:\n  pos: [0, 0, 0]\n", 2, "initial.pos", "unknown key");
  ExpectBad("helicopter:\n  Xuu: 1\n", 2, "helicopter.Xuu", "unknown key");
  ExpectBad("ship:\n  kind: static\n  speed: 3\n", 3, "ship.speed", "unknown key");
  ExpectBad("controller:\n  llc:\n    kp: [1, 1, 1]\n", 3, "controller.llc.kp", "unknown key");
  ExpectBad("open_loop:\n  csv: u.csv\n", 2, "open_loop.csv", "unknown key");
  ExpectBad("output:\n  rate: 50\n", 2, "output.rate", "unknown key");
  ExpectBad("metrics:\n  settle: 1\n", 2, "metrics.settle", "unknown key");
  ExpectBad("ship:\n  kind: multisine\n  multisine:\n    heave:\n      - {amp: 1, freq: 2}\n", 5,
            "ship.multisine.heave[0].freq", "unknown key");
}

// ---------------------------------------------------------------- wrong types

TEST(BadScenario, StringWhereANumberGoes) {
  ExpectBad("sim:\n  duration_s: ten\n", 2, "sim.duration_s", "expected a number");
  ExpectBad("helicopter:\n  Xu: abc\n", 2, "helicopter.Xu", "expected a number");
  ExpectBad("sim:\n  duration_s: true\n", 2, "sim.duration_s", "expected a number");
}

TEST(BadScenario, ScalarWhereA3ListGoes) {
  ExpectBad("initial:\n  position_m: 3\n", 2, "initial.position_m", "list of 3");
}

TEST(BadScenario, TwoListWhereA3ListGoes) {
  ExpectBad("initial:\n  euler_rad: [0, 0]\n", 2, "initial.euler_rad", "list of 3");
  ExpectBad("initial:\n  velocity_body_mps: [0, 0, 0, 0]\n", 2, "initial.velocity_body_mps", "list of 3");
}

TEST(BadScenario, NonNumberInsideA3List) {
  ExpectBad("initial:\n  rate_body_radps: [0, x, 0]\n", 2, "initial.rate_body_radps", "expected a number");
}

TEST(BadScenario, MapWhereAScalarGoes) {
  ExpectBad("sim:\n  dt_s: {a: 1}\n", 2, "sim.dt_s", "expected a number");
  ExpectBad("initial:\n  r_fb: [1]\n", 2, "initial.r_fb", "expected a number");
  ExpectBad("controller:\n  hlc: [paper]\n", 2, "controller.hlc", "expected one of paper, transient_aware");
}

TEST(BadScenario, AnAliasAndItsNameTogether) {
  ExpectBad("helicopter:\n  tau_f: 0.05\n  tauf: 0.06\n", 3, "helicopter.tauf", "not both");
}

TEST(BadScenario, ScalarWhereASectionGoes) {
  ExpectBad("sim: 5\n", 1, "sim", "expected a mapping");
  ExpectBad("metrics:\n  settle_s: 1\ncontroller: paper\n", 3, "controller", "expected a mapping");
}

TEST(BadScenario, TopLevelNotAMapping) {
  ExpectBad("- 1\n- 2\n", 1, "", "expected a mapping");
}

TEST(BadScenario, WrongTypeInMultisineTerms) {
  ExpectBad("ship:\n  kind: multisine\n  multisine:\n    surge: 5\n", 4, "ship.multisine.surge",
            "expected a list");
  ExpectBad("ship:\n  kind: multisine\n  multisine:\n    surge:\n      - 5\n", 5,
            "ship.multisine.surge[0]", "expected a mapping");
}

TEST(BadScenario, WholeNumberRequired) {
  ExpectBad("controller:\n  max_iterations: 2.5\n", 2, "controller.max_iterations", "whole number");
}

// ---------------------------------------------------------------- out of range

TEST(BadScenario, NegativeDuration) {
  ExpectBad("sim:\n  duration_s: -1\n", 2, "sim.duration_s", "out of range");
}

TEST(BadScenario, ZeroStep) {
  ExpectBad("sim:\n  dt_s: 0\n", 2, "sim.dt_s", "out of range");
}

TEST(BadScenario, NegativeSettle) {
  ExpectBad("metrics:\n  settle_s: -0.5\n", 2, "metrics.settle_s", "out of range");
}

TEST(BadScenario, UnknownShipKind) {
  const std::string msg = LoadError("ship:\n  kind: boat\n");
  ExpectMessage(msg, kFile, 2, "ship.kind", "boat");
  for (const char* option : {"static", "paper", "multisine"}) EXPECT_TRUE(Contains(msg, option)) << msg;
}

TEST(BadScenario, UnknownHlc) {
  const std::string msg = LoadError("controller:\n  dt_llc_s: 0.01\n  hlc: magic\n");
  ExpectMessage(msg, kFile, 3, "controller.hlc", "magic");
  for (const char* option : {"paper", "transient_aware"}) EXPECT_TRUE(Contains(msg, option)) << msg;
}

TEST(BadScenario, OtherRanges) {
  ExpectBad("helicopter:\n  m: 0\n", 2, "helicopter.m", "out of range");
  ExpectBad("helicopter:\n  r_hc_m: [0, 0, 20]\n", 2, "helicopter.r_hc_m", "out of range");
  ExpectBad("initial:\n  euler_rad: [0, 0, 5]\n", 2, "initial.euler_rad", "out of range");
  ExpectBad("controller:\n  h_d_m: 0\n", 2, "controller.h_d_m", "out of range");
  ExpectBad("controller:\n  dt_llc_s: -0.01\n", 2, "controller.dt_llc_s", "out of range");
  ExpectBad("controller:\n  max_iterations: 0\n", 2, "controller.max_iterations", "out of range");
  ExpectBad("output:\n  rate_hz: 0\n", 2, "output.rate_hz", "out of range");
  ExpectBad("sim:\n  duration_s: inf\n", 2, "sim.duration_s", "expected a number");
  ExpectBad("sim:\n  duration_s: nan\n", 2, "sim.duration_s", "expected a number");
}

TEST(BadScenario, InconsistentLimits) {
  ExpectBad("controller:\n  limits:\n    dcol_min: 1\n    dcol_max: 0\n", 0, "controller.limits.dcol_min",
            "dcol_max");
  ExpectBad("controller:\n  tension_pref_N: 1000\n", 0, "controller.tension_pref_N", "tension limits");
}

TEST(BadScenario, MultisineTermsWithAnotherKind) {
  ExpectBad("ship:\n  kind: paper\n  multisine:\n    heave:\n      - {amp: 1, freq_hz: 1}\n", 0,
            "ship.multisine", "multisine");
}

TEST(BadScenario, SpectralDeckKeys) {
  // The sea's and the ship's keys only with ship.kind spectral; the sea state or its Hs/Tp.
  ExpectBad("ship:\n  kind: paper\n  sea_state: 4\n", 3, "ship.sea_state", "not 'spectral'");
  ExpectBad("ship:\n  kind: multisine\n  multisine:\n    heave:\n      - {amp: 1, freq_hz: 1}\n  rao:\n    roll:\n"
            "      period_s: 9\n",
            8, "ship.rao.roll.period_s", "not 'spectral'");
  ExpectBad("ship:\n  kind: spectral\n  sea_state: 4\n  sea:\n    Hs_m: 2\n", 5, "ship.sea.Hs_m", "sea_state");
  ExpectBad("ship:\n  kind: spectral\n  sea_state: 7\n", 3, "ship.sea_state", "in [2, 6]");
  ExpectBad("ship:\n  kind: spectral\n  sea:\n    Hs_m: -1\n", 4, "ship.sea.Hs_m", "(0, 30]");
  // A natural period needs damping: the deck's own check, naming the key.
  ExpectBad("ship:\n  kind: spectral\n  rao:\n    heave:\n      damping: 0\n", 0, "ship.rao.heave.damping",
            "with a natural period");
}

TEST(BadScenario, RecordedDeck) {
  TempDir dir;
  std::string csv = "t,x,y,z,phi,theta,psi\n";
  for (int i = 0; i <= 100; ++i) csv += std::to_string(0.1 * i) + ",0,0," + std::to_string(0.01 * i) + ",0,0,0\n";
  dir.Write("deck.csv", csv);
  const auto load = [&](const std::string& yaml) { return tl::LoadScenarioText(yaml, kFile, dir.path().string(), "t"); };
  const auto error = [&](const std::string& yaml) { return LoadError(yaml, dir.path().string()); };
  // Loads (relative to the scenario's folder), the lever arm kept.
  const tl::Scenario s = load("sim: {duration_s: 10}\nship:\n  kind: recorded\n  recorded: {csv: deck.csv}\n"
                              "  anchor_offset_m: [-10, 0, -2]\n");
  EXPECT_EQ(s.ship.kind, tl::DeckKind::kRecorded);
  EXPECT_EQ(s.ship.recorded.r_GS_G, tl::Vec3(-10, 0, -2));
  EXPECT_NEAR(tl::DeckAt(s.ship, 5.0).p_NS_N[2], 0.5 - 2.0, 1e-6);
  // The record must cover the run; its own faults name the file and line; the keys need
  // the kind.
  std::string m = error("sim: {duration_s: 20}\nship:\n  kind: recorded\n  recorded: {csv: deck.csv}\n");
  EXPECT_TRUE(Contains(m, "ship.recorded.csv") && Contains(m, "shorter than sim.duration_s")) << m;
  dir.Write("bad.csv", "t,x,y,z,phi,theta,psi\n0,0,0,0,0,0,0\n1,0,0,0,0,0,0\n0.5,0,0,0,0,0,0\n");
  m = error("ship:\n  kind: recorded\n  recorded: {csv: bad.csv}\n");
  EXPECT_TRUE(Contains(m, "ship.recorded.csv") && Contains(m, "bad.csv:4")) << m;
  m = error("ship:\n  kind: recorded\n");
  EXPECT_TRUE(Contains(m, "needs ship.recorded.csv")) << m;
  ExpectBad("ship:\n  kind: paper\n  recorded: {csv: deck.csv}\n", 3, "ship.recorded.csv", "not 'recorded'");
  ExpectBad("ship:\n  kind: paper\n  anchor_offset_m: [1, 0, 0]\n", 3, "ship.anchor_offset_m", "neither");
}

TEST(BadScenario, WindKeys) {
  ExpectBad("wind:\n  speed_mps: -1\n", 2, "wind.speed_mps", "[0, 50]");
  ExpectBad("wind:\n  turbulence: gale\n", 2, "wind.turbulence", "moderate");
  ExpectBad("wind:\n  w20_mps: 10\n", 0, "wind.w20_mps", "turbulence none");
  ExpectBad("wind:\n  gusts:\n    - {start_s: 1, length_s: 0, amp_mps: [1, 0, 0]}\n", 3, "wind.gusts[0].length_s",
            "(0, 3600]");
}

TEST(Scenario, SeaStateTakesBalesTable) {
  const tl::Scenario s = tl::LoadScenarioText("ship:\n  kind: spectral\n  sea_state: 5\n", kFile, "", "t");
  ASSERT_EQ(s.ship.kind, tl::DeckKind::kSpectral);
  ASSERT_NE(s.ship.spectral, nullptr);
  EXPECT_EQ(s.ship.spectral->sea.spectrum.Hs_m, 3.25);
  EXPECT_EQ(s.ship.spectral->sea.spectrum.Tp_s, 9.7);
  EXPECT_EQ(s.ship.spectral->w_e_radps.size(), 200u);
  // The run's seed draws the sea: another seed, another deck.
  const tl::Scenario t = tl::LoadScenarioText("seed: 2\nship:\n  kind: spectral\n  sea_state: 5\n", kFile, "", "t");
  EXPECT_NE(s.ship.spectral->phase_rad, t.ship.spectral->phase_rad);
}

// ---------------------------------------------------------------- periods

TEST(BadScenario, HlcPeriodNotAMultipleOfDt) {
  ExpectBad("controller:\n  dt_hlc_s: 0.015\n", 0, "controller.dt_hlc_s", "multiple of sim.dt_s");
}

TEST(BadScenario, LlcPeriodShorterThanDt) {
  ExpectBad("sim:\n  dt_s: 0.01\ncontroller:\n  dt_llc_s: 0.005\n", 0, "controller.dt_llc_s",
            "multiple of sim.dt_s");
}

TEST(BadScenario, OutputPeriodNotAMultipleOfDt) {
  ExpectBad("output:\n  rate_hz: 30\n", 0, "output.rate_hz", "multiple of sim.dt_s");
}

TEST(BadScenario, DurationNotAMultipleOfDt) {
  ExpectBad("sim:\n  duration_s: 1.005\n  dt_s: 0.01\n", 0, "sim.duration_s", "multiple of sim.dt_s");
}

// ---------------------------------------------------------------- malformed YAML, missing files

TEST(BadScenario, MalformedYaml) {
  ExpectBad("sim:\n  duration_s: [1, 2\n", 0, "", "malformed YAML");
  ExpectBad("sim:\n  duration_s: 1\n\tdt_s: 2\n", 3, "", "malformed YAML");
  ExpectBad("sim:\n  a: 1\n b: 2\n", 3, "", "malformed YAML");
}

TEST(BadScenario, MissingScenarioFile) {
  TempDir dir;
  const std::string path = (dir.path() / "nope.yaml").string();
  try {
    tl::LoadScenario(path);
    FAIL() << "no ConfigError";
  } catch (const tl::ConfigError& e) {
    ExpectMessage(e.what(), path, 0, "", "no such scenario file");
    // Mentions the built-ins it would have accepted instead.
    EXPECT_TRUE(Contains(e.what(), "paper-literal")) << e.what();
  }
}

TEST(BadScenario, ErrorsFromAFileNameThatFile) {
  TempDir dir;
  const std::string path = dir.Write("bad.yaml", "sim:\n  duration_s: 1\n  dt: 0.01\n");
  try {
    tl::LoadScenario(path);
    FAIL() << "no ConfigError";
  } catch (const tl::ConfigError& e) {
    ExpectMessage(e.what(), path, 3, "sim.dt", "unknown key");
  }
}

// Gap: the message names the CSV path but neither the scenario key that gave it
// (open_loop.inputs_csv) nor the scenario file and line.
TEST(BadScenario, MissingInputsCsvNamesTheCsvAndTheKey) {
  TempDir dir;
  const std::string csv = (dir.path() / "missing.csv").string();
  const std::string msg = LoadError("open_loop:\n  inputs_csv: missing.csv\n", dir.path().string());
  ExpectMessage(msg, csv, 0, "", "cannot open");
  EXPECT_TRUE(NamesKey(msg, "open_loop.inputs_csv")) << "must name the key open_loop.inputs_csv: " << msg;
}

// ---------------------------------------------------------------- malformed inputs CSV

class BadCsv : public ::testing::Test {
 protected:
  // Loads a scenario whose open_loop.inputs_csv is a file with `text`; returns the error.
  std::string Error(const std::string& text) {
    csv_ = dir_.Write("u.csv", text);
    return LoadError("open_loop:\n  inputs_csv: u.csv\n", dir_.path().string());
  }
  TempDir dir_;
  std::string csv_;
};

TEST_F(BadCsv, WrongHeader) {
  ExpectMessage(Error("t,a,b,dcol,dped\n0,0,0,-1,0\n"), csv_, 1, "", "header");
  ExpectMessage(Error("time,a,b,dcol,dped,F\n0,0,0,-1,0,1\n"), csv_, 1, "", "header");
}

TEST_F(BadCsv, EmptyFile) { ExpectMessage(Error(""), csv_, 0, "", "empty"); }

TEST_F(BadCsv, HeaderOnly) { ExpectMessage(Error(kCsvHeader), csv_, 0, "", "no data rows"); }

TEST_F(BadCsv, NonNumericCellNamesFileAndLine) {
  const std::string msg = Error(std::string(kCsvHeader) + "0,0,0,-1,0,50\n0.1,0,0,-1,0,50\n0.2,0,abc,-1,0,50\n");
  ExpectMessage(msg, csv_, 4, "", "expected 6 comma-separated numbers");
  EXPECT_TRUE(Contains(msg, "abc")) << msg;
}

TEST_F(BadCsv, LineNumbersCountBlankLines) {
  ExpectMessage(Error(std::string(kCsvHeader) + "0,0,0,-1,0,50\n\n0.2,0,0,-1,0,x\n"), csv_, 4, "",
                "expected 6 comma-separated numbers");
}

TEST_F(BadCsv, ShortRow) {
  ExpectMessage(Error(std::string(kCsvHeader) + "0,0,0,-1,0,50\n0.1,0,0,-1,0\n"), csv_, 3, "",
                "expected 6 comma-separated numbers");
}

TEST_F(BadCsv, LongRow) {
  ExpectMessage(Error(std::string(kCsvHeader) + "0,0,0,-1,0,50,7\n"), csv_, 2, "",
                "expected 6 comma-separated numbers");
}

TEST_F(BadCsv, NonFiniteCell) {
  ExpectMessage(Error(std::string(kCsvHeader) + "0,0,0,-1,0,nan\n"), csv_, 2, "",
                "expected 6 comma-separated numbers");
}

TEST_F(BadCsv, RepeatedTime) {
  ExpectMessage(Error(std::string(kCsvHeader) + "0,0,0,-1,0,50\n0,0,0,-1,0,50\n"), csv_, 3, "", "t must increase");
}

TEST_F(BadCsv, DecreasingTime) {
  ExpectMessage(Error(std::string(kCsvHeader) + "0,0,0,-1,0,50\n0.5,0,0,-1,0,50\n0.4,0,0,-1,0,50\n"), csv_, 4, "",
                "t must increase");
}

// ---------------------------------------------------------------- strictness gaps

// Gap: yaml-cpp keeps duplicate keys; the loader reads the first and silently ignores the
// second, so a user's later value has no effect.
TEST(StrictnessGap, DuplicateKeyIsRejected) {
  ExpectBad("sim:\n  duration_s: 1\n  duration_s: 2\n", 3, "sim.duration_s", "duplicate");
}

TEST(StrictnessGap, DuplicateSectionIsRejected) {
  ExpectBad("sim:\n  duration_s: 1\nsim:\n  dt_s: 0.02\n", 3, "sim", "duplicate");
}

// Gap: a quoted scalar is a YAML string, yet "5" is accepted where a number goes.
TEST(StrictnessGap, QuotedStringWhereANumberGoesIsRejected) {
  ExpectBad("sim:\n  duration_s: \"5\"\n", 2, "sim.duration_s", "expected a number");
}

// Gap: a key with no value is reported at the line of whatever follows it (here the next
// key, line 3), not at the key's own line 2.
TEST(StrictnessGap, EmptyValueIsReportedAtItsKeysLine) {
  ExpectBad("sim:\n  duration_s:\n  dt_s: 0.01\n", 2, "sim.duration_s", "expected a number");
}

// ---------------------------------------------------------------- --set overrides

TEST(Overrides, ReplaceAndAddKeysBeforeValidation) {
  const tl::Scenario s = tl::LoadScenarioText("sim:\n  duration_s: 1\n", kFile, "", "t",
                                              {"sim.duration_s=3", "controller.h_d_m=2.5",
                                               "initial.euler_rad=[0, 0.1, 0]", "ship.kind=static"});
  EXPECT_DOUBLE_EQ(s.sim.duration_s, 3.0);
  EXPECT_DOUBLE_EQ(s.controller.h_d_m, 2.5);
  EXPECT_EQ(s.initial.euler_rad, tl::Vec3(0, 0.1, 0));
  EXPECT_EQ(s.ship.kind, tl::DeckKind::kStatic);
  EXPECT_EQ(s.steps, std::llround(3.0 / s.sim.dt_s));
}

TEST(Overrides, AreValidatedLikeTheFile) {
  auto error = [](const std::vector<std::string>& sets) -> std::string {
    try {
      tl::LoadScenarioText("sim:\n  duration_s: 1\n", kFile, "", "t", sets);
    } catch (const tl::ConfigError& e) {
      return e.what();
    }
    ADD_FAILURE() << "no ConfigError";
    return "";
  };
  // An override's error names the --set argument, not a line of the file.
  ExpectMessage(error({"sim.dt=0.01"}), "--set 'sim.dt=0.01'", 0, "sim.dt", "unknown key");
  ExpectMessage(error({"sim.duration_s=-2"}), "--set 'sim.duration_s=-2'", 0, "sim.duration_s", "out of range");
  ExpectMessage(error({"initial.position_m=[1, 2]"}), "--set 'initial.position_m=[1, 2]'", 0,
                "initial.position_m", "list of 3");
  const std::string no_eq = error({"sim.duration_s"});
  EXPECT_TRUE(Contains(no_eq, "--set") && Contains(no_eq, "KEY=VALUE")) << no_eq;
  const std::string not_section = error({"sim.duration_s.x=1"});
  EXPECT_TRUE(Contains(not_section, "--set") && Contains(not_section, "sim.duration_s")) << not_section;
}

// ---------------------------------------------------------------- sensing (issue 4)

TEST(SensingKeys, DefaultsAreTruthModeAndTheHardwareClass) {
  const tl::Scenario s = tl::LoadScenarioText("sim:\n  dt_s: 0.01\n", kFile, "", "t");
  EXPECT_EQ(s.sensing.mode, tl::SensingMode::kTruth);
  EXPECT_FALSE(s.sensing.ideal);
  EXPECT_EQ(s.seed, 1u);
  // GNSS at 10 Hz with 80 ms latency: every 10 ticks, 8 ticks late.
  EXPECT_EQ(s.sensing.sensors.gnss_position.every_ticks, 10);
  EXPECT_EQ(s.sensing.sensors.gnss_position.latency_ticks, 8);
  EXPECT_DOUBLE_EQ(s.sensing.sensors.gnss_position.sigma[2], 0.02);
  // The navigator's noise follows the sensors'.
  EXPECT_DOUBLE_EQ(s.sensing.navigator.heli.gnss_pos_sigma_m[2], 0.02);
}

TEST(SensingKeys, PerSensorKeysInTheSensorsUnitsLandInSI) {
  const tl::Scenario s = tl::LoadScenarioText(
      "seed: 42\n"
      "sim:\n  dt_s: 0.01\n"
      "sensing:\n  mode: measured\n  noise_scale: 2\n"
      "  cable_angles_deck:\n    rate_hz: 25\n    latency_s: 0.05\n    sigma_deg: 0.1\n"
      "    bias_deg: [0.01, -0.02]\n    quantum_deg: 0.02\n    dropout_prob: 0.01\n"
      "    dropout_windows_s: [[10, 12], [15, 15.5]]\n"
      "  gnss_position:\n    sigma_m: [0.01, 0.02, 0.03]\n    ideal: true\n"
      "estimation:\n  degenerate_tol: 0.1\n  deck:\n    num_modes: 2\n    initial_freq_hz: [0.4, 0.9]\n",
      kFile, "", "t");
  EXPECT_EQ(s.seed, 42u);
  EXPECT_EQ(s.sensing.mode, tl::SensingMode::kMeasured);
  const auto& d = s.sensing.sensors.cable_angles_deck;
  EXPECT_EQ(d.every_ticks, 4);
  EXPECT_EQ(d.latency_ticks, 5);
  EXPECT_NEAR(d.sigma[0], 2 * 0.1 * tl::kRadPerDeg, 1e-15);  // noise_scale 2
  EXPECT_NEAR(d.bias[1], 2 * -0.02 * tl::kRadPerDeg, 1e-15);
  EXPECT_NEAR(d.quantum[0], 0.02 * tl::kRadPerDeg, 1e-15);    // quantization is not scaled
  EXPECT_DOUBLE_EQ(d.dropout_prob, 0.01);
  ASSERT_EQ(d.num_dropout_windows, 2);
  EXPECT_EQ(d.dropout_windows[0].start_tick, 1000);
  EXPECT_EQ(d.dropout_windows[0].end_tick, 1200);
  EXPECT_EQ(d.dropout_windows[1].end_tick, 1550);
  EXPECT_TRUE(s.sensing.sensors.gnss_position.ideal);
  EXPECT_DOUBLE_EQ(s.sensing.sensors.gnss_position.sigma[2], 0.06);
  EXPECT_DOUBLE_EQ(s.sensing.navigator.degenerate_tol, 0.1);
  EXPECT_EQ(s.sensing.navigator.deck.num_modes, 2);
  EXPECT_NEAR(s.sensing.navigator.deck.initial_freq_radps[1], 2 * 3.14159265358979323846 * 0.9, 1e-12);
}

TEST(SensingKeys, IdealMakesEverySensorExact) {
  const tl::Scenario s = tl::LoadScenario("paper", {"sensing.mode=measured", "sensing.ideal=true"});
  EXPECT_TRUE(s.sensing.sensors.ahrs_euler.ideal);
  EXPECT_TRUE(s.sensing.sensors.ship_heading.ideal);
  EXPECT_TRUE(s.sensing.navigator.heli_passthrough);
}

TEST(BadScenario, SensingKeys) {
  ExpectBad("sensing:\n  mode: estimated\n", 2, "sensing.mode", "not one of: truth, measured");
  ExpectBad("sensing:\n  gnss:\n    sigma_m: 1\n", 2, "sensing.gnss", "unknown key");
  ExpectBad("sensing:\n  gnss_position:\n    sigma_deg: 1\n", 3, "sensing.gnss_position.sigma_deg",
            "unknown key");
  ExpectBad("sensing:\n  gnss_position:\n    sigma_m: [1, 2]\n", 3, "sensing.gnss_position.sigma_m",
            "a list of 3");
  ExpectBad("sensing:\n  ahrs_euler:\n    sigma_deg: -1\n", 3, "sensing.ahrs_euler.sigma_deg", "out of range");
  ExpectBad("sensing:\n  ideal: yes please\n", 2, "sensing.ideal", "expected true or false");
  ExpectBad("sim:\n  dt_s: 0.02\nsensing:\n  ship_heading:\n    rate_hz: 30\n", 5,
            "sensing.ship_heading.rate_hz", "not a whole multiple");
  ExpectBad("sim:\n  dt_s: 0.02\nsensing:\n  cable_length:\n    latency_s: 0.03\n", 5,
            "sensing.cable_length.latency_s", "not a whole multiple");
  ExpectBad("sim:\n  dt_s: 0.01\nsensing:\n  cable_length:\n    latency_s: 2\n", 5,
            "sensing.cable_length.latency_s", "more than 64");
  ExpectBad("sensing:\n  cable_angles_deck:\n    dropout_windows_s: [[12, 10]]\n", 3,
            "sensing.cable_angles_deck.dropout_windows_s[0]", "after start_s");
  ExpectBad("sensing:\n  cable_angles_deck:\n    dropout_windows_s: [10, 12]\n", 3,
            "sensing.cable_angles_deck.dropout_windows_s[0]", "[start_s, end_s]");
  ExpectBad("sensing:\n  body_rates:\n    dropout_prob: 1.5\n", 3, "sensing.body_rates.dropout_prob",
            "out of range");
  ExpectBad("seed: -1\n", 1, "seed", "out of range");
  ExpectBad("seed: 1.5\n", 1, "seed", "whole number");
  ExpectBad("estimation:\n  deck:\n    num_modes: 2\n    initial_freq_hz: [0.5]\n", 4,
            "estimation.deck.initial_freq_hz", "num_modes = 2");
  ExpectBad("estimation:\n  deck:\n    num_modes: 4\n", 3, "estimation.deck.num_modes", "out of range");
  ExpectBad("estimation:\n  heli:\n    tau_s: 1\n", 3, "estimation.heli.tau_s", "unknown key");
  ExpectBad("estimation:\n  deck:\n    min_freq_hz: 0.5\n    max_freq_hz: 0.1\n", 4, "estimation.deck.max_freq_hz",
            "must be below");
}

// ---------------------------------------------------------------- issue 9: hardening
// Each case failed before the hardening (an abort, a wrong key, several lines, or a run of
// something other than what was written).

namespace {

// The scenario of overrides on a small truth-mode base, or the error's message.
std::string SetError(const std::vector<std::string>& sets, const std::string& yaml = "") {
  try {
    tl::LoadScenarioText(yaml, kFile, "", "t", sets);
  } catch (const tl::ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected a ConfigError";
  return "";
}

}  // namespace

TEST(Hardening, NonScalarKeysAreRefusedNotAborted) {
  ExpectBad("[a, b]: 1\n", 1, "", "a key must be a plain name");
  ExpectBad("sim:\n  {a: 1}: 2\n", 2, "sim", "a key must be a plain name");
  ExpectBad("~: 1\n", 1, "", "a key must be a plain name");
  ExpectBad("controller:\n  llc:\n    [kp]: 1\n", 3, "controller.llc", "a key must be a plain name");
  // In a --set value too, named by the argument.
  const std::string set = SetError({"sim={[a]: 1}"});
  EXPECT_TRUE(set.starts_with("--set 'sim={[a]: 1}': a key must be a plain name")) << set;
}

TEST(Hardening, AliasesThatContainThemselvesOrExplodeAreRefused) {
  // A node its own descendant crashed the loader (stack overflow, found by issue 10's
  // sweep-spec fuzzer); ten levels of ten-fold aliases expand 11 bytes a level to 1e7 nodes.
  ExpectBad("name: &a [*a]\n", 0, "", "nested more than 200 levels deep (an alias that contains itself?)");
  std::string bomb = "description: [&a0 [1,1,1,1,1,1,1,1,1,1]";
  for (int i = 1; i < 8; ++i) {
    const std::string prev = "*a" + std::to_string(i - 1);
    bomb += ", &a" + std::to_string(i) + " [" + prev;
    for (int k = 1; k < 10; ++k) bomb += "," + prev;
    bomb += "]";
  }
  ExpectBad(bomb + "]\n", 0, "", "the document expands to more than 200000 values");
  const std::string set = SetError({"name=&a [*a]"});
  EXPECT_TRUE(set.starts_with("--set 'name=&a [*a]': malformed value")) << set;
  // An alias of a small section is fine.
  EXPECT_NO_THROW(tl::LoadScenarioText("initial:\n  euler_rad: &e [0, 0, 0]\n  rate_body_radps: *e\n", kFile, "", "t"));
}

TEST(Hardening, AFolderIsNotAScenario) {
  TempDir dir;
  dir.Write("sub/x.txt", "");
  try {
    tl::LoadScenario((dir.path() / "sub").string());
    ADD_FAILURE() << "a folder loaded";
  } catch (const tl::ConfigError& e) {
    EXPECT_TRUE(Contains(e.what(), "is a folder")) << e.what();
  }
}

TEST(Hardening, InvalidUtf8IsRefusedInStringsAndEscapedInThePath) {
  ExpectBad("name: a\xff\n", 1, "name", "not valid UTF-8");
  ExpectBad("description: \xc3\x28\n", 1, "description", "not valid UTF-8");
  // A file whose name is not UTF-8 loads; its name and source are made printable.
  TempDir dir;
  const std::string path = dir.Write("bad\xff.yaml", "sim:\n  duration_s: 1\n");
  const tl::Scenario s = tl::LoadScenario(path);
  EXPECT_TRUE(tl::IsValidUtf8(s.name)) << s.name;
  EXPECT_TRUE(tl::IsValidUtf8(s.source)) << s.source;
  EXPECT_TRUE(Contains(s.name, "\\xFF")) << s.name;
  // A newline or escape byte in the path is escaped; UTF-8 beyond ASCII is kept.
  const std::string odd = dir.Write("caf\xc3\xa9\n\x1b.yaml", "sim:\n  duration_s: -1\n");
  try {
    tl::LoadScenario(odd);
    ADD_FAILURE() << "loaded";
  } catch (const tl::ConfigError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.find_first_of("\n\x1b"), std::string::npos) << m;
    EXPECT_TRUE(Contains(m, "caf\xc3\xa9\\x0A\\x1B.yaml")) << m;
  }
  EXPECT_TRUE(tl::IsValidUtf8("plain \xc3\xa9t\xc3\xa9 \xe2\x82\xac \xf0\x9f\x9a\x81"));
  for (const char* bad : {"\xc0\xaf", "\xed\xa0\x80", "\xf4\x90\x80\x80", "\xe2\x82", "\x80"}) {
    EXPECT_FALSE(tl::IsValidUtf8(bad)) << tl::Quoted(bad);
  }
}

TEST(Hardening, EchoedValuesAreQuotedEscapedAndTruncated) {
  // A quoted value holding newlines, where a number goes.
  const std::string msg = LoadError("sim:\n  dt_s: \"1\\n2\\n3\"\n");
  EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  EXPECT_TRUE(Contains(msg, "'1\\n2\\n3'")) << msg;
  // A huge binary value is cut to a bounded length.
  std::string big(100000, 'x');
  big[10] = '\x01';
  const std::string huge = SetError({"sim.dt_s=" + big});
  EXPECT_LT(huge.size(), 400u) << huge.size();
  EXPECT_TRUE(Contains(huge, "\\x01")) << huge;
  // A key with a newline in it (a YAML block key).
  const std::string key = LoadError("? |\n  a\n  b\n: 1\n");
  EXPECT_EQ(key.find('\n'), std::string::npos) << key;
}

TEST(Hardening, MalformedOrAmbiguousYamlIsRefused) {
  // An unclosed quote would swallow the rest of the file.
  ExpectBad("name: \"abc\nsim:\n  duration_s: 1\n", 1, "", "never closed");
  ExpectBad("sim:\n  duration_s: 2\ndescription: 'it is\n", 3, "", "never closed");
  // One document only.
  ExpectBad("sim:\n  duration_s: 2\n---\nsim:\n  duration_s: 3\n", 3, "", "second YAML document");
  // Nesting deep enough to exhaust a recursive parser.
  ExpectBad("a: " + std::string(100000, '['), 0, "", "nested too deeply");
  // A document end marker alone is fine.
  EXPECT_NO_THROW(tl::LoadScenarioText("sim:\n  duration_s: 2\n...\n", kFile, "", "t"));
  // Typing: a string is a string in the file and in --set alike.
  ExpectBad("sim:\n  duration_s: !!str 1\n", 2, "sim.duration_s", "expected a number");
  ExpectBad("sim:\n  duration_s: '1'\n", 2, "sim.duration_s", "expected a number");
  EXPECT_TRUE(Contains(SetError({"sim.duration_s='1'"}), "expected a number"));
  EXPECT_TRUE(Contains(SetError({"sim.duration_s=!!str 1"}), "expected a number"));
  EXPECT_TRUE(Contains(SetError({"sim.duration_s=\"1"}), "never closed"));
  EXPECT_TRUE(Contains(SetError({"sim.duration_s=1\n---\n2"}), "a second YAML document"));
  // yaml-cpp's LoadAll loops forever on a stray ',' at the top; one document is read.
  EXPECT_TRUE(Contains(SetError({"controller.model.Ncol=, dT_L = 0.02 s"}), "reads as nothing"));
  ExpectBad(", a\nsim:\n  duration_s: 1\n", 0, "", "reads as nothing");
  ExpectBad("sim:\n  duration_s: 2\n...\nsim: 3\n", 4, "", "second YAML document");
  EXPECT_NO_THROW(tl::LoadScenarioText("%YAML 1.2\n---\nsim:\n  duration_s: 2\n...\n# end\n", kFile, "", "t"));
  EXPECT_NO_THROW(tl::LoadScenarioText("~\n", kFile, "", "t"));
  EXPECT_TRUE(Contains(SetError({"sensing.ideal='true'"}), "expected true or false"));
  // Explicit numeric tags are numbers.
  EXPECT_DOUBLE_EQ(tl::LoadScenarioText("sim:\n  duration_s: !!float 2\n", kFile, "", "t").sim.duration_s, 2.0);
  EXPECT_DOUBLE_EQ(tl::LoadScenarioText("", kFile, "", "t", {"sim.duration_s=!!int 4"}).sim.duration_s, 4.0);
}

TEST(Hardening, HugeAndTinyPeriodsAreRefusedByRangeNamingTheKey) {
  const std::string rate = SetError({"sensing.mode=measured", "sensing.gnss_position.rate_hz=2.3e-8"});
  EXPECT_TRUE(NamesKey(rate, "sensing.gnss_position.rate_hz")) << rate;
  EXPECT_TRUE(Contains(rate, "more than")) << rate;
  const std::string win = SetError({"sensing.cable_angles_deck.dropout_windows_s=[[0, 1e300]]"});
  EXPECT_TRUE(NamesKey(win, "sensing.cable_angles_deck.dropout_windows_s[0]")) << win;
  EXPECT_TRUE(Contains(win, "out of range")) << win;
  const std::string dur = SetError({"sim.duration_s=1e300"});
  EXPECT_TRUE(NamesKey(dur, "sim.duration_s") && Contains(dur, "out of range")) << dur;
  const std::string out = SetError({"output.rate_hz=1e-300"});
  EXPECT_TRUE(NamesKey(out, "output.rate_hz") && Contains(out, "more than")) << out;
  const std::string hlc = SetError({"controller.dt_hlc_s=1e300"});
  EXPECT_TRUE(NamesKey(hlc, "controller.dt_hlc_s") && Contains(hlc, "out of range")) << hlc;
  const std::string noise = SetError({"sensing.mode=measured", "sensing.noise_scale=1e300"});
  EXPECT_TRUE(NamesKey(noise, "sensing.noise_scale") && Contains(noise, "out of range")) << noise;
}

TEST(Hardening, DerivedChecksNameTheUsersKey) {
  // A step longer than the default output period blames sim.dt_s, not output.rate_hz.
  const std::string out = SetError({"sim.dt_s=0.25"});
  EXPECT_TRUE(Contains(out, "--set 'sim.dt_s=0.25': sim.dt_s: makes the default")) << out;
  // With every period fitting, a truth run at dt 0.25 loads: the estimator's time
  // constant only matters on a measured run ...
  const std::vector<std::string> fit = {"sim.dt_s=0.25", "controller.dt_llc_s=0.25", "controller.dt_hlc_s=0.25",
                                        "output.rate_hz=4"};
  EXPECT_NO_THROW(tl::LoadScenarioText("", kFile, "", "t", fit));
  // ... where it is named with the key that broke it.
  std::vector<std::string> measured = fit;
  measured.push_back("sensing.mode=measured");
  const std::string tau = SetError(measured);
  EXPECT_TRUE(Contains(tau, "sim.dt_s: makes the default estimation.heli.attitude_tau_s invalid")) << tau;
  // The autopilot's model, inherited or its own.
  const std::string own = SetError({"controller.model.Xa=0"});
  EXPECT_TRUE(Contains(own, "--set 'controller.model.Xa=0': controller.model.Xa: must be non-zero")) << own;
  ExpectBad("helicopter:\n  Zcol: 0\n", 2, "helicopter.Zcol", "must be non-zero");
  // An open-loop run has no controller to invert.
  TempDir dir;
  dir.Write("u.csv", std::string(kCsvHeader) + "0,0,0,-0.9,0,0\n");
  EXPECT_NO_THROW(tl::LoadScenarioText("helicopter:\n  Xa: 0\nopen_loop:\n  inputs_csv: u.csv\n", kFile,
                                       dir.path().string(), "t"));
}

TEST(Hardening, NumbersInMessagesAreExact) {
  const std::string seed = SetError({"seed=3000000000"});
  EXPECT_TRUE(Contains(seed, "in [0, 2147483647]")) << seed;
  EXPECT_TRUE(Contains(SetError({"sim.duration_s=20.01"}), "period 20.01 s is not a whole multiple of sim.dt_s = 0.02 s"));
}

TEST(Hardening, UnknownKeysSuggestTheClosestAndListTheValidOnes) {
  const std::string msg = LoadError("sim:\n  dt: 0.01\n");
  EXPECT_TRUE(Contains(msg, "did you mean sim.dt_s?")) << msg;
  EXPECT_TRUE(Contains(msg, "Valid keys in sim: dt_s, duration_s")) << msg;
  const std::string top = LoadError("sensnig:\n  mode: measured\n");
  EXPECT_TRUE(Contains(top, "did you mean sensing?")) << top;
  const std::string far = LoadError("zzzzzzzz: 1\n");
  EXPECT_FALSE(Contains(far, "did you mean")) << far;
  EXPECT_TRUE(Contains(far, "Valid keys at the top: name")) << far;
}

TEST(Hardening, AnEmptyScenarioIsThePapersCase) {
  const tl::Scenario empty = tl::LoadScenarioText("", kFile, "", "e");
  const tl::Scenario paper = tl::LoadScenario("paper");
  EXPECT_EQ(empty.steps, paper.steps);
  EXPECT_EQ(empty.llc_every, paper.llc_every);
  EXPECT_EQ(empty.hlc_every, paper.hlc_every);
  EXPECT_DOUBLE_EQ(empty.sim.dt_s, paper.sim.dt_s);
  EXPECT_EQ(empty.controller.hlc.kp_att_per_s2, paper.controller.hlc.kp_att_per_s2);
  EXPECT_EQ(empty.controller.hlc.kd_att_per_s, paper.controller.hlc.kd_att_per_s);
  EXPECT_DOUBLE_EQ(empty.controller.hlc.weight_tension, paper.controller.hlc.weight_tension);
  EXPECT_EQ(empty.controller.hlc.formulation, paper.controller.hlc.formulation);
  EXPECT_EQ(empty.ship.kind, paper.ship.kind);
  EXPECT_TRUE(empty.warnings.empty());
}

TEST(Hardening, SettingsWithNoEffectAreRefusedOrWarned) {
  ExpectBad("ship:\n  kind: multisine\n", 2, "ship.kind", "no components");
  ExpectBad("ship:\n  kind: multisine\n  multisine:\n    roll:\n      - {amp: 5, freq_hz: 0.1}\n", 5,
            "ship.multisine.roll[0].amp", "5 rad is more than pi/2: angles are in radians (5 deg would be 0.0872665 rad)");
  const auto warnings = [](const std::string& yaml, const std::vector<std::string>& sets = {}) {
    return tl::LoadScenarioText(yaml, kFile, "", "t", sets).warnings;
  };
  const auto has = [](const std::vector<std::string>& w, const std::string& what) {
    for (const std::string& l : w) {
      if (Contains(l, what) && l.find('\n') == std::string::npos) return true;
    }
    return false;
  };
  auto w = warnings("sensing:\n  gnss_position:\n    sigma_m: 0.5\n");
  EXPECT_TRUE(has(w, "scen.yaml:3: sensing.gnss_position.sigma_m: has no effect with sensing.mode truth")) << w.size();
  w = warnings("", {"estimation.deck.num_modes=2", "estimation.deck.initial_freq_hz=[0.4, 0.8]"});
  EXPECT_TRUE(has(w, "--set 'estimation.deck.num_modes=2': estimation.deck.num_modes: has no effect"));
  w = warnings("controller:\n  dt_hlc_s: 30\n");
  EXPECT_TRUE(has(w, "controller.dt_hlc_s: 30 s is longer than sim.duration_s = 20 s"));
  w = warnings("controller:\n  xy_hold:\n    kp_per_s2: 1\n");
  EXPECT_TRUE(has(w, "scen.yaml:3: controller.xy_hold.kp_per_s2: has no effect: the x/y hold is off"));
  w = warnings("controller:\n  xy_hold:\n    capture:\n      near_m: 0.5\n");
  EXPECT_TRUE(has(w, "scen.yaml:4: controller.xy_hold.capture.near_m: has no effect: capture is off"));
  w = warnings("helicopter:\n  tau_f: 0.05\n  Ab: -0.2\n");
  EXPECT_TRUE(has(w, "scen.yaml:2: helicopter.tau_f: has no effect: the plant takes the rotor response"));
  EXPECT_TRUE(has(w, "scen.yaml:3: helicopter.Ab: has no effect"));
  w = warnings("controller:\n  hlc: robust\n  robust:\n    moment_observer_hz: 8\n    compensate_sensor_latency: false\n");
  EXPECT_TRUE(w.empty()) << "the observer pairs the late gyros with the command that acted then (test_autopilot)";
  w = warnings("plant:\n  contact:\n    enabled: true\n");
  EXPECT_TRUE(has(w, "sim.plant_substeps: 1 RK4 step(s) of sim.dt_s = 0.02 s are coarser than the 2.5 ms"));
  w = warnings("sim:\n  plant_substeps: 8\nplant:\n  contact:\n    enabled: true\n");
  EXPECT_TRUE(w.empty()) << "8 steps of 2.5 ms resolve the contact (docs/contact.md)";
  ExpectBad("plant:\n  contact:\n    back_m: 0.6\n", 0, "plant.contact.back_m", "must be < plant.contact.front_m");
  w = warnings("metrics:\n  settle_s: 25\n");
  EXPECT_TRUE(has(w, "metrics.settle_s: is not before the end of the run"));
  for (const tl::BuiltinScenario& b : tl::BuiltinScenarios()) {
    EXPECT_TRUE(tl::LoadScenario(b.name).warnings.empty()) << b.name;
  }
}

TEST(Keys, EveryKeyIsDeclaredOnceWithAUnitRuleAndLoads) {
  const tl::KeyCatalog keys = tl::DescribeScenarioKeys();
  EXPECT_GT(keys.size(), 200u);
  std::set<std::string> seen;
  for (const tl::KeyInfo& k : keys) {
    EXPECT_TRUE(seen.insert(k.path).second) << "declared twice: " << k.path;
    EXPECT_FALSE(k.meaning.empty()) << k.path;
    // The unit rule: a suffix names the unit, and the unit column agrees with it.
    for (const auto& [suffix, unit] : {std::pair{"_s", "s"}, std::pair{"_m", "m"}, std::pair{"_deg", "deg"},
                                       std::pair{"_hz", "Hz"}, std::pair{"_N", "N"}, std::pair{"_rad", "rad"}}) {
      if (k.path.ends_with(suffix) && !k.path.ends_with("_per_sqrt_s") && !k.path.ends_with("_per_s") &&
          !k.path.ends_with("_per_m")) {
        EXPECT_EQ(k.unit, unit) << k.path;
      }
    }
    for (const auto& [suffix, unit] : {std::pair{"_per_s", "1/s"}, std::pair{"_per_s2", "1/s^2"},
                                       std::pair{"_N_per_m", "N/m"}, std::pair{"_Ns_per_m", "N s/m"}}) {
      if (k.path.ends_with(suffix)) {
        EXPECT_EQ(k.unit, unit) << k.path;
      }
    }
    // Every key is known to the reader: setting it never says "unknown key".
    if (k.kind == "number" || k.kind == "integer" || k.kind == "true|false" || k.kind == "choice" ||
        k.kind == "3 numbers") {
      if (k.path.find("[]") != std::string::npos) continue;  // inside a list item
      std::string value = k.fallback;
      if (k.kind == "choice") value = value.substr(0, value.find(','));
      try {
        tl::LoadScenarioText("", kFile, "", "t", {k.path + "=" + value});
      } catch (const tl::ConfigError& e) {
        EXPECT_FALSE(Contains(e.what(), "unknown key")) << e.what();
      }
    }
  }
  for (const char* must : {"sensing.gnss_position.sigma_m", "sensing.ahrs_euler.bias_walk_deg_per_sqrt_s",
                           "sensing.ship_heading.dropout_windows_s", "helicopter.Lb", "controller.model.Ma",
                           "ship.multisine.roll[].amp", "estimation.deck.initial_freq_hz"}) {
    EXPECT_TRUE(seen.count(must)) << must;
  }
}

TEST(Keys, DocsKeysMdIsTheCatalog) {
  // docs/keys.md holds the generated table between its markers: `tetherland keys
  // --markdown` writes it. A key added, removed or changed without it fails here.
  const std::string doc = ReadFile(fs::path(TL_SOURCE_DIR) / "docs" / "keys.md");
  const std::string begin = "<!-- keys:begin -->\n", end = "<!-- keys:end -->";
  const size_t a = doc.find(begin), b = doc.find(end);
  ASSERT_NE(a, std::string::npos);
  ASSERT_NE(b, std::string::npos);
  EXPECT_EQ(doc.substr(a + begin.size(), b - a - begin.size()), tl::KeyCatalogMarkdown(tl::DescribeScenarioKeys()))
      << "docs/keys.md is out of date: regenerate it with scripts/update-keys-doc.sh";
}

// ---------------------------------------------------------------- a campaign's base

TEST(Overrides, ANumberReadsAsTheSameNumberWrittenInTheFile) {
  // Numbers skip the YAML parser (ApplyOverride): each reads as it does in the file, or
  // fails in both; the near misses take the parser and must agree too.
  for (const char* text : {"3", "3.", "3.0", "+3", "0.3e1", "30e-1", "3E0", "003", ".5", "+.5e+1", "-3", "1e400",
                           "0", "3.0.0", "1e", "e5", "-", ".", "3 ", " 3", "0x10", "1_0"}) {
    std::string via_file, via_set;
    double file_s = -1, set_s = -1;
    try {
      file_s = tl::LoadScenarioText(std::string("sim:\n  duration_s: ") + text + "\n", kFile, "", "t").sim.duration_s;
    } catch (const tl::ConfigError& e) {
      via_file = e.what();
    }
    try {
      set_s = tl::LoadScenarioText("", kFile, "", "t", {std::string("sim.duration_s=") + text}).sim.duration_s;
    } catch (const tl::ConfigError& e) {
      via_set = e.what();
    }
    EXPECT_EQ(via_file.empty(), via_set.empty()) << "'" << text << "': " << via_file << " | " << via_set;
    EXPECT_EQ(file_s, set_s) << "'" << text << "'";
  }
}

// What a load gives that the simulation or the messages read.
struct LoadOutcome {
  tl::KeyValues values;
  std::string error, name, source, csv;
  std::vector<std::string> warnings;
  int kind = -1, mode = -1;
  long long steps = 0;
  bool operator==(const LoadOutcome&) const = default;
};

template <class Load>
LoadOutcome Outcome(Load&& load) {
  LoadOutcome o;
  try {
    const tl::Scenario s = load(&o.values);
    o.name = s.name, o.source = s.source, o.csv = s.open_loop_csv, o.warnings = s.warnings;
    o.kind = static_cast<int>(s.ship.kind), o.mode = static_cast<int>(s.sensing.mode), o.steps = s.steps;
  } catch (const tl::ConfigError& e) {
    o.error = e.what();
    o.values.clear();
  }
  return o;
}

TEST(ScenarioDocument, LoadsWhatLoadScenarioLoadsWithTheSameMessages) {
  TempDir dir;
  dir.Write("in.csv", std::string(kCsvHeader) + "0,0,0,0,0,0\n1,0,0,0,0,0\n");
  const std::string file = dir.Write("base.yaml",
                                     "# a base file\nsim:\n  duration_s: 2\ncontroller:\n  dt_hlc_s: 0.04\n");
  const std::string open_loop = dir.Write("ol.yaml", "sim:\n  duration_s: 1\nopen_loop:\n  inputs_csv: in.csv\n");
  const std::vector<std::vector<std::string>> sets = {
      {},
      {"sim.duration_s=7", "seed=12", "controller.model.Ixx=0.2"},
      {"ship.kind=multisine", "ship.multisine.roll=[{amp: 0.05, freq_hz: 0.2, phase_rad: 0}]",
       "ship.multisine.roll[0].freq_hz=0.3"},
      {"metrics.settle_s=1000"},                       // warns
      {"sim.duration_s=0.02"},                         // warns, naming a line of the file base
      {"sim.duration_s=-1"},                           // fails at the override
      {"sim.dt_s=0.03"},                               // fails at a key of the base's
      {"sensing.mode=measured", "sensing.noise_scale=2"},
      {"controller.kp=1"},                             // unknown key
  };
  for (const std::string& base : {std::string("paper"), std::string("paper-long"), std::string("paper-measured"),
                                   file, open_loop}) {
    const tl::ScenarioDocument doc(base);
    for (const auto& o : sets) {
      const LoadOutcome exact = Outcome([&](tl::KeyValues* v) { return tl::LoadScenario(base, o, v); });
      const LoadOutcome reused = Outcome([&](tl::KeyValues* v) { return doc.Load(o, v); });
      const LoadOutcome again = Outcome([&](tl::KeyValues* v) { return doc.Load(o, v); });
      std::string sets_text;
      for (const std::string& kv : o) sets_text += kv + " ";
      EXPECT_TRUE(exact == reused && exact == again) << base << " with " << sets_text << ": " << exact.error << " | "
                                                     << reused.error;
    }
  }
  // The file base's messages still name its lines (line 3: duration_s, 2 s in steps of 0.03 s).
  const LoadOutcome bad = Outcome([&](tl::KeyValues* v) { return tl::ScenarioDocument(file).Load({"sim.dt_s=0.03"}, v); });
  EXPECT_TRUE(Contains(bad.error, "base.yaml:3")) << bad.error;
  const LoadOutcome warned =
      Outcome([&](tl::KeyValues* v) { return tl::ScenarioDocument(file).Load({"sim.duration_s=0.02"}, v); });
  ASSERT_FALSE(warned.warnings.empty());
  EXPECT_TRUE(Contains(warned.warnings[0], "base.yaml:5: controller.dt_hlc_s")) << warned.warnings[0];
}

TEST(ScenarioDocument, LoadsOnTwoThreadsAtOnce) {
  // Each thread has its own parse of the text: loads on two threads are the same loads.
  const tl::ScenarioDocument doc("paper-measured");
  const LoadOutcome exact =
      Outcome([&](tl::KeyValues* v) { return tl::LoadScenario("paper-measured", {"seed=5"}, v); });
  std::atomic<int> same{0};
  const auto work = [&] {
    for (int i = 0; i < 50; ++i) {
      same += Outcome([&](tl::KeyValues* v) { return doc.Load({"seed=5"}, v); }) == exact;
    }
  };
  std::thread a(work), b(work);
  a.join();
  b.join();
  EXPECT_EQ(same.load(), 100);
}

TEST(ScenarioDocument, RefusesWhatLoadScenarioRefuses) {
  for (const char* bad : {"no-such-scenario", "/"}) {
    std::string a, b;
    try {
      tl::LoadScenario(bad);
    } catch (const tl::ConfigError& e) {
      a = e.what();
    }
    try {
      tl::ScenarioDocument d(bad);
    } catch (const tl::ConfigError& e) {
      b = e.what();
    }
    EXPECT_FALSE(a.empty());
    EXPECT_EQ(a, b);
  }
  TempDir dir;
  EXPECT_THROW(tl::ScenarioDocument(dir.Write("m.yaml", "sim: [\n")), tl::ConfigError);
}
