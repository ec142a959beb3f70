// The robust formulation's model-error estimator (issue 13): on a known constant
// disturbance (a wind the autopilot's model does not know) it converges on the residual
// accelerations the plant's model gives, and the autopilot then holds the attitude; on a
// model whose effectiveness is off it identifies the ratios; its checks name their keys; in
// a synthetic heave loop it keeps most of the loop's own estimate errors out of its fit.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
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
                                        "controller.robust.tension_plan.enabled=false",
                                        "controller.robust.moment_observer_hz=0"});  // the regression alone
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
                                                          "controller.model.Ma=65.84", "controller.model.Nped=-92.7",
                                                          "controller.robust.moment_observer_hz=0"});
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
  p = {};
  p.translation_filter_hz = -1.0;
  EXPECT_EQ(message(p, 0.02), "controller robust: translation_filter_hz: must be finite and >= 0");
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

// The estimator fed a pitch axis whose only moment is a disturbance d(t) (rad/s^2) the
// model does not have: the rates integrate it exactly tick by tick, the attitude, the
// velocities and the commands stay as the model's hover needs them (the collective holds
// gravity, no rotor part in pitch, no tension), so every tick's pitch residual is d's mean
// over the tick. Returns the applied pitch offset after each tick.
std::vector<double> PitchOffsets(const tl::RobustParams& p, double (*d_of_t)(double), double duration_s) {
  const tl::HelicopterParams m;
  const double dt = 0.02;
  tl::ModelErrorEstimator e(m, p, dt);
  const tl::Vec3 abc(0.0, 0.0, -m.g_mps2 / m.Zcol);
  tl::HelicopterEstimate est;
  std::vector<double> out;
  const int n = static_cast<int>(std::lround(duration_s / dt));
  for (int k = 0; k <= n; ++k) {
    if (k > 0) {
      // The rate over the tick: d's integral by Simpson's rule (exact on a step at a tick).
      const double t0 = (k - 1) * dt, t1 = k * dt;
      est.w_NH_H[1] += dt / 6.0 * (d_of_t(t0 + 1e-12) + 4.0 * d_of_t(0.5 * (t0 + t1)) + d_of_t(t1 - 1e-12));
    }
    const tl::ModelErrorStatus st = e.Update(est, tl::Vec3::UnitZ(), abc, 0.0, 0.0);
    EXPECT_NE(st, tl::ModelErrorStatus::kNonFinite) << k;
    out.push_back(e.correction().moment_offset_radps2[1]);
  }
  return out;
}

double StepAt2s(double t) { return t >= 2.0 && t < 5.0 ? 4.0 : 0.0; }
double StepAt0(double t) { return t >= 0.0 ? 2.0 : 0.0; }
double Sine05Hz(double t) { return 2.0 * std::sin(M_PI * t); }

TEST(ModelError, TheMomentObserverFollowsAStepWithinItsTimeConstantAndTheRegressionAloneDoesNot) {
  // A 4 rad/s^2 step in pitch at t = 2 s (the estimator warm since 1 s). A first-order
  // low-pass of corner f leaves exp(-2 pi f t) of a step after t; over whole ticks of
  // 0.02 s its per-tick gain is 1 - exp(-2 pi f dt), exactly so. At 2 Hz, 15 ticks (0.3 s)
  // after the step the observer alone leaves 0.778^15 = 2.3% (the regression beside it
  // takes some of the step, and the observer what the regression leaves, so the sum is at
  // least as close): within 3% of 4. The regression alone (memory 5 s) has then taken 16%
  // of it (0.63 when written; bound 25%).
  tl::RobustParams on;
  on.moment_observer_hz = 2.0;
  const std::vector<double> with = PitchOffsets(on, StepAt2s, 5.0);
  const std::vector<double> without = PitchOffsets(tl::RobustParams{}, StepAt2s, 5.0);
  const size_t at = 100 + 15;  // tick 100 is t = 2 s
  EXPECT_NEAR(with[at], 4.0, 0.03 * 4.0);
  EXPECT_LT(without[at], 0.25 * 4.0) << "the regression alone";
  EXPECT_GT(without[at], 0.0);
  // Before the step both hold zero (the residual is exactly none).
  EXPECT_NEAR(with[99], 0.0, 1e-12);
  // Held for 3 s, the sum stays within 3% of the step: the observer follows what the
  // regression leaves, lagging the regression's slow climb by its time constant (0.08 s), so
  // it overshoots by 2.7% at most when written; by the hold's end within 1%.
  for (size_t k = at; k < 250; ++k) EXPECT_NEAR(with[k], 4.0, 0.03 * 4.0) << k;
  EXPECT_NEAR(with[249], 4.0, 0.01 * 4.0);
}

