// Unit tests of the higher-level controller (tl/control/hlc.h, E18-E22), transient-aware
// formulation: the moment the LLC will produce with the HLC's (x_d, y_d, F, dped), computed
// on the plant side (tl::BodyWrench with the true cable direction), is the moment of the
// attitude law (E19-E20).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "tl/common/rotation.h"
#include "tl/common/units.h"
#include "tl/control/controller_types.h"
#include "tl/control/hlc.h"
#include "tl/control/llc.h"
#include "tl/model/helicopter_model.h"
#include "tl/plant/plant.h"
#include "tl/ship/deck_motion.h"
#include "tl/sim/truth_adapter.h"

namespace {

using tl::Mat3;
using tl::StateVec;
using tl::Vec3;
namespace idx = tl::idx;
constexpr double kPi = std::numbers::pi;
using tl::kRadPerDeg;

// Default controller with actuator limits wide enough that the LLC never clamps here (the
// HLC's moment model is the unclamped LLC law).
tl::ControllerParams Params() {
  tl::ControllerParams cp;
  cp.limits.flap_max_rad = 2.0;
  cp.limits.dcol_min = -10.0;
  cp.limits.dcol_max = 10.0;
  return cp;
}

struct Scene {
  tl::HelicopterEstimate est;
  tl::DeckState deck;
  tl::CableGeometry cable;  // true geometry
  tl::CableMeasurement meas;
};

// The helicopter near its station over the paper deck at time t, attitude off the deck's.
Scene MakeScene(const tl::ControllerParams& cp, double t, const Vec3& att_offset_rad) {
  Scene s;
  s.deck = tl::DeckAt(tl::PaperDeckMotion(), t);
  s.est.p_NH_N = s.deck.p_NS_N + Vec3(0.3, -0.2, -cp.h_d_m + 0.1);
  s.est.euler_rad = s.deck.euler_rad + att_offset_rad;
  s.est.v_NH_N = Vec3(0.2, -0.1, 0.05);
  s.est.w_NH_H = Vec3(0.05, -0.04, 0.02);
  s.est.r_fb = 0.01;
  const Mat3 R = tl::RotationFromEuler(s.est.euler_rad);
  s.cable = tl::ComputeCable(cp.model, s.est.p_NH_N, R, s.deck.p_NS_N);
  s.meas = tl::TrueCable(s.cable);
  return s;
}

// The LLC reference that goes with an HLC output (as the simulator builds it).
tl::PositionReference ReferenceOf(const tl::HlcOutput& o, const tl::DeckState& deck) {
  tl::PositionReference ref;
  ref.p_N = Vec3(o.x_d_m, o.y_d_m, o.z_d_m);
  ref.v_N = Vec3(0.0, 0.0, deck.v_NS_N[2]);
  ref.a_N = Vec3(0.0, 0.0, deck.a_NS_N[2]);
  return ref;
}

// Moment about the CoM (N m, body axes) the plant gets from the LLC's inputs for the HLC's
// output, with the true cable direction. Sets *saturated when the LLC clamped anything.
Vec3 PlantMoment(const tl::ControllerParams& cp, const Scene& s, const tl::HlcOutput& o,
                 bool* saturated, tl::Inputs* inputs = nullptr) {
  tl::LowLevelController llc(cp);
  EXPECT_TRUE(llc.Update(s.est, ReferenceOf(o, s.deck), o.dped, o.tension_N, s.cable.l_H));
  const tl::LlcOutput& lo = llc.output();
  *saturated = lo.saturated[0] || lo.saturated[1] || lo.saturated[2];
  const tl::Inputs u{lo.abc[0], lo.abc[1], lo.abc[2], o.dped, o.tension_N};
  if (inputs != nullptr) *inputs = u;
  const Mat3 R = tl::RotationFromEuler(s.est.euler_rad);
  const Vec3 v_H = R.transpose() * s.est.v_NH_N;
  return tl::BodyWrench(cp.model, R, v_H, s.est.w_NH_H, s.est.r_fb, u, s.cable.l_H).moment_H;
}

void ExpectWithinBounds(const tl::ControllerParams& cp, const tl::HelicopterEstimate& est,
                        const tl::HlcOutput& o) {
  // The solver clamps into the box: exact comparisons.
  const double off = cp.hlc.max_setpoint_offset_m;
  EXPECT_GE(o.x_d_m, est.p_NH_N[0] - off);
  EXPECT_LE(o.x_d_m, est.p_NH_N[0] + off);
  EXPECT_GE(o.y_d_m, est.p_NH_N[1] - off);
  EXPECT_LE(o.y_d_m, est.p_NH_N[1] + off);
  EXPECT_GE(o.tension_N, cp.limits.tension_min_N);
  EXPECT_LE(o.tension_N, cp.limits.tension_max_N);
  EXPECT_GE(o.dped, cp.limits.dped_min);
  EXPECT_LE(o.dped, cp.limits.dped_max);
}

// E20 written out: the Euler-angle acceleration the attitude law asks for.
Vec3 AttitudeLaw(const tl::HlcParams& h, const tl::HelicopterEstimate& est, const tl::DeckState& deck) {
  const Vec3 ed = tl::EulerRateMatrix(est.euler_rad) * est.w_NH_H;
  Vec3 err = est.euler_rad - deck.euler_rad;
  err[2] = std::remainder(err[2], 2 * kPi);
  return deck.euler_acc_radps2 - h.kd_att_per_s.cwiseProduct(ed - deck.euler_rate_radps) -
         h.kp_att_per_s2.cwiseProduct(err);
}

// Euler-angle acceleration produced by body moment tau on the rigid body: w_dot from
// Euler's equation, Theta_ddot = Pi w_dot + Pi_dot w.
Vec3 EulerAcceleration(const tl::HelicopterParams& m, const Vec3& euler, const Vec3& w, const Vec3& tau) {
  const Vec3 I(m.Ixx, m.Iyy, m.Izz);
  const Vec3 w_dot = (tau - w.cross(I.cwiseProduct(w))).cwiseQuotient(I);
  const Vec3 ed = tl::EulerRateMatrix(euler) * w;
  return tl::EulerRateMatrix(euler) * w_dot + tl::EulerRateMatrixDot(euler, ed) * w;
}

}  // namespace

