// Unit tests of the helicopter state estimator (tl/estimation/heli_estimator.h). Noisy
// runs are seeded (SensorChannel engines and a mt19937_64 for the input noise), so every
// figure replays exactly; tolerances are the measured figure with a stated margin or a
// closed-form bound.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>

#include "tl/estimation/heli_estimator.h"
#include "tl/common/units.h"
#include "tl/sensors/sensor_channel.h"
#include "tl/sensors/sensor_suite.h"

#include "allocation_counter.h"

namespace {

using tl::HeliEstimator;
using tl::HeliEstimatorParams;
using tl::HeliEstimatorStatus;
using tl::HelicopterEstimate;
using tl::Vec3;

constexpr double kPi = std::numbers::pi;
using tl::kRadPerDeg;

// Truth: per-axis sinusoids A sin(w t + c), z a 0.2 m 0.5 Hz heave; Euler angles with a
// 5 deg 0.5 Hz roll/pitch oscillation and a slow yaw swing.
const Vec3 kAmp{1.0, 0.5, 0.2}, kOmega{0.8, 1.3, kPi}, kPhase{0.0, 0.4, 0.0};
Vec3 TruePos(double t) {
  return kAmp.cwiseProduct((kOmega * t + kPhase).array().sin().matrix());
}
Vec3 TrueVel(double t) {
  return kAmp.cwiseProduct(kOmega).cwiseProduct((kOmega * t + kPhase).array().cos().matrix());
}
Vec3 MaxJerk() { return kAmp.cwiseProduct(kOmega.array().cube().matrix()); }
// The true mean acceleration over [t, t + dt): the exact piecewise-constant input.
Vec3 MeanAccel(double t, double dt) { return (TrueVel(t + dt) - TrueVel(t)) / dt; }

Vec3 TrueEuler(double t) {
  return {5 * kRadPerDeg * std::sin(kPi * t), 5 * kRadPerDeg * std::sin(kPi * t + 1.0),
          0.5 + 10 * kRadPerDeg * std::sin(0.4 * t)};
}
Vec3 TrueEulerRate(double t) {
  return {5 * kRadPerDeg * kPi * std::cos(kPi * t), 5 * kRadPerDeg * kPi * std::cos(kPi * t + 1.0),
          10 * kRadPerDeg * 0.4 * std::cos(0.4 * t)};
}
Vec3 TrueBodyRate(double t) { return tl::EulerRateMatrixInverse(TrueEuler(t)) * TrueEulerRate(t); }

Vec3 WrapDiff(const Vec3& a, const Vec3& b) {
  return {tl::WrapAngle(a[0] - b[0]), tl::WrapAngle(a[1] - b[1]), tl::WrapAngle(a[2] - b[2])};
}

// RMS and max of |error| per axis over the ticks added.
struct Stats {
  Vec3 sum_sq = Vec3::Zero(), max = Vec3::Zero();
  long long n = 0;
  void Add(const Vec3& e) {
    sum_sq += e.cwiseAbs2();
    max = max.cwiseMax(e.cwiseAbs());
    ++n;
  }
  Vec3 rms() const { return (sum_sq / static_cast<double>(n)).cwiseSqrt(); }
};

// One closed run: sensors (SensorChannel) -> estimator, errors after warmup_s.
struct Scenario {
  double dt = 0.02, duration_s = 30.0, warmup_s = 3.0;
  tl::SensorSuiteParams sensors = tl::DefaultSensorSuiteParams(0.02);
  double accel_noise_mps2 = 0.0;  // white noise on each tick's a_cmd (1 sigma)
  double accel_mismatch_mps2 = 0.0;  // amplitude of a slow (0.5 rad/s) a_cmd error, all axes
  std::uint64_t seed = 7;
  HeliEstimatorParams est;
};
struct Result {
  Stats pos, vel, att;           // estimate - truth now
  Stats naive_pos, naive_att;    // latest raw sample - truth now
  Stats raw_pos, raw_vel, raw_att;  // raw sample - truth at its measured tick
  bool finite = true;
  HelicopterEstimate last;
};

template <class OnTick>
Result Simulate(const Scenario& sc, OnTick&& on_tick) {
  const tl::SensorSuiteParams& sp = sc.sensors;
  tl::SensorSuiteState ss;
  ss.Seed(sc.seed);
  std::mt19937_64 rng(sc.seed);
  HeliEstimatorParams ep = sc.est;
  ep.tick_s = sc.dt;
  HeliEstimator est(ep);
  Result r;
  tl::SensorOutput<3> gp, gv, ah, gy;
  const long long ticks = std::llround(sc.duration_s / sc.dt);
  for (long long k = 0; k < ticks; ++k) {
    const double t = k * sc.dt;
    // Sensors on the truth, then the estimator: Step, fuse what was released, estimate.
    // (Statuses are this harness's plumbing; the status tests below check each of them.)
    (void)tl::Step(sp.gnss_position, &ss.gnss_position, k, TruePos(t), &gp);
    (void)tl::Step(sp.gnss_velocity, &ss.gnss_velocity, k, TrueVel(t), &gv);
    (void)tl::Step(sp.ahrs_euler, &ss.ahrs_euler, k, TrueEuler(t), &ah);
    (void)tl::Step(sp.body_rates, &ss.body_rates, k, TrueBodyRate(t), &gy);
    double n[3], spare;
    tl::StandardNormalPair(&rng, &n[0], &n[1]);
    tl::StandardNormalPair(&rng, &n[2], &spare);
    // The command the plant was integrated with over [t - dt, t).
    const Vec3 a_cmd = MeanAccel(t - sc.dt, sc.dt) +
                       sc.accel_noise_mps2 * Vec3(n[0], n[1], n[2]) +
                       Vec3::Constant(sc.accel_mismatch_mps2 * std::sin(0.5 * t));
    (void)est.Step(k, a_cmd, gy.value, gy.fresh);
    if (gp.fresh) (void)est.FuseGnss(gp.measured_tick, &gp.value, nullptr);
    if (gv.fresh) (void)est.FuseGnss(gv.measured_tick, nullptr, &gv.value);
    if (ah.fresh) (void)est.FuseAhrs(ah.measured_tick, ah.value);
    HelicopterEstimate e;
    (void)est.Estimate(&e);
    r.finite = r.finite && e.p_NH_N.allFinite() && e.v_NH_N.allFinite() &&
               e.euler_rad.allFinite();
    r.last = e;
    on_tick(k, est, e);
    if (t < sc.warmup_s) continue;
    // Errors of the estimate, of the latest raw sample now and of the raw samples.
    r.pos.Add(e.p_NH_N - TruePos(t));
    r.vel.Add(e.v_NH_N - TrueVel(t));
    r.att.Add(WrapDiff(e.euler_rad, TrueEuler(t)));
    r.naive_pos.Add(gp.value - TruePos(t));
    r.naive_att.Add(WrapDiff(ah.value, TrueEuler(t)));
    if (gp.fresh) r.raw_pos.Add(gp.value - TruePos(gp.measured_tick * sc.dt));
    if (gv.fresh) r.raw_vel.Add(gv.value - TrueVel(gv.measured_tick * sc.dt));
    if (ah.fresh) r.raw_att.Add(WrapDiff(ah.value, TrueEuler(ah.measured_tick * sc.dt)));
  }
  return r;
}
Result Simulate(const Scenario& sc) {
  return Simulate(sc, [](long long, const HeliEstimator&, const HelicopterEstimate&) {});
}

// Default channels with exact values but their rates and latencies.
tl::SensorSuiteParams NoiselessSensors(double dt) {
  tl::SensorSuiteParams s = tl::DefaultSensorSuiteParams(dt);
  for (auto* c : {&s.gnss_position, &s.gnss_velocity, &s.ahrs_euler, &s.body_rates}) {
    c->sigma.setZero();
    c->bias_walk_sigma_per_sqrt_s.setZero();
  }
  return s;
}

// Steady-state 1-sigma of the estimate (p in m, v in m/s) at the current tick for the
// filter's own model: fixes of p (sigma_p) and v (sigma_v) every `every` ticks, `latency`
// ticks late; the covariance averaged over the ticks between fixes. The reference a
// matched filter must meet.
std::pair<double, double> SteadyStateSigma(double dt, double q, double sigma_p, double sigma_v,
                                           int every, int latency) {
  double a = 1.0, b = 0.0, c = 1.0;  // Ppp, Ppv, Pvv
  auto predict = [&] {
    a += 2 * dt * b + dt * dt * c + q * dt * dt * dt / 3;
    b += dt * c + q * dt * dt / 2;
    c += q * dt;
  };
  for (int fix = 0; fix < 5000; ++fix) {
    for (int k = 0; k < every; ++k) predict();
    const double k0 = a / (a + sigma_p * sigma_p), k1 = b / (a + sigma_p * sigma_p);
    c -= k1 * b, b -= k0 * b, a -= k0 * a;
    const double m0 = b / (c + sigma_v * sigma_v), m1 = c / (c + sigma_v * sigma_v);
    a -= m0 * b, b -= m1 * b, c -= m1 * c;
  }
  double sa = 0.0, sc = 0.0;
  for (int k = 0; k < latency + every; ++k) {
    if (k >= latency) sa += a / every, sc += c / every;
    predict();
  }
  return {std::sqrt(sa), std::sqrt(sc)};
}

// --- 1. Validation ---------------------------------------------------------------------

void ExpectInvalid(const HeliEstimatorParams& p, const std::string& field) {
  try {
    HeliEstimator e(p);
    ADD_FAILURE() << field << " accepted";
  } catch (const std::invalid_argument& ex) {
    EXPECT_EQ(std::string(ex.what()).rfind("HeliEstimatorParams." + field + ": ", 0), 0u)
        << ex.what();
  }
}

TEST(HeliEstimatorParams, ValidatesEveryField) {
  EXPECT_NO_THROW(HeliEstimatorParams{}.Validate());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (double bad : {0.0, -1.0, nan, std::numeric_limits<double>::infinity()}) {
    HeliEstimatorParams p;
    p.tick_s = bad;
    ExpectInvalid(p, "tick_s");
    for (int i = 0; i < 3; ++i) {
      const std::string idx = std::string(1, '[') + std::to_string(i) + ']';
      p = {};
      p.gnss_pos_sigma_m[i] = bad;
      ExpectInvalid(p, "gnss_pos_sigma_m" + idx);
      p = {};
      p.gnss_vel_sigma_mps[i] = bad;
      ExpectInvalid(p, "gnss_vel_sigma_mps" + idx);
      p = {};
      p.accel_noise_psd[i] = bad;
      ExpectInvalid(p, "accel_noise_psd" + idx);
    }
    p = {};
    p.max_gnss_age_s = bad;
    ExpectInvalid(p, "max_gnss_age_s");
    p = {};
    p.max_ahrs_age_s = bad;
    ExpectInvalid(p, "max_ahrs_age_s");
    p = {};
    p.attitude_tau_s = bad;
    ExpectInvalid(p, "attitude_tau_s");
  }
  // tau below one tick, and the message carries the value.
  HeliEstimatorParams p;
  p.attitude_tau_s = 0.01;
  ExpectInvalid(p, "attitude_tau_s");
  try {
    p.Validate();
  } catch (const std::invalid_argument& ex) {
    EXPECT_NE(std::string(ex.what()).find("got 0.01"), std::string::npos) << ex.what();
  }
  p.attitude_tau_s = p.tick_s;
  EXPECT_NO_THROW(p.Validate());
}

// --- 2. Exact inputs ---------------------------------------------------------------------

// With the tick-mean acceleration as input, the ZOH double integrator reproduces v exactly
// at the ticks, and each tick adds to p the error int_0^dt (dt/2 - s) a(t + s) ds, whose
// magnitude is at most J dt^3 / 12 (J = max |jerk|). Dead-reckoning n ticks from an exact
// first fix: |v error| = rounding, |p error| <= n J dt^3 / 12.
TEST(HeliEstimator, DeadReckoningMeetsClosedFormBound) {
  const double dt = 0.02;
  HeliEstimator est(HeliEstimatorParams{});
  const Vec3 p0 = TruePos(0.0), v0 = TrueVel(0.0);
  ASSERT_EQ(est.Step(0, Vec3::Zero(), Vec3::Zero(), true), HeliEstimatorStatus::kOk);
  ASSERT_EQ(est.FuseGnss(0, &p0, &v0), HeliEstimatorStatus::kOk);
  const Vec3 per_tick = MaxJerk() * dt * dt * dt / 12.0;
  double worst_ratio = 0.0;
  for (long long k = 1; k <= 500; ++k) {  // 10 s: the filter is pushed along the buffer
    const double t = k * dt;
    ASSERT_EQ(est.Step(k, MeanAccel(t - dt, dt), Vec3::Zero(), true), HeliEstimatorStatus::kOk);
    HelicopterEstimate e;
    (void)est.Estimate(&e);
    const Vec3 bound = static_cast<double>(k) * per_tick;
    for (int i = 0; i < 3; ++i) {
      ASSERT_LE(std::abs(e.p_NH_N[i] - TruePos(t)[i]), bound[i] + 1e-12) << k << " " << i;
      ASSERT_NEAR(e.v_NH_N[i], TrueVel(t)[i], 1e-12) << k << " " << i;
      worst_ratio = std::max(worst_ratio, std::abs(e.p_NH_N[i] - TruePos(t)[i]) / bound[i]);
    }
  }
  // The bound is reached within a factor of a few (it is the sharp per-tick constant).
  EXPECT_GT(worst_ratio, 0.05);
}

// Truth that is itself a ZOH double integrator: every fused sample equals the prediction,
// so the estimate is exact to rounding, with the latency and the rate of the default GNSS.
TEST(HeliEstimator, PiecewiseConstantTruthIsReproducedExactly) {
  const double dt = 0.02;
  HeliEstimator est(HeliEstimatorParams{});
  Vec3 p = TruePos(0.0), v = TrueVel(0.0);
  std::array<Vec3, 8> p_hist{}, v_hist{};
  double max_err = 0.0;
  Vec3 a = Vec3::Zero();  // the command over [k - 1, k)
  for (long long k = 0; k < 1000; ++k) {
    p_hist[k % 8] = p;
    v_hist[k % 8] = v;
    (void)est.Step(k, a, Vec3::Zero(), true);
    // 10 Hz fixes 4 ticks late (position and velocity).
    if (k >= 4 && (k - 4) % 5 == 0) {
      ASSERT_EQ(est.FuseGnss(k - 4, &p_hist[(k - 4) % 8], &v_hist[(k - 4) % 8]),
                HeliEstimatorStatus::kOk);
    }
    HelicopterEstimate e;
    (void)est.Estimate(&e);
    if (k >= 4) max_err = std::max({max_err, (e.p_NH_N - p).norm(), (e.v_NH_N - v).norm()});
    a = MeanAccel(k * dt, dt);  // the truth over [k, k + 1)
    p += v * dt + 0.5 * a * dt * dt;
    v += a * dt;
  }
  EXPECT_LT(max_err, 1e-12);
}

// Ideal GNSS (every tick, no latency, exact) with the tick-mean input: each tick's
// prediction is off by at most the one-tick bound J dt^3 / 12 in p and exact in v. The
// filter, tuned for noisy fixes, takes a position gain of ~0.1 per fix, so these errors
// add up over ~1/gain ticks: the position error stays below 20 one-tick bounds.
TEST(HeliEstimator, IdealGnssTracksWithinBoundOfAccumulatedTickErrors) {
  Scenario sc;
  sc.sensors = tl::IdealSensorSuiteParams(sc.dt);
  sc.duration_s = 20.0;
  const Result r = Simulate(sc);
  const Vec3 bound = MaxJerk() * std::pow(sc.dt, 3) / 12.0;
  for (int i = 0; i < 3; ++i) {
    std::printf("ideal axis %d: p max %.3g m = %.2f one-tick bounds, v max %.3g m/s\n", i,
                r.pos.max[i], r.pos.max[i] / bound[i], r.vel.max[i]);
    EXPECT_LE(r.pos.max[i], 20.0 * bound[i]) << i;
    EXPECT_LE(r.vel.max[i], 3e-5) << i;
  }
  // Told that the fixes are exact (sigma 1 um, 1 um/s), it follows them to the bound.
  sc.est.gnss_pos_sigma_m.setConstant(1e-6);
  sc.est.gnss_vel_sigma_mps.setConstant(1e-6);
  const Result exact = Simulate(sc);
  for (int i = 0; i < 3; ++i) EXPECT_LE(exact.pos.max[i], bound[i]) << i;
}

// --- 3. Latency compensation ---------------------------------------------------------------

// GNSS at 10 Hz, 4 ticks late, exact values and exact inputs: the estimate now is as good
// as with no latency; the latest raw fix is ~5 cm off on the 0.2 m 0.5 Hz heave.
TEST(HeliEstimator, GnssLatencyIsCompensated) {
  Scenario sc;
  sc.sensors = NoiselessSensors(sc.dt);
  ASSERT_EQ(sc.sensors.gnss_position.latency_ticks, 4);
  const Result late = Simulate(sc);
  sc.sensors.gnss_position.latency_ticks = sc.sensors.gnss_velocity.latency_ticks = 0;
  const Result prompt = Simulate(sc);
  std::printf("heave error (mm): compensated rms %.4f max %.4f, no latency max %.4f, "
              "naive rms %.1f max %.1f\n", 1e3 * late.pos.rms()[2], 1e3 * late.pos.max[2],
              1e3 * prompt.pos.max[2], 1e3 * late.naive_pos.rms()[2], 1e3 * late.naive_pos.max[2]);
  // Naive: the held fix is 80 to 160 ms old: up to 0.2 pi m/s * 0.16 s = 0.10 m.
  EXPECT_GT(late.naive_pos.max[2], 0.08);
  EXPECT_GT(late.naive_pos.rms()[2], 0.04);
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT(late.pos.max[i], 2e-4) << i;
    EXPECT_LT(late.pos.max[i], 1.5 * prompt.pos.max[i] + 1e-6) << i;
    EXPECT_LT(late.vel.max[i], 1e-3) << i;
  }
}

