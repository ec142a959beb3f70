// Open-loop mode: the inputs CSV reader, its zero-order hold, and a replay through
// tl::Simulate (hover trim stays put, negative tension is counted, the trajectory is the
// plain RK4 integration of the held inputs).
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "temp_dir.h"

#include "tl/config/inputs_csv.h"
#include "tl/config/scenario.h"
#include "tl/config/yaml_reader.h"
#include "tl/plant/plant.h"
#include "tl/sim/output.h"
#include "tl/sim/simulator.h"

namespace fs = std::filesystem;

namespace {

using tl::testing::TempDir;

constexpr const char* kHeader = "t,a,b,dcol,dped,F\n";

// Shortest round-trip text of v, so a CSV carries the exact double.
std::string Num(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

std::string Row(double t, const tl::Inputs& u) {
  return Num(t) + "," + Num(u.a) + "," + Num(u.b) + "," + Num(u.dcol) + "," + Num(u.dped) + "," +
         Num(u.tension_N) + "\n";
}

// Hover trim of a level, resting helicopter with the cable straight down pulling F:
// rotor force balances weight plus F, the tail rotor cancels the collective's yaw moment.
tl::Inputs HoverTrim(const tl::HelicopterParams& p, double F) {
  tl::Inputs u;
  u.a = 0.0;
  u.b = 0.0;
  u.dcol = -(p.g_mps2 + F / p.m) / p.Zcol;
  u.dped = -p.Ncol * u.dcol / p.Nped;
  u.tension_N = F;
  return u;
}

// Open-loop scenario text on deck `kind`, reading inputs from csv.
std::string OpenLoopYaml(const std::string& csv, const std::string& kind, double duration_s,
                         double settle_s = 0.0) {
  return "sim:\n  duration_s: " + Num(duration_s) + "\n  dt_s: 0.01\n"
         "ship:\n  kind: " + kind + "\n"
         "controller:\n  h_d_m: 2.0\n"
         "open_loop:\n  inputs_csv: " + csv + "\n"
         "output:\n  rate_hz: 100\n"
         "metrics:\n  settle_s: " + Num(settle_s) + "\n";
}

bool SameInputs(const tl::Inputs& x, const tl::Inputs& y) {
  return x.a == y.a && x.b == y.b && x.dcol == y.dcol && x.dped == y.dped && x.tension_N == y.tension_N;
}

}  // namespace

// ---------------------------------------------------------------- reading the CSV

TEST(LoadInputsCsv, ReadsRowsInOrder) {
  TempDir dir;
  const std::string path = dir.Write("u.csv", std::string(kHeader) +
                                                  "0,0.01,-0.02,-1.1,0.05,40\n"
                                                  "0.25,1e-3,2E-3,-1,-0.5,0\n"
                                                  "\n"
                                                  "1.5,0,0,-0.9,0,-12.5\n");
  const std::vector<tl::InputSample> rows = tl::LoadInputsCsv(path);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0].t_s, 0.0);
  EXPECT_EQ(rows[0].u.a, 0.01);
  EXPECT_EQ(rows[0].u.b, -0.02);
  EXPECT_EQ(rows[0].u.dcol, -1.1);
  EXPECT_EQ(rows[0].u.dped, 0.05);
  EXPECT_EQ(rows[0].u.tension_N, 40.0);
  EXPECT_EQ(rows[1].t_s, 0.25);
  EXPECT_EQ(rows[1].u.a, 1e-3);
  EXPECT_EQ(rows[1].u.b, 2e-3);
  EXPECT_EQ(rows[2].t_s, 1.5);
  EXPECT_EQ(rows[2].u.tension_N, -12.5);  // read as given; the plant clamps it
}

TEST(LoadInputsCsv, AcceptsCrLfLineEnds) {
  TempDir dir;
  const std::string path = dir.Write("u.csv", "t,a,b,dcol,dped,F\r\n0,0,0,-1,0,50\r\n0.5,0,0,-1,0,60\r\n");
  const auto rows = tl::LoadInputsCsv(path);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[1].u.tension_N, 60.0);
}

