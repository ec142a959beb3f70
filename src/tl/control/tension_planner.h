// The tension plan (the robust formulation, controller.robust.tension_plan; docs/robust.md,
// "The tension plan"). Under exact attitude tracking the HLC's three moment equations fix
// the LLC's x, y accelerations and the pedal for any tension F, affinely in F:
//   a_xy = a0(deck, p, v) + s(deck, p, v) F,
// so x and y are the zero dynamics of the attitude lock, driven by the deck and steered
// only by the tension (through s, which is proportional to the tilt of the rotor against
// the cable). A per-tick choice of F cannot see that the steering comes and goes with the
// deck's phase; the plan does. Every replan_s it linearises those dynamics along the deck
// the deck estimator predicts over horizon_s and along its last plan, and solves the
// box-bounded quadratic problem of TensionPlanParams over kPlanKnots piecewise-constant
// tensions (one Gauss-Newton step a replan, warm-started from the last plan, shifted).
// Inputs: the helicopter estimate (m, m/s in N), the deck estimator (its Predict), the
// model's correction (may be null), the tension now held (N). Output: the planned tension
// (N) at any tick. Plan, TensionAt and PredictedAt allocate nothing and never throw.
#pragma once

#include <array>

#include "tl/common/types.h"
#include "tl/control/controller_types.h"
#include "tl/estimation/deck_estimator.h"

namespace tl {

inline constexpr int kPlanKnots = 40;

// The tracking dynamics (TrackingAcceleration, below), prepared once for a deck state (the
// attitude law's moment and the moment's parts, solved for) and then evaluated at any rel in
// a few products. Prepare is false when the moment cannot be solved for; Acceleration when
// it is not finite.
class TrackingModel {
 public:
  // The model and its correction (kept by reference: they must outlive the Prepare and
  // Acceleration calls); computes the moment's parts that do not depend on the deck.
  void SetModel(const ControllerParams& params, const ModelCorrection* corr);
  bool Prepare(const DeckState& deck, double r_fb);
  bool Acceleration(const Eigen::Vector4d& rel, Eigen::Vector2d* a0_N, Eigen::Vector2d* dadF_N) const;
  // d(a0 + dadF F)/d(x, y, x', y') at rel (exact: the model is affine in the velocity, and the
  // cable's direction is the only way the position enters).
  Eigen::Matrix<double, 2, 4> Jacobian(const Eigen::Vector4d& rel, double F_N) const;
  // The acceleration relative to the anchor at tension F_N, a0 + dadF F - the deck's (x, y),
  // and dadF. False when not finite.
  bool RelativeAcceleration(const Eigen::Vector4d& rel, double F_N, Eigen::Vector2d* a,
                            Eigen::Vector2d* dadF_N) const;

