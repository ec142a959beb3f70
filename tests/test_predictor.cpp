// Latency compensation (issue 13): the robust autopilot's prediction of its state to the
// tick its command acts. On the model's own plant, in truth mode, the prediction made at
// tick k equals the plant's state at tick k + L: to rounding on a deck at rest (the
// anchor's constant-acceleration extrapolation is then exact), and within the
// extrapolation's third-order error on the paper's moving deck.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "truth_input.h"

#include "tl/autopilot/autopilot.h"
#include "tl/config/scenario.h"
#include "tl/control/predictor.h"
#include "tl/plant/plant.h"
#include "tl/sim/truth_adapter.h"

namespace {

using tl::testing::TruthInput;

// Flies `name` with `latency` ticks (a delay line as Simulate's) and returns the largest
// distance of the prediction made at each tick from the true state L ticks later:
// position (m), attitude (rad), rates (rad/s), cable direction (rad: the unit vectors' distance).
struct PredictionError {
  double pos_m = 0.0, att_rad = 0.0, rate_radps = 0.0, cable_rad = 0.0;
};
PredictionError Fly(const std::string& name, int latency, const std::vector<std::string>& extra) {
  std::vector<std::string> set = {"sim.duration_s=6", "controller.latency_s=" + std::to_string(0.02 * latency)};
  set.insert(set.end(), extra.begin(), extra.end());
  const tl::Scenario s = tl::LoadScenario(name, set);
  EXPECT_EQ(s.latency_ticks, latency);
  tl::Autopilot ap(tl::AutopilotParamsOf(s));
  tl::StateVec x = tl::InitialState(s);
  std::vector<tl::Inputs> line(static_cast<size_t>(latency), ap.trim());
  std::vector<tl::FlightState> predicted;
  PredictionError worst;
  for (long long k = 0; k < s.steps; ++k) {
    const tl::AutopilotInput in = TruthInput(s, x, k);
    if (k >= latency + 1) {
      // The prediction made L ticks ago against the truth now.
      const tl::FlightState& p = predicted[static_cast<size_t>(k - latency)];
      worst.pos_m = std::max(worst.pos_m, (p.heli.p_NH_N - in.heli.p_NH_N).norm());
      worst.att_rad = std::max(worst.att_rad, (p.heli.euler_rad - in.heli.euler_rad).cwiseAbs().maxCoeff());
      worst.rate_radps = std::max(worst.rate_radps, (p.heli.w_NH_H - in.heli.w_NH_H).cwiseAbs().maxCoeff());
      // The cable's direction (its azimuth alone is ill-conditioned near the vertical).
      const tl::Vec3 lp = tl::UnitFromAngles(p.cable.alpha_rad, p.cable.beta_rad);
      const tl::Vec3 lt = tl::UnitFromAngles(in.cable.alpha_rad, in.cable.beta_rad);
      worst.cable_rad = std::max(worst.cable_rad, (lp - lt).norm());
    }
    EXPECT_EQ(ap.Step(in), tl::AutopilotStatus::kOk) << k;
    predicted.push_back(ap.flown());
    line.push_back(ap.output().command);
    const tl::Inputs u = line.front();
    line.erase(line.begin());
    EXPECT_EQ(tl::Rk4Step(s.plant, s.ship, static_cast<double>(k) * s.sim.dt_s, s.sim.dt_s, u, &x),
              tl::PlantStatus::kOk);
  }
  return worst;
}

TEST(Predictor, IsThePlantsStateLatencyTicksOnOverADeckAtRest) {
  // The model is the plant (Table I), one RK4 step a tick as the plant's; the estimator's
  // correction is zero-mean noise of rounding here, so it is switched off (warm-up longer
  // than the run), and so is the moment observer, which acts from the first interval, to
  // make the comparison exact.
  const PredictionError e = Fly("paper-robust", 3,
                                {"ship.kind=static", "controller.robust.warmup_s=100", "controller.robust.moment_observer_hz=0"});
  EXPECT_LT(e.pos_m, 1e-12);
  EXPECT_LT(e.att_rad, 1e-12);
  EXPECT_LT(e.rate_radps, 1e-11);
  EXPECT_LT(e.cable_rad, 1e-11);
}

TEST(Predictor, FollowsThePapersDeckWithinTheExtrapolationsError) {
  // The anchor and the deck's attitude extrapolated at constant acceleration over 60 ms of
  // the paper's 0.5 Hz deck: (pi * 0.06)^3 / 6 of 5 deg = 5e-5 rad in attitude, of 0.2 m
  // = 1.1e-4 m in heave; the helicopter's prediction follows through the cable.
  const PredictionError e =
      Fly("paper-robust", 3, {"controller.robust.warmup_s=100", "controller.robust.moment_observer_hz=0"});
  EXPECT_LT(e.pos_m, 1e-4);
  EXPECT_LT(e.att_rad, 1e-5);
  EXPECT_LT(e.cable_rad, 1e-4);
}

TEST(Predictor, AtNoLatencyIsTheInputAndRefusesTheSingularity) {
  tl::FlightState now;
  now.heli.p_NH_N = tl::Vec3(0.0, 0.0, -2.5);
  now.cable = {1.5, 0.1, 2.0};
  tl::FlightState ahead;
  EXPECT_TRUE(tl::PredictAhead(tl::HelicopterParams{}, nullptr, now, nullptr, 0, 0.02, &ahead));
  EXPECT_EQ(ahead.heli.p_NH_N, now.heli.p_NH_N);
  EXPECT_EQ(ahead.cable.alpha_rad, 1.5);
  now.heli.euler_rad[1] = M_PI / 2;
  const tl::SentCommand u;
  EXPECT_FALSE(tl::PredictAhead(tl::HelicopterParams{}, nullptr, now, &u, 1, 0.02, &ahead));
  EXPECT_EQ(ahead.heli.euler_rad, now.heli.euler_rad) << "the input back";
}

}  // namespace
