// Unit tests of the lower-level controller (tl/control/llc.h, E16-E17): on the paper's
// plant its inversion makes the inertial acceleration equal the commanded one.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

#include "tl/common/rotation.h"
#include "tl/common/units.h"
#include "tl/control/controller_types.h"
#include "tl/control/llc.h"
#include "tl/model/helicopter_model.h"
#include "tl/plant/plant.h"

namespace {

using tl::Mat3;
using tl::StateVec;
using tl::Vec3;
namespace idx = tl::idx;
constexpr double kPi = std::numbers::pi;
using tl::kRadPerDeg;

// Limits wide enough that no random case below saturates.
tl::ControllerParams WideLimits() {
  tl::ControllerParams cp;
  cp.limits.flap_max_rad = 10.0;
  cp.limits.dcol_min = -100.0;
  cp.limits.dcol_max = 100.0;
  return cp;
}

struct Case {
  tl::HelicopterEstimate est;
  tl::PositionReference ref;
  Vec3 anchor;
  double tension_N, dped;
};

Case RandomCase(std::mt19937& rng) {
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  Case c;
  c.est.p_NH_N = Vec3(U(rng), U(rng), -2.0 + 0.5 * U(rng));
  c.est.euler_rad = Vec3(20 * kRadPerDeg * U(rng), 20 * kRadPerDeg * U(rng), kPi * U(rng));
  c.est.v_NH_N = 2.0 * Vec3(U(rng), U(rng), U(rng));
  c.est.w_NH_H = 0.5 * Vec3(U(rng), U(rng), U(rng));
  c.est.r_fb = 0.2 * U(rng);
  c.ref.p_N = c.est.p_NH_N + 0.5 * Vec3(U(rng), U(rng), U(rng));
  c.ref.v_N = 0.5 * Vec3(U(rng), U(rng), U(rng));
  c.ref.a_N = Vec3(U(rng), U(rng), U(rng));
  c.anchor = Vec3(0.5 * U(rng), 0.5 * U(rng), 0.2 * U(rng));
  c.tension_N = 105.0 + 95.0 * U(rng);  // 10 .. 200 N
  c.dped = 0.3 * U(rng);
  return c;
}

StateVec StateOf(const tl::HelicopterEstimate& e) {
  const Mat3 R = tl::RotationFromEuler(e.euler_rad);
  StateVec x;
  x << e.p_NH_N, e.euler_rad, R.transpose() * e.v_NH_N, e.w_NH_H, e.r_fb;
  return x;
}

// Inertial acceleration of the CoM from the plant: R (v_dot_H + w x v_H).
Vec3 InertialAcceleration(const StateVec& x, const StateVec& xd) {
  const Mat3 R = tl::RotationFromEuler(tl::Euler(x));
  const Vec3 w = tl::RateH(x), v = tl::VelH(x);
  return R * (Vec3(xd.segment<3>(idx::kVel)) + w.cross(v));
}

}  // namespace

// 3. x_ddot_N = a_cmd_N: the LLC's inputs, applied to the plant with the true cable direction,
// give exactly the commanded acceleration.
TEST(Llc, PlantAccelerationEqualsCommand) {
  const tl::ControllerParams cp = WideLimits();
  tl::PlantParams pp;
  pp.heli = cp.model;
  tl::LowLevelController llc(cp);
  std::mt19937 rng(21);
  for (int k = 0; k < 50; ++k) {
    const Case c = RandomCase(rng);
    const StateVec x = StateOf(c.est);
    const Mat3 R = tl::RotationFromEuler(c.est.euler_rad);
    const tl::CableGeometry cable = tl::ComputeCable(pp.heli, c.est.p_NH_N, R, c.anchor);
    ASSERT_TRUE(llc.Update(c.est, c.ref, c.dped, c.tension_N, cable.l_H));
    const tl::LlcOutput& o = llc.output();
    for (int i = 0; i < 3; ++i) ASSERT_FALSE(o.saturated[i]) << "case " << k << " input " << i;
    // The reported command is the E17 PD law (same expression: a few ulp of ~30 m/s^2).
    const Vec3 a_cmd = tl::LlcAcceleration(cp.llc, c.est, c.ref);
    EXPECT_LT((o.a_cmd_N - a_cmd).norm(), 1e-13);

    StateVec xd;
    ASSERT_EQ(tl::PlantDerivative(pp, x, {o.abc[0], o.abc[1], o.abc[2], c.dped, c.tension_N},
                                  c.anchor, &xd),
              tl::PlantStatus::kOk);
    // Accelerations up to ~40 m/s^2 built from terms of ~10-700 N / 69 kg: rounding ~1e-13;
    // 1e-9 (the bound) is far above it and far below any modelling error (which
    // would be of order of a force derivative times a state, >= 1e-3 m/s^2).
    EXPECT_LT((InertialAcceleration(x, xd) - a_cmd).norm(), 1e-9) << "case " << k;
  }
}

