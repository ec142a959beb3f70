#include "tl/control/model_error.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>

#include "tl/common/rotation.h"

namespace tl {

const char* ToString(ModelErrorStatus s) {
  switch (s) {
    case ModelErrorStatus::kOk: return "ok";
    case ModelErrorStatus::kFirst: return "first sample";
    case ModelErrorStatus::kNonFinite: return "non-finite sample";
  }
  return "unknown";
}

ModelErrorEstimator::ModelErrorEstimator(const HelicopterParams& model, const RobustParams& p, double dt_s)
    : model_(model), params_(p), dt_s_(dt_s) {
  const auto bad = [](const std::string& key, const std::string& what) {
    throw std::invalid_argument("controller robust: " + key + ": " + what);
  };
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  const auto non_negative = [](double v) { return std::isfinite(v) && v >= 0.0; };
  if (!positive(p.memory_s)) bad("memory_s", "must be finite and > 0");
  if (!positive(p.max_gain_error) || p.max_gain_error >= 1.0) bad("max_gain_error", "must lie in (0, 1)");
  if (!positive(p.max_force_offset_mps2)) bad("max_force_offset_mps2", "must be finite and > 0");
  if (!positive(p.max_moment_offset_radps2)) bad("max_moment_offset_radps2", "must be finite and > 0");
  if (!positive(p.prior_gain_sigma)) bad("prior_gain_sigma", "must be finite and > 0");
  if (!positive(p.prior_offset_sigma)) bad("prior_offset_sigma", "must be finite and > 0");
  if (!positive(p.noise_sigma)) bad("noise_sigma", "must be finite and > 0");
  if (!non_negative(p.warmup_s)) bad("warmup_s", "must be finite and >= 0");
  if (!non_negative(p.translation_filter_hz)) bad("translation_filter_hz", "must be finite and >= 0");
  if (!non_negative(p.moment_observer_hz)) bad("moment_observer_hz", "must be finite and >= 0");
  if (!positive(p.max_moment_observer_radps2)) bad("max_moment_observer_radps2", "must be finite and > 0");
  if (!non_negative(p.force_observer_hz)) bad("force_observer_hz", "must be finite and >= 0");
  if (!positive(p.max_force_observer_mps2)) bad("max_force_observer_mps2", "must be finite and > 0");
  if (!positive(dt_s)) throw std::invalid_argument("controller robust: the tick must be > 0 s");
  if (!(std::isfinite(model.m) && model.m > 0.0 && model.Ixx > 0.0 && model.Iyy > 0.0 && model.Izz > 0.0)) {
    throw std::invalid_argument("controller robust: model.m, Ixx, Iyy, Izz: must be > 0");
  }
  lambda_ = std::exp(-dt_s / p.memory_s);
  // A first-order low-pass's per-tick gain at a corner of hz (0 at 0 Hz).
  const auto per_tick_gain = [dt_s](double hz) { return 1.0 - std::exp(-(2.0 * std::numbers::pi * hz) * dt_s); };
  filter_gain_ = p.translation_filter_hz > 0.0 ? per_tick_gain(p.translation_filter_hz) : 1.0;
  observer_gain_ = per_tick_gain(p.moment_observer_hz);
  force_observer_gain_ = per_tick_gain(p.force_observer_hz);
  const double gs = p.prior_gain_sigma, gb = p.max_gain_error;
  sigma_force_ = Eigen::Vector3d(p.prior_offset_sigma, gs, gs);
  sigma_moment_ = Eigen::Vector4d(p.prior_offset_sigma, gs, gs, gs);
  bound_force_ = Eigen::Vector3d(p.max_force_offset_mps2, gb, gb);
  bound_moment_ = Eigen::Vector4d(p.max_moment_offset_radps2, gb, gb, gb);
  Reset();
}

void ModelErrorEstimator::Reset() {
  for (Axis<3>& a : force_) a = Axis<3>{};
  for (Axis<4>& a : moment_) a = Axis<4>{};
  observer_.setZero();
  force_observer_.setZero();
  have_prev_ = false;
  samples_ = 0;
  estimate_ = applied_ = ModelCorrection{};
}

ModelErrorEstimator::Terms ModelErrorEstimator::TermsAt(const HelicopterEstimate& est, const Vec3& l_H,
                                                        const Vec3& abc, double dped, double F) const {
  const HelicopterParams& m = model_;
  const Mat3 R_NH = RotationFromEuler(est.euler_rad);
  const Vec3 v_H = R_NH.transpose() * est.v_NH_N;
  const Vec3& w = est.w_NH_H;
  Terms t;
  // Translation per unit mass, gravity included (the difference quotient sees it).
  t.force_rotor = ForceInputMatrix(m) * abc;
  t.force_cable = (F / m.m) * l_H;
  t.force_model = R_NH.transpose() * Vec3(0.0, 0.0, m.g_mps2) + AeroForcePerMass(m, v_H, w, dped) +
                  t.force_rotor + t.force_cable;
  // Rotation: Euler's equations in body axes, each part over the inertia.
  const Vec3 I(m.Ixx, m.Iyy, m.Izz);
  t.moment_rotor = (MomentInputMatrix(m) * abc).cwiseQuotient(I);
  t.moment_tail = Vec3(0.0, 0.0, m.Nped * dped);
  t.moment_cable = m.r_HC_H.cross(F * l_H).cwiseQuotient(I);
  t.moment_model = (AeroMoment(m, v_H, w, est.r_fb) - w.cross(I.cwiseProduct(w))).cwiseQuotient(I) +
                   t.moment_rotor + t.moment_tail + t.moment_cable;
  return t;
}

template <int N>
void ModelErrorEstimator::UpdateAxis(Axis<N>* a, const typename Axis<N>::Vec& phi, double y,
                                     const typename Axis<N>::Vec& sigma, const typename Axis<N>::Vec& bound) const {
  using Vec = typename Axis<N>::Vec;
  // Scaled regressor (the parameters over their prior sigmas).
  const Vec phs = phi.cwiseProduct(sigma);
  const double r = params_.noise_sigma * params_.noise_sigma;
  if (params_.stabilized_forgetting) {
    // The information and its right-hand side forgotten toward the prior's (unit, zero mean),
    // the parameters their solution, then projected on the bounds for use alone.
    a->info = lambda_ * a->info + (1.0 - lambda_) * Eigen::Matrix<double, N, N>::Identity() +
              phs * phs.transpose() / r;
    a->info_theta = lambda_ * a->info_theta + phs * (y / r);
    a->theta = a->info.ldlt().solve(a->info_theta);
    for (int j = 0; j < N; ++j) a->theta[j] = std::clamp(a->theta[j], -bound[j] / sigma[j], bound[j] / sigma[j]);
    return;
  }
  // Innovation and gain.
  const Vec Pphi = a->P * phs;
  const double s = r + phs.dot(Pphi);
  const Vec K = Pphi / s;
  a->theta += K * (y - phs.dot(a->theta));
  // Covariance update with forgetting, kept symmetric and within the prior's (trace N).
  a->P = (a->P - K * Pphi.transpose()) / lambda_;
  a->P = 0.5 * (a->P + a->P.transpose());
  const double tr = a->P.trace();
  if (tr > N) a->P *= N / tr;
  // Projection on the bounds.
  for (int j = 0; j < N; ++j) a->theta[j] = std::clamp(a->theta[j], -bound[j] / sigma[j], bound[j] / sigma[j]);
}

ModelErrorStatus ModelErrorEstimator::Update(const HelicopterEstimate& est, const Vec3& l_H, const Vec3& abc,
                                             double dped, double tension_N) {
  const ModelErrorSample sample{est, l_H, {abc, dped, tension_N}};
  return Update(sample, sample);
}

ModelErrorStatus ModelErrorEstimator::Update(const ModelErrorSample& f, const ModelErrorSample& r) {
  const auto finite = [](const ModelErrorSample& s) {
    const HelicopterEstimate& e = s.est;
    return e.p_NH_N.allFinite() && e.v_NH_N.allFinite() && e.euler_rad.allFinite() && e.w_NH_H.allFinite() &&
           std::isfinite(e.r_fb) && s.l_H.allFinite() && s.command.abc.allFinite() && std::isfinite(s.command.dped) &&
           std::isfinite(s.command.tension_N);
  };
  const bool one = &f == &r;  // one sample for both: the model once per end
  if (!finite(f) || (!one && !finite(r))) return ModelErrorStatus::kNonFinite;
  if (!have_prev_) {
    prev_translation_ = f;
    prev_rotation_ = r;
    have_prev_ = true;
    return ModelErrorStatus::kFirst;
  }

  // The model at both ends of each interval under the command that acted over it.
  const auto terms = [&](const ModelErrorSample& end, const SentCommand& u) {
    return TermsAt(end.est, end.l_H, u.abc, u.dped, u.tension_N);
  };
  const Terms f0 = terms(prev_translation_, f.command), f1 = terms(f, f.command);
  const Terms r0 = one ? f0 : terms(prev_rotation_, r.command), r1 = one ? f1 : terms(r, r.command);
  // Measured accelerations over the intervals: translation in the mid-interval body axes.
  const HelicopterEstimate& pf = prev_translation_.est;
  Vec3 e_mid = 0.5 * (pf.euler_rad + f.est.euler_rad);
  e_mid[2] = pf.euler_rad[2] + 0.5 * WrapAngle(f.est.euler_rad[2] - pf.euler_rad[2]);
  const Vec3 acc_H = RotationFromEuler(e_mid).transpose() * (f.est.v_NH_N - pf.v_NH_N) / dt_s_;
  const Vec3 wdot_H = (r.est.w_NH_H - prev_rotation_.est.w_NH_H) / dt_s_;
  const Vec3 y_force = acc_H - 0.5 * (f0.force_model + f1.force_model);
  const Vec3 y_moment = wdot_H - 0.5 * (r0.moment_model + r1.moment_model);
  if (!y_force.allFinite() || !y_moment.allFinite()) return ModelErrorStatus::kNonFinite;
  prev_translation_ = f;
  prev_rotation_ = r;

  // Each axis's regression on [1, rotor part, cable part]. The observers low-pass what the
  // applied correction leaves: before warm-up the whole residual, after it what the fit
  // leaves; on the tick the fit is first applied they give up its prediction, so the sum
  // they and the fit apply goes on without a step.
  const bool was_warm = warm();
  const bool warm_now = static_cast<double>(samples_ + 1) * dt_s_ >= params_.warmup_s;
  // One observer's step on one axis: residual is the tick's, fit the regression's prediction
  // of it (applied from warm-up on), *state within +-bound.
  const auto Observe = [&](double gain, double bound, double residual, double fit, double* state) {
    if (!warm_now) fit = 0.0;
    if (warm_now && !was_warm) *state -= fit;
    *state = std::clamp(*state + gain * ((residual - fit) - *state), -bound, bound);
  };
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d phi_f(1.0, 0.5 * (f0.force_rotor[i] + f1.force_rotor[i]),
                                0.5 * (f0.force_cable[i] + f1.force_cable[i]));
    const Eigen::Vector4d phi_m(1.0, 0.5 * (r0.moment_rotor[i] + r1.moment_rotor[i]),
                                0.5 * (r0.moment_tail[i] + r1.moment_tail[i]),
                                0.5 * (r0.moment_cable[i] + r1.moment_cable[i]));
    // The translation's two sides low-passed alike (from the first interval's values on;
    // unfiltered, taken as they are, to the bit).
    Eigen::Vector4d xf;
    xf << y_force[i], phi_f;
    if (samples_ == 0 || filter_gain_ == 1.0) {
      force_[i].filtered = xf;
    } else {
      force_[i].filtered += filter_gain_ * (xf - force_[i].filtered);
    }
    UpdateAxis<3>(&force_[i], force_[i].filtered.tail<3>(), force_[i].filtered[0], sigma_force_, bound_force_);
    UpdateAxis<4>(&moment_[i], phi_m, y_moment[i], sigma_moment_, bound_moment_);
    estimate_.force_offset_mps2[i] = force_[i].theta[0] * sigma_force_[0];
    estimate_.force_rotor[i] = force_[i].theta[1] * sigma_force_[1];
    estimate_.force_cable[i] = force_[i].theta[2] * sigma_force_[2];
    estimate_.moment_offset_radps2[i] = moment_[i].theta[0] * sigma_moment_[0];
    estimate_.moment_rotor[i] = moment_[i].theta[1] * sigma_moment_[1];
    estimate_.moment_tail[i] = moment_[i].theta[2] * sigma_moment_[2];
    estimate_.moment_cable[i] = moment_[i].theta[3] * sigma_moment_[3];
    // The force observer, on the body z axis only: what the applied model leaves of the
    // filtered residual, low-passed. (Along x and y the air's force is small, Xu and Yv, and
    // the residual carries the velocity estimate's errors, which it would fly.)
    if (force_observer_gain_ > 0.0 && i == 2) {
      const Eigen::Vector4d& x = force_[i].filtered;
      Observe(force_observer_gain_, params_.max_force_observer_mps2, x[0],
              x.tail<3>().dot(force_[i].theta.cwiseProduct(sigma_force_)), &force_observer_[i]);
      estimate_.force_offset_mps2[i] += force_observer_[i];
    }
    // The moment observer: what the applied model leaves of this tick's residual, low-passed.
    if (observer_gain_ > 0.0) {
      Observe(observer_gain_, params_.max_moment_observer_radps2, y_moment[i],
              phi_m.dot(moment_[i].theta.cwiseProduct(sigma_moment_)), &observer_[i]);
      estimate_.moment_offset_radps2[i] += observer_[i];
    }
  }
  ++samples_;
  if (warm()) {
    applied_ = estimate_;
  } else if (observer_gain_ > 0.0 || force_observer_gain_ > 0.0) {
    // The observers act from the first interval: a low-pass of the residual needs no warm-up.
    applied_.moment_offset_radps2 = observer_;
    applied_.force_offset_mps2 = force_observer_;
  }
  return ModelErrorStatus::kOk;
}

}  // namespace tl