TEST(LoadInputsCsv, BadFilesThrowNamingFileAndLine) {
  TempDir dir;
  struct Case {
    std::string text;
    std::string where;  // ":<line>:" expected after the path, or ":" for none
    std::string what;
  };
  const std::vector<Case> cases = {
      {"t,a,b,dcol,dped\n0,0,0,-1,0\n", ":1:", "header"},
      {"", ":1:", "empty"},
      {kHeader, ":", "no data rows"},
      {std::string(kHeader) + "0,0,0,-1,0,50\n0.1,0,zz,-1,0,50\n", ":3:", "zz"},
      {std::string(kHeader) + "0,0,0,-1,0,50\n0.1,0,0,-1,0\n", ":3:", "6 comma-separated numbers"},
      {std::string(kHeader) + "0,0,0,-1,0,50\n0,0,0,-1,0,50\n", ":3:", "t must increase"},
      {std::string(kHeader) + "0.5,0,0,-1,0,50\n0.4,0,0,-1,0,50\n", ":3:", "t must increase"},
  };
  for (const Case& c : cases) {
    const std::string path = dir.Write("bad.csv", c.text);
    SCOPED_TRACE("csv:\n" + c.text);
    try {
      tl::LoadInputsCsv(path);
      ADD_FAILURE() << "no ConfigError";
    } catch (const tl::ConfigError& e) {
      const std::string msg = e.what();
      EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
      EXPECT_NE(msg.find(path + c.where), std::string::npos) << msg;
      EXPECT_NE(msg.find(c.what), std::string::npos) << msg;
    }
  }
  try {
    tl::LoadInputsCsv((dir.path() / "absent.csv").string());
    ADD_FAILURE() << "no ConfigError for a missing file";
  } catch (const tl::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("absent.csv"), std::string::npos) << e.what();
  }
}

// ---------------------------------------------------------------- zero-order hold

TEST(HoldInput, ZeroOrderHoldOverTime) {
  std::vector<tl::InputSample> s(3);
  s[0].t_s = 0.5;  s[0].u.a = 1.0;
  s[1].t_s = 1.0;  s[1].u.a = 2.0;
  s[2].t_s = 2.0;  s[2].u.a = 3.0;
  size_t cursor = 0;
  EXPECT_EQ(tl::HoldInput(s, 0.0, &cursor).a, 1.0);    // before the first sample: the first
  EXPECT_EQ(tl::HoldInput(s, 0.5, &cursor).a, 1.0);
  EXPECT_EQ(tl::HoldInput(s, 0.999, &cursor).a, 1.0);  // held until the next sample's time
  EXPECT_EQ(tl::HoldInput(s, 1.0, &cursor).a, 2.0);    // a sample applies from its own time
  EXPECT_EQ(cursor, 1u);
  EXPECT_EQ(tl::HoldInput(s, 1.5, &cursor).a, 2.0);
  EXPECT_EQ(tl::HoldInput(s, 2.0, &cursor).a, 3.0);
  EXPECT_EQ(tl::HoldInput(s, 100.0, &cursor).a, 3.0);  // after the last: the last
  EXPECT_EQ(cursor, 2u);
}

TEST(HoldInput, SkipsSamplesBetweenCalls) {
  std::vector<tl::InputSample> s(5);
  for (int i = 0; i < 5; ++i) {
    s[i].t_s = 0.1 * i;
    s[i].u.tension_N = 10.0 * i;
  }
  size_t cursor = 0;
  EXPECT_EQ(tl::HoldInput(s, 0.35, &cursor).tension_N, 30.0);
  EXPECT_EQ(cursor, 3u);
}

TEST(HoldInput, SampleAppliesAtTheTickOfItsTime) {
  // A sample at 0.3 s applies at tick 30 of dt = 0.01 s (30 * 0.01 and 0.3 may differ in
  // the last bit) and not a microsecond before.
  std::vector<tl::InputSample> s(2);
  s[0].t_s = 0.0;
  s[1].t_s = 0.3;
  s[1].u.b = 7.0;
  size_t c1 = 0;
  EXPECT_EQ(tl::HoldInput(s, 30 * 0.01, &c1).b, 7.0);
  size_t c2 = 0;
  EXPECT_EQ(tl::HoldInput(s, 0.1 + 0.2, &c2).b, 7.0);
  size_t c3 = 0;
  EXPECT_EQ(tl::HoldInput(s, 0.3 - 1e-6, &c3).b, 0.0);
}

