// The helicopter's own state estimate from GNSS (position, velocity) and the AHRS
// (attitude) with the gyros (body rates), issue 4. No plant/ dependency.
//
// Translation: per N axis a Kalman filter on [p, v] driven by the acceleration the low-level
// controller commanded (the LLC makes m x_ddot = m v on its model, so v is the best known
// input; the mismatch is the process noise). GNSS samples arrive late (latency): the filter
// is kept at the tick of its last GNSS fix and the commanded accelerations since then are
// kept in a ring buffer, so a late fix is fused at the tick it was measured and the
// estimate is propagated forward to the current tick through the recorded inputs.
//
// Rotation: a complementary filter. The gyro rates are integrated through the Euler
// kinematics; each AHRS sample, compared with the filter's attitude at the AHRS sample's
// measured tick (kept in a ring buffer), pulls the estimate by dt/attitude_tau_s, so the
// AHRS's latency is compensated by the gyros and its white noise is averaged over tau.
// The body-rate estimate is the latest gyro sample.
//
// Steps allocate nothing and never throw; the constructor validates and throws
// std::invalid_argument("HeliEstimatorParams.<field>: ...").
#pragma once

#include <array>

#include "tl/control/controller_types.h"
#include "tl/estimation/pos_vel_filter.h"

namespace tl {

inline constexpr int kHeliHistoryTicks = 128;  // ring-buffer length (ticks) of inputs and attitude
// Below this |cos(pitch)| the Euler kinematics are evaluated with it held there.
inline constexpr double kHeliMinCosPitch = 1e-3;
// Velocity 1-sigma (m/s) assumed when the first GNSS fix has no velocity.
inline constexpr double kHeliUnknownVelSigmaMps = 2.0;

struct HeliEstimatorParams {
  double tick_s = 0.02;                 // tick of every tick argument (s), > 0
  Vec3 gnss_pos_sigma_m{0.01, 0.01, 0.02};   // GNSS position noise (1 sigma), > 0
  Vec3 gnss_vel_sigma_mps{0.05, 0.05, 0.05}; // GNSS velocity noise (1 sigma), > 0
  // White acceleration noise between the commanded and the true acceleration, per axis
  // (m/s^2/sqrt(Hz)), > 0: model mismatch, clipping, tension changes. 0.2 [decision]: with
  // the default GNSS, of 0.03..1 it has the least worst-case velocity RMS relative to the
  // best value, over a white 0.3 m/s^2-per-tick error alone and with a slow 0.2..1 m/s^2
  // mismatch (1.44x the best for the white one, <= 1.2x with a mismatch); see
  // tests/test_heli_estimator.cpp, DefaultAccelNoisePsdIsMinimaxRegret.
  Vec3 accel_noise_psd{0.2, 0.2, 0.2};
  double attitude_tau_s = 0.2;          // complementary-filter time constant (s), >= tick_s
  // A GNSS fix older than this (s) leaves the translation estimate unhealthy, > 0.
  double max_gnss_age_s = 1.0;
  double max_ahrs_age_s = 0.5;          // likewise for the AHRS (s), > 0
  void Validate() const;
};

enum class [[nodiscard]] HeliEstimatorStatus {
  kOk,
  // sample's measured_tick unusable: before the filter's tick (GNSS) or not after the last
  // sample's (AHRS), after the current tick, out of the buffer, or no Step yet; ignored
  kStale,
  kNonFinite,   // sample or input not finite; ignored
  kNotStarted,  // Estimate before the first GNSS fix and AHRS sample
  kTickNotIncreasing,  // Step with a tick not after the last one
  // Step: the attitude is within ~0.06 deg of pitch +-90 deg, where the Euler kinematics
  // are singular; it was integrated with |cos(pitch)| held at kHeliMinCosPitch (no NaN).
  kSingularPitch,
};
const char* ToString(HeliEstimatorStatus s);

class HeliEstimator {
 public:
  explicit HeliEstimator(const HeliEstimatorParams& params);  // validates; throws
  void Reset();

  // Once per tick, first: records a_cmd_N (m/s^2, N axes), the acceleration commanded over
  // [previous Step's tick, tick) -- the command the plant was just integrated with, known
  // before this tick's estimate and control (ignored on the first Step) -- and the gyro
  // sample w_NH_H (rad/s) when gyro_valid, and integrates the attitude over the same
  // interval (midpoint rule on the mean of the previous and this gyro sample; skipped
  // ticks hold the previous one). A non-finite a_cmd_N is replaced by the previous one and
  // a non-finite gyro sample ignored (both kNonFinite).
  HeliEstimatorStatus Step(long long tick, const Vec3& a_cmd_N, const Vec3& w_NH_H,
                           bool gyro_valid);

  // A GNSS fix measured at measured_tick (<= the current tick): position p_NH_N (m) and
  // velocity v_NH_N (m/s), either may be null (not available; both null: kOk, no-op).
  // kStale: measured_tick after the current tick, before the filter's tick or out of the
  // buffer (or no Step yet); kNotStarted: a first fix without a position (ignored).
  HeliEstimatorStatus FuseGnss(long long measured_tick, const Vec3* p_NH_N, const Vec3* v_NH_N);

  // An AHRS attitude sample (ZYX Euler, rad) measured at measured_tick. The gain is
  // min(1, (measured_tick - previous sample's measured_tick) * tick_s / attitude_tau_s);
  // the first sample sets the attitude. kStale: measured_tick not after the previous
  // sample's, after the current tick or out of the buffer (or no Step yet).
  HeliEstimatorStatus FuseAhrs(long long measured_tick, const Vec3& euler_rad);

  // The estimate at the current tick (the last Step's). r_fb is left 0: the yaw damper is
  // the flight computer's own state, supplied by the caller. kNotStarted before the
  // first GNSS fix and the first AHRS sample (out is still written).
  HeliEstimatorStatus Estimate(HelicopterEstimate* out) const;

  // true when both a GNSS fix and an AHRS sample are recent enough (params).
  bool healthy() const;
  const HeliEstimatorParams& params() const { return params_; }

 private:
  // One N axis's [p, v] Kalman filter: mean and (symmetric) covariance.
  static int Slot(long long tick);  // ring-buffer index of a tick
  void PredictFilter(double dt_s, const Vec3& a_N);  // mean and covariance over dt_s

  HeliEstimatorParams params_;
  std::array<PosVelFilter, 3> axis_{};                  // at filter_tick_
  std::array<Vec3, kHeliHistoryTicks> a_cmd_hist_{};  // a_cmd_N (m/s^2) over [t, t + 1)
  std::array<Vec3, kHeliHistoryTicks> euler_hist_{};  // attitude estimate (rad) at tick t
  long long tick_ = 0;             // the last Step's tick
  long long filter_tick_ = 0;      // tick the translation filter refers to
  long long last_gnss_tick_ = 0;   // measured tick of the newest fused GNSS fix
  long long last_ahrs_tick_ = 0;   // measured tick of the newest fused AHRS sample
  Vec3 last_a_cmd_N_ = Vec3::Zero();  // last finite a_cmd_N (stands in for a non-finite one)
  Vec3 w_NH_H_ = Vec3::Zero();     // last valid gyro sample (rad/s)
  bool stepped_ = false, have_gnss_ = false, have_ahrs_ = false;
};

}  // namespace tl