TEST(ModelError, TheMomentObserverActsBeforeWarmUpAndFollowsA05HzDisturbanceWithAFirstOrdersLag) {
  // From t = 0 a constant 2 rad/s^2: the observer's part is applied from the first interval,
  // before the regression's warm-up of 1 s (which alone applies nothing until then).
  tl::RobustParams on;
  on.moment_observer_hz = 8.0;
  const std::vector<double> early = PitchOffsets(on, StepAt0, 0.5);
  EXPECT_NEAR(early[10], 2.0, 0.01) << "0.2 s in: 0.366^9 of 2 is 2e-4";
  EXPECT_EQ(PitchOffsets(tl::RobustParams{}, StepAt0, 0.5)[10], 0.0) << "nothing before warm-up";
  // A 0.5 Hz sine of 2 rad/s^2 (the deck's frequency): a first-order lag of corner 8 Hz
  // passes 1/sqrt(1 + (0.5/8)^2) = 0.998 of it, 3.6 deg (0.02 s) late, and the tick's mean
  // and the sample-and-hold add half a tick each: about 0.04 s in all, so the error is
  // about 2 * 2 pi 0.5 * 0.04 = 0.25 rad/s^2 at most; bound 0.35 over the last 5 s. The
  // regression alone, its offset a 5 s memory's mean, leaves nearly all of it (> 1.5).
  const std::vector<double> with = PitchOffsets(on, Sine05Hz, 10.0);
  const std::vector<double> without = PitchOffsets(tl::RobustParams{}, Sine05Hz, 10.0);
  double worst_with = 0.0, worst_without = 0.0;
  for (size_t k = 250; k < with.size(); ++k) {
    const double d = Sine05Hz(0.02 * static_cast<double>(k));
    worst_with = std::max(worst_with, std::abs(with[k] - d));
    worst_without = std::max(worst_without, std::abs(without[k] - d));
  }
  EXPECT_LT(worst_with, 0.35);
  EXPECT_GT(worst_without, 1.5);
}

TEST(ModelError, TheObserversRefuseBadParametersNamingTheKey) {
  const tl::HelicopterParams m;
  const auto message = [&](const tl::RobustParams& p) {
    try {
      tl::ModelErrorEstimator e(m, p, 0.02);
    } catch (const std::invalid_argument& ex) {
      return std::string(ex.what());
    }
    return std::string();
  };
  tl::RobustParams p;
  p.moment_observer_hz = -1.0;
  EXPECT_EQ(message(p), "controller robust: moment_observer_hz: must be finite and >= 0");
  p = {};
  p.force_observer_hz = NAN;
  EXPECT_EQ(message(p), "controller robust: force_observer_hz: must be finite and >= 0");
  p = {};
  p.max_moment_observer_radps2 = 0.0;
  EXPECT_EQ(message(p), "controller robust: max_moment_observer_radps2: must be finite and > 0");
  p = {};
  p.max_force_observer_mps2 = -2.0;
  EXPECT_EQ(message(p), "controller robust: max_force_observer_mps2: must be finite and > 0");
}

}  // namespace