// --- 4. Realistic noise -------------------------------------------------------------------

// Default GNSS (1/1/2 cm + 1 mm/sqrt(s) walk, 5 cm/s, 10 Hz, 80 ms late), a_cmd = truth +
// 0.3 m/s^2 white per tick. The walk is slow: the filter keeps it, and removes most of
// the white part; without the walk the position error is well below the raw sigma.
TEST(HeliEstimator, RealisticNoiseBeatsRawGnss) {
  Scenario sc;
  sc.duration_s = 60.0;
  sc.accel_noise_mps2 = 0.3;
  const Result r = Simulate(sc);
  ASSERT_TRUE(r.finite);
  sc.sensors.gnss_position.bias_walk_sigma_per_sqrt_s.setZero();
  const Result white = Simulate(sc);
  // The same without the walk and with accel_noise_psd matched to the input noise.
  sc.est.accel_noise_psd.setConstant(sc.accel_noise_mps2 * std::sqrt(sc.dt));
  const Result matched = Simulate(sc);
  const Vec3 pos = r.pos.rms(), vel = r.vel.rms(), raw_p = r.raw_pos.rms();
  const Vec3 raw_v = r.raw_vel.rms(), pos_w = white.pos.rms(), raw_pw = white.raw_pos.rms();
  const Vec3 pos_m = matched.pos.rms(), vel_m = matched.vel.rms();
  auto mm = [](const char* what, const Vec3& v) {
    std::printf("  %-34s %6.2f %6.2f %6.2f\n", what, 1e3 * v[0], 1e3 * v[1], 1e3 * v[2]);
  };
  mm("pos rms (mm)", pos);
  mm("raw GNSS pos rms (mm)", raw_p);
  mm("pos rms, no walk (mm)", pos_w);
  mm("raw GNSS pos rms, no walk (mm)", raw_pw);
  mm("pos rms, no walk, matched psd (mm)", pos_m);
  mm("vel rms (mm/s)", vel);
  mm("raw GNSS vel rms (mm/s)", raw_v);
  mm("vel rms, no walk, matched psd (mm/s)", vel_m);
  mm("max |pos error| (mm)", r.pos.max);
  mm("max |vel error| (mm/s)", r.vel.max);
  for (int i = 0; i < 3; ++i) {
    const double sigma_p = sc.sensors.gnss_position.sigma[i];
    EXPECT_LT(pos[i], raw_p[i]) << i;
    EXPECT_LT(pos_w[i], 0.95 * raw_pw[i]) << i;
    EXPECT_LT(pos_w[i], sigma_p) << i;
    EXPECT_LT(vel[i], 0.85 * raw_v[i]) << i;
    // Matched: the RMS the filter's own Riccati predicts, within the sampling spread of a
    // 57 s run (errors correlated over ~0.5 s: ~7% standard error; band 3.5 of them).
    const auto [sp, sv] = SteadyStateSigma(sc.dt, std::pow(sc.est.accel_noise_psd[i], 2),
                                           sigma_p, sc.est.gnss_vel_sigma_mps[i], 5, 4);
    std::printf("  axis %d matched: pos %.2f mm (Riccati %.2f), vel %.2f mm/s (Riccati %.2f)\n",
                i, 1e3 * pos_m[i], 1e3 * sp, 1e3 * vel_m[i], 1e3 * sv);
    EXPECT_NEAR(pos_m[i] / sp, 1.0, 0.25) << i;
    EXPECT_NEAR(vel_m[i] / sv, 1.0, 0.25) << i;
    EXPECT_LT(r.pos.max[i], 0.06) << i;
    EXPECT_LT(r.vel.max[i], 0.15) << i;
  }
}

