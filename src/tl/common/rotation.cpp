#include "tl/common/rotation.h"

#include <cmath>
#include <numbers>

namespace tl {

Mat3 RotationFromEuler(const Vec3& e) {
  const double cf = std::cos(e[0]), sf = std::sin(e[0]);
  const double ct = std::cos(e[1]), st = std::sin(e[1]);
  const double cp = std::cos(e[2]), sp = std::sin(e[2]);
  Mat3 R;
  R << cp * ct, cp * st * sf - sp * cf, cp * st * cf + sp * sf,
       sp * ct, sp * st * sf + cp * cf, sp * st * cf - cp * sf,
       -st, ct * sf, ct * cf;
  return R;
}

Mat3 EulerRateMatrix(const Vec3& e) {
  const double cf = std::cos(e[0]), sf = std::sin(e[0]);
  const double ct = std::cos(e[1]), tt = std::tan(e[1]);
  Mat3 P;
  P << 1.0, sf * tt, cf * tt,
       0.0, cf, -sf,
       0.0, sf / ct, cf / ct;
  return P;
}

Mat3 EulerRateMatrixInverse(const Vec3& e) {
  const double cf = std::cos(e[0]), sf = std::sin(e[0]);
  const double ct = std::cos(e[1]), st = std::sin(e[1]);
  Mat3 Pinv;
  Pinv << 1.0, 0.0, -st,
          0.0, cf, sf * ct,
          0.0, -sf, cf * ct;
  return Pinv;
}

Mat3 EulerRateMatrixDot(const Vec3& e, const Vec3& ed) {
  const double cf = std::cos(e[0]), sf = std::sin(e[0]);
  const double ct = std::cos(e[1]), st = std::sin(e[1]), tt = std::tan(e[1]);
  const double sec2 = 1.0 / (ct * ct);
  const double fd = ed[0], td = ed[1];
  // Derivatives of each entry of Pi by the chain rule in phi and theta.
  Mat3 D;
  D << 0.0, cf * fd * tt + sf * sec2 * td, -sf * fd * tt + cf * sec2 * td,
       0.0, -sf * fd, -cf * fd,
       0.0, (cf * fd * ct + sf * st * td) * sec2, (-sf * fd * ct + cf * st * td) * sec2;
  return D;
}

double WrapAngle(double a) {
  constexpr double kPi = std::numbers::pi;
  a = std::remainder(a, 2.0 * kPi);
  return a <= -kPi ? a + 2.0 * kPi : a;
}

Vec3 UnitFromAngles(double alpha, double beta) {
  const double ca = std::cos(alpha);
  return {ca * std::cos(beta), ca * std::sin(beta), std::sin(alpha)};
}

void AnglesFromUnit(const Vec3& u, double* alpha, double* beta) {
  *alpha = std::atan2(u[2], std::hypot(u[0], u[1]));
  *beta = std::atan2(u[1], u[0]);
}

}  // namespace tl