// E19 inverts the rigid-body rotation: the required moment, applied, gives exactly the
// Euler-angle acceleration of E20, including a yaw error across +-pi (wrapped).
TEST(Hlc, RequiredMomentRealizesAttitudeLaw) {
  const tl::ControllerParams cp = Params();
  const tl::DeckMotionParams deckp = tl::PaperDeckMotion();
  for (double t : {0.0, 0.37, 1.2, 2.9}) {
    tl::HelicopterEstimate est;
    est.euler_rad = Vec3(0.2, -0.3, 2.0);
    est.w_NH_H = Vec3(0.4, -0.7, 0.3);
    const tl::DeckState deck = tl::DeckAt(deckp, t);
    const Vec3 tau = tl::RequiredMoment(cp.model, cp.hlc, est, deck);
    // Accelerations ~100 rad/s^2 from terms of that size: rounding ~1e-13.
    EXPECT_LT((EulerAcceleration(cp.model, est.euler_rad, est.w_NH_H, tau) - AttitudeLaw(cp.hlc, est, deck)).norm(),
              1e-10) << "t " << t;
  }
  // Yaw across the cut: the helicopter at pi - 0.05 is 0.1 rad short of the deck at
  // -pi + 0.05 (= pi + 0.05). The law must see an error of -0.1 rad, not 2 pi - 0.1.
  tl::HelicopterEstimate est;
  est.euler_rad = Vec3(0.0, 0.0, kPi - 0.05);
  tl::DeckState deck;
  deck.euler_rad = Vec3(0.0, 0.0, -kPi + 0.05);
  const Vec3 tau = tl::RequiredMoment(cp.model, cp.hlc, est, deck);
  // At rest and level: tau_z = Izz * (-kp * -0.1) = +100 N m, to the rounding of pi (1e-13).
  EXPECT_NEAR(tau[2], cp.model.Izz * cp.hlc.kp_att_per_s2[2] * 0.1, 1e-12);
  EXPECT_NEAR(tau[0], 0.0, 1e-12);
  EXPECT_NEAR(tau[1], 0.0, 1e-12);
}