// The same check must fail when the LLC is told a wrong cable direction: the error is the
// cable force it did not cancel, F/m |l_true - l_told|.
TEST(Llc, WrongCableDirectionShowsAsAccelerationError) {
  const tl::ControllerParams cp = WideLimits();
  tl::PlantParams pp;
  pp.heli = cp.model;
  tl::LowLevelController llc(cp);
  std::mt19937 rng(22);
  const Case c = RandomCase(rng);
  const StateVec x = StateOf(c.est);
  const Mat3 R = tl::RotationFromEuler(c.est.euler_rad);
  const tl::CableGeometry cable = tl::ComputeCable(pp.heli, c.est.p_NH_N, R, c.anchor);
  const Vec3 told = tl::UnitFromAngles(60 * kRadPerDeg, 0.4);
  ASSERT_TRUE(llc.Update(c.est, c.ref, c.dped, c.tension_N, told));
  const Vec3 abc = llc.output().abc;
  StateVec xd;
  ASSERT_EQ(tl::PlantDerivative(pp, x, {abc[0], abc[1], abc[2], c.dped, c.tension_N}, c.anchor, &xd),
            tl::PlantStatus::kOk);
  const Vec3 err = InertialAcceleration(x, xd) - llc.output().a_cmd_N;
  // Exactly R * F/m (l_true - l_told), up to rounding of ~1e-13.
  EXPECT_LT((err - R * (c.tension_N / pp.heli.m * (cable.l_H - told))).norm(), 1e-9);
  EXPECT_GT(err.norm(), 0.1);
}

TEST(Llc, AccelerationIsThePdLaw) {
  tl::LlcParams g;
  g.kp_per_s2 = Vec3(16, 9, 25);
  g.kd_per_s = Vec3(8, 6, 10);
  tl::HelicopterEstimate est;
  est.p_NH_N = Vec3(1.0, -2.0, -3.0);
  est.v_NH_N = Vec3(0.5, 0.25, -1.0);
  tl::PositionReference ref;
  ref.p_N = Vec3(1.5, -2.5, -2.0);
  ref.v_N = Vec3(0.0, 0.5, 0.0);
  ref.a_N = Vec3(0.1, 0.2, 0.3);
  // x: 0.1 - 8*0.5 - 16*(-0.5) = 4.1; y: 0.2 - 6*(-0.25) - 9*0.5 = -2.8;
  // z: 0.3 - 10*(-1) - 25*(-1) = 35.3. Binary-exact inputs, rounding of the 0.1s: 1e-14.
  EXPECT_LT((tl::LlcAcceleration(g, est, ref) - Vec3(4.1, -2.8, 35.3)).norm(), 1e-14);
}

TEST(Llc, InversionCancelsTheForceModel) {
  // LlcInversion solves J abc = R^T (a_cmd_N - g) - f_u - F l / m: check the equation itself.
  const tl::HelicopterParams m;
  const Vec3 e(0.1, -0.2, 0.7), v_H(1.0, -0.5, 0.2), w_H(0.1, 0.2, -0.3), l_H(0.3, -0.2, 0.9327379);
  const double dped = 0.1, F = 80.0;
  const Vec3 a_cmd_N(0.5, -1.0, 2.0);
  const Mat3 R = tl::RotationFromEuler(e);
  const Vec3 abc = tl::LlcInversion(m, R, v_H, w_H, dped, F, l_H, a_cmd_N);
  const Vec3 lhs = tl::ForceInputMatrix(m) * abc;
  const Vec3 rhs = R.transpose() * (a_cmd_N - Vec3(0, 0, m.g_mps2)) - tl::AeroForcePerMass(m, v_H, w_H, dped) -
                   F / m.m * l_H;
  EXPECT_LT((lhs - rhs).norm(), 1e-13);  // terms ~10 m/s^2: rounding ~1e-14
}

