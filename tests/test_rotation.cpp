// Unit tests of tl/common/rotation.h: ZYX Euler rotation, the Euler kinematics Pi (E3),
// its inverse and time derivative, and the cable angle helpers (E12).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <functional>
#include <numbers>
#include <random>

#include "tl/common/rotation.h"
#include "tl/common/units.h"

namespace {

using tl::Mat3;
using tl::Vec3;
constexpr double kPi = std::numbers::pi;
using tl::kRadPerDeg;

// Max absolute entry of a matrix difference.
double MaxAbs(const Mat3& m) { return m.cwiseAbs().maxCoeff(); }

Mat3 Rx(double a) { return Eigen::AngleAxisd(a, Vec3::UnitX()).toRotationMatrix(); }
Mat3 Ry(double a) { return Eigen::AngleAxisd(a, Vec3::UnitY()).toRotationMatrix(); }
Mat3 Rz(double a) { return Eigen::AngleAxisd(a, Vec3::UnitZ()).toRotationMatrix(); }

Mat3 Skew(const Vec3& w) {
  Mat3 S;
  S << 0.0, -w[2], w[1], w[2], 0.0, -w[0], -w[1], w[0], 0.0;
  return S;
}

// Random Euler angles with |theta| <= theta_max.
Vec3 RandomEuler(std::mt19937& rng, double theta_max) {
  std::uniform_real_distribution<double> ang(-kPi, kPi), pit(-theta_max, theta_max);
  return {ang(rng), pit(rng), ang(rng)};
}

// --- A small, independent unit quaternion [w, x, y, z] (Hamilton, body -> inertial). ---
using Quat = Eigen::Vector4d;

Quat QMul(const Quat& p, const Quat& q) {
  const double pw = p[0], qw = q[0];
  const Vec3 pv = p.tail<3>(), qv = q.tail<3>();
  Quat r;
  r[0] = pw * qw - pv.dot(qv);
  r.tail<3>() = pw * qv + qw * pv + pv.cross(qv);
  return r;
}

Quat QAxis(int axis, double angle) {
  Quat q = Quat::Zero();
  q[0] = std::cos(0.5 * angle);
  q[1 + axis] = std::sin(0.5 * angle);
  return q;
}

// Rotation matrix of a unit quaternion (written out; not Eigen's).
Mat3 QToR(const Quat& q) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  Mat3 R;
  R << 1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y),
       2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
       2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y);
  return R;
}

// q_dot = 0.5 q (x) [0, w_H] for body-axis rates.
Quat QDot(const Quat& q, const Vec3& w) {
  Quat wq;
  wq << 0.0, w;
  return 0.5 * QMul(q, wq);
}

// Body rates as a smooth function of time for the kinematics tests.
Vec3 BodyRate(double t) { return {0.5 * std::sin(t), 0.3 * std::cos(2.0 * t), 0.2}; }

}  // namespace

TEST(Rotation, EulerMatchesZyxComposition) {
  std::mt19937 rng(1);
  for (int k = 0; k < 200; ++k) {
    const Vec3 e = RandomEuler(rng, 0.5 * kPi);
    const Mat3 R = tl::RotationFromEuler(e);
    // Entries are products of three rounded trig values: a few ulp of 1.
    EXPECT_LT(MaxAbs(R - Rz(e[2]) * Ry(e[1]) * Rx(e[0])), 1e-14);
    EXPECT_LT(MaxAbs(R.transpose() * R - Mat3::Identity()), 1e-14);  // same rounding argument
    EXPECT_NEAR(R.determinant(), 1.0, 1e-14);
  }
  // A known case: pure yaw of +90 deg takes body x to inertial y (east), body y to -x.
  const Mat3 R = tl::RotationFromEuler(Vec3(0.0, 0.0, 0.5 * kPi));
  EXPECT_LT((R * Vec3::UnitX() - Vec3::UnitY()).norm(), 1e-15);  // cos(pi/2) rounding, 6e-17
  EXPECT_LT((R * Vec3::UnitY() + Vec3::UnitX()).norm(), 1e-15);
  // Pitch up +30 deg: the body x axis points up, i.e. toward -z in NED.
  const Vec3 nose = tl::RotationFromEuler(Vec3(0.0, 30 * kRadPerDeg, 0.0)) * Vec3::UnitX();
  EXPECT_NEAR(nose[2], -0.5, 1e-15);  // sin(30 deg) in double: 1 ulp
}

