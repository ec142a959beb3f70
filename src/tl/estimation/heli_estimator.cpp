#include "tl/estimation/heli_estimator.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace tl {

namespace {

constexpr double kPi = std::numbers::pi;

[[noreturn]] void Fail(const std::string& field, const char* what, double value) {
  throw std::invalid_argument("HeliEstimatorParams." + field + ": " + what + ", got " +
                              std::to_string(value));
}

void RequirePositive(const char* field, double value) {
  if (!(std::isfinite(value) && value > 0.0)) Fail(field, "must be finite and > 0", value);
}

void RequirePositive(const char* field, const Vec3& value) {
  for (int i = 0; i < 3; ++i) {
    if (!(std::isfinite(value[i]) && value[i] > 0.0)) {
      Fail(std::string(field) + "[" + std::to_string(i) + "]", "must be finite and > 0",
           value[i]);
    }
  }
}

// Pi(Theta) with |cos(pitch)| held at kHeliMinCosPitch or above; *singular when held.
Mat3 GuardedRateMatrix(const Vec3& euler_rad, bool* singular) {
  EulerTrig t(euler_rad);
  if (std::abs(t.ct) < kHeliMinCosPitch) {
    t.ct = t.ct < 0.0 ? -kHeliMinCosPitch : kHeliMinCosPitch;
    *singular = true;
  }
  return EulerRateMatrix(t);
}

// Euler angles in their canonical range: pitch in [-pi/2, pi/2] (the equivalent triple
// (phi + pi, pi - theta, psi + pi) otherwise), roll and yaw wrapped to (-pi, pi].
Vec3 Canonical(Vec3 e) {
  e[1] = WrapAngle(e[1]);
  if (std::abs(e[1]) > 0.5 * kPi) {
    e[0] += kPi;
    e[1] = (e[1] > 0.0 ? kPi : -kPi) - e[1];
    e[2] += kPi;
  }
  return {WrapAngle(e[0]), e[1], WrapAngle(e[2])};
}

// Midpoint rule for Theta_dot = Pi(Theta) w over dt_s, w the mean of w0 and w1.
Vec3 IntegrateEuler(const Vec3& euler_rad, double dt_s, const Vec3& w0, const Vec3& w1,
                    bool* singular) {
  const Vec3 w = 0.5 * (w0 + w1);
  const Vec3 mid = euler_rad + 0.5 * dt_s * (GuardedRateMatrix(euler_rad, singular) * w);
  return Canonical(euler_rad + dt_s * (GuardedRateMatrix(mid, singular) * w));
}

}  // namespace

void HeliEstimatorParams::Validate() const {
  RequirePositive("tick_s", tick_s);
  RequirePositive("gnss_pos_sigma_m", gnss_pos_sigma_m);
  RequirePositive("gnss_vel_sigma_mps", gnss_vel_sigma_mps);
  RequirePositive("accel_noise_psd", accel_noise_psd);
  if (!(std::isfinite(attitude_tau_s) && attitude_tau_s >= tick_s)) {
    Fail("attitude_tau_s", "must be finite and >= tick_s", attitude_tau_s);
  }
  RequirePositive("max_gnss_age_s", max_gnss_age_s);
  RequirePositive("max_ahrs_age_s", max_ahrs_age_s);
}

const char* ToString(HeliEstimatorStatus s) {
  switch (s) {
    case HeliEstimatorStatus::kOk: return "ok";
    case HeliEstimatorStatus::kStale: return "stale";
    case HeliEstimatorStatus::kNonFinite: return "non-finite";
    case HeliEstimatorStatus::kNotStarted: return "not started";
    case HeliEstimatorStatus::kTickNotIncreasing: return "tick not increasing";
    case HeliEstimatorStatus::kSingularPitch: return "singular pitch";
  }
  return "unknown";
}

HeliEstimator::HeliEstimator(const HeliEstimatorParams& params) : params_(params) {
  params_.Validate();
  Reset();
}

void HeliEstimator::Reset() {
  // Everything but the parameters as constructed (Eigen members are not zeroed by {}).
  axis_ = {};
  a_cmd_hist_.fill(Vec3::Zero());
  euler_hist_.fill(Vec3::Zero());
  tick_ = filter_tick_ = last_gnss_tick_ = last_ahrs_tick_ = 0;
  last_a_cmd_N_ = w_NH_H_ = Vec3::Zero();
  stepped_ = have_gnss_ = have_ahrs_ = false;
}

int HeliEstimator::Slot(long long tick) {
  const long long r = tick % kHeliHistoryTicks;
  return static_cast<int>(r < 0 ? r + kHeliHistoryTicks : r);
}

