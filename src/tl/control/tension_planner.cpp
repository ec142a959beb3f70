#include "tl/control/tension_planner.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include <Eigen/LU>

#include "tl/common/rotation.h"
#include "tl/control/bounded_lsq.h"
#include "tl/control/hlc.h"
#include "tl/control/llc.h"

namespace tl {

namespace {

using Vec2d = Eigen::Vector2d;
using Vec4d = Eigen::Vector4d;
using Mat4 = Eigen::Matrix4d;
using VecK = Eigen::Matrix<double, kPlanKnots, 1>;
using MatK = Eigen::Matrix<double, kPlanKnots, kPlanKnots>;

constexpr double kTensionScale_N = 100.0;  // the plan's unknowns are F / 100 N

}  // namespace

void TrackingModel::SetModel(const ControllerParams& params, const ModelCorrection* corr) {
  params_ = &params;
  corr_ = corr;
  // The moment of the LLC's inputs, M = M00 + B_H R' [a_x, a_y, 0] + b_ped dped + C_v v_H +
  // F C l_H: affine in the acceleration asked, the pedal and the body velocity, bilinear in
  // the tension and the cable's body direction (LlcInversion, LlcMoment), so its parts are
  // differences; these do not depend on the attitude (which enters M00 through gravity).
  const Vec3 zero = Vec3::Zero();
  const Vec3 M00 = Moment(Mat3::Identity(), zero, zero, 0.0, zero, zero, 0.0, 0.0);
  for (int i = 0; i < 3; ++i) {
    const Vec3 e = Vec3::Unit(i);
    b_H_.col(i) = Moment(Mat3::Identity(), zero, zero, 0.0, e, zero, 0.0, 0.0) - M00;
    c_v_.col(i) = Moment(Mat3::Identity(), zero, zero, 0.0, zero, e, 0.0, 0.0) - M00;
    c_l_.col(i) = Moment(Mat3::Identity(), zero, zero, 0.0, zero, zero, 0.0, 1.0, e) - M00;
  }
  b_ped_ = Moment(Mat3::Identity(), zero, zero, 0.0, zero, zero, 1.0, 0.0) - M00;
}

Vec3 TrackingModel::Moment(const Mat3& R, const Vec3& w_H, const Vec3& a_N, double r_fb, const Vec3& a_H,
                           const Vec3& v_H, double dped, double F, const Vec3& l_H) const {
  const HelicopterParams& m = params_->model;
  const Vec3 abc = LlcInversion(m, R, v_H, w_H, dped, F, l_H, a_N + R * a_H, corr_);
  return LlcMoment(m, corr_, v_H, w_H, r_fb, abc, dped, F, l_H);
}

bool TrackingModel::Prepare(const DeckState& deck, double r_fb) {
  const HelicopterParams& m = params_->model;
  // The helicopter on the deck's attitude and rates: the attitude law's moment.
  HelicopterEstimate est;
  const EulerTrig trig(deck.euler_rad);
  est.euler_rad = deck.euler_rad;
  est.w_NH_H = EulerRateMatrixInverse(trig) * deck.euler_rate_radps;
  const Mat3 R = RotationFromEuler(trig);
  const Vec3 tau = RequiredMoment(m, params_->hlc, est, deck);
  // The rest of the moment at this attitude, the deck's vertical acceleration asked.
  const Vec3 zero = Vec3::Zero();
  const Vec3 M00 = Moment(R, est.w_NH_H, Vec3(0.0, 0.0, deck.a_NS_N[2]), r_fb, zero, zero, 0.0, 0.0);
  // (a_x, a_y, dped) = B^-1 (tau - M00 - C_v R' v_N - F C R' l_N): its x, y rows.
  Mat3 B;
  B.col(0) = b_H_ * R.transpose().col(0);
  B.col(1) = b_H_ * R.transpose().col(1);
  B.col(2) = b_ped_;
  // B's x and y rows of its inverse by cofactors (B is 3 x 3 and well scaled: its columns
  // are the moment per m/s^2 and per unit pedal).
  const double det = B.determinant();
  if (!(std::abs(det) > 1e-12)) return false;
  const Eigen::Matrix<double, 2, 3> Binv_xy = B.inverse().topRows<2>();
  k0_ = Binv_xy * (tau - M00);
  kv_ = Binv_xy * c_v_ * R.transpose();
  kl_ = Binv_xy * c_l_ * R.transpose();
  v_NS_N_ = deck.v_NS_N;
  a_NS_N_ = deck.a_NS_N;
  p_attach_ = R * m.r_HC_H - Vec3(0.0, 0.0, params_->h_d_m);  // the attachment point less the CoM's offset
  return k0_.allFinite() && kv_.allFinite() && kl_.allFinite();
}

Vec3 TrackingModel::CableToAnchor(const Vec4d& rel, double* length_m) const {
  // From the attachment point (the CoM rel from the anchor, h_d above it) to the anchor.
  const Vec3 d_N = -(Vec3(rel[0], rel[1], 0.0) + p_attach_);
  *length_m = d_N.norm();
  return d_N / *length_m;
}

bool TrackingModel::Acceleration(const Vec4d& rel, Vec2d* a0_N, Vec2d* dadF_N) const {
  double L = 0.0;
  const Vec3 l_N = CableToAnchor(rel, &L);
  const Vec3 v_N(v_NS_N_[0] + rel[2], v_NS_N_[1] + rel[3], v_NS_N_[2]);
  *a0_N = k0_ - kv_ * v_N;
  *dadF_N = -kl_ * l_N;
  return a0_N->allFinite() && dadF_N->allFinite();
}

Eigen::Matrix<double, 2, 4> TrackingModel::Jacobian(const Vec4d& rel, double F_N) const {
  // d/dp of -F kl l_N, with dl_N/dp = -(I - l l') / L; d/dv of -kv v_N.
  double L = 0.0;
  const Vec3 l_N = CableToAnchor(rel, &L);
  const Mat3 dl_dp = -(Mat3::Identity() - l_N * l_N.transpose()) / L;
  Eigen::Matrix<double, 2, 4> A;
  A.leftCols<2>() = (-F_N * kl_ * dl_dp).leftCols<2>();
  A.rightCols<2>() = -kv_.leftCols<2>();
  return A;
}

bool TrackingModel::RelativeAcceleration(const Vec4d& rel, double F_N, Vec2d* a, Vec2d* dadF_N) const {
  Vec2d a0;
  if (!Acceleration(rel, &a0, dadF_N)) return false;
  *a = a0 + *dadF_N * F_N - a_NS_N_.head<2>();
  return true;
}

bool TrackingAcceleration(const ControllerParams& params, const ModelCorrection* corr, const DeckState& deck,
                          const Vec4d& rel, double r_fb, Vec2d* a0_N, Vec2d* dadF_N) {
  TrackingModel model;
  model.SetModel(params, corr);
  return model.Prepare(deck, r_fb) && model.Acceleration(rel, a0_N, dadF_N);
}

TensionPlanner::TensionPlanner(const ControllerParams& params, double dt_s) : params_(params), dt_s_(dt_s) {
  const TensionPlanParams& t = params.hlc.robust.tension_plan;
  const auto bad = [](const std::string& key, const std::string& what) {
    throw std::invalid_argument("controller robust tension_plan: " + key + ": " + what);
  };
  if (!(dt_s > 0.0)) bad("dt_s", "must be > 0");
  if (!(t.horizon_s > 0.0) || !std::isfinite(t.horizon_s)) bad("horizon_s", "must be > 0");
  if (!(t.replan_s > 0.0) || !std::isfinite(t.replan_s)) bad("replan_s", "must be > 0");
  if (!(t.replan_s < t.horizon_s)) bad("replan_s", "must be < horizon_s");
  for (const auto& [key, w] : {std::pair{"weight_position", t.weight_position}, {"weight_velocity", t.weight_velocity},
                               {"weight_rate", t.weight_rate}, {"weight_pref", t.weight_pref},
                               {"follow_weight", t.follow_weight}}) {
    if (!(w >= 0.0) || !std::isfinite(w)) bad(key, "must be >= 0");
  }
  if (!(t.weight_rate > 0.0 || t.weight_pref > 0.0)) bad("weight_pref", "weight_rate or weight_pref must be > 0");
  if (!(t.min_tension_N >= params.limits.tension_min_N) || !(t.min_tension_N < params.limits.tension_max_N)) {
    bad("min_tension_N", "must be within [limits.tension_min_N, limits.tension_max_N)");
  }
  if (!(t.horizon_periods >= 0.0) || !std::isfinite(t.horizon_periods)) bad("horizon_periods", "must be >= 0");
  if (!(t.state_gain > 0.0 && t.state_gain <= 1.0)) bad("state_gain", "must be within (0, 1]");
  knot_ticks_ = KnotTicks(t.horizon_s);
  plan_N_.setConstant(params.hlc.tension_pref_N);
  for (auto& p : pred_) p.setZero();
}

long long TensionPlanner::KnotTicks(double horizon_s) const {
  // Knots of 1..kMaxKnotTicks ticks, of one substep up to kMaxSubTicks and of two above.
  // (Clamped before rounding: a horizon from a deck frequency near 0 may be huge or inf.)
  const double raw = std::clamp(horizon_s / kPlanKnots / dt_s_, 1.0, static_cast<double>(kMaxKnotTicks));
  long long k = std::llround(std::isnan(raw) ? 1.0 : raw);
  if (k > kMaxSubTicks) k = 2 * std::llround(static_cast<double>(k) / 2.0);  // 4 or 6
  return k;
}

double TensionPlanner::TensionAt(long long tick) const {
  if (!planned_) return std::numeric_limits<double>::quiet_NaN();
  const long long k = (tick - plan_tick_) / knot_ticks_;
  if (k < 0 || k >= kPlanKnots) return std::numeric_limits<double>::quiet_NaN();
  return plan_N_[static_cast<int>(k)];
}

bool TensionPlanner::PredictedAt(long long tick, Vec4d* rel) const {
  if (!planned_) return false;
  const long long dt = tick - plan_tick_;
  if (dt < 0 || dt > kPlanKnots * knot_ticks_) return false;
  // Knot k ends at (k + 1) knot_ticks; "knot -1" is the start.
  const long long k = dt / knot_ticks_;
  const double f = static_cast<double>(dt - k * knot_ticks_) / static_cast<double>(knot_ticks_);
  const Vec4d& a = k == 0 ? start_ : pred_[static_cast<size_t>(k - 1)];
  *rel = k == kPlanKnots ? a : Vec4d(a + f * (pred_[static_cast<size_t>(k)] - a));
  return true;
}

bool TensionPlanner::Plan(long long tick, const HelicopterEstimate& est, const DeckEstimator& deck,
                          const ModelCorrection* corr, double tension_now_N, double state_gain) {
  const TensionPlanParams& t = params_.hlc.robust.tension_plan;
  const DeckEstimatorHealth health = deck.health(tick);
  if (t.start_when_warm ? !health.warm : !health.healthy) return false;
  const double Fmin = t.min_tension_N, Fmax = params_.limits.tension_max_N;

  // The horizon: horizon_s, or horizon_periods of the deck's slowest roll or pitch mode, in
  // knots of at most kMaxKnotTicks.
  double w_min = std::numeric_limits<double>::infinity();
  for (const DeckChannel c : {kDeckRoll, kDeckPitch}) {
    for (int i = 0; i < deck.params().num_modes; ++i) w_min = std::min(w_min, deck.frequency_radps(c, i));
  }
  const double horizon_s = std::max(t.horizon_s, t.horizon_periods * 2.0 * std::numbers::pi / w_min);
  const long long knot_ticks = KnotTicks(horizon_s);
  const long long n_sub = knot_ticks > kMaxSubTicks ? 2 : 1;
  const long long sub_ticks = knot_ticks / n_sub;
  const double hs = static_cast<double>(sub_ticks) * dt_s_;  // the rollout's step (s)

  // The nominal tensions: the last plan moved on to now (its last knot held), or the
  // preference.
  VecK Fbar;
  for (int k = 0; k < kPlanKnots; ++k) {
    const double f = TensionAt(tick + k * knot_ticks);
    Fbar[k] = std::isfinite(f) ? f : planned_ ? plan_N_[kPlanKnots - 1] : params_.hlc.tension_pref_N;
  }
  Fbar = Fbar.cwiseMax(Fmin).cwiseMin(Fmax);

  // Roll out the tracking dynamics under Fbar from the state now relative to the anchor,
  // linearised: over knot k, s_(k+1) = Phi_k s_k + Gamma_k dF_k, the state Jacobian taken
  // at the knot's start and held over it, the acceleration held over each substep.
  static_assert(kMaxKnotTicks / kMaxSubTicks <= 2, "deck_pred_ holds 2 substeps a knot");
  (void)deck.PredictSeries(tick, sub_ticks, static_cast<int>(kPlanKnots * n_sub), deck_pred_.data());
  const DeckState& d = deck_pred_[0];
  Vec4d s(est.p_NH_N[0] - d.p_NS_N[0], est.p_NH_N[1] - d.p_NS_N[1], est.v_NH_N[0] - d.v_NS_N[0],
          est.v_NH_N[1] - d.v_NS_N[1]);
  // Or from the last plan's prediction of it, moved state_gain toward the estimate.
  Vec4d predicted_now;
  if (state_gain > 0.0 && state_gain < 1.0 && PredictedAt(tick, &predicted_now)) {
    s = predicted_now + state_gain * (s - predicted_now);
  }
  const Vec4d s0 = s;
  TrackingModel model;
  model.SetModel(params_, corr);
  for (int k = 0; k < kPlanKnots; ++k) {
    const size_t kk = static_cast<size_t>(k);
    // The acceleration at substep i of this knot, on the deck predicted there.
    Vec2d a, dadF;
    const auto accelerate = [&](long long i) {
      return model.Prepare(deck_pred_[static_cast<size_t>(k * n_sub + i)], est.r_fb) &&
             model.RelativeAcceleration(s, Fbar[k], &a, &dadF);
    };
    if (!accelerate(0)) return false;
    const Eigen::Matrix<double, 2, 4> A = model.Jacobian(s, Fbar[k]);
    Mat4 Ps = Mat4::Identity();
    Ps.topRightCorner<2, 2>() = hs * Eigen::Matrix2d::Identity();
    Ps.topRows<2>() += 0.5 * hs * hs * A;
    Ps.bottomRows<2>() += hs * A;
    Mat4 P = Mat4::Identity();
    Vec4d Gm = Vec4d::Zero();
    for (long long i = 0; i < n_sub; ++i) {
      if (i > 0 && !accelerate(i)) return false;
      P = Ps * P;
      Gm = Ps * Gm;
      Gm.head<2>() += 0.5 * hs * hs * dadF;
      Gm.tail<2>() += hs * dadF;
      s << s.head<2>() + hs * s.tail<2>() + 0.5 * hs * hs * a, s.tail<2>() + hs * a;
    }
    if (!s.allFinite()) return false;
    phi_[kk] = P;
    gamma_[kk] = Gm * kTensionScale_N;  // per unit of u = F / 100 N
    sbar_[kk] = s;
  }

  // The quadratic problem in du = (F - Fbar) / 100 N, 1/2 du'H du - b'du. The state at the
  // end of knot k is sbar_k + sum_(j<=k) G_kj du_j, G_kj = Phi_k ... Phi_(j+1) Gamma_j, so
  // its cost sum_k (.)' Q (.) gives H_ij = 2 Gamma_i' Phi_(i+1)' ... Phi_j' P_j Gamma_j
  // (i <= j) and b_j = -2 Gamma_j' m_j, by the backward sums P_j = Q + Phi_(j+1)' P_(j+1)
  // Phi_(j+1) and m_j = Q sbar_j + Phi_(j+1)' m_(j+1): O(K^2) rather than O(K^3).
  const Vec4d q(t.weight_position, t.weight_position, t.weight_velocity, t.weight_velocity);
  MatK H;
  VecK b;
  Mat4 Pj = q.asDiagonal();
  Vec4d mj = q.cwiseProduct(sbar_[kPlanKnots - 1]);
  for (int j = kPlanKnots - 1; j >= 0; --j) {
    const size_t jj = static_cast<size_t>(j);
    if (j < kPlanKnots - 1) {
      const Mat4& Phi_next = phi_[jj + 1];
      Pj = Mat4(q.asDiagonal()) + Phi_next.transpose() * Pj * Phi_next;
      mj = q.cwiseProduct(sbar_[jj]) + Phi_next.transpose() * mj;
    }
    b[j] = -2.0 * gamma_[jj].dot(mj);
    Vec4d v = Pj * gamma_[jj];
    H(j, j) = 2.0 * gamma_[jj].dot(v);
    for (int i = j - 1; i >= 0; --i) {
      v = phi_[static_cast<size_t>(i) + 1].transpose() * v;
      H(i, j) = H(j, i) = 2.0 * gamma_[static_cast<size_t>(i)].dot(v);
    }
  }
  const VecK ubar = Fbar / kTensionScale_N;
  // The tension's change between knots (the first from the tension now) and its preference,
  // 1/2 du' R du + (R ubar - r)' du with R and r of the u-form weight_rate |D u - d|^2 +
  // weight_pref |u - upref|^2 (times 2, as the state cost).
  const double upref = params_.hlc.tension_pref_N / kTensionScale_N;
  const double unow = tension_now_N / kTensionScale_N;
  for (int k = 0; k < kPlanKnots; ++k) {
    const double prev = k > 0 ? ubar[k - 1] : unow;
    double g = 2.0 * t.weight_pref * (ubar[k] - upref) + 2.0 * t.weight_rate * (ubar[k] - prev);
    H(k, k) += 2.0 * (t.weight_rate + t.weight_pref);
    if (k + 1 < kPlanKnots) {
      g -= 2.0 * t.weight_rate * (ubar[k + 1] - ubar[k]);
      H(k, k) += 2.0 * t.weight_rate;
      H(k, k + 1) -= 2.0 * t.weight_rate;
      H(k + 1, k) -= 2.0 * t.weight_rate;
    }
    b[k] -= g;
  }

  // Within the bounds, from the nominal (du = 0).
  VecK du = VecK::Zero();
  const VecK lo = VecK::Constant(Fmin / kTensionScale_N) - ubar, hi = VecK::Constant(Fmax / kTensionScale_N) - ubar;
  (void)SolveBoxQp<kPlanKnots>(H, b, lo, hi, &du);
  if (!du.allFinite()) return false;
  const VecK u = ubar + du;
  plan_N_ = (u * kTensionScale_N).cwiseMax(Fmin).cwiseMin(Fmax);
  plan_tick_ = tick;
  knot_ticks_ = knot_ticks;
  planned_ = true;
  start_ = s0;

  // The states the plan predicts at its knots' ends (linearised about the rollout).
  Vec4d ds = Vec4d::Zero();
  for (int k = 0; k < kPlanKnots; ++k) {
    const size_t kk = static_cast<size_t>(k);
    ds = phi_[kk] * ds + gamma_[kk] * (plan_N_[k] - Fbar[k]) / kTensionScale_N;
    pred_[kk] = sbar_[kk] + ds;
  }
  return true;
}

}  // namespace tl