// ---------------------------------------------------------------- open-loop runs

TEST(OpenLoopRun, HoverTrimOnAStaticDeckStaysPut) {
  TempDir dir;
  const tl::HelicopterParams heli;
  const tl::Inputs trim = HoverTrim(heli, 50.0);
  dir.Write("trim.csv", std::string(kHeader) + Row(0.0, trim) + Row(2.0, trim));
  const tl::Scenario s = tl::LoadScenarioText(OpenLoopYaml("trim.csv", "static", 5.0), "ol.yaml",
                                              dir.path().string(), "ol");
  ASSERT_EQ(s.open_loop.size(), 2u);
  tl::MemorySink sink;
  const tl::RunResult r = tl::Simulate(s, &sink);
  EXPECT_TRUE(r.ok) << r.reason;
  EXPECT_EQ(r.reason, "completed");
  EXPECT_DOUBLE_EQ(r.sim_time_s, 5.0);
  EXPECT_EQ(r.steps, 500);
  const tl::StateVec x0 = tl::InitialState(s);
  EXPECT_NEAR(x0[2], -2.0, 1e-15);
  EXPECT_LT((r.final_state - x0).cwiseAbs().maxCoeff(), 1e-9) << r.final_state.transpose();
  ASSERT_EQ(sink.rows.size(), 501u);
  for (const tl::LogRow& row : sink.rows) {
    ASSERT_LT((row.x - x0).cwiseAbs().maxCoeff(), 1e-9) << "t = " << row.t_s;
    ASSERT_TRUE(SameInputs(row.u, trim)) << "t = " << row.t_s;
    ASSERT_TRUE(std::isnan(row.p_d_N[0]) && std::isnan(row.hlc_residual_Nm));  // no controller
  }
  EXPECT_EQ(r.whole.hlc_solves, 0);
  EXPECT_EQ(r.whole.negative_tension_clamps, 0);
  for (long long n : r.whole.saturations) EXPECT_EQ(n, 0);
  EXPECT_LT(r.whole.max_abs_z_err_m, 1e-9);
  EXPECT_EQ(r.whole.input_min[4], 50.0);
  EXPECT_EQ(r.whole.input_max[4], 50.0);
}

TEST(OpenLoopRun, NegativeTensionRowIsCountedAndClampedToZero) {
  TempDir dir;
  const tl::HelicopterParams heli;
  const tl::Inputs trim = HoverTrim(heli, 50.0);
  tl::Inputs slack = trim;
  slack.tension_N = -10.0;
  tl::Inputs zero = trim;
  zero.tension_N = 0.0;
  dir.Write("neg.csv", std::string(kHeader) + Row(0.0, trim) + Row(0.5, slack) + Row(0.8, trim));
  dir.Write("zero.csv", std::string(kHeader) + Row(0.0, trim) + Row(0.5, zero) + Row(0.8, trim));
  const tl::Scenario neg = tl::LoadScenarioText(OpenLoopYaml("neg.csv", "static", 1.0), "n.yaml",
                                                dir.path().string(), "n");
  const tl::Scenario zer = tl::LoadScenarioText(OpenLoopYaml("zero.csv", "static", 1.0), "z.yaml",
                                                dir.path().string(), "z");
  const tl::RunResult rn = tl::Simulate(neg, nullptr);
  const tl::RunResult rz = tl::Simulate(zer, nullptr);
  ASSERT_TRUE(rn.ok) << rn.reason;
  ASSERT_TRUE(rz.ok) << rz.reason;
  // One negative command (held for 30 ticks) is one clamp.
  EXPECT_EQ(rn.whole.negative_tension_clamps, 1);
  EXPECT_EQ(rn.settled.negative_tension_clamps, 1);  // settle_s = 0
  EXPECT_EQ(rz.whole.negative_tension_clamps, 0);
  EXPECT_EQ(rn.whole.input_min[4], -10.0);  // the command as logged
  // The plant applied max(F, 0): same motion as commanding zero.
  EXPECT_EQ(rn.final_state, rz.final_state);
  // And the slack cable did change the motion against the trim.
  EXPECT_GT((rn.final_state - tl::InitialState(neg)).cwiseAbs().maxCoeff(), 1e-3);
}

