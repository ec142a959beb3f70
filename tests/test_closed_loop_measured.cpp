// Closed loop on measurements (issue 4): the controller sees only the sensors through the
// navigator (sensing.mode: measured). Bounds are the issue's; tracking errors are always
// against the true deck.
#include <gtest/gtest.h>

#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

#include "temp_dir.h"
#include "tl/config/scenario.h"
#include "tl/common/units.h"
#include "tl/sim/output.h"
#include "tl/sim/simulator.h"

namespace {

using tl::kDegPerRad;

std::string Slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// trajectory.csv of one run, as bytes.
std::string TrajectoryBytes(const tl::Scenario& s) {
  tl::testing::TempDir dir;
  tl::CsvTrajectoryWriter w(dir.path().string());
  EXPECT_TRUE(tl::Simulate(s, &w).ok);
  EXPECT_TRUE(w.Commit());
  return Slurp(dir.path() / "trajectory.csv");
}

// Exact sensors: E14 and E15 give the deck pose to rounding at every sample of the paper
// run; the bound 1e-9 is the issue's (the solves are closed form: about 1e-15 here).
TEST(ClosedLoopMeasured, IdealSensorsGiveTheDeckPoseExactlyAtEverySample) {
  const tl::Scenario s = tl::LoadScenario("paper", {"sensing.mode=measured", "sensing.ideal=true"});
  const tl::RunResult r = tl::Simulate(s, nullptr);
  ASSERT_TRUE(r.ok) << r.reason;
  const tl::EstimationMetrics& e = r.whole.est;
  // Exact sensors sample every tick with no delay: one E14 and one E15 solve per tick.
  EXPECT_EQ(e.meas_pos_m.n, s.steps + 1);
  EXPECT_EQ(e.meas_att_rad[0].n, s.steps + 1);
  EXPECT_LE(e.meas_pos_m.max_abs, 1e-9);
  EXPECT_LE(e.meas_att_rad[0].max_abs, 1e-9);
  EXPECT_LE(e.meas_att_rad[1].max_abs, 1e-9);
  EXPECT_EQ(e.degenerate, 0);
  EXPECT_EQ(e.inconsistent, 0);
  EXPECT_EQ(e.dropouts, 0);
  EXPECT_EQ(e.not_ready_ticks, 0);
  RecordProperty("e14_max_m", std::to_string(e.meas_pos_m.max_abs));
  RecordProperty("e15_max_rad", std::to_string(std::max(e.meas_att_rad[0].max_abs, e.meas_att_rad[1].max_abs)));
}

// paper-measured with the default sensors: the issue's bounds after settle.
TEST(ClosedLoopMeasured, PaperMeasuredMeetsTheIssueBounds) {
  const tl::Scenario s = tl::LoadScenario("paper-measured");
  ASSERT_EQ(s.sensing.mode, tl::SensingMode::kMeasured);
  const tl::RunResult r = tl::Simulate(s, nullptr);
  ASSERT_TRUE(r.ok) << r.reason;
  const tl::WindowMetrics& m = r.settled;
  EXPECT_LE(m.est.deck_att_rad[0].rms() * kDegPerRad, 0.2);
  EXPECT_LE(m.est.deck_att_rad[1].rms() * kDegPerRad, 0.2);
  for (int i = 0; i < 3; ++i) EXPECT_LE(m.max_abs_att_err_rad[i] * kDegPerRad, 1.0) << "axis " << i;
  EXPECT_LE(m.max_abs_z_err_m, 0.03);
  EXPECT_EQ(m.hlc_failures, 0);
  EXPECT_EQ(m.est.not_ready_ticks, 0);
  EXPECT_EQ(m.est.deck_unhealthy_ticks, 0);
  EXPECT_EQ(m.est.heli_unhealthy_ticks, 0);
}

// A 2 s loss of the deck-end angle sensor in mid-run: the deck filter predicts through it.
// At 50 Hz the window [10 s, 12 s) holds exactly 100 samples, all counted as dropouts.
TEST(ClosedLoopMeasured, DeckAngleDropoutOf2sIsPredictedThroughAndCounted) {
  const tl::Scenario s =
      tl::LoadScenario("paper-measured", {"sensing.cable_angles_deck.dropout_windows_s=[[10, 12]]"});
  const tl::RunResult r = tl::Simulate(s, nullptr);
  ASSERT_TRUE(r.ok) << r.reason;
  const tl::WindowMetrics& m = r.settled;
  for (int i = 0; i < 3; ++i) EXPECT_LE(m.max_abs_att_err_rad[i] * kDegPerRad, 2.0) << "axis " << i;
  EXPECT_EQ(m.est.dropouts, 100);
  EXPECT_EQ(r.whole.est.dropouts, 100);
  EXPECT_EQ(m.est.not_ready_ticks, 0);
  // The gap shows in the deck filter's error but stays small.
  EXPECT_LE(m.est.deck_att_rad[0].max_abs * kDegPerRad, 1.0);
  EXPECT_LE(m.est.deck_att_rad[1].max_abs * kDegPerRad, 1.0);
}

// Same seed, same bytes; another seed, other noise.
TEST(ClosedLoopMeasured, SameSeedSameBytesOtherSeedOtherBytes) {
  const tl::Scenario s = tl::LoadScenario("paper-measured");
  const std::string a = TrajectoryBytes(s);
  const std::string b = TrajectoryBytes(s);
  ASSERT_GT(a.size(), 100000u);
  EXPECT_TRUE(a == b);
  const std::string c = TrajectoryBytes(tl::LoadScenario("paper-measured", {"seed=2"}));
  EXPECT_FALSE(a == c);
}

// Truth mode is untouched by the sensing keys: the same rows with or without them.
TEST(ClosedLoopMeasured, TruthModeIgnoresTheSensors) {
  tl::MemorySink a, b;
  tl::Simulate(tl::LoadScenario("paper"), &a);
  tl::Simulate(tl::LoadScenario("paper", {"sensing.noise_scale=5", "seed=9"}), &b);
  ASSERT_EQ(a.rows.size(), b.rows.size());
  for (size_t i = 0; i < a.rows.size(); ++i) ASSERT_EQ(a.rows[i].x, b.rows[i].x) << "row " << i;
}

}  // namespace
