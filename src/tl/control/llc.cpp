#include "tl/control/llc.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tl {

Vec3 LlcInversion(const HelicopterParams& m, const Mat3& R_NH, const Vec3& v_B,
                  const Vec3& w_B, double dped, double tension_N, const Vec3& l_B,
                  const Vec3& v_N) {
  // E16 per unit mass: J [a b dcol] = R^T v - f_u - f_cable/m - R^T g.
  const Vec3 rhs = R_NH.transpose() * (v_N - Vec3(0.0, 0.0, m.g_mps2)) -
                   AeroForcePerMass(m, v_B, w_B, dped) - (tension_N / m.m) * l_B;
  // J is lower triangular: forward substitution.
  Vec3 abc;
  abc[0] = rhs[0] / m.Xa;
  abc[1] = rhs[1] / m.Yb;
  abc[2] = (rhs[2] - m.Za * abc[0] - m.Zb * abc[1]) / m.Zcol;
  return abc;
}

Vec3 LlcAcceleration(const LlcParams& g, const HelicopterEstimate& est,
                     const PositionReference& ref) {
  return ref.a_N - g.kd_per_s.cwiseProduct(est.v_NH_N - ref.v_N) -
         g.kp_per_s2.cwiseProduct(est.p_NH_N - ref.p_N);
}

LowLevelController::LowLevelController(const ControllerParams& params) : params_(params) {
  const HelicopterParams& m = params.model;
  if (m.Xa == 0.0 || m.Yb == 0.0 || m.Zcol == 0.0 || m.m <= 0.0) {
    throw std::invalid_argument("LLC: force model not invertible (Xa, Yb, Zcol must be non-zero, m > 0)");
  }
  if ((params.llc.kp_per_s2.array() < 0.0).any() || (params.llc.kd_per_s.array() < 0.0).any()) {
    throw std::invalid_argument("LLC: gains must be non-negative");
  }
}

bool LowLevelController::Update(const HelicopterEstimate& est, const PositionReference& ref,
                                double dped, double tension_N, const Vec3& l_B) {
  // Commanded acceleration and its inversion through the force model.
  const Mat3 R_NH = RotationFromEuler(est.euler_rad);
  const Vec3 v_B = R_NH.transpose() * est.v_NH_N;
  out_.v_cmd_N = LlcAcceleration(params_.llc, est, ref);
  const Vec3 abc = LlcInversion(params_.model, R_NH, v_B, est.w_NH_H, dped, tension_N, l_B,
                                out_.v_cmd_N);
  if (!abc.allFinite()) return false;
  // Clamp to the actuator limits and flag what was cut.
  const InputLimits& L = params_.limits;
  const Vec3 lo(-L.flap_max_rad, -L.flap_max_rad, L.dcol_min);
  const Vec3 hi(L.flap_max_rad, L.flap_max_rad, L.dcol_max);
  out_.abc = abc.cwiseMax(lo).cwiseMin(hi);
  for (int i = 0; i < 3; ++i) out_.saturated[i] = out_.abc[i] != abc[i];
  return true;
}

}  // namespace tl
