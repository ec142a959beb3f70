#include "tl/common/rotation.h"

#include <cmath>
#include <numbers>

namespace tl {

EulerTrig::EulerTrig(const Vec3& e)
    : cf(std::cos(e[0])), sf(std::sin(e[0])), ct(std::cos(e[1])), st(std::sin(e[1])),
      cp(std::cos(e[2])), sp(std::sin(e[2])) {}

Mat3 RotationFromEuler(const EulerTrig& t) {
  Mat3 R;
  R << t.cp * t.ct, t.cp * t.st * t.sf - t.sp * t.cf, t.cp * t.st * t.cf + t.sp * t.sf,
       t.sp * t.ct, t.sp * t.st * t.sf + t.cp * t.cf, t.sp * t.st * t.cf - t.cp * t.sf,
       -t.st, t.ct * t.sf, t.ct * t.cf;
  return R;
}

Mat3 EulerRateMatrix(const EulerTrig& t) {
  const double tt = t.st / t.ct;
  Mat3 P;
  P << 1.0, t.sf * tt, t.cf * tt,
       0.0, t.cf, -t.sf,
       0.0, t.sf / t.ct, t.cf / t.ct;
  return P;
}

Mat3 EulerRateMatrixInverse(const EulerTrig& t) {
  Mat3 Pinv;
  Pinv << 1.0, 0.0, -t.st,
          0.0, t.cf, t.sf * t.ct,
          0.0, -t.sf, t.cf * t.ct;
  return Pinv;
}

Mat3 EulerRateMatrixDot(const EulerTrig& t, const Vec3& ed) {
  const double cf = t.cf, sf = t.sf, ct = t.ct, st = t.st, tt = t.st / t.ct;
  const double sec2 = 1.0 / (ct * ct);
  const double fd = ed[0], td = ed[1];
  // Derivatives of each entry of Pi by the chain rule in phi and theta.
  Mat3 D;
  D << 0.0, cf * fd * tt + sf * sec2 * td, -sf * fd * tt + cf * sec2 * td,
       0.0, -sf * fd, -cf * fd,
       0.0, (cf * fd * ct + sf * st * td) * sec2, (-sf * fd * ct + cf * st * td) * sec2;
  return D;
}

Mat3 RotationFromEuler(const Vec3& e) { return RotationFromEuler(EulerTrig(e)); }
Mat3 EulerRateMatrix(const Vec3& e) { return EulerRateMatrix(EulerTrig(e)); }
Mat3 EulerRateMatrixInverse(const Vec3& e) { return EulerRateMatrixInverse(EulerTrig(e)); }
Mat3 EulerRateMatrixDot(const Vec3& e, const Vec3& ed) { return EulerRateMatrixDot(EulerTrig(e), ed); }

double WrapAngle(double a) {
  constexpr double kPi = std::numbers::pi;
  if (a > -kPi && a <= kPi) return a;  // the common case, without a division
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