// 4a. A reachable moment is met: the plant-side moment equals the required one.
TEST(Hlc, TransientAwareMeetsRequiredMomentOnPaperDeck) {
  const tl::ControllerParams cp = Params();
  ASSERT_EQ(cp.hlc.formulation, tl::HlcFormulation::kTransientAware);
  tl::PlantParams pp;
  pp.heli = cp.model;
  for (double t : {0.3, 1.1, 2.7, 4.45}) {
    const Scene s = MakeScene(cp, t, Vec3(2 * kRadPerDeg, -3 * kRadPerDeg, 5 * kRadPerDeg));
    tl::HigherLevelController hlc(cp);
    hlc.Reset(s.est, s.deck);
    ASSERT_TRUE(hlc.Update(s.est, s.deck, s.meas));
    const tl::HlcOutput& o = hlc.output();
    EXPECT_EQ(o.status, tl::HlcStatus::kMet) << tl::ToString(o.status) << " t " << t;
    ExpectWithinBounds(cp, s.est, o);
    for (int i = 0; i < 4; ++i) EXPECT_FALSE(o.at_bound[i]) << "t " << t << " unknown " << i;
    const Vec3 tau_req = tl::RequiredMoment(cp.model, cp.hlc, s.est, s.deck);
    EXPECT_LT((o.tau_req_H - tau_req).norm(), 1e-12);  // same function: rounding of ~50 N m
    EXPECT_GT(tau_req.norm(), 10.0);                   // a real demand, not a trivial zero
    bool sat = true;
    tl::Inputs u;
    const Vec3 tau = PlantMoment(cp, s, o, &sat, &u);
    EXPECT_FALSE(sat);
    // The bound, equal to the HLC's residual_tol_Nm: a 'met' solve is within it.
    EXPECT_LT((tau - tau_req).norm(), 1e-6) << "t " << t;
    // The reported residual is the real one: model and plant differ only by the cable
    // direction's round trip through (alpha, beta), ~1e-16 * F * 1 m.
    EXPECT_NEAR(o.residual_Nm, (tau - tau_req).norm(), 1e-9);
    // Through the plant: the Euler-angle acceleration follows the attitude law (E20).
    StateVec x;
    const Mat3 R = tl::RotationFromEuler(s.est.euler_rad);
    x << s.est.p_NH_N, s.est.euler_rad, R.transpose() * s.est.v_NH_N, s.est.w_NH_H, s.est.r_fb;
    StateVec xd;
    ASSERT_EQ(tl::PlantDerivative(pp, x, u, s.deck.p_NS_N, &xd), tl::PlantStatus::kOk);
    const Vec3 e_acc = tl::EulerRateMatrix(s.est.euler_rad) * Vec3(xd.segment<3>(idx::kRate)) +
                       tl::EulerRateMatrixDot(s.est.euler_rad, xd.segment<3>(idx::kEuler)) * s.est.w_NH_H;
    // 1e-6 N m over Ixx = 5.98 kg m^2, times |Pi| ~ 1: 2e-7 rad/s^2.
    EXPECT_LT((e_acc - AttitudeLaw(cp.hlc, s.est, s.deck)).norm(), 2e-7) << "t " << t;
  }
}

