#include "tl/plant/plant.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace tl {

const char* ToString(PlantStatus s) {
  switch (s) {
    case PlantStatus::kOk: return "ok";
    case PlantStatus::kNonFinite: return "non-finite state";
    case PlantStatus::kSingularAttitude: return "singular attitude (pitch at +-90 deg)";
    case PlantStatus::kCableCollapsed: return "cable length reached zero";
  }
  return "unknown";
}

CableGeometry ComputeCable(const HelicopterParams& p, const Vec3& p_NH_N, const Mat3& R_NH,
                           const Vec3& p_NS_N) {
  const Vec3 d_N = p_NS_N - (p_NH_N + R_NH * p.r_HC_H);
  CableGeometry c;
  c.length_m = d_N.norm();
  if (c.length_m > 0.0) c.l_H = R_NH.transpose() * (d_N / c.length_m);
  return c;
}

PlantStatus PlantDerivative(const PlantParams& params, const StateVec& x, const Inputs& u,
                            const Vec3& p_NS_N, StateVec* x_dot, PlantOutputs* out) {
  const HelicopterParams& p = params.heli;
  if (!x.allFinite()) return PlantStatus::kNonFinite;
  const Vec3 euler = Euler(x);
  if (std::abs(std::cos(euler[1])) < 1e-9) return PlantStatus::kSingularAttitude;

  // Geometry: rotation and the straight cable to the anchor.
  const EulerTrig trig(euler);
  const Mat3 R_NH = RotationFromEuler(trig);
  const CableGeometry cable = ComputeCable(p, PosN(x), R_NH, p_NS_N);
  if (cable.length_m < 1e-9) return PlantStatus::kCableCollapsed;

  // Wrench with the tension clamped at zero: the cable only pulls.
  Inputs applied = u;
  applied.tension_N = std::max(u.tension_N, 0.0);
  const Vec3 v_H = VelH(x), w_H = RateH(x);
  const double r_fb = x[idx::kRfb];
  const Wrench wr = BodyWrench(p, R_NH, v_H, w_H, r_fb, applied, cable.l_H);

  // Newton-Euler in body axes (E2) and the kinematics (E3).
  const Vec3 I = Vec3(p.Ixx, p.Iyy, p.Izz);
  x_dot->segment<3>(idx::kPos) = R_NH * v_H;
  x_dot->segment<3>(idx::kEuler) = EulerRateMatrix(trig) * w_H;
  x_dot->segment<3>(idx::kVel) = wr.force_H / p.m - w_H.cross(v_H);
  x_dot->segment<3>(idx::kRate) = (wr.moment_H - w_H.cross(I.cwiseProduct(w_H))).cwiseQuotient(I);
  (*x_dot)[idx::kRfb] = YawDamperRate(p, w_H[2], r_fb);

  if (out != nullptr) {
    out->cable = cable;
    out->applied_tension_N = applied.tension_N;
  }
  return x_dot->allFinite() ? PlantStatus::kOk : PlantStatus::kNonFinite;
}

PlantStatus Rk4Step(const PlantParams& params, const DeckMotionParams& deck, double t,
                    double dt, const Inputs& u, StateVec* x) {
  StateVec k1, k2, k3, k4;
  const Vec3 a0 = DeckAnchorAt(deck, t);
  const Vec3 ah = DeckAnchorAt(deck, t + 0.5 * dt);
  const Vec3 a1 = DeckAnchorAt(deck, t + dt);
  PlantStatus s;
  if ((s = PlantDerivative(params, *x, u, a0, &k1)) != PlantStatus::kOk) return s;
  if ((s = PlantDerivative(params, *x + 0.5 * dt * k1, u, ah, &k2)) != PlantStatus::kOk) return s;
  if ((s = PlantDerivative(params, *x + 0.5 * dt * k2, u, ah, &k3)) != PlantStatus::kOk) return s;
  if ((s = PlantDerivative(params, *x + dt * k3, u, a1, &k4)) != PlantStatus::kOk) return s;
  const StateVec next = *x + (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  if (!next.allFinite()) return PlantStatus::kNonFinite;
  *x = next;
  return PlantStatus::kOk;
}

}  // namespace tl