// The default accel_noise_psd against a grid: the velocity RMS (what the LLC's D term
// sees) for a white a_cmd error (0.3 m/s^2 per tick) alone and with a slow (0.5 rad/s)
// mismatch of 0.2, 0.5 and 1 m/s^2 (model error, saturation). The default has the
// smallest worst-case ratio to the best psd of each case (minimax regret), below 1.5.
TEST(HeliEstimator, DefaultAccelNoisePsdIsMinimaxRegret) {
  constexpr std::array<double, 7> kPsd{0.03, 0.05, 0.1, 0.2, 0.3, 0.5, 1.0};
  constexpr std::array<double, 4> kMismatch{0.0, 0.2, 0.5, 1.0};
  std::array<std::array<double, kPsd.size()>, kMismatch.size()> vel{};
  for (size_t m = 0; m < kMismatch.size(); ++m) {
    for (size_t j = 0; j < kPsd.size(); ++j) {
      Scenario sc;
      sc.duration_s = 60.0;
      sc.accel_noise_mps2 = 0.3;
      sc.accel_mismatch_mps2 = kMismatch[m];
      sc.est.accel_noise_psd.setConstant(kPsd[j]);
      vel[m][j] = Simulate(sc).vel.rms().norm() / std::sqrt(3.0);
    }
  }
  // Worst ratio to each case's best, per psd.
  std::array<double, kPsd.size()> regret{};
  for (size_t m = 0; m < kMismatch.size(); ++m) {
    const double best = *std::min_element(vel[m].begin(), vel[m].end());
    for (size_t j = 0; j < kPsd.size(); ++j) regret[j] = std::max(regret[j], vel[m][j] / best);
  }
  for (size_t j = 0; j < kPsd.size(); ++j) {
    std::printf("psd %.2f: vel rms (mm/s) %6.1f %6.1f %6.1f %6.1f, regret %.2f\n", kPsd[j],
                1e3 * vel[0][j], 1e3 * vel[1][j], 1e3 * vel[2][j], 1e3 * vel[3][j], regret[j]);
  }
  const size_t def = std::find(kPsd.begin(), kPsd.end(), HeliEstimatorParams{}.accel_noise_psd[0]) -
                     kPsd.begin();
  ASSERT_LT(def, kPsd.size());
  EXPECT_EQ(std::min_element(regret.begin(), regret.end()) - regret.begin(),
            static_cast<std::ptrdiff_t>(def));
  EXPECT_LT(regret[def], 1.5);
}