TEST(Rotation, EulerRateMatrixInverseIsInverse) {
  std::mt19937 rng(2);
  for (int k = 0; k < 500; ++k) {
    // |theta| <= 80 deg: |Pi| <= 1/cos(80 deg) ~ 5.8, so products stay within ~10 ulp.
    const Vec3 e = RandomEuler(rng, 80 * kRadPerDeg);
    const Mat3 P = tl::EulerRateMatrix(e), Pi = tl::EulerRateMatrixInverse(e);
    EXPECT_LT(MaxAbs(Pi * P - Mat3::Identity()), 1e-13) << e.transpose();
    EXPECT_LT(MaxAbs(P * Pi - Mat3::Identity()), 1e-13) << e.transpose();
  }
}

// The defining property of Pi: d/dt R(Theta) = R [w]x when Theta_dot = Pi w. Checked by a
// central difference of R along Theta + s Pi w.
TEST(Rotation, EulerRateMatrixGivesBodyRateKinematics) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> wr(-2.0, 2.0);
  const double h = 1e-5;
  for (int k = 0; k < 100; ++k) {
    const Vec3 e = RandomEuler(rng, 70 * kRadPerDeg);
    const Vec3 w(wr(rng), wr(rng), wr(rng));
    const Vec3 ed = tl::EulerRateMatrix(e) * w;
    const Mat3 dR = (tl::RotationFromEuler(e + h * ed) - tl::RotationFromEuler(e - h * ed)) / (2 * h);
    // Central difference: truncation h^2/6 |R'''| ~ 1e-10 * |ed|^3 (|ed| < 12), rounding
    // eps/h ~ 2e-11: 1e-7 bounds both.
    EXPECT_LT(MaxAbs(dR - tl::RotationFromEuler(e) * Skew(w)), 1e-7) << e.transpose();
  }
}

TEST(Rotation, EulerRateMatrixDotMatchesFiniteDifferenceAlongTrajectory) {
  // A smooth Euler trajectory with a large pitch excursion (max 1.2 rad).
  auto theta = [](double t) {
    return Vec3(0.8 * std::sin(1.3 * t), 1.2 * std::sin(0.7 * t + 0.3), 2.0 * std::cos(0.5 * t));
  };
  auto theta_dot = [](double t) {
    return Vec3(0.8 * 1.3 * std::cos(1.3 * t), 1.2 * 0.7 * std::cos(0.7 * t + 0.3),
                -2.0 * 0.5 * std::sin(0.5 * t));
  };
  const double h = 1e-5;
  for (double t = 0.0; t <= 10.0; t += 0.25) {
    const Mat3 fd = (tl::EulerRateMatrix(theta(t + h)) - tl::EulerRateMatrix(theta(t - h))) / (2 * h);
    const Mat3 an = tl::EulerRateMatrixDot(theta(t), theta_dot(t));
    // Truncation h^2/6 |Pi'''|: at |theta| <= 1.2 rad sec^4 <= 56, so < 1e-8; rounding
    // eps |Pi|/h ~ 1e-10. 1e-7 is ten times the larger.
    EXPECT_LT(MaxAbs(fd - an), 1e-7) << "t = " << t;
  }
}

TEST(Rotation, EulerKinematicsAgreeWithQuaternionIntegration) {
  const Vec3 e0(0.1, -0.2, 0.3);
  Vec3 e = e0;
  // q0 = qz(psi) qy(theta) qx(phi), same ZYX convention built independently.
  Quat q = QMul(QMul(QAxis(2, e0[2]), QAxis(1, e0[1])), QAxis(0, e0[0]));
  ASSERT_LT(MaxAbs(QToR(q) - tl::RotationFromEuler(e0)), 1e-15);  // same rounding as above

  auto fe = [](double t, const Vec3& x) -> Vec3 { return tl::EulerRateMatrix(x) * BodyRate(t); };
  auto fq = [](double t, const Quat& x) -> Quat { return QDot(x, BodyRate(t)); };
  const double dt = 1e-3;
  const int n = 10000;  // 10 s
  double max_theta = 0.0, max_err = 0.0;
  for (int i = 0; i < n; ++i) {
    const double t = i * dt;
    const Vec3 k1 = fe(t, e), k2 = fe(t + dt / 2, e + dt / 2 * k1), k3 = fe(t + dt / 2, e + dt / 2 * k2),
               k4 = fe(t + dt, e + dt * k3);
    e += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    const Quat j1 = fq(t, q), j2 = fq(t + dt / 2, q + dt / 2 * j1), j3 = fq(t + dt / 2, q + dt / 2 * j2),
               j4 = fq(t + dt, q + dt * j3);
    q += dt / 6 * (j1 + 2 * j2 + 2 * j3 + j4);
    max_theta = std::max(max_theta, std::abs(e[1]));
    max_err = std::max(max_err, MaxAbs(tl::RotationFromEuler(e) - QToR(q.normalized())));
  }
  // The Euler integration is only valid away from theta = +-90 deg: check it stayed so.
  EXPECT_LT(max_theta, 60 * kRadPerDeg);
  // The trajectory must actually rotate a lot, else the comparison is weak.
  EXPECT_GT(MaxAbs(tl::RotationFromEuler(e) - tl::RotationFromEuler(e0)), 0.5);
  // Both are RK4 at dt = 1e-3 with |w| <= 0.6 rad/s: global truncation ~ T dt^4 |w|^5 ~ 1e-12,
  // rounding over 1e4 steps ~ 1e-12; 1e-9 leaves a margin of 1000 yet catches any error
  // in Pi or the convention (which would show at order |w| T ~ 1).
  EXPECT_LT(max_err, 1e-9);
  // RK4 does not keep |q| = 1 exactly; its drift is of the truncation order.
  EXPECT_NEAR(q.norm(), 1.0, 1e-10);
}