// A closed loop in heave, synthetic: the plant is the model itself (level, no body rates),
// the tension stepping between 10 and 300 N every 0.2 s as the tension plan's does, and the
// collective each tick the LLC's inversion (E16's z row at a = b = 0) of a PD law on the
// estimated height and climb rate. Their errors are white but held for 5 ticks, as the
// GNSS's 10 Hz fixes move the navigator's estimate. The model is exact, so the estimator
// should find nothing; but the z axis's offset, rotor gain and cable gain along (g, 1, 1)
// change its prediction only by the gain times the vertical acceleration (rotor + cable + g
// is the acceleration), so the data see that direction almost only through the errors, and
// the command answers the very estimate whose difference is the measured acceleration
// (closed-loop identification): the fit is biased along it. Returns the z rotor gain after
// 60 s; the other two move with it.
double HeaveLoopRotorGain(const tl::RobustParams& p, unsigned seed) {
  const tl::HelicopterParams m;
  const double dt = 0.02, kp = 4.0, kd = 4.0, sigma_w_mps = 0.02, sigma_z_m = 0.002;
  tl::ModelErrorEstimator e(m, p, dt);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> unit(0.0, 1.0);
  const tl::Vec3 l_H = tl::Vec3::UnitZ();
  double z = 0.0, w = 0.0, F = 50.0, err_z = 0.0, err_w = 0.0;
  tl::Vec3 abc = tl::Vec3::Zero();
  for (int k = 0; k < 3000; ++k) {
    // The estimate, and the sample of the tick just ended under the command that acted.
    if (k % 5 == 0) {
      err_z = sigma_z_m * unit(rng);
      err_w = sigma_w_mps * unit(rng);
    }
    tl::HelicopterEstimate est;
    est.p_NH_N[2] = z + err_z;
    est.v_NH_N[2] = w + err_w;
    if (k > 0) (void)e.Update(est, l_H, abc, 0.0, F);
    // The next command: the tension's step, and the collective of the PD law.
    if (k % 10 == 0) F = (k / 10) % 2 == 0 ? 300.0 : 10.0;
    const double a_cmd = -kp * est.p_NH_N[2] - kd * est.v_NH_N[2];
    abc = tl::Vec3(0.0, 0.0, (a_cmd - m.g_mps2 - m.Zw * est.v_NH_N[2] - F / m.m) / m.Zcol);
    // The plant (the model) over the tick, on the true climb rate.
    const double a_true = m.g_mps2 + m.Zw * w + m.Zcol * abc[2] + F / m.m;
    z += w * dt + 0.5 * a_true * dt * dt;
    w += a_true * dt;
  }
  return e.estimate().force_rotor[2];
}

// Over 10 seeds, the estimator as it was (forgetting toward no information, the covariance
// bounded by the prior's trace, no filter) puts the z rotor gain at 0.003-0.5 (its bound;
// mean 0.20), and the defaults (stabilized forgetting and the 3 Hz translation filter) at
// 0.005-0.12 (mean 0.056): the loop's own estimate errors mistaken for a 20% error in the
// collective's effectiveness, against 6%. Neither alone does it: stabilized forgetting alone
// holds the bound on seeds 1-3, the filter alone 0.15-0.5. Bounds: every seed at most 0.15
// now, the mean at most a third of before's. (With the errors white tick to tick instead,
// both are near the bound: that regime is not covered; docs/robust.md.)
TEST(ModelError, ItsFilterAndStabilizedForgettingKeepMostOfTheLoopsOwnEstimateErrorsOutOfTheFit) {
  tl::RobustParams before;
  before.stabilized_forgetting = false;
  before.translation_filter_hz = 0.0;
  double sum_before = 0.0, sum_now = 0.0;
  for (unsigned seed = 1; seed <= 10; ++seed) {
    const double old = std::abs(HeaveLoopRotorGain(before, seed));
    const double now = std::abs(HeaveLoopRotorGain(tl::RobustParams{}, seed));
    std::printf("seed %2u: |z rotor gain| before %.3f, now %.3f\n", seed, old, now);
    EXPECT_LE(now, 0.15) << seed;
    sum_before += old;
    sum_now += now;
  }
  EXPECT_LE(sum_now, sum_before / 3.0);
}