// --- 5. Attitude --------------------------------------------------------------------------

// Default gyros (0.03 deg/s + walk) with a 0.1 deg/s constant bias, default AHRS (0.05 /
// 0.05 / 0.1 deg, one tick late): below the raw AHRS noise and far below the latest raw
// sample on the 5 deg 0.5 Hz roll/pitch oscillation (15.7 deg/s * 20 ms = 0.31 deg).
TEST(HeliEstimator, AttitudeBeatsRawAndCompensatesLatency) {
  for (double dt : {0.02, 0.01}) {
    Scenario sc;
    sc.dt = dt;
    sc.sensors = tl::DefaultSensorSuiteParams(dt);
    sc.sensors.body_rates.bias.setConstant(0.1 * kRadPerDeg);
    ASSERT_EQ(sc.sensors.ahrs_euler.latency_ticks, 1);
    const Result r = Simulate(sc);
    const Vec3 att = r.att.rms() / kRadPerDeg, raw = r.raw_att.rms() / kRadPerDeg;
    const Vec3 naive = r.naive_att.rms() / kRadPerDeg;
    std::printf("dt %.2f att rms (deg) %.4f %.4f %.4f raw %.4f %.4f %.4f naive %.4f %.4f\n", dt,
                att[0], att[1], att[2], raw[0], raw[1], raw[2], naive[0], naive[1]);
    for (int i = 0; i < 3; ++i) EXPECT_LT(att[i], 0.7 * raw[i]) << dt << " " << i;
    for (int i = 0; i < 2; ++i) EXPECT_LT(att[i], 0.2 * naive[i]) << dt << " " << i;
  }
}