TEST(OpenLoopRun, EachNegativeRowCountsAndTheSettledWindowOnlyItsOwn) {
  TempDir dir;
  const tl::Inputs trim = HoverTrim(tl::HelicopterParams{}, 50.0);
  tl::Inputs a = trim, b = trim, c = trim;
  a.tension_N = -1.0;
  b.tension_N = -2.0;
  c.tension_N = -3.0;
  // Three negative commands: at 0.2 (before settle_s = 0.5), 0.6 and 0.7 (after).
  dir.Write("neg.csv", std::string(kHeader) + Row(0.0, trim) + Row(0.2, a) + Row(0.3, trim) + Row(0.6, b) +
                           Row(0.7, c) + Row(0.8, trim));
  const tl::Scenario s = tl::LoadScenarioText(OpenLoopYaml("neg.csv", "static", 1.0, 0.5), "n.yaml",
                                              dir.path().string(), "n");
  const tl::RunResult r = tl::Simulate(s, nullptr);
  ASSERT_TRUE(r.ok) << r.reason;
  EXPECT_EQ(r.whole.negative_tension_clamps, 3);
  EXPECT_EQ(r.settled.negative_tension_clamps, 2);
}

TEST(OpenLoopRun, TrajectoryEqualsDirectRk4WithHeldInputs) {
  TempDir dir;
  const tl::HelicopterParams heli;
  const tl::Inputs trim = HoverTrim(heli, 50.0);
  // Varying inputs, some rows between ticks (0.013, 0.4567), some on ticks; a moving deck.
  std::vector<tl::InputSample> rows = {
      {0.0, trim},
      {0.013, {0.01, -0.005, trim.dcol - 0.05, trim.dped + 0.01, 60.0}},
      {0.25, {-0.008, 0.004, trim.dcol + 0.02, trim.dped - 0.02, 40.0}},
      {0.4567, {0.0, 0.0, trim.dcol, trim.dped, -5.0}},
      {1.2, {0.003, 0.002, trim.dcol - 0.01, trim.dped, 55.0}},
  };
  std::string csv = kHeader;
  for (const auto& r : rows) csv += Row(r.t_s, r.u);
  dir.Write("u.csv", csv);
  const tl::Scenario s = tl::LoadScenarioText(OpenLoopYaml("u.csv", "paper", 2.0), "u.yaml",
                                              dir.path().string(), "u");
  ASSERT_EQ(s.output_every, 1);
  tl::MemorySink sink;
  const tl::RunResult res = tl::Simulate(s, &sink);
  ASSERT_TRUE(res.ok) << res.reason;
  ASSERT_EQ(sink.rows.size(), static_cast<size_t>(s.steps + 1));

  // Reference: the same initial state, a hand-written hold (the last row with t_row <= t),
  // and the plant's RK4 step.
  tl::StateVec x = tl::InitialState(s);
  double max_diff = 0.0;
  for (long long k = 0; k <= s.steps; ++k) {
    const double t = static_cast<double>(k) * s.sim.dt_s;
    tl::Inputs u = rows[0].u;
    for (const auto& r : rows) {
      if (r.t_s <= t + 1e-9) u = r.u;
    }
    const tl::LogRow& row = sink.rows[static_cast<size_t>(k)];
    ASSERT_NEAR(row.t_s, t, 1e-12);
    ASSERT_TRUE(SameInputs(row.u, u)) << "held inputs differ at t = " << t;
    max_diff = std::max(max_diff, (row.x - x).cwiseAbs().maxCoeff());
    ASSERT_LE(max_diff, 1e-12) << "state differs at t = " << t;
    const tl::DeckState deck = tl::DeckAt(s.ship, t);
    ASSERT_EQ(row.deck.p_NS_N, deck.p_NS_N);
    if (k == s.steps) break;
    ASSERT_EQ(tl::Rk4Step(s.plant, s.ship, t, s.sim.dt_s, u, &x), tl::PlantStatus::kOk);
  }
  EXPECT_LE((res.final_state - x).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(res.whole.negative_tension_clamps, 1);
  // The inputs actually moved the helicopter, so the comparison is not trivially of rest.
  EXPECT_GT((x - tl::InitialState(s)).head<3>().norm(), 1e-3);
}