 private:
  // The unit vector from the attachment point to the anchor, and its length (m).
  Vec3 CableToAnchor(const Eigen::Vector4d& rel, double* length_m) const;
  // a_xy = k0 - kv v_N - F kl l_N (v_N the velocity, l_N the cable's direction, in N).
  Eigen::Vector2d k0_ = Eigen::Vector2d::Zero();
  Eigen::Matrix<double, 2, 3> kv_ = Eigen::Matrix<double, 2, 3>::Zero(), kl_ = Eigen::Matrix<double, 2, 3>::Zero();
  // The moment of the LLC's inputs at attitude R, rates w_H, yaw damper r_fb: the
  // acceleration asked a_N + R a_H, body velocity v_H, pedal, tension F along body l_H.
  Vec3 Moment(const Mat3& R, const Vec3& w_H, const Vec3& a_N, double r_fb, const Vec3& a_H, const Vec3& v_H,
              double dped, double F, const Vec3& l_H = Vec3::Zero()) const;
  const ControllerParams* params_ = nullptr;
  const ModelCorrection* corr_ = nullptr;
  Mat3 b_H_ = Mat3::Zero(), c_v_ = Mat3::Zero(), c_l_ = Mat3::Zero();  // the moment's parts (SetModel)
  Vec3 b_ped_ = Vec3::Zero();
  Vec3 v_NS_N_ = Vec3::Zero(), a_NS_N_ = Vec3::Zero();  // the prepared deck's velocity, acceleration
  Vec3 p_attach_ = Vec3::Zero();  // attachment point relative to the CoM's point h_d over the anchor (m, N)
};

// The x, y acceleration (m/s^2 in N) of the helicopter, a0_N + dadF_N * F, when its
// attitude tracks the deck state exactly and the LLC and the tension F (N) make the moment
// of the attitude law, at (x, y, x', y') = rel relative to the anchor (m, m/s in N), on the
// reference's height and vertical motion; through the model corrected by corr (may be
// null). False when the moment cannot be solved for (singular or non-finite).
bool TrackingAcceleration(const ControllerParams& params, const ModelCorrection* corr, const DeckState& deck,
                          const Eigen::Vector4d& rel, double r_fb, Eigen::Vector2d* a0_N, Eigen::Vector2d* dadF_N);

class TensionPlanner {
 public:
  // Validates params.hlc.robust.tension_plan against the limits (throws
  // std::invalid_argument naming the key); dt_s is the tick (s).
  TensionPlanner(const ControllerParams& params, double dt_s);

  // Plans from `tick` on. False (the plan unchanged) when the deck estimator is not
  // healthy or the linearisation is not finite. state_gain in (0, 1]: the plan starts from
  // the last plan's prediction of the state at `tick` (PredictedAt) moved this fraction of
  // the way to the state of est; 1 (or no prediction for `tick`) starts from est's.
  bool Plan(long long tick, const HelicopterEstimate& est, const DeckEstimator& deck, const ModelCorrection* corr,
            double tension_now_N, double state_gain = 1.0);
  // The planned tension at tick (N); NaN before the first plan or past its horizon.
  double TensionAt(long long tick) const;
  bool planned() const { return planned_; }
  // The height the next plans assume over their horizon (controller.h_d_m until set; m).
  void SetHeight(double h_d_m) { params_.h_d_m = h_d_m; }
  // The relative state (x, y, x', y') the last plan predicts at the end of its knot k
  // (m, m/s in N; linearised about its rollout), and its knot's length (ticks).
  const Eigen::Vector4d& predicted(int k) const { return pred_[static_cast<size_t>(k)]; }
  // The relative state the last plan predicts at `tick`: its start state at its first tick,
  // predicted(k) at the end of knot k, linear between. False before the first plan or
  // outside the last plan's horizon.
  bool PredictedAt(long long tick, Eigen::Vector4d* rel) const;
  long long knot_ticks() const { return knot_ticks_; }

 private:
  ControllerParams params_;
  double dt_s_;
  static constexpr long long kMaxSubTicks = 3;   // the rollout's longest step (ticks)
  static constexpr long long kMaxKnotTicks = 2 * kMaxSubTicks;  // the longest knot (ticks)
  long long KnotTicks(double horizon_s) const;
  long long knot_ticks_;  // ticks per knot of the last plan
  bool planned_ = false;
  long long plan_tick_ = 0;
  Eigen::Matrix<double, kPlanKnots, 1> plan_N_;
  std::array<Eigen::Vector4d, kPlanKnots> pred_;
  Eigen::Vector4d start_ = Eigen::Vector4d::Zero();  // the last plan's start state
  // Scratch of Plan: the rollout's knot transitions (per u = F / 100 N) and its states.
  std::array<Eigen::Matrix4d, kPlanKnots> phi_;
  std::array<Eigen::Vector4d, kPlanKnots> gamma_, sbar_;
  // The deck predicted at the rollout's substeps (at most 2 a knot).
  std::array<DeckState, 2 * kPlanKnots> deck_pred_;
};

}  // namespace tl