// 4b. No solution in the box: set-points pinned (offset 0), tension within 49..51 N, and
// a 20 deg roll error asking ~200 N m of roll that F can change by only ~4 N m.
TEST(Hlc, UnreachableMomentIsReportedUnmet) {
  tl::ControllerParams cp = Params();
  cp.hlc.max_setpoint_offset_m = 0.0;
  cp.limits.tension_min_N = 49.0;
  cp.limits.tension_max_N = 51.0;
  const Scene s = MakeScene(cp, 0.8, Vec3(20 * kRadPerDeg, 0.0, 0.0));
  tl::HigherLevelController hlc(cp);
  hlc.Reset(s.est, s.deck);
  ASSERT_TRUE(hlc.Update(s.est, s.deck, s.meas));
  const tl::HlcOutput& o = hlc.output();
  EXPECT_EQ(o.status, tl::HlcStatus::kUnmet) << tl::ToString(o.status) << ", residual "
                                             << o.residual_Nm << " N m, " << o.iterations << " iterations";
  // Roll demand Ixx * kp * 0.35 rad ~ 210 N m against <= ~10 N m of authority.
  EXPECT_GT(o.residual_Nm, 100.0);
  ExpectWithinBounds(cp, s.est, o);
  EXPECT_EQ(o.x_d_m, s.est.p_NH_N[0]);  // pinned: exactly the helicopter's position
  EXPECT_EQ(o.y_d_m, s.est.p_NH_N[1]);
  EXPECT_TRUE(o.at_bound[0] && o.at_bound[1]);
  // The residual reported is the one the plant will see (same tolerance argument as above).
  bool sat = true;
  const Vec3 tau = PlantMoment(cp, s, o, &sat);
  EXPECT_FALSE(sat);
  EXPECT_NEAR(o.residual_Nm, (tau - tl::RequiredMoment(cp.model, cp.hlc, s.est, s.deck)).norm(), 1e-9);
  // And it is the best the box allows for roll: the tension sits at the bound that helps.
  EXPECT_TRUE(o.tension_N == cp.limits.tension_min_N || o.tension_N == cp.limits.tension_max_N)
      << o.tension_N;
}

// 4b'. The same over a sweep of unreachable demands: set-points pinned, tension within
// 40..60 N, roll and pitch errors of 10-30 deg. Every case has no solution in the box (the
// residual stays > 10 N m), so every case must end as kUnmet once the step vanishes, well
// within max_iterations (20): the problem is affine, so after the first step nothing moves.
// (Before 77b05b8 one of these 32 ended kNotConverged: SolvePenalizedBoxLsq lost ~7 digits
// with fewer than 3 free unknowns, and the step never fell below the HLC's 1e-12.)
TEST(Hlc, UnreachableMomentIsReportedUnmetAcrossCases) {
  tl::ControllerParams cp = Params();
  cp.hlc.max_setpoint_offset_m = 0.0;
  cp.limits.tension_min_N = 40.0;
  cp.limits.tension_max_N = 60.0;
  int cases = 0, unmet = 0;
  for (double t : {0.1, 1.7}) {
    for (double roll : {-30.0, -15.0, 15.0, 30.0}) {
      for (double pitch : {-20.0, -10.0, 10.0, 20.0}) {
        const Scene s = MakeScene(cp, t, Vec3(roll * kRadPerDeg, pitch * kRadPerDeg, 3 * kRadPerDeg));
        tl::HigherLevelController hlc(cp);
        hlc.Reset(s.est, s.deck);
        ASSERT_TRUE(hlc.Update(s.est, s.deck, s.meas));
        const tl::HlcOutput& o = hlc.output();
        ++cases;
        EXPECT_GT(o.residual_Nm, 10.0);  // ~100 N m of roll/pitch demand against ~10 of authority
        ExpectWithinBounds(cp, s.est, o);
        unmet += o.status == tl::HlcStatus::kUnmet;
        EXPECT_EQ(o.status, tl::HlcStatus::kUnmet)
            << "t " << t << " roll " << roll << " pitch " << pitch << ": " << tl::ToString(o.status)
            << " after " << o.iterations << " iterations, residual " << o.residual_Nm << " N m";
      }
    }
  }
  EXPECT_EQ(unmet, cases);
}