// --- 6. GNSS dropout ------------------------------------------------------------------------

// Coasting T = 2.16 s (last fix measured at 9.90 s, the next fused at 12.08 s) on inputs
// with 0.3 m/s^2 white noise per tick (q = 0.3^2 * 0.02 = 1.8e-3 m^2/s^3) from a velocity
// known to ~38 mm/s: sigma_p = sqrt((0.038 T)^2 + q T^3 / 3) = 0.11 m; bound 3 sigma.
TEST(HeliEstimator, TwoSecondDropoutCoastsAndRecovers) {
  Scenario sc;
  sc.accel_noise_mps2 = 0.3;
  sc.duration_s = 20.0;
  const long long start = 500, end = 600;  // measured ticks lost: [10 s, 12 s)
  for (auto* c : {&sc.sensors.gnss_position, &sc.sensors.gnss_velocity}) {
    c->num_dropout_windows = 1;
    c->dropout_windows[0] = {start, end};
  }
  // The last fix before the window was measured at tick 495, the first after at 600.
  const long long last_fix = 495;
  const double age_ticks = sc.est.max_gnss_age_s / sc.dt;  // 50
  Stats coast, after;
  bool healthy_ok = true;
  const auto on_tick = [&](long long k, const HeliEstimator& est, const HelicopterEstimate& e) {
    const Vec3 err = e.p_NH_N - TruePos(k * sc.dt);
    if (k >= start && k < end + 4) coast.Add(err);
    if (k >= end + 4 + 50) after.Add(err);
    if (k > 200 && k <= last_fix + age_ticks - 1) healthy_ok &= est.healthy();
    if (k >= last_fix + age_ticks + 1 && k < end + 4) healthy_ok &= !est.healthy();
    if (k >= end + 4) healthy_ok &= est.healthy();
  };
  const Result r = Simulate(sc, on_tick);
  EXPECT_TRUE(healthy_ok);
  ASSERT_TRUE(r.finite);
  std::printf("coast max err (mm) %.1f %.1f %.1f, after %.1f %.1f %.1f\n", 1e3 * coast.max[0],
              1e3 * coast.max[1], 1e3 * coast.max[2], 1e3 * after.max[0], 1e3 * after.max[1],
              1e3 * after.max[2]);
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT(coast.max[i], 0.34) << i;
    EXPECT_LT(after.max[i], 0.05) << i;
  }
}

