// The robust formulation's model-error estimator: identifies in flight how far the
// autopilot's model of the vehicle is off, per body axis, as a ModelCorrection
// (controller_types.h) that the HLC's moment model and the LLC's inversion then use.
//
// Per tick k it takes the helicopter's estimate and the measured cable direction at t_k and
// the command that acted over (t_{k-1}, t_k] (the commanded flapping a, b, the collective,
// the pedal and the tension, as the autopilot sent them latency ticks earlier). Over that
// interval, per body axis i, the measured acceleration minus the model's (both averaged over
// the interval: a difference quotient of the estimates against the trapezoid of the model at
// its ends) is regressed on [1, the rotor's part, the cable's part] of the model's own
// acceleration:
//   translation (m/s^2):  R_mid^T (v_k - v_{k-1}) / dt - avg(R^T g + f_u + J [a b dcol] + F l_H / m)
//   rotation (rad/s^2):   (w_k - w_{k-1}) / dt - avg(I^-1 (f_w + M [a b dcol] + r_HC x F l_H - w x I w))
// by recursive least squares with exponential forgetting (lambda = exp(-dt / memory_s)) and
// priors on each parameter, the parameters projected on their bounds. The forgetting is
// toward the prior's information (stabilized_forgetting), so that a direction the motion does
// not excite keeps the prior (no wind-up, no wander), or else toward none with the covariance
// bounded by the prior's trace. Both sides of each translation regression pass through one
// first-order low-pass (translation_filter_hz) before it: the relation is linear in the
// parameters, so it holds filtered, while the steps of the velocity estimate at each GNSS
// fix, which the commands answer within a tick and so would bias the fit (closed-loop
// identification; tests/test_model_error.cpp), are mostly kept out. The rotation
// differences the gyros' rates, far quieter.
// With moment_observer_hz (force_observer_hz), what the applied correction still leaves of
// each tick's rotation residual (the body z translation residual) is low-passed, the
// observer, and added to the moment (force) offset: it follows what changes faster than
// the memory, the regression the slow part and the gains.
// Errors of the effectiveness (Lb, Ma, Xa, Yb, Zcol, Nped, Ncol), of the inertia and mass
// (which scale the cable's part) and slowly varying residual forces and moments (wind
// through Mu, Mv; an unknown trim) are all of this form.
// Pure over its parameters and state; Update allocates nothing and never throws.
#pragma once

#include <array>

#include "tl/control/controller_types.h"

namespace tl {

// One interval's end as the estimator takes it: the helicopter's estimate and the unit cable
// direction (helicopter -> deck, H axes) at its end, and the command that acted over it.
struct ModelErrorSample {
  HelicopterEstimate est;
  Vec3 l_H = Vec3::UnitZ();
  SentCommand command;
};

enum class [[nodiscard]] ModelErrorStatus {
  kOk,          // a sample was taken in
  kFirst,       // the first sample since Reset: kept, nothing estimated yet
  kNonFinite,   // the sample or its residual was not finite: skipped (the estimate is kept)
};
const char* ToString(ModelErrorStatus s);

class ModelErrorEstimator {
 public:
  // Throws std::invalid_argument naming the key ("controller robust: memory_s: must be > 0")
  // on parameters out of range or a non-positive dt_s.
  ModelErrorEstimator(const HelicopterParams& model, const RobustParams& params, double dt_s);

  // Forgets everything: the correction zero, the covariance the prior's.
  void Reset();

  // One tick's sample (see above): est and l_H at t_k (l_H the unit cable direction,
  // helicopter -> deck, H axes); abc = [a, b, dcol], dped, tension_N the command that acted
  // over the tick before.
  ModelErrorStatus Update(const HelicopterEstimate& est, const Vec3& l_H, const Vec3& abc,
                          double dped, double tension_N);
  // The same with the translation and the rotation each regressed over its own interval:
  // on sensors whose gyros are late, the rates (and the attitude integrated from them) end
  // an older interval than the velocities do, with the cable direction and the command of
  // that interval. Passing one sample as both is the call above, to the bit.
  ModelErrorStatus Update(const ModelErrorSample& translation, const ModelErrorSample& rotation);

  // The correction: zero until warmup_s of samples have been taken in (but for the
  // observers' offsets, which act from the first interval).
  const ModelCorrection& correction() const { return applied_; }
  // The estimate itself, whether or not warm-up has passed.
  const ModelCorrection& estimate() const { return estimate_; }
  bool warm() const { return samples_ * dt_s_ >= params_.warmup_s; }
  long long samples() const { return samples_; }

 private:
  // One axis's recursive least squares over N scaled parameters (unit prior covariance).
  template <int N>
  struct Axis {
    using Vec = Eigen::Matrix<double, N, 1>;
    Vec theta = Vec::Zero();  // scaled: parameter / prior sigma
    Eigen::Matrix<double, N, N> P = Eigen::Matrix<double, N, N>::Identity();     // covariance
    // Stabilized forgetting: the information (the covariance's inverse) and info * theta
    // before the projection.
    Eigen::Matrix<double, N, N> info = Eigen::Matrix<double, N, N>::Identity();
    Vec info_theta = Vec::Zero();
    // The translation axes: [y, phi] low-passed (translation_filter_hz).
    Eigen::Matrix<double, N + 1, 1> filtered = Eigen::Matrix<double, N + 1, 1>::Zero();
  };
  // What the model says at one end of the interval (body axes).
  struct Terms {
    Vec3 force_model, force_rotor, force_cable;                  // m/s^2
    Vec3 moment_model, moment_rotor, moment_tail, moment_cable;  // rad/s^2
  };
  Terms TermsAt(const HelicopterEstimate& est, const Vec3& l_H, const Vec3& abc, double dped,
                double tension_N) const;
  template <int N>
  void UpdateAxis(Axis<N>* axis, const typename Axis<N>::Vec& phi, double y, const typename Axis<N>::Vec& sigma,
                  const typename Axis<N>::Vec& bound) const;

  HelicopterParams model_;
  RobustParams params_;
  double dt_s_;
  double lambda_;
  double filter_gain_;  // the translation low-pass's per-tick gain, 1 - exp(-2 pi f dt); 1: unfiltered
  double observer_gain_;  // the moment observer's per-tick gain, 1 - exp(-2 pi f dt); 0: off
  Vec3 observer_ = Vec3::Zero();  // the moment observer's estimate (rad/s^2, body axes)
  double force_observer_gain_;    // the force observer's, likewise
  Vec3 force_observer_ = Vec3::Zero();  // its estimate (m/s^2, body axes)
  Eigen::Vector3d sigma_force_, bound_force_;    // prior sigmas and bounds of [offset, rotor, cable]
  Eigen::Vector4d sigma_moment_, bound_moment_;  // ... of [offset, main rotor, tail rotor, cable]
  std::array<Axis<3>, 3> force_;
  std::array<Axis<4>, 3> moment_;
  ModelErrorSample prev_translation_, prev_rotation_;  // the previous interval's ends
  bool have_prev_ = false;
  long long samples_ = 0;
  ModelCorrection estimate_, applied_;
};

}  // namespace tl