// 4b''. Unreachable demands with the cable along the body z axis (the helicopter hangs
// straight "above" the anchor in its own axes): the tension then acts on yaw only (through
// dcol), like the pedal. Set-points within 1 cm of the helicopter, roll errors up to 30 deg.
// The transient-aware model is affine, so the solve is one bounded least-squares problem:
// each case must end kMet (residual within 1e-6 N m) or kUnmet, never kNotConverged.
TEST(Hlc, UnreachableMomentWithCableAlongBodyZIsReportedUnmet) {
  tl::ControllerParams cp = Params();
  cp.hlc.max_setpoint_offset_m = 0.01;
  int unmet = 0, bad = 0;
  for (double t : {0.1, 0.8, 1.7}) {
    for (double roll = -30.0; roll <= 30.0; roll += 5.0) {
      for (double pitch = -4.0; pitch <= 4.0; pitch += 2.0) {
        Scene s;
        s.deck = tl::DeckAt(tl::PaperDeckMotion(), t);
        s.est.euler_rad = s.deck.euler_rad + Vec3(roll, pitch, 3.0) * kRadPerDeg;
        s.est.v_NH_N = Vec3(0.2, -0.1, 0.05);
        s.est.w_NH_H = Vec3(0.05, -0.04, 0.02);
        const Mat3 R = tl::RotationFromEuler(s.est.euler_rad);
        s.est.p_NH_N = s.deck.p_NS_N - R * (cp.model.r_HC_H + Vec3(0.0, 0.0, 1.5));
        s.cable = tl::ComputeCable(cp.model, s.est.p_NH_N, R, s.deck.p_NS_N);
        s.meas = tl::TrueCable(s.cable);
        ASSERT_LT((s.cable.l_H - Vec3::UnitZ()).norm(), 1e-12);  // the geometry intended
        tl::HigherLevelController hlc(cp);
        hlc.Reset(s.est, s.deck);
        ASSERT_TRUE(hlc.Update(s.est, s.deck, s.meas));
        const tl::HlcOutput& o = hlc.output();
        ExpectWithinBounds(cp, s.est, o);
        const bool ok = (o.status == tl::HlcStatus::kMet && o.residual_Nm <= cp.hlc.residual_tol_Nm) ||
                        (o.status == tl::HlcStatus::kUnmet && o.residual_Nm > cp.hlc.residual_tol_Nm);
        unmet += o.status == tl::HlcStatus::kUnmet;
        bad += !ok;
        EXPECT_TRUE(ok) << "t " << t << " roll " << roll << " pitch " << pitch << ": "
                        << tl::ToString(o.status) << " after " << o.iterations << " iterations, residual "
                        << o.residual_Nm << " N m";
      }
    }
  }
  EXPECT_GT(unmet, 100);  // the regime this test is about (195 cases in all)
  EXPECT_EQ(bad, 0);
}

// 4c. The redundant unknown follows its preference: a higher tension_pref_N gives a
// higher tension, and both solutions meet the moment.
TEST(Hlc, TensionFollowsPreference) {
  double F[2];
  const double pref[2] = {50.0, 150.0};
  for (int k = 0; k < 2; ++k) {
    tl::ControllerParams cp = Params();
    cp.hlc.tension_pref_N = pref[k];
    const Scene s = MakeScene(cp, 1.1, Vec3(2 * kRadPerDeg, -3 * kRadPerDeg, 5 * kRadPerDeg));
    tl::HigherLevelController hlc(cp);
    hlc.Reset(s.est, s.deck);
    ASSERT_TRUE(hlc.Update(s.est, s.deck, s.meas));
    EXPECT_EQ(hlc.output().status, tl::HlcStatus::kMet);
    bool sat = true;
    const Vec3 tau = PlantMoment(cp, s, hlc.output(), &sat);
    EXPECT_LT((tau - tl::RequiredMoment(cp.model, cp.hlc, s.est, s.deck)).norm(), 1e-6);
    F[k] = hlc.output().tension_N;
  }
  // The tension moves the moment by only ~1 N m per N (cable and dcol paths) against
  // ~1600 N m per m of set-point, so the preference (1 per (100 N)^2 vs 1 per m^2) keeps F
  // near its preferred value: it must follow at least half of the 100 N change.
  EXPECT_GT(F[1] - F[0], 50.0) << F[0] << " " << F[1];
  EXPECT_LT(std::abs(F[0] - pref[0]), std::abs(F[1] - pref[0]));
}