void HeliEstimator::PredictFilter(double dt_s, const Vec3& a_N) {
  // Double integrator with constant input; white acceleration noise of density q.
  for (int i = 0; i < 3; ++i) {
    axis_[i].Predict(dt_s, a_N[i], params_.accel_noise_psd[i] * params_.accel_noise_psd[i]);
  }
}

HeliEstimatorStatus HeliEstimator::Step(long long tick, const Vec3& a_cmd_N, const Vec3& w_NH_H,
                                        bool gyro_valid) {
  if (stepped_ && tick <= tick_) return HeliEstimatorStatus::kTickNotIncreasing;
  HeliEstimatorStatus status = HeliEstimatorStatus::kOk;

  // Screen the inputs: a non-finite command holds the previous, a bad gyro sample is ignored.
  Vec3 a_N = last_a_cmd_N_;
  if (a_cmd_N.allFinite()) {
    a_N = a_cmd_N;
  } else {
    status = HeliEstimatorStatus::kNonFinite;
  }
  Vec3 w_new = w_NH_H_;
  if (gyro_valid) {
    if (w_NH_H.allFinite()) {
      w_new = w_NH_H;
    } else {
      status = HeliEstimatorStatus::kNonFinite;
    }
  }
  const double dt = params_.tick_s;
  bool singular = false;

  // The first Step only records: the attitude starts at zero until the first AHRS sample.
  if (!stepped_) {
    stepped_ = true;
    tick_ = tick;
    euler_hist_[Slot(tick)] = Vec3::Zero();
    last_a_cmd_N_ = a_N;
    w_NH_H_ = w_new;
    return status;
  }

  // A gap longer than the buffer: bring the filter to the last tick through the recorded
  // inputs, then jump over the excess with this input and the held rate in one step.
  const long long gap = tick - tick_;
  if (gap > kHeliHistoryTicks) {
    const long long skip = gap - kHeliHistoryTicks;
    const double skip_s = static_cast<double>(skip) * dt;
    if (have_gnss_) {
      for (; filter_tick_ < tick_; ++filter_tick_) {
        PredictFilter(dt, a_cmd_hist_[Slot(filter_tick_)]);
      }
      PredictFilter(skip_s, a_N);
      filter_tick_ += skip;
    }
    const Vec3 euler =
        IntegrateEuler(euler_hist_[Slot(tick_)], skip_s, w_NH_H_, w_NH_H_, &singular);
    tick_ += skip;
    euler_hist_[Slot(tick_)] = euler;
  }

  // Tick by tick: keep the filter inside the buffer, record the input, integrate.
  for (long long t = tick_ + 1; t <= tick; ++t) {
    if (have_gnss_ && filter_tick_ <= t - 1 - kHeliHistoryTicks) {
      PredictFilter(dt, a_cmd_hist_[Slot(filter_tick_)]);  // its input is about to go
      ++filter_tick_;
    }
    a_cmd_hist_[Slot(t - 1)] = a_N;
    const Vec3 w1 = t == tick ? w_new : w_NH_H_;
    euler_hist_[Slot(t)] = IntegrateEuler(euler_hist_[Slot(t - 1)], dt, w_NH_H_, w1, &singular);
  }
  tick_ = tick;
  last_a_cmd_N_ = a_N;
  w_NH_H_ = w_new;
  if (singular && status == HeliEstimatorStatus::kOk) status = HeliEstimatorStatus::kSingularPitch;
  return status;
}