// 10 s without GNSS and AHRS (more than the 128-tick buffer), then both return.
TEST(HeliEstimator, LongDropoutStaysFiniteAndRecovers) {
  Scenario sc;
  sc.accel_noise_mps2 = 0.3;
  sc.duration_s = 20.0;
  for (auto* c : {&sc.sensors.gnss_position, &sc.sensors.gnss_velocity, &sc.sensors.ahrs_euler}) {
    c->num_dropout_windows = 1;
    c->dropout_windows[0] = {200, 700};
  }
  Stats after_pos, after_att;
  const auto on_tick = [&](long long k, const HeliEstimator& est, const HelicopterEstimate& e) {
    if (k > 800) {
      after_pos.Add(e.p_NH_N - TruePos(k * sc.dt));
      after_att.Add(WrapDiff(e.euler_rad, TrueEuler(k * sc.dt)));
      EXPECT_TRUE(est.healthy());
    }
  };
  const Result r = Simulate(sc, on_tick);
  EXPECT_TRUE(r.finite);
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT(after_pos.max[i], 0.05) << i;
    EXPECT_LT(after_att.max[i], 0.5 * kRadPerDeg) << i;
  }
}

// A Step gap longer than the buffer jumps in one go and stays finite.
TEST(HeliEstimator, StepGapLongerThanBufferIsFinite) {
  HeliEstimator est(HeliEstimatorParams{});
  const Vec3 p(1, 2, 3), v(0.1, 0, 0), a(0, 0, 0.5), w(0.01, 0.02, 0.03);
  (void)est.Step(0, a, w, true);
  (void)est.FuseGnss(0, &p, &v);
  (void)est.FuseAhrs(0, Vec3::Zero());
  EXPECT_EQ(est.Step(1000, a, w, true), HeliEstimatorStatus::kOk);
  HelicopterEstimate e;
  EXPECT_EQ(est.Estimate(&e), HeliEstimatorStatus::kOk);
  // Held input over 1000 ticks = 20 s: z = 3 + 0.5 * 0.5 * 20^2 = 103, v_z = 10.
  EXPECT_NEAR(e.p_NH_N[2], 103.0, 1e-9);
  EXPECT_NEAR(e.v_NH_N[2], 10.0, 1e-9);
  EXPECT_NEAR(e.p_NH_N[0], 1.0 + 0.1 * 20.0, 1e-9);
  EXPECT_TRUE(e.euler_rad.allFinite());
  EXPECT_FALSE(est.healthy());
  const Vec3 p2(5, 5, 5);
  EXPECT_EQ(est.FuseGnss(999, &p2, nullptr), HeliEstimatorStatus::kOk);
}