// The paper formulation at a settled hover over a static deck: the trim solution.
TEST(Hlc, PaperFormulationTrimsLevelHover) {
  tl::ControllerParams cp = Params();
  cp.hlc.formulation = tl::HlcFormulation::kPaper;
  cp.hlc.tension_pref_N = 80.0;
  tl::HelicopterEstimate est;
  est.p_NH_N = Vec3(0.0, 0.0, -cp.h_d_m);
  const tl::DeckState deck{};
  const tl::CableMeasurement meas =
      tl::TrueCable(tl::ComputeCable(cp.model, est.p_NH_N, Mat3::Identity(), Vec3::Zero()));
  tl::HigherLevelController hlc(cp);
  hlc.Reset(est, deck);
  ASSERT_TRUE(hlc.Update(est, deck, meas));
  const tl::HlcOutput& o = hlc.output();
  EXPECT_EQ(o.status, tl::HlcStatus::kMet);
  // Level, at rest over the anchor: set-points at the anchor and F at the preference, up
  // to the pedal preference's pull of ~3e-6 N (see the plant's trim test) and the solve's
  // moment band (1e-6 N m over >= 100 N m per m of set-point).
  EXPECT_NEAR(o.x_d_m, 0.0, 1e-6);
  EXPECT_NEAR(o.y_d_m, 0.0, 1e-6);
  EXPECT_NEAR(o.tension_N, 80.0, 1e-4);
  EXPECT_NEAR(o.z_d_m, -cp.h_d_m, 0.0);  // z_d = z_S - h_d exactly
  // dped cancels the collective's yaw moment: Ncol dcol + Nped dped = 0, dcol the trim's.
  const double dcol = -(cp.model.g_mps2 + o.tension_N / cp.model.m) / cp.model.Zcol;
  EXPECT_NEAR(o.dped, -cp.model.Ncol * dcol / cp.model.Nped, 1e-8);  // 1e-6 N m / (Izz |Nped|) = 1e-9
}

