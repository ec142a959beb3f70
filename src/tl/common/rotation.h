// ZYX Euler angles (roll phi, pitch theta, yaw psi), rotation matrices and the Euler
// kinematics of docs/model.md section 1. All angles in radians.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace tl {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

// R_NH = Rz(psi) Ry(theta) Rx(phi): maps vectors expressed in body H to frame N.
Mat3 RotationFromEuler(const Vec3& euler_rad);

// Sines and cosines of the three Euler angles, evaluated once for several matrices.
struct EulerTrig {
  double cf, sf, ct, st, cp, sp;
  explicit EulerTrig(const Vec3& euler_rad);
};
Mat3 RotationFromEuler(const EulerTrig& t);
Mat3 EulerRateMatrix(const EulerTrig& t);
Mat3 EulerRateMatrixInverse(const EulerTrig& t);
Mat3 EulerRateMatrixDot(const EulerTrig& t, const Vec3& euler_rate_radps);

// Pi(Theta): Euler-angle rates from body rates, Theta_dot = Pi * w_NH_H (E3).
// Singular at theta = +-pi/2; callers check |theta| before use.
Mat3 EulerRateMatrix(const Vec3& euler_rad);

// Inverse of Pi: body rates from Euler rates, w_NH_H = Pi^-1 * Theta_dot.
Mat3 EulerRateMatrixInverse(const Vec3& euler_rad);

// Time derivative of Pi along the Euler-angle rate Theta_dot.
Mat3 EulerRateMatrixDot(const Vec3& euler_rad, const Vec3& euler_rate_radps);

// Angle wrapped to (-pi, pi].
double WrapAngle(double angle_rad);

// Cable unit vector from elevation alpha and azimuth beta (E12):
// [cos a cos b, cos a sin b, sin a].
Vec3 UnitFromAngles(double alpha_rad, double beta_rad);

// Elevation and azimuth of a unit vector, computed with atan2 so that both keep full
// precision near alpha = +-pi/2 (where beta is undefined and returned as atan2(y, x)).
void AnglesFromUnit(const Vec3& unit, double* alpha_rad, double* beta_rad);

}  // namespace tl
