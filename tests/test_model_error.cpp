// The robust formulation's model-error estimator (issue 13): on a known constant
// disturbance (a wind the autopilot's model does not know) it converges on the residual
// accelerations the plant's model gives, and the autopilot then holds the attitude; on a
// model whose effectiveness is off it identifies the ratios; its checks name their keys.
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "truth_input.h"

#include "tl/autopilot/autopilot.h"
#include "tl/config/scenario.h"
#include "tl/control/model_error.h"
#include "tl/plant/plant.h"
#include "tl/sim/metrics.h"
#include "tl/sim/truth_adapter.h"

namespace {

using tl::testing::TruthInput;

// Flies the scenario in truth mode for its duration in a steady wind v_wind_N the autopilot
// does not know; returns the largest attitude error (rad) over the last `tail_s` seconds.
double Fly(const tl::Scenario& s, const tl::Vec3& v_wind_N, tl::Autopilot* ap, double tail_s) {
  tl::StateVec x = tl::InitialState(s);
  double worst = 0.0;
  for (long long k = 0; k < s.steps; ++k) {
    const tl::AutopilotInput in = TruthInput(s, x, k);
    EXPECT_EQ(ap->Step(in), tl::AutopilotStatus::kOk) << k;
    const double t = static_cast<double>(k) * s.sim.dt_s;
    if (t >= s.sim.duration_s - tail_s) {
      const tl::TrackingErrors e = tl::ComputeTrackingErrors(tl::PosN(x), tl::Euler(x), in.deck, 0.0);
      worst = std::max(worst, e.att_err_rad.cwiseAbs().maxCoeff());
    }
    EXPECT_EQ(tl::Rk4Step(s.plant, s.ship, t, s.sim.dt_s, ap->output().command, &x, v_wind_N), tl::PlantStatus::kOk)
        << k;
  }
  return worst;
}

TEST(ModelError, ConvergesOnAKnownConstantDisturbanceAndTheAttitudeHolds) {
  // Over a level static deck, 1 m/s of wind along N's x that the autopilot's model does not
  // know is, at hover (body ~ N), a constant residual of the speed derivatives: in pitch
  // -Mu * 1 = -1.3 rad/s^2, in roll -Lu * 1 = -0.023 rad/s^2, along x -Xu * 1 = +0.06 m/s^2.
  // At the tension preferred (the tension plan off: steering x back against the wind it
  // swings the tension, and the yaw offset then settles 0.020 rad/s^2 off, outside the 1%).
  const tl::Vec3 wind(1.0, 0.0, 0.0);
  const tl::Scenario robust =
      tl::LoadScenario("paper-robust", {"ship.kind=static", "sim.duration_s=30", "controller.xy_hold.max_offset_deg=0",
                                        "controller.robust.tension_plan.enabled=false"});
  tl::Autopilot ap(tl::AutopilotParamsOf(robust));
  const double worst_robust = Fly(robust, wind, &ap, 10.0);
  const tl::HelicopterParams& m = robust.plant.heli;
  const tl::ModelCorrection& c = ap.model_error()->estimate();
  // The tilt it holds is under 0.5 deg, so the wind in body axes is 1 m/s within 4e-5: the
  // offsets match to 1% of the pitch residual.
  EXPECT_NEAR(c.moment_offset_radps2[1], -m.Mu, 0.013) << c.moment_offset_radps2.transpose() << " / " << c.force_offset_mps2.transpose();
  EXPECT_NEAR(c.moment_offset_radps2[0], -m.Lu, 0.013);
  EXPECT_NEAR(c.moment_offset_radps2[2], 0.0, 0.013);
  EXPECT_NEAR(c.force_offset_mps2[0], -m.Xu, 0.006);
  EXPECT_NEAR(c.force_offset_mps2[1], 0.0, 0.006);
  // The attitude then holds the deck's over the last 10 s within 0.1 deg (0.036 deg when
  // written); the transient-aware autopilot, without the estimator, keeps 8.7 deg (Mu's
  // 1.3 rad/s^2 against kp = 9 s^-2, and the drift downwind it cannot stop).
  const tl::Scenario nominal = tl::LoadScenario(
      "paper-robust", {"ship.kind=static", "sim.duration_s=30", "controller.xy_hold.max_offset_deg=0",
                       "controller.hlc=transient_aware"});
  tl::Autopilot ap_nominal(tl::AutopilotParamsOf(nominal));
  EXPECT_EQ(ap_nominal.model_error(), nullptr);
  const double worst_nominal = Fly(nominal, wind, &ap_nominal, 10.0);
  EXPECT_GT(worst_nominal, 1.0 * M_PI / 180.0);
  EXPECT_LT(worst_robust, 0.1 * M_PI / 180.0) << "nominal " << worst_nominal;
}

TEST(ModelError, IdentifiesTheEffectivenessOfAModelThatIsOff) {
  // The autopilot's model: Lb x1.2, Ma x0.8, Nped x0.9, the rest Table I, on the paper's
  // deck (which excites the rotor's and the cable's parts). The plant's rotor moment is the
  // model's times 1/1.2 in roll, 1/0.8 in pitch, the tail rotor's 1/0.9 in yaw.
  const tl::Scenario s = tl::LoadScenario("paper-robust", {"sim.duration_s=40", "controller.model.Lb=199.2",
                                                          "controller.model.Ma=65.84", "controller.model.Nped=-92.7"});
  tl::Autopilot ap(tl::AutopilotParamsOf(s));
  (void)Fly(s, tl::Vec3::Zero(), &ap, 0.0);
  const tl::ModelCorrection& c = ap.model_error()->estimate();
  EXPECT_NEAR(c.moment_rotor[0], 1.0 / 1.2 - 1.0, 0.01);
  EXPECT_NEAR(c.moment_rotor[1], 1.0 / 0.8 - 1.0, 0.01);
  EXPECT_NEAR(c.moment_tail[2], 1.0 / 0.9 - 1.0, 0.01);
  // The cable's part and the offsets: the model is right there.
  EXPECT_NEAR(c.moment_cable[0], 0.0, 0.01);
  EXPECT_NEAR(c.moment_cable[1], 0.0, 0.01);
  EXPECT_NEAR(c.force_rotor[2], 0.0, 0.01);
}

TEST(ModelError, RefusesBadParametersNamingTheKeyAndSkipsNonFiniteSamples) {
  const tl::HelicopterParams m;
  const auto message = [&](tl::RobustParams p, double dt) {
    try {
      tl::ModelErrorEstimator e(m, p, dt);
    } catch (const std::invalid_argument& ex) {
      return std::string(ex.what());
    }
    return std::string();
  };
  tl::RobustParams p;
  p.memory_s = 0.0;
  EXPECT_EQ(message(p, 0.02), "controller robust: memory_s: must be finite and > 0");
  p = {};
  p.max_gain_error = 1.0;
  EXPECT_EQ(message(p, 0.02), "controller robust: max_gain_error: must lie in (0, 1)");
  EXPECT_EQ(message(tl::RobustParams{}, 0.0), "controller robust: the tick must be > 0 s");
  EXPECT_EQ(message(tl::RobustParams{}, 0.02), "");

  tl::ModelErrorEstimator e(m, tl::RobustParams{}, 0.02);
  tl::HelicopterEstimate est;
  const tl::Vec3 l = tl::Vec3::UnitZ();
  EXPECT_EQ(e.Update(est, l, tl::Vec3::Zero(), 0.0, 50.0), tl::ModelErrorStatus::kFirst);
  est.w_NH_H[0] = NAN;
  EXPECT_EQ(e.Update(est, l, tl::Vec3::Zero(), 0.0, 50.0), tl::ModelErrorStatus::kNonFinite);
  EXPECT_EQ(e.samples(), 0);
  est.w_NH_H[0] = 0.0;
  EXPECT_EQ(e.Update(est, l, tl::Vec3::Zero(), 0.0, 50.0), tl::ModelErrorStatus::kOk);
  EXPECT_EQ(e.samples(), 1);
  EXPECT_FALSE(e.warm());
  EXPECT_EQ(e.correction().moment_offset_radps2, tl::Vec3::Zero()) << "nothing applied before warm-up";
  e.Reset();
  EXPECT_EQ(e.samples(), 0);
}

}  // namespace