TEST(Hlc, RejectsInvalidInputsAndParams) {
  const tl::ControllerParams cp = Params();
  Scene s = MakeScene(cp, 0.5, Vec3::Zero());
  tl::HigherLevelController hlc(cp);
  hlc.Reset(s.est, s.deck);
  s.est.w_NH_H[1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(hlc.Update(s.est, s.deck, s.meas));
  EXPECT_EQ(hlc.output().status, tl::HlcStatus::kInvalidInput);
  s = MakeScene(cp, 0.5, Vec3::Zero());
  s.meas.alpha_rad = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(hlc.Update(s.est, s.deck, s.meas));
  EXPECT_EQ(hlc.output().status, tl::HlcStatus::kInvalidInput);
  s = MakeScene(cp, 0.5, Vec3::Zero());
  s.est.euler_rad[1] = 0.5 * kPi;  // Pi undefined
  EXPECT_FALSE(hlc.Update(s.est, s.deck, s.meas));
  // And a valid update afterwards still works.
  s = MakeScene(cp, 0.5, Vec3::Zero());
  EXPECT_TRUE(hlc.Update(s.est, s.deck, s.meas));
  EXPECT_NE(hlc.output().status, tl::HlcStatus::kInvalidInput);

  tl::ControllerParams bad = cp;
  bad.limits.tension_min_N = 400.0;  // above the maximum
  EXPECT_THROW(tl::HigherLevelController{bad}, std::invalid_argument);
  bad = cp;
  bad.hlc.weight_tension = -1.0;
  EXPECT_THROW(tl::HigherLevelController{bad}, std::invalid_argument);
  bad = cp;
  bad.hlc.max_iterations = 0;
  EXPECT_THROW(tl::HigherLevelController{bad}, std::invalid_argument);
  bad = cp;
  bad.hlc.max_setpoint_offset_m = -0.1;
  EXPECT_THROW(tl::HigherLevelController{bad}, std::invalid_argument);
}

// Defect 5 of issue 9: a controller model whose moments overflow (Lb = 1e308: Ixx Lb is
// inf) makes every residual non-finite. Before the fix the solve reported kUnmet with
// Update() true and residual inf; now it is kNonFinite, not usable, and the residual is
// kept so the caller can count it.
TEST(Hlc, NonFiniteResidualIsNotUsable) {
  tl::ControllerParams cp = Params();
  cp.model.Lb = 1e308;
  const Scene s = MakeScene(cp, 0.5, Vec3(2 * kRadPerDeg, -1 * kRadPerDeg, 0.0));
  tl::HigherLevelController hlc(cp);
  hlc.Reset(s.est, s.deck);
  EXPECT_FALSE(hlc.Update(s.est, s.deck, s.meas));
  EXPECT_EQ(hlc.output().status, tl::HlcStatus::kNonFinite);
  EXPECT_FALSE(std::isfinite(hlc.output().residual_Nm));
  EXPECT_STREQ(tl::ToString(tl::HlcStatus::kNonFinite), "non-finite residual");
  // The same scene with the default model is usable: the model, not the scene, did it.
  tl::HigherLevelController good(Params());
  good.Reset(s.est, s.deck);
  EXPECT_TRUE(good.Update(s.est, s.deck, s.meas));
  EXPECT_TRUE(std::isfinite(good.output().residual_Nm));
}

// The constructor's messages name the offending parameter by its scenario key, so the
// loader can point at the key the user wrote.
TEST(Hlc, ConstructorErrorsNameTheParameter) {
  const auto message = [](const tl::ControllerParams& cp) -> std::string {
    try {
      tl::HigherLevelController hlc(cp);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "(no throw)";
  };
  tl::ControllerParams cp = Params();
  cp.model.Xa = 0.0;
  EXPECT_EQ(message(cp), "controller model: Xa: must be finite and non-zero (the force input matrix J is not invertible)");
  cp = Params();
  cp.limits.dped_min = 1.0;
  EXPECT_EQ(message(cp), "controller limits: dped_min: must be <= dped_max");
  cp = Params();
  cp.limits.tension_min_N = 400.0;
  EXPECT_EQ(message(cp), "controller limits: tension_min_N: must be <= tension_max_N");
  cp = Params();
  cp.hlc.weight_y_d = -1.0;
  EXPECT_EQ(message(cp), "controller: weight_y_d: must be >= 0");
  cp = Params();
  cp.hlc.xy_hold.kd_per_s = -1.0;
  EXPECT_EQ(message(cp), "controller xy_hold: kd_per_s: must be >= 0");
  cp = Params();
  cp.hlc.xy_hold.capture_ramp_m = 0.0;
  EXPECT_EQ(message(cp), "controller xy_hold capture: ramp_m: must be > 0");
}

namespace {

// The x/y hold's bound under capture, read off a saturated hold (kp so large that tanh is
// +-1, so the offset is the bound itself): the hold's own bound within near_m and when not
// capturing, capture's beyond near_m + ramp_m, linear in the distance between.
TEST(Hlc, XyHoldCaptureGrowsTheBoundWithTheDistance) {
  tl::XyHoldParams p;
  p.max_offset_rad = 0.2 * tl::kRadPerDeg;
  p.kp_per_s2 = 1e9;
  p.kd_per_s = 0.0;
  p.capture_offset_rad = 8.0 * tl::kRadPerDeg;
  p.capture_near_m = 0.3;
  p.capture_ramp_m = 1.0;
  const tl::DeckState deck;
  tl::HelicopterEstimate est;
  const auto pitch_at = [&](double x_m, bool capturing) {
    est.p_NH_N = tl::Vec3(x_m, 0.0, -2.0);
    return tl::XyHoldOffset(p, 9.81, est, deck, capturing)[1];
  };
  EXPECT_DOUBLE_EQ(pitch_at(0.2, true), p.max_offset_rad);
  EXPECT_DOUBLE_EQ(pitch_at(2.0, false), p.max_offset_rad);
  EXPECT_NEAR(pitch_at(0.8, true), p.max_offset_rad + 0.5 * (p.capture_offset_rad - p.max_offset_rad), 1e-15);
  EXPECT_DOUBLE_EQ(pitch_at(1.3, true), p.capture_offset_rad);
  EXPECT_DOUBLE_EQ(pitch_at(3.0, true), p.capture_offset_rad);
  EXPECT_DOUBLE_EQ(pitch_at(-3.0, true), -p.capture_offset_rad);
  // With the hold itself off, capture alone steers, and nothing within near_m.
  p.max_offset_rad = 0.0;
  EXPECT_EQ(pitch_at(0.2, true), 0.0);
  EXPECT_DOUBLE_EQ(pitch_at(3.0, true), p.capture_offset_rad);
  // The distance is horizontal: the height does not enter.
  est.p_NH_N = tl::Vec3(0.6, 0.8, -40.0);
  EXPECT_DOUBLE_EQ(tl::DistanceFromAnchor(est, deck), 1.0);
}

}  // namespace