TEST(Llc, ClampsAndFlagsSaturation) {
  tl::ControllerParams cp;  // default limits: |a|, |b| <= 0.25, dcol in [-2.5, 0.5]
  tl::LowLevelController llc(cp);
  tl::HelicopterEstimate est;
  est.p_NH_N = Vec3(0, 0, -2);
  tl::PositionReference ref;
  // 10 m north: v1 = 160 m/s^2 -> a = -160/9.8 ~ -16 rad, far beyond 0.25. East: none.
  ref.p_N = Vec3(10.0, 0.0, -2.0);
  ASSERT_TRUE(llc.Update(est, ref, 0.0, 50.0, Vec3::UnitZ()));
  const tl::LlcOutput& o = llc.output();
  EXPECT_TRUE(o.saturated[0]);
  EXPECT_FALSE(o.saturated[1]);
  EXPECT_EQ(o.abc[0], -cp.limits.flap_max_rad);  // clamped exactly onto the bound
  EXPECT_NEAR(o.abc[1], 0.0, 1e-15);              // nothing asked east: b = 0 to rounding
  // The collective is not clamped and is the unclamped law's value (Za a couples it).
  const Vec3 raw = tl::LlcInversion(cp.model, Mat3::Identity(), Vec3::Zero(), Vec3::Zero(), 0.0, 50.0,
                                    Vec3::UnitZ(), o.a_cmd_N);
  EXPECT_LT(raw[0], -cp.limits.flap_max_rad);
  if (raw[2] >= cp.limits.dcol_min && raw[2] <= cp.limits.dcol_max) {
    EXPECT_FALSE(o.saturated[2]);
    EXPECT_EQ(o.abc[2], raw[2]);  // same computation: identical double
  } else {
    EXPECT_TRUE(o.saturated[2]);
  }
  // Climb hard: dcol hits its lower bound (Zcol > 0, z down: more lift is more negative).
  ref.p_N = Vec3(0.0, 0.0, -12.0);
  ASSERT_TRUE(llc.Update(est, ref, 0.0, 50.0, Vec3::UnitZ()));
  EXPECT_TRUE(llc.output().saturated[2]);
  EXPECT_EQ(llc.output().abc[2], cp.limits.dcol_min);
}

TEST(Llc, RejectsBadModelsGainsAndInputs) {
  tl::ControllerParams cp;
  cp.model.Zcol = 0.0;
  EXPECT_THROW(tl::LowLevelController{cp}, std::invalid_argument);
  cp = tl::ControllerParams{};
  cp.model.Xa = 0.0;
  EXPECT_THROW(tl::LowLevelController{cp}, std::invalid_argument);
  cp = tl::ControllerParams{};
  cp.llc.kp_per_s2[1] = -1.0;
  EXPECT_THROW(tl::LowLevelController{cp}, std::invalid_argument);
  cp = tl::ControllerParams{};
  tl::LowLevelController llc(cp);
  tl::HelicopterEstimate est;
  est.p_NH_N = Vec3(0, 0, -2);
  tl::PositionReference ref;
  ref.p_N = est.p_NH_N;
  EXPECT_TRUE(llc.Update(est, ref, 0.0, 50.0, Vec3::UnitZ()));
  est.euler_rad[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(llc.Update(est, ref, 0.0, 50.0, Vec3::UnitZ()));
  est.euler_rad[0] = 0.0;
  EXPECT_FALSE(llc.Update(est, ref, 0.0, std::numeric_limits<double>::infinity(), Vec3::UnitZ()));
}

// The constructor's messages name every offending parameter (issue 9, defect 9: today's
// "controller.model.Xa=0" failed at run time naming no key).
TEST(Llc, ConstructorErrorsNameTheParameter) {
  const auto message = [](const tl::ControllerParams& cp) -> std::string {
    try {
      tl::LowLevelController llc(cp);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "(no throw)";
  };
  const std::string j = ": must be finite and non-zero (the force input matrix J is not invertible)";
  tl::ControllerParams cp;
  cp.model.Xa = 0.0;
  EXPECT_EQ(message(cp), "controller model: Xa" + j);
  cp.model.Yb = 0.0;
  EXPECT_EQ(message(cp), "controller model: Xa, Yb" + j);
  cp = tl::ControllerParams{};
  cp.model.Zcol = std::numeric_limits<double>::infinity();
  EXPECT_EQ(message(cp), "controller model: Zcol" + j);
  cp = tl::ControllerParams{};
  cp.model.m = 0.0;
  EXPECT_EQ(message(cp), "controller model: m: must be finite and > 0");
  cp = tl::ControllerParams{};
  cp.llc.kd_per_s[2] = -0.5;
  EXPECT_EQ(message(cp), "controller llc: kd_per_s: must be >= 0 in every axis");
  cp.llc.kp_per_s2[0] = -0.5;
  EXPECT_EQ(message(cp), "controller llc: kp_per_s2, kd_per_s: must be >= 0 in every axis");
}
