// Deck pose from the tether (tl/estimation/tether_geometry.h, docs/model.md E14, E15): exact
// measurements along a paper run, random poses against tl::RotationFromEuler, the two
// pitch roots, degenerate/inconsistent geometry, and a hand-computed loop closure.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>
#include <string>

#include "tl/common/rotation.h"
#include "tl/common/units.h"
#include "tl/config/scenario.h"
#include "tl/estimation/tether_geometry.h"
#include "tl/plant/plant.h"
#include "tl/sim/output.h"
#include "tl/sim/simulator.h"

namespace {

constexpr double kPi = std::numbers::pi;
using tl::kRadPerDeg;
using tl::DeckTiltStatus;
using tl::Mat3;
using tl::Vec3;

Mat3 Rx(double a) { return tl::RotationFromEuler(Vec3(a, 0.0, 0.0)); }
Mat3 Ry(double a) { return tl::RotationFromEuler(Vec3(0.0, a, 0.0)); }
Mat3 Rz(double a) { return tl::RotationFromEuler(Vec3(0.0, 0.0, a)); }

// The conventions the solver's closed form relies on, checked numerically.
TEST(TetherGeometry, SignConventionsOfRotationFromEuler) {
  const double a = 0.3, c = std::cos(a), s = std::sin(a);
  Mat3 rx, ry, rz;
  rx << 1, 0, 0, 0, c, -s, 0, s, c;
  ry << c, 0, s, 0, 1, 0, -s, 0, c;
  rz << c, -s, 0, s, c, 0, 0, 0, 1;
  // A few ulps of trig rounding.
  EXPECT_LT((Rx(a) - rx).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((Ry(a) - ry).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((Rz(a) - rz).cwiseAbs().maxCoeff(), 1e-15);
  const Vec3 e(0.1, -0.2, 0.7);
  EXPECT_LT((tl::RotationFromEuler(e) - Rz(e[2]) * Ry(e[1]) * Rx(e[0])).cwiseAbs().maxCoeff(),
            1e-15);
}

// Test 1: exact measurements along the paper run give the deck pose at every sample.
TEST(TetherGeometry, ExactMeasurementsRecoverTheDeckAlongThePaperRun) {
  const tl::Scenario s = tl::LoadScenario("paper");
  tl::MemorySink sink;
  const tl::RunResult run = tl::Simulate(s, &sink);
  ASSERT_TRUE(run.ok) << run.reason;
  ASSERT_GT(sink.rows.size(), 100u);
  const tl::HelicopterParams& heli = s.plant.heli;
  double worst_pos = 0.0, worst_roll = 0.0, worst_pitch = 0.0, worst_cond = 1.0, max_tilt = 0.0;
  double roll_prev = 0.0, pitch_prev = 0.0;
  int not_ok = 0;
  for (const tl::LogRow& row : sink.rows) {
    const Vec3 p = tl::PosN(row.x);
    const Mat3 R_NH = tl::RotationFromEuler(Vec3(tl::Euler(row.x)));
    const tl::CableGeometry cab = tl::ComputeCable(heli, p, R_NH, row.deck.p_NS_N);
    double alpha = 0.0, beta = 0.0, alpha_s = 0.0, beta_s = 0.0;
    tl::AnglesFromUnit(cab.l_H, &alpha, &beta);
    const Mat3 R_NS = tl::RotationFromEuler(row.deck.euler_rad);
    tl::AnglesFromUnit(R_NS.transpose() * R_NH * cab.l_H, &alpha_s, &beta_s);

    const Vec3 p_S = tl::DeckPositionFromTether(p, R_NH, heli.r_HC_H, cab.length_m, alpha, beta);
    worst_pos = std::max(worst_pos, (p_S - row.deck.p_NS_N).cwiseAbs().maxCoeff());

    const tl::DeckTiltResult r = tl::DeckTiltFromTether(
        R_NH, alpha, beta, alpha_s, beta_s, row.deck.euler_rad[2], roll_prev, pitch_prev);
    if (r.status != DeckTiltStatus::kOk) ++not_ok;
    worst_roll = std::max(worst_roll, std::abs(tl::WrapAngle(r.roll_rad - row.deck.euler_rad[0])));
    worst_pitch =
        std::max(worst_pitch, std::abs(tl::WrapAngle(r.pitch_rad - row.deck.euler_rad[1])));
    worst_cond = std::min(worst_cond, r.conditioning);
    max_tilt = std::max({max_tilt, std::abs(row.deck.euler_rad[0]), std::abs(row.deck.euler_rad[1])});
    roll_prev = r.roll_rad;
    pitch_prev = r.pitch_rad;
  }
  EXPECT_EQ(not_ok, 0);
  EXPECT_GT(max_tilt, 1.0 * kRadPerDeg);  // the deck does roll/pitch, so the check has content
  // The bounds; the arithmetic is a handful of products of O(10 m) terms, so the
  // position error is ~1e-15 m and the angle errors ~1e-16 rad / conditioning.
  EXPECT_LE(worst_pos, 1e-9);
  EXPECT_LE(worst_roll, 1e-9);
  EXPECT_LE(worst_pitch, 1e-9);
  std::printf("paper run, %zu samples: worst |p_S err| %.3g m, roll %.3g rad, pitch %.3g rad, "
              "min conditioning %.4f, max deck tilt %.2f deg\n",
              sink.rows.size(), worst_pos, worst_roll, worst_pitch, worst_cond, max_tilt / kRadPerDeg);
  testing::Test::RecordProperty("worst_pos_err_m", std::to_string(worst_pos));
  testing::Test::RecordProperty("worst_roll_err_rad", std::to_string(worst_roll));
  testing::Test::RecordProperty("worst_pitch_err_rad", std::to_string(worst_pitch));
}

// A random configuration: the measurements of one cable direction from both ends.
struct Pose {
  Mat3 R_NH, R_NS;
  Vec3 deck_euler;
  double alpha, beta, alpha_s, beta_s;
};

Pose RandomPose(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Pose q;
  q.R_NH = tl::RotationFromEuler(Vec3(30 * kRadPerDeg * u(rng), 30 * kRadPerDeg * u(rng), kPi * u(rng)));
  q.deck_euler = Vec3(20 * kRadPerDeg * u(rng), 20 * kRadPerDeg * u(rng), kPi * u(rng));
  q.R_NS = tl::RotationFromEuler(q.deck_euler);
  // Cable direction within 60 deg of straight down (+z in NED), uniform azimuth.
  const double tilt = 60 * kRadPerDeg * (0.5 * (u(rng) + 1.0)), az = kPi * u(rng);
  const Vec3 d_N(std::sin(tilt) * std::cos(az), std::sin(tilt) * std::sin(az), std::cos(tilt));
  tl::AnglesFromUnit(q.R_NH.transpose() * d_N, &q.alpha, &q.beta);
  tl::DeckEndAngles(q.R_NS, d_N, &q.alpha_s, &q.beta_s);
  return q;
}

// Residual of Ry(theta) Rx(phi) s = Rz(psi)^T R_NH l_hat for a returned solution.
double Residual(const Pose& q, double roll, double pitch) {
  const Vec3 n = Rz(q.deck_euler[2]).transpose() * q.R_NH * tl::UnitFromAngles(q.alpha, q.beta);
  const Vec3 s = tl::UnitFromAngles(q.alpha_s, q.beta_s);
  return (Ry(pitch) * Rx(roll) * s - n).cwiseAbs().maxCoeff();
}

// Test 2: random poses; both roots exist; "nearest previous" picks between them.
TEST(TetherGeometry, RandomPosesRecoverRollPitchAndTheOtherRootNeedsTheRightPrev) {
  std::mt19937_64 rng(20240611);
  std::uniform_real_distribution<double> jitter(-0.05, 0.05);
  double worst = 0.0, min_gap = 1e9, worst_other_residual = 0.0;
  int wrong_with_zero_prev = 0;
  const int kCases = 20000;
  for (int i = 0; i < kCases; ++i) {
    const Pose q = RandomPose(rng);
    const double phi = q.deck_euler[0], theta = q.deck_euler[1], psi = q.deck_euler[2];
    // prev within 0.05 rad of the truth; the roots are >= 0.34 rad apart here (below).
    const tl::DeckTiltResult r = tl::DeckTiltFromTether(
        q.R_NH, q.alpha, q.beta, q.alpha_s, q.beta_s, psi, phi + jitter(rng), theta + jitter(rng));
    ASSERT_EQ(r.status, DeckTiltStatus::kOk) << "case " << i;
    worst = std::max({worst, std::abs(r.roll_rad - phi), std::abs(r.pitch_rad - theta)});

    // The other root, from theta + gamma = +-delta: theta_other = -2 gamma - theta.
    const Vec3 n = Rz(psi).transpose() * q.R_NH * tl::UnitFromAngles(q.alpha, q.beta);
    const double theta_other = tl::WrapAngle(-2.0 * std::atan2(n.z(), n.x()) - theta);
    min_gap = std::min(min_gap, std::abs(tl::WrapAngle(theta_other - theta)));
    const tl::DeckTiltResult o = tl::DeckTiltFromTether(
        q.R_NH, q.alpha, q.beta, q.alpha_s, q.beta_s, psi, 0.0, theta_other);
    ASSERT_EQ(o.status, DeckTiltStatus::kOk);
    EXPECT_NEAR(o.pitch_rad, theta_other, 1e-9);
    worst_other_residual = std::max(worst_other_residual, Residual(q, o.roll_rad, o.pitch_rad));
    // A zero prev is the wrong guess whenever the other root lies nearer to 0.
    const tl::DeckTiltResult z = tl::DeckTiltFromTether(q.R_NH, q.alpha, q.beta, q.alpha_s,
                                                        q.beta_s, psi, 0.0, 0.0);
    if (std::abs(tl::WrapAngle(theta_other)) < std::abs(theta)) {
      ++wrong_with_zero_prev;
      EXPECT_NEAR(z.pitch_rad, theta_other, 1e-9);
    } else {
      EXPECT_NEAR(z.pitch_rad, theta, 1e-9);
    }
  }
  // Cable within 60 deg of down and deck pitch within 20 deg keep |m_z| >= cos 80 deg, so
  // the error is ~1e-16 / 0.17; 1e-9 is the bound.
  EXPECT_LE(worst, 1e-9);
  EXPECT_GE(min_gap, 0.34);  // 2 asin(cos 80 deg) = 0.349 rad, the analytic lower bound
  // The other root solves the same equation (residual a few ulps) but is a different deck.
  EXPECT_LE(worst_other_residual, 1e-14);
  // Here the root gap always exceeds 2 |theta|, so a zero prev never misleads (count 0);
  // the wrong-root case is built in BadPreviousPitchSelectsTheOtherRoot.
  EXPECT_EQ(wrong_with_zero_prev, 0);
  std::printf("%d random poses: worst roll/pitch err %.3g rad, min root gap %.3f rad, "
              "other-root residual %.3g, zero prev picks the other root in %d\n",
              kCases, worst, min_gap, worst_other_residual, wrong_with_zero_prev);
}

// A concrete wrong-root case: with a bad prev the solver returns the other deck attitude.
TEST(TetherGeometry, BadPreviousPitchSelectsTheOtherRoot) {
  // Level helicopter, cable straight down, deck yaw 0, deck roll 5 deg, pitch 15 deg.
  const Vec3 deck(5 * kRadPerDeg, 15 * kRadPerDeg, 0.0);
  const Vec3 d_N(0, 0, 1);
  double a = 0, b = 0, as = 0, bs = 0;
  tl::AnglesFromUnit(d_N, &a, &b);
  tl::DeckEndAngles(tl::RotationFromEuler(deck), d_N, &as, &bs);
  const tl::DeckTiltResult good = tl::DeckTiltFromTether(Mat3::Identity(), a, b, as, bs, 0.0,
                                                         0.0, 0.0);
  ASSERT_EQ(good.status, DeckTiltStatus::kOk);
  EXPECT_NEAR(good.roll_rad, deck[0], 1e-15);   // a few ulps
  EXPECT_NEAR(good.pitch_rad, deck[1], 1e-15);
  // n = [0, 0, 1], gamma = pi/2: other root -pi - theta, i.e. an upside-down deck
  // (pitch 165 deg, roll -175 deg in (-pi, pi]) that sees the cable the same way.
  const tl::DeckTiltResult bad = tl::DeckTiltFromTether(Mat3::Identity(), a, b, as, bs, 0.0,
                                                        0.0, 3.0);
  ASSERT_EQ(bad.status, DeckTiltStatus::kOk);
  EXPECT_NEAR(bad.pitch_rad, tl::WrapAngle(-kPi - deck[1]), 1e-15);
  EXPECT_NEAR(bad.roll_rad, tl::WrapAngle(deck[0] - kPi), 1e-15);
  // It solves the same equation: Ry(pitch) Rx(roll) s = n = e_z, to a few ulps.
  const Vec3 s_S = tl::UnitFromAngles(as, bs);
  EXPECT_LE((Ry(bad.pitch_rad) * Rx(bad.roll_rad) * s_S - d_N).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LE((Ry(good.pitch_rad) * Rx(good.roll_rad) * s_S - d_N).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_NEAR(good.conditioning, bad.conditioning, 1e-15);  // same |m_z| for both roots
  std::printf("prev 0: roll %.6f pitch %.6f; prev 3: roll %.6f pitch %.6f (rad)\n",
              good.roll_rad, good.pitch_rad, bad.roll_rad, bad.pitch_rad);
}

void ExpectPrevious(const tl::DeckTiltResult& r, DeckTiltStatus st, double roll, double pitch) {
  EXPECT_EQ(r.status, st) << tl::ToString(r.status);
  EXPECT_EQ(r.roll_rad, roll);  // returned unchanged, bit for bit
  EXPECT_EQ(r.pitch_rad, pitch);
  EXPECT_TRUE(std::isfinite(r.conditioning));
}

// Test 3: degenerate and inconsistent geometry is reported with the previous values.
TEST(TetherGeometry, DegenerateAndInconsistentAreReported) {
  const Mat3 I = Mat3::Identity();
  const double rp = 0.01, pp = -0.02;
  // Well conditioned reference: level deck, cable straight down: conditioning 1.
  const tl::DeckTiltResult ok = tl::DeckTiltFromTether(I, kPi / 2, 0, kPi / 2, 0, 0, rp, pp);
  EXPECT_EQ(ok.status, DeckTiltStatus::kOk);
  EXPECT_NEAR(ok.conditioning, 1.0, 1e-15);  // |m_z| = 1 up to rounding
  EXPECT_NEAR(ok.roll_rad, 0.0, 1e-15);
  EXPECT_NEAR(ok.pitch_rad, 0.0, 1e-15);

  // Cable along the deck x axis (horizontal, forward): roll undefined.
  const tl::DeckTiltResult ax = tl::DeckTiltFromTether(I, 0, 0, 0, 0, 0, rp, pp);
  ExpectPrevious(ax, DeckTiltStatus::kDegenerate, rp, pp);
  EXPECT_LE(ax.conditioning, 1e-15);
  // Cable along the pitch axis (horizontal, starboard): n_x^2 + n_z^2 = 0, pitch undefined.
  const tl::DeckTiltResult py = tl::DeckTiltFromTether(I, 0, kPi / 2, 0, kPi / 2, 0, rp, pp);
  ExpectPrevious(py, DeckTiltStatus::kDegenerate, rp, pp);
  EXPECT_LE(py.conditioning, 1e-15);
  // Same with a yawed deck: the pitch axis is then Rz(psi) e_y.
  const double psi = 0.7;
  const tl::DeckTiltResult pyy =
      tl::DeckTiltFromTether(I, 0, kPi / 2 + psi, 0, kPi / 2, psi, rp, pp);
  ExpectPrevious(pyy, DeckTiltStatus::kDegenerate, rp, pp);
  // Merging roots: cable horizontal at 45 deg, deck level: m_z = 0 for the true solution.
  const tl::DeckTiltResult mg = tl::DeckTiltFromTether(I, 0, kPi / 4, 0, kPi / 4, 0, rp, pp);
  ExpectPrevious(mg, DeckTiltStatus::kDegenerate, rp, pp);

  // Near the degeneracy the conditioning is |m_z| = sin(elevation) of a level deck: just
  // above/below the tolerance flips the status. cond^2 carries ~1e-16 of rounding from the
  // unit vectors, so cond is good to ~1e-16 / (2 cond): 3e-11 at 2e-6, 1e-10 at 5e-7.
  // The two roots are then only ~2 cond apart (0 and -4.2e-6 rad): a prev of +0.01 picks
  // the true one, a negative prev the other, which is why it is nearly degenerate.
  const tl::DeckTiltResult above = tl::DeckTiltFromTether(I, 2e-6, 0.3, 2e-6, 0.3, 0, rp, 0.01);
  EXPECT_EQ(above.status, DeckTiltStatus::kOk);
  EXPECT_NEAR(above.conditioning, 2e-6, 1e-10);
  EXPECT_NEAR(above.pitch_rad, 0.0, 1e-9);  // rounding / cond ~ 5e-11
  EXPECT_NEAR(above.roll_rad, 0.0, 1e-9);
  const tl::DeckTiltResult other = tl::DeckTiltFromTether(I, 2e-6, 0.3, 2e-6, 0.3, 0, rp, pp);
  EXPECT_NEAR(other.pitch_rad, -2.0 * std::atan2(std::sin(2e-6), std::cos(2e-6) * std::cos(0.3)),
              1e-9);
  const tl::DeckTiltResult below = tl::DeckTiltFromTether(I, 5e-7, 0.3, 5e-7, 0.3, 0, rp, pp);
  ExpectPrevious(below, DeckTiltStatus::kDegenerate, rp, pp);
  EXPECT_NEAR(below.conditioning, 5e-7, 5e-10);

  // Inconsistent: n mostly along the pitch axis (rho = cos 80 deg) but s along deck x.
  const tl::DeckTiltResult inc = tl::DeckTiltFromTether(I, 0, 80 * kRadPerDeg, 0, 0, 0, rp, pp);
  ExpectPrevious(inc, DeckTiltStatus::kInconsistent, rp, pp);
  EXPECT_EQ(inc.conditioning, 0.0);
  // Also the wrong ship heading: the deck reports "straight ahead", the helicopter sees
  // the cable to starboard with psi_S = 0.
  const tl::DeckTiltResult hd = tl::DeckTiltFromTether(I, 0.1, kPi / 2, 0.1, 0.0, 0.0, rp, pp);
  ExpectPrevious(hd, DeckTiltStatus::kInconsistent, rp, pp);

  // Non-finite input: reported, never NaN out; a NaN prev comes back as 0.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  ExpectPrevious(tl::DeckTiltFromTether(I, nan, 0, kPi / 2, 0, 0, rp, pp),
                 DeckTiltStatus::kInconsistent, rp, pp);
  const tl::DeckTiltResult np = tl::DeckTiltFromTether(I, 0, 0, 0, 0, 0, nan, nan);
  ExpectPrevious(np, DeckTiltStatus::kDegenerate, 0.0, 0.0);
}

// Test 4: E14 against hand-computed layouts.
TEST(TetherGeometry, LoopClosureMatchesHandComputedLayouts) {
  // Level at [0, 0, -2], attachment 0.5 m below the CoM, 1.5 m straight down: the origin.
  const Vec3 p1 = tl::DeckPositionFromTether(Vec3(0, 0, -2), Mat3::Identity(), Vec3(0, 0, 0.5),
                                             1.5, kPi / 2, 0.0);
  EXPECT_LE(p1.cwiseAbs().maxCoeff(), 1e-15);  // cos(pi/2) * 1.5 ~ 9e-17
  // Yawed 90 deg (body x along +y_N, east), attachment [1, 0, 0.5], 2 m forward
  // and level: [1, 2, -3] + [0, 1, 0.5] + [0, 2, 0] = [1, 5, -2.5].
  const Vec3 p2 = tl::DeckPositionFromTether(Vec3(1, 2, -3), Rz(kPi / 2), Vec3(1, 0, 0.5), 2.0,
                                             0.0, 0.0);
  EXPECT_LE((p2 - Vec3(1, 5, -2.5)).cwiseAbs().maxCoeff(), 1e-15);  // cos(pi/2) * 3 ~ 2e-16
  // DeckEndAngles inverts UnitFromAngles for a level deck.
  double as = 0, bs = 0;
  tl::DeckEndAngles(Mat3::Identity(), tl::UnitFromAngles(0.4, -1.1), &as, &bs);
  EXPECT_NEAR(as, 0.4, 1e-15);
  EXPECT_NEAR(bs, -1.1, 1e-15);
}

}  // namespace