HeliEstimatorStatus HeliEstimator::FuseGnss(long long measured_tick, const Vec3* p_NH_N,
                                            const Vec3* v_NH_N) {
  // Screen: nothing to fuse, non-finite, outside [filter tick, current tick] or the buffer.
  if (p_NH_N == nullptr && v_NH_N == nullptr) return HeliEstimatorStatus::kOk;
  if ((p_NH_N != nullptr && !p_NH_N->allFinite()) ||
      (v_NH_N != nullptr && !v_NH_N->allFinite())) {
    return HeliEstimatorStatus::kNonFinite;
  }
  if (!stepped_ || measured_tick > tick_ || measured_tick <= tick_ - kHeliHistoryTicks ||
      (have_gnss_ && measured_tick < filter_tick_)) {
    return HeliEstimatorStatus::kStale;
  }
  const Vec3& sp = params_.gnss_pos_sigma_m;
  const Vec3& sv = params_.gnss_vel_sigma_mps;

  // First fix: the measurement with its covariance (velocity unknown if not given).
  if (!have_gnss_) {
    if (p_NH_N == nullptr) return HeliEstimatorStatus::kNotStarted;
    for (int i = 0; i < 3; ++i) {
      PosVelFilter& f = axis_[i];
      f.p_m = (*p_NH_N)[i];
      f.v_mps = v_NH_N != nullptr ? (*v_NH_N)[i] : 0.0;
      f.Ppp = sp[i] * sp[i];
      f.Ppv = 0.0;
      f.Pvv = v_NH_N != nullptr ? sv[i] * sv[i] : kHeliUnknownVelSigmaMps * kHeliUnknownVelSigmaMps;
    }
    have_gnss_ = true;
    filter_tick_ = last_gnss_tick_ = measured_tick;
    return HeliEstimatorStatus::kOk;
  }

  // Propagate the filter to the measured tick through the recorded inputs.
  for (; filter_tick_ < measured_tick; ++filter_tick_) {
    PredictFilter(params_.tick_s, a_cmd_hist_[Slot(filter_tick_)]);
  }

  // Scalar updates per axis: position (H = [1 0]) then velocity (H = [0 1]).
  for (int i = 0; i < 3; ++i) {
    if (p_NH_N != nullptr) axis_[i].FusePosition((*p_NH_N)[i], sp[i] * sp[i]);
    if (v_NH_N != nullptr) axis_[i].FuseVelocity((*v_NH_N)[i], sv[i] * sv[i]);
  }
  last_gnss_tick_ = std::max(last_gnss_tick_, measured_tick);
  return HeliEstimatorStatus::kOk;
}

HeliEstimatorStatus HeliEstimator::FuseAhrs(long long measured_tick, const Vec3& euler_rad) {
  // Screen: non-finite, not newer than the last sample, outside the buffer.
  if (!euler_rad.allFinite()) return HeliEstimatorStatus::kNonFinite;
  if (!stepped_ || measured_tick > tick_ || measured_tick <= tick_ - kHeliHistoryTicks ||
      (have_ahrs_ && measured_tick <= last_ahrs_tick_)) {
    return HeliEstimatorStatus::kStale;
  }

  // Gain from the time since the previous sample; the first sample sets the attitude.
  const double gain =
      have_ahrs_ ? std::min(1.0, static_cast<double>(measured_tick - last_ahrs_tick_) *
                                     params_.tick_s / params_.attitude_tau_s)
                 : 1.0;
  const Vec3& then = euler_hist_[Slot(measured_tick)];
  const Vec3 err(WrapAngle(euler_rad[0] - then[0]), WrapAngle(euler_rad[1] - then[1]),
                 WrapAngle(euler_rad[2] - then[2]));

  // Shift the history from the measured tick on, so later samples compare consistently.
  const Vec3 correction = gain * err;
  for (long long t = measured_tick; t <= tick_; ++t) {
    euler_hist_[Slot(t)] = Canonical(euler_hist_[Slot(t)] + correction);
  }
  have_ahrs_ = true;
  last_ahrs_tick_ = measured_tick;
  return HeliEstimatorStatus::kOk;
}

HeliEstimatorStatus HeliEstimator::Estimate(HelicopterEstimate* out) const {
  *out = HelicopterEstimate{};
  if (!stepped_) return HeliEstimatorStatus::kNotStarted;

  // Translation: the filter mean propagated to the current tick through the inputs.
  if (have_gnss_) {
    const double dt = params_.tick_s;
    for (int i = 0; i < 3; ++i) {
      double p = axis_[i].p_m, v = axis_[i].v_mps;
      for (long long t = filter_tick_; t < tick_; ++t) {
        const double a = a_cmd_hist_[Slot(t)][i];
        p += v * dt + 0.5 * a * dt * dt;
        v += a * dt;
      }
      out->p_NH_N[i] = p;
      out->v_NH_N[i] = v;
    }
  }

  // Rotation: the complementary filter's attitude and the last gyro sample.
  out->euler_rad = euler_hist_[Slot(tick_)];
  out->w_NH_H = w_NH_H_;
  return have_gnss_ && have_ahrs_ ? HeliEstimatorStatus::kOk : HeliEstimatorStatus::kNotStarted;
}

bool HeliEstimator::healthy() const {
  const double dt = params_.tick_s;
  return stepped_ && have_gnss_ && have_ahrs_ &&
         static_cast<double>(tick_ - last_gnss_tick_) * dt <= params_.max_gnss_age_s &&
         static_cast<double>(tick_ - last_ahrs_tick_) * dt <= params_.max_ahrs_age_s;
}

}  // namespace tl