// --- 7. Determinism and statuses -------------------------------------------------------------

TEST(HeliEstimator, DeterministicReplay) {
  Scenario sc;
  sc.accel_noise_mps2 = 0.3;
  sc.duration_s = 10.0;
  const Result a = Simulate(sc), b = Simulate(sc);
  EXPECT_EQ(a.last.p_NH_N, b.last.p_NH_N);
  EXPECT_EQ(a.last.v_NH_N, b.last.v_NH_N);
  EXPECT_EQ(a.last.euler_rad, b.last.euler_rad);
  EXPECT_EQ(a.pos.sum_sq, b.pos.sum_sq);
  EXPECT_EQ(a.att.sum_sq, b.att.sum_sq);
}

TEST(HeliEstimator, Statuses) {
  using S = HeliEstimatorStatus;
  HeliEstimator est(HeliEstimatorParams{});
  HelicopterEstimate e;
  const Vec3 p(1, 2, 3), v(0.5, 0, 0), z = Vec3::Zero();
  const Vec3 nan3(std::numeric_limits<double>::quiet_NaN(), 0, 0);
  EXPECT_EQ(est.Estimate(&e), S::kNotStarted);
  EXPECT_EQ(est.FuseGnss(0, &p, nullptr), S::kStale);  // no Step yet
  EXPECT_EQ(est.Step(10, z, z, true), S::kOk);
  EXPECT_EQ(est.Step(10, z, z, true), S::kTickNotIncreasing);
  EXPECT_EQ(est.Step(9, z, z, true), S::kTickNotIncreasing);
  EXPECT_EQ(est.Estimate(&e), S::kNotStarted);
  EXPECT_EQ(est.FuseGnss(10, nullptr, &v), S::kNotStarted);  // a first fix needs p
  EXPECT_EQ(est.FuseGnss(10, &nan3, nullptr), S::kNonFinite);
  EXPECT_EQ(est.FuseGnss(11, &p, nullptr), S::kStale);  // in the future
  EXPECT_EQ(est.FuseGnss(10, nullptr, nullptr), S::kOk);
  EXPECT_EQ(est.FuseGnss(10, &p, nullptr), S::kOk);
  EXPECT_EQ(est.Estimate(&e), S::kNotStarted);  // no AHRS yet
  EXPECT_EQ(e.p_NH_N, p);
  EXPECT_EQ(e.v_NH_N, z);
  EXPECT_FALSE(est.healthy());
  EXPECT_EQ(est.FuseAhrs(10, nan3), S::kNonFinite);
  EXPECT_EQ(est.FuseAhrs(10, Vec3(0.1, 0.2, 3.0)), S::kOk);
  EXPECT_EQ(est.FuseAhrs(10, Vec3(0.1, 0.2, 3.0)), S::kStale);  // not newer
  EXPECT_EQ(est.Estimate(&e), S::kOk);
  EXPECT_TRUE(est.healthy());
  EXPECT_EQ(e.euler_rad, Vec3(0.1, 0.2, 3.0));
  EXPECT_EQ(e.r_fb, 0.0);
  // Non-finite inputs: the command is held, the gyro sample ignored; the rate estimate is
  // the last valid gyro sample.
  const Vec3 w(0.01, -0.02, 0.03);
  EXPECT_EQ(est.Step(11, nan3, w, true), S::kNonFinite);
  EXPECT_EQ(est.Step(12, z, nan3, true), S::kNonFinite);
  (void)est.Estimate(&e);
  EXPECT_TRUE(e.p_NH_N.allFinite() && e.euler_rad.allFinite());
  EXPECT_EQ(e.w_NH_H, w);
  EXPECT_EQ(est.Step(13, z, z, false), S::kOk);
  (void)est.Estimate(&e);
  EXPECT_EQ(e.w_NH_H, w);
  // Stale: before the filter's tick, and out of the buffer.
  EXPECT_EQ(est.FuseGnss(12, &p, &v), S::kOk);
  EXPECT_EQ(est.FuseGnss(11, &p, nullptr), S::kStale);
  EXPECT_EQ(est.FuseGnss(12, nullptr, &v), S::kOk);  // same tick, the other half of a fix
  for (long long k = 14; k < 13 + tl::kHeliHistoryTicks; ++k) (void)est.Step(k, z, z, true);
  EXPECT_EQ(est.FuseAhrs(12, z), S::kStale);  // 12 left the buffer
  EXPECT_EQ(est.FuseGnss(12, &p, nullptr), S::kStale);
  EXPECT_FALSE(est.healthy());
  EXPECT_EQ(est.FuseAhrs(13 + tl::kHeliHistoryTicks - 1, z), S::kOk);
  for (S st : {S::kOk, S::kStale, S::kNonFinite, S::kNotStarted, S::kTickNotIncreasing,
               S::kSingularPitch}) {
    EXPECT_STRNE(tl::ToString(st), "unknown");
  }
  est.Reset();
  EXPECT_EQ(est.Estimate(&e), S::kNotStarted);
  EXPECT_EQ(est.Step(0, z, z, true), S::kOk);  // ticks start over
}