TEST(Rotation, WrapAngle) {
  // remainder() is exact; adding 2 pi rounds once: 1 ulp of pi.
  EXPECT_NEAR(tl::WrapAngle(0.0), 0.0, 0.0);
  EXPECT_NEAR(tl::WrapAngle(3 * kPi / 2), -kPi / 2, 1e-15);
  EXPECT_NEAR(tl::WrapAngle(-3 * kPi / 2), kPi / 2, 1e-15);
  EXPECT_NEAR(tl::WrapAngle(kPi), kPi, 1e-15);       // (-pi, pi]: +pi stays
  EXPECT_NEAR(tl::WrapAngle(-kPi), kPi, 1e-15);      // -pi maps to +pi
  EXPECT_NEAR(tl::WrapAngle(7 * 2 * kPi + 0.25), 0.25, 1e-13);  // 14 pi: ~10 ulp of 44
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> a(-50.0, 50.0);
  for (int k = 0; k < 1000; ++k) {
    const double x = a(rng), w = tl::WrapAngle(x);
    EXPECT_GT(w, -kPi);
    EXPECT_LE(w, kPi);
    // Same angle: sin and cos agree to the rounding of |x| <= 50 (1e-14).
    EXPECT_NEAR(std::sin(w), std::sin(x), 1e-13);
    EXPECT_NEAR(std::cos(w), std::cos(x), 1e-13);
  }
}

TEST(Rotation, CableAnglesRoundTrip) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> al(-0.5 * kPi + 1e-3, 0.5 * kPi - 1e-3), be(-kPi + 1e-9, kPi);
  for (int k = 0; k < 1000; ++k) {
    const double alpha = al(rng), beta = be(rng);
    const Vec3 u = tl::UnitFromAngles(alpha, beta);
    EXPECT_NEAR(u.norm(), 1.0, 1e-15);  // sin^2 + cos^2 in double: 1 ulp
    double a2 = 0, b2 = 0;
    tl::AnglesFromUnit(u, &a2, &b2);
    // atan2 keeps full precision; beta's error grows like eps / cos(alpha) <= 2e-13.
    EXPECT_NEAR(a2, alpha, 1e-14);
    EXPECT_NEAR(b2, beta, 1e-12);
  }
  // The known layout of E12: straight down the body z axis is alpha = +90 deg.
  double a = 0, b = 0;
  tl::AnglesFromUnit(Vec3(0, 0, 1), &a, &b);
  EXPECT_NEAR(a, 0.5 * kPi, 1e-15);  // atan2(1, 0) is pi/2 to 1 ulp
  // Near the pole the elevation still resolves 1e-10 rad (no acos/asin loss).
  const Vec3 near_pole = tl::UnitFromAngles(0.5 * kPi - 1e-10, 0.7);
  tl::AnglesFromUnit(near_pole, &a, &b);
  EXPECT_NEAR(a, 0.5 * kPi - 1e-10, 1e-15);  // atan2 at full precision: 1 ulp of pi/2
  EXPECT_NEAR(b, 0.7, 1e-6);                 // beta from components of size 1e-10: eps/1e-10
  // The inverse direction: a 3-4-5 vector.
  tl::AnglesFromUnit(Vec3(0.0, -0.6, 0.8), &a, &b);
  EXPECT_NEAR(a, std::atan2(0.8, 0.6), 1e-15);
  EXPECT_NEAR(b, -0.5 * kPi, 1e-15);
}