// Wrapping: the AHRS error is taken on the circle, the yaw estimate stays in (-pi, pi].
TEST(HeliEstimator, YawWrapsAcrossPi) {
  HeliEstimator est(HeliEstimatorParams{});
  const Vec3 z = Vec3::Zero();
  (void)est.Step(0, z, z, true);
  (void)est.FuseAhrs(0, Vec3(0, 0, kPi - 0.01));
  for (long long k = 1; k <= 200; ++k) {
    (void)est.Step(k, z, z, true);
    (void)est.FuseAhrs(k, Vec3(0, 0, -kPi + 0.01));  // 0.02 rad further on, across the cut
  }
  HelicopterEstimate e;
  (void)est.Estimate(&e);
  EXPECT_NEAR(e.euler_rad[2], -kPi + 0.01, 1e-9);
}

// Pitch at +-90 deg: the kinematics are held off the singularity, no NaN, a status.
TEST(HeliEstimator, SingularPitchIsGuarded) {
  HeliEstimator est(HeliEstimatorParams{});
  const Vec3 z = Vec3::Zero(), w(0.3, 0.2, -0.4);
  (void)est.Step(0, z, w, true);
  (void)est.FuseAhrs(0, Vec3(0.1, kPi / 2, 0.2));
  EXPECT_EQ(est.Step(1, z, w, true), HeliEstimatorStatus::kSingularPitch);
  for (long long k = 2; k < 100; ++k) (void)est.Step(k, z, w, true);
  HelicopterEstimate e;
  (void)est.Estimate(&e);
  EXPECT_TRUE(e.euler_rad.allFinite());
  EXPECT_LE(std::abs(e.euler_rad[1]), kPi / 2);
  EXPECT_LE(std::abs(e.euler_rad[0]), kPi);
  EXPECT_LE(std::abs(e.euler_rad[2]), kPi);
}

TEST(HeliEstimator, StepsAllocateNothing) {
  ASSERT_EQ(tl::testing::SelfCheckAllocations(), 1);
  HeliEstimator est(HeliEstimatorParams{});
  const Vec3 p(1, 2, 3), v(0.1, 0.2, 0.3), w(0.01, 0.02, 0.03);
  HelicopterEstimate e;
  const long n = tl::testing::AllocationsDuring([&] {
    for (long long k = 0; k < 1000; ++k) {
      (void)est.Step(k, v, w, true);
      if (k % 5 == 0 && k >= 4) (void)est.FuseGnss(k - 4, &p, &v);
      (void)est.FuseAhrs(k > 0 ? k - 1 : 0, w);
      (void)est.Estimate(&e);
      (void)est.healthy();
    }
  });
  EXPECT_EQ(n, 0);
}

}  // namespace
