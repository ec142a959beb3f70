// Skid-deck contact (issue 14, part 3; docs/contact.md): the force is zero above the deck
// and repels below it, never pulls; a helicopter resting on a static deck settles at the
// static sink m g / (4 k) and stays; friction holds it on a deck tilted less than atan(mu)
// and lets it slide at g (sin - mu cos) above; a drop onto the deck without damping or
// friction bounces back to its height, to an error that falls with the sub-step.
#include <cmath>
#include <cstdio>
#include <numbers>

#include <gtest/gtest.h>

#include "tl/plant/contact.h"
#include "tl/plant/plant.h"
#include "tl/ship/deck_motion.h"
#include "tl/sim/metrics.h"

namespace {

// The truth plant with the skids on, the cable ideal and slack (the rotor off: zero inputs).
tl::PlantParams ContactPlant(int substeps) {
  tl::PlantParams p;
  p.contact.enabled = true;
  p.substeps = substeps;
  return p;
}

// The helicopter's Table I without its aerodynamics: mass, inertia and gravity alone, so that
// the contact is the only other force and the closed forms are exact.
void NoAerodynamics(tl::HelicopterParams* h) {
  const tl::HelicopterParams keep = *h;
  for (const tl::NamedParam& np : tl::HelicopterParamTable()) h->*np.member = 0.0;
  h->m = keep.m;
  h->Ixx = keep.Ixx;
  h->Iyy = keep.Iyy;
  h->Izz = keep.Izz;
  h->g_mps2 = keep.g_mps2;
  h->tau_f = keep.tau_f;
  h->tau_s = keep.tau_s;
}

// A deck held at roll or pitch angle_rad (a multisine term of zero frequency), the anchor at
// the origin.
tl::DeckMotionParams TiltedDeck(tl::DeckDof dof, double angle_rad) {
  tl::DeckMotionParams d;
  d.kind = tl::DeckKind::kMultisine;
  d.terms[dof].push_back({angle_rad, 0.0, std::numbers::pi / 2});
  return d;
}

// The helicopter at the deck's attitude, its skids clearance_m above the deck's plane
// (over the anchor), at rest; its stick anchors under the skids.
struct Start {
  tl::StateVec x;
  tl::ExtraVec e;
};
Start AtRestOver(const tl::PlantParams& p, const tl::DeckMotionParams& deck, double clearance_m) {
  const tl::DeckState d = tl::DeckAt(deck, 0.0);
  const tl::DeckSurface s = tl::DeckSurfaceOf(d);
  Start st;
  st.x.setZero();
  st.x.segment<3>(tl::idx::kEuler) = d.euler_rad;
  st.x.segment<3>(tl::idx::kPos) = s.p_NS_N - s.R_NS * tl::Vec3(0.0, 0.0, p.contact.height_m + clearance_m);
  st.e = tl::ExtraStatesHeldBy(p, st.x, s.p_NS_N, 0.0, 0.0, 0.0, &s);
  return st;
}

// Steps the plant from st over t0_s..t1_s at ticks of dt_s with zero inputs; false on a
// non-ok status. f (may be empty) sees the state and the contact after each tick.
template <typename F>
bool StepFor(const tl::PlantParams& p, const tl::DeckMotionParams& deck, double dt_s, double t0_s, double t1_s,
             Start* st, F&& f) {
  const long n = std::lround((t1_s - t0_s) / dt_s);
  for (long k = 0; k < n; ++k) {
    tl::PlantOutputs po;
    if (tl::TruthRk4Step(p, deck, t0_s + k * dt_s, dt_s, tl::Inputs{}, &st->x, &st->e, &po) != tl::PlantStatus::kOk) {
      return false;
    }
    f(st->x, po.contact);
  }
  return true;
}
bool StepFor(const tl::PlantParams& p, const tl::DeckMotionParams& deck, double dt_s, double t0_s, double t1_s,
             Start* st) {
  return StepFor(p, deck, dt_s, t0_s, t1_s, st, [](const tl::StateVec&, const tl::SkidContactResult&) {});
}

TEST(Contact, IsZeroAboveTheDeckRepelsBelowItAndNeverPulls) {
  // A level helicopter over a deck rolled 10 deg: the skids' depth along the deck's normal.
  const tl::SkidContactParams p = ContactPlant(1).contact;
  const tl::DeckSurface s = tl::DeckSurfaceOf(tl::DeckAt(TiltedDeck(tl::kRoll, 10.0 * std::numbers::pi / 180), 0.0));
  const tl::Mat3 R_NH = s.R_NS;  // the helicopter at the deck's attitude
  const tl::Vec3 n_N = s.R_NS.col(2);
  const tl::StickAnchors anchors = tl::StickAnchors::Zero();
  const auto at = [&](double depth_m, double sink_rate_mps) {
    const tl::Vec3 p_NH_N = s.p_NS_N - n_N * (p.height_m - depth_m);
    const tl::Vec3 v_NH_H = R_NH.transpose() * (n_N * sink_rate_mps);
    tl::StickAnchors a = anchors;
    tl::SlipStickAnchors(p, p_NH_N, R_NH, s, tl::SkidContactResult{}, &a);  // anchors under the points
    return tl::SkidContact(p, p_NH_N, R_NH, v_NH_H, tl::Vec3::Zero(), s, a);
  };
  // Above the plane (1 mm, 1 m), even moving into it: nothing.
  for (double h : {1e-3, 1.0}) {
    const tl::SkidContactResult c = at(-h, 2.0);
    EXPECT_EQ(c.touching, 0);
    EXPECT_EQ(c.force_H.norm(), 0.0);
    EXPECT_EQ(c.moment_H.norm(), 0.0);
  }
  // 5 mm below, at rest: 4 k d along the deck's normal, out of the deck; no moment (the
  // points are symmetric about the CoM) and no friction (the springs unstretched).
  const tl::SkidContactResult c = at(5e-3, 0.0);
  EXPECT_EQ(c.touching, 4);
  const tl::Vec3 f_N = R_NH * c.force_H;
  EXPECT_NEAR(f_N.dot(-n_N), 4 * p.stiffness_N_per_m * 5e-3, 1e-9);
  EXPECT_NEAR((f_N + f_N.dot(-n_N) * n_N).norm(), 0.0, 1e-9);
  EXPECT_NEAR(c.moment_H.norm(), 0.0, 1e-9);
  // Sinking at 0.1 m/s the damper adds 4 c v; leaving faster than k d / c the force is zero,
  // not a pull.
  EXPECT_NEAR(at(5e-3, 0.1).normal_total_N, 4 * (p.stiffness_N_per_m * 5e-3 + p.damping_Ns_per_m * 0.1), 1e-9);
  const double leave_mps = -2.0 * p.stiffness_N_per_m * 5e-3 / p.damping_Ns_per_m;
  EXPECT_EQ(at(5e-3, leave_mps).normal_total_N, 0.0);
  EXPECT_EQ(at(5e-3, leave_mps).force_H.norm(), 0.0);
}

TEST(Contact, ARestingHelicopterSettlesAtTheStaticSinkAndStays) {
  // The paper's helicopter, rotor off, set down 1 cm above a static level deck: each of the
  // four points carries m g / 4, so the skids settle k-compressed by m g / (4 k) = 6.77 mm.
  const tl::PlantParams p = ContactPlant(10);
  const tl::DeckMotionParams deck;  // static
  Start st = AtRestOver(p, deck, 0.01);
  ASSERT_TRUE(StepFor(p, deck, 0.02, 0.0, 5.0, &st));
  const double sink_m = p.heli.m * p.heli.g_mps2 / (4 * p.contact.stiffness_N_per_m);
  EXPECT_NEAR(st.x[2], -p.contact.height_m + sink_m, 1e-9);
  EXPECT_LT(tl::VelH(st.x).norm() + tl::RateH(st.x).norm(), 1e-9);
  // It stays: 5 s later it has moved less than a nanometre.
  const tl::StateVec x5 = st.x;
  ASSERT_TRUE(StepFor(p, deck, 0.02, 5.0, 10.0, &st));
  EXPECT_LT((tl::PosN(st.x) - tl::PosN(x5)).norm(), 1e-9);
}

TEST(Contact, FrictionHoldsBelowAtanMuAndSlidesAtTheCoulombRateAbove) {
  // Mass, inertia and gravity alone, on a deck pitched theta; mu = 0.5 (atan mu = 26.6 deg).
  // Pitched, so that it slides along x: sliding sideways on a rolled deck the friction's
  // moment about the CoM (mu F_n at the skids, 0.6 m below it) leaves the uphill skid 7% of
  // the load, and the helicopter rocks on the downhill one (docs/contact.md).
  tl::PlantParams p = ContactPlant(10);
  NoAerodynamics(&p.heli);
  const double mu = p.contact.friction, g = p.heli.g_mps2;
  // Along the slope: the deck's x axis in N.
  const auto along = [](const tl::DeckMotionParams& d, const tl::Vec3& v) {
    return tl::DeckSurfaceOf(tl::DeckAt(d, 0.0)).R_NS.col(0).dot(v);
  };
  const auto v_N = [](const tl::StateVec& x) { return tl::Vec3(tl::RotationFromEuler(tl::Euler(x)) * tl::VelH(x)); };
  {
    // 20 deg: tan 0.36 < mu. Set down with the skids unloaded it slips 2-3 cm while the normal
    // force builds, then the stick springs take m g sin theta and it stays: once its rocking
    // has died out (10 s) it moves less than 0.1 um in the next 10 s, where sliding would go
    // tens of metres.
    const tl::DeckMotionParams deck = TiltedDeck(tl::kPitch, 20.0 * std::numbers::pi / 180);
    Start st = AtRestOver(p, deck, 0.0);
    ASSERT_TRUE(StepFor(p, deck, 0.02, 0.0, 10.0, &st));
    const tl::Vec3 p10 = tl::PosN(st.x);
    ASSERT_TRUE(StepFor(p, deck, 0.02, 10.0, 20.0, &st));
    EXPECT_LT((tl::PosN(st.x) - p10).norm(), 1e-7);
    EXPECT_LT(std::abs(along(deck, tl::PosN(st.x))), 0.05);
  }
  {
    // 30 deg: tan 0.58 > mu. It slides down the slope at g (sin theta - mu cos theta) =
    // 0.657 m/s^2: once the sliding is steady the friction is mu F_n and F_n = m g cos theta.
    // Measured over 2..6 s from the velocity in N, to 1e-6 of it.
    const double theta = 30.0 * std::numbers::pi / 180;
    const tl::DeckMotionParams deck = TiltedDeck(tl::kPitch, theta);
    Start st = AtRestOver(p, deck, 0.0);
    ASSERT_TRUE(StepFor(p, deck, 0.02, 0.0, 2.0, &st));
    const double v2 = along(deck, v_N(st.x));
    double normal_N = 0.0;
    ASSERT_TRUE(StepFor(p, deck, 0.02, 2.0, 6.0, &st,
                        [&](const tl::StateVec&, const tl::SkidContactResult& c) { normal_N = c.normal_total_N; }));
    const double a = -(along(deck, v_N(st.x)) - v2) / 4.0;  // down the slope: -x
    const double expected = g * (std::sin(theta) - mu * std::cos(theta));
    EXPECT_NEAR(a, expected, 1e-6 * expected);
    EXPECT_NEAR(normal_N, p.heli.m * g * std::cos(theta), 1e-6 * p.heli.m * g);
  }
}

TEST(Contact, ADropWithoutLossesKeepsItsEnergyToAnErrorThatFallsWithTheSubStep) {
  // Mass, inertia and gravity, the skids elastic (no damping, no friction): dropped from
  // 10 cm onto a static deck it meets it at 1.4 m/s and bounces. Its energy (kinetic, the
  // height's, the springs' 1/2 k d^2) is conserved; what moves it is the integrator's error,
  // which the contact's kink (the force's slope jumps from 0 to k at first touch) keeps from
  // RK4's fourth order. Over 1.5 s at a 20 ms tick: sub-steps of 5, 1.25 and 0.3125 ms.
  tl::PlantParams p = ContactPlant(1);
  NoAerodynamics(&p.heli);
  p.contact.damping_Ns_per_m = 0.0;
  p.contact.friction = 0.0;
  const tl::DeckMotionParams deck;
  const tl::HelicopterParams& h = p.heli;
  const auto energy = [&](const tl::StateVec& x, const tl::SkidContactResult& c) {
    const tl::Vec3 w = tl::RateH(x);
    double e = 0.5 * h.m * tl::VelH(x).squaredNorm() - h.m * h.g_mps2 * x[2] +
               0.5 * (h.Ixx * w[0] * w[0] + h.Iyy * w[1] * w[1] + h.Izz * w[2] * w[2]);
    for (double d : c.depth_m) e += d > 0.0 ? 0.5 * p.contact.stiffness_N_per_m * d * d : 0.0;
    return e;
  };
  const auto drift = [&](int substeps) {
    p.substeps = substeps;
    Start st = AtRestOver(p, deck, 0.1);
    const double e0 = energy(st.x, tl::SkidContactResult{});
    double worst = 0.0;
    int touches = 0, was = 0;
    EXPECT_TRUE(StepFor(p, deck, 0.02, 0.0, 1.5, &st, [&](const tl::StateVec& x, const tl::SkidContactResult& c) {
      worst = std::max(worst, std::abs(energy(x, c) - e0));
      touches += c.touching > 0 && was == 0;
      was = c.touching;
    }));
    EXPECT_GE(touches, 2);  // it bounced and came down again
    return worst / (h.m * h.g_mps2 * 0.1);  // relative to the drop's energy
  };
  const double d4 = drift(4), d16 = drift(16), d64 = drift(64);
  // Measured 2.0e-3, 3.1e-4 and 1.8e-5 of the drop's energy: order 1.4 then 2.0 (the kink's
  // step, once a touch, dominates). Asserted: a quarter step cuts the error at least 5 and
  // 10 times, and 0.3125 ms keeps it under 5e-5.
  EXPECT_LT(d16, d4 / 5.0) << d4 << " " << d16 << " " << d64;
  EXPECT_LT(d64, d16 / 10.0) << d4 << " " << d16 << " " << d64;
  EXPECT_LT(d64, 5e-5) << d4 << " " << d16 << " " << d64;
}

TEST(Contact, StepStudyOfADropOnThePapersDeck) {
  // The paper's helicopter, rotor off, dropped from 10 cm onto the paper's deck (rolling,
  // pitching and heaving at 0.5 Hz) with the default skids: the deepest sink, the peak of
  // the total normal force and the CoM's height at 2 s, stepped at h = 5 ms down to
  // 0.078 ms (a tick of h, one sub-step, so each is sampled at its own step), against
  // h = 0.0195 ms. The table is docs/contact.md's step study; asserted: from h = 1 ms down the
  // sink's error falls with h, and the errors are within 1% of the sink and the peak and 1 mm
  // of the height. (The peak's error stays near 1 N, 0.04%, below 1 ms: the stick anchors
  // slip between steps, a first-order part.)
  tl::PlantParams p = ContactPlant(1);
  const tl::DeckMotionParams deck = tl::PaperDeckMotion();
  struct Drop {
    double depth_m = 0.0, peak_N = 0.0, z_m = 0.0;
  };
  const auto drop = [&](double h_s) {
    Start st = AtRestOver(p, deck, 0.1);
    Drop d;
    EXPECT_TRUE(StepFor(p, deck, h_s, 0.0, 2.0, &st, [&](const tl::StateVec& x, const tl::SkidContactResult& c) {
      for (double dep : c.depth_m) d.depth_m = std::max(d.depth_m, dep);
      d.peak_N = std::max(d.peak_N, c.normal_total_N);
      d.z_m = x[2];
    }));
    return d;
  };
  const Drop ref = drop(2.0 / 102400);
  Drop last_err{1e9, 1e9, 1e9};
  std::printf("  h (ms)   deepest sink (mm, error)   peak force (N, error)   z at 2 s (mm, error)\n");
  for (double h_ms : {5.0, 2.5, 1.0, 0.3125, 0.078125}) {
    const Drop d = drop(h_ms * 1e-3);
    const Drop err{std::abs(d.depth_m - ref.depth_m), std::abs(d.peak_N - ref.peak_N), std::abs(d.z_m - ref.z_m)};
    std::printf("  %7.4f  %8.3f (%.1e)          %7.1f (%.1e)          %8.2f (%.1e)\n", h_ms, 1e3 * d.depth_m,
                1e3 * err.depth_m, d.peak_N, err.peak_N, 1e3 * d.z_m, 1e3 * err.z_m);
    if (h_ms <= 1.0) {
      EXPECT_LT(err.depth_m, 0.01 * ref.depth_m) << h_ms;
      EXPECT_LT(err.peak_N, 0.01 * ref.peak_N) << h_ms;
      EXPECT_LT(err.z_m, 1e-3) << h_ms;
      EXPECT_LT(err.depth_m, last_err.depth_m) << h_ms;
    }
    last_err = err;
  }
  // Dormand-Prince at 1 ms ticks (each at most one step of 1 ms, adapted within it), at two
  // tolerances: within the same 1% and 1 mm.
  p.integrator = tl::PlantIntegrator::kDopri5;
  for (double tol : {1e-6, 1e-8}) {
    p.tolerance = tol;
    const Drop d = drop(1e-3);
    const Drop err{std::abs(d.depth_m - ref.depth_m), std::abs(d.peak_N - ref.peak_N), std::abs(d.z_m - ref.z_m)};
    std::printf("  dopri5 %.0e: %8.3f (%.1e)          %7.1f (%.1e)          %8.2f (%.1e)\n", tol, 1e3 * d.depth_m,
                1e3 * err.depth_m, d.peak_N, err.peak_N, 1e3 * d.z_m, 1e3 * err.z_m);
    EXPECT_LT(err.depth_m, 0.01 * ref.depth_m) << tol;
    EXPECT_LT(err.peak_N, 0.01 * ref.peak_N) << tol;
    EXPECT_LT(err.z_m, 1e-3) << tol;
  }
}

TEST(Contact, TheFirstTouchIsScoredFromTheStateJustBeforeIt) {
  // Mass and gravity alone, dropped from 10 cm over the anchor onto a static deck, at 20 ms
  // ticks of 8 sub-steps: the first touch's start is just before the skids meet the deck
  // (within the 2.5 ms sub-step), its sink rate sqrt(2 g 0.1) = 1.40 m/s to g h, and nothing
  // else to score: no lateral speed, no mismatch, over the anchor. The skids' damping ratio
  // of 0.19 (a restitution near 0.54) bounces it: 3 touches in 0.5 s.
  tl::PlantParams p = ContactPlant(8);
  NoAerodynamics(&p.heli);
  const tl::DeckMotionParams deck;
  Start st = AtRestOver(p, deck, 0.1);
  int touches = 0;
  tl::TouchScore score;
  double touch_t = -1.0;
  for (long k = 0; k < 25; ++k) {
    tl::PlantOutputs po;
    ASSERT_EQ(tl::TruthRk4Step(p, deck, k * 0.02, 0.02, tl::Inputs{}, &st.x, &st.e, &po), tl::PlantStatus::kOk);
    if (po.touches > 0 && touches == 0) {
      touch_t = po.touch_t_s;
      score = tl::ScoreTouch(po.touch_x, tl::DeckAt(deck, po.touch_t_s));
    }
    touches += po.touches;
  }
  EXPECT_EQ(touches, 3);
  const double g = p.heli.g_mps2, t_fall = std::sqrt(2 * 0.1 / g), h = 0.02 / 8;
  EXPECT_LE(touch_t, t_fall + 1e-12);
  EXPECT_GT(touch_t, t_fall - h);
  EXPECT_NEAR(score.sink_rate_mps, std::sqrt(2 * g * 0.1), g * h);
  EXPECT_NEAR(score.lateral_speed_mps, 0.0, 1e-12);
  EXPECT_NEAR(score.roll_mismatch_rad, 0.0, 1e-12);
  EXPECT_NEAR(score.pitch_mismatch_rad, 0.0, 1e-12);
  EXPECT_NEAR(score.position_error_m, 0.0, 1e-12);
}

TEST(Contact, TheScoreIsRelativeToTheMovingDeck) {
  // A deck heaving up at 0.3 m/s (N's z down: -0.3) and rolling at 0.1 rad/s about x, level
  // now; the helicopter 0.6 m above the anchor and 0.2 m aft of it, rolled 2 deg, pitched
  // -1 deg, moving at (0.2, 0, 1.0) m/s. The deck's point under the CoM moves at
  // v_S + w x r = (0, 0.06, -0.3): relative (0.2, -0.06, 1.3), so a sink of 1.3 m/s and a
  // lateral speed of |(0.2, -0.06)|; the mismatch is its attitude; the position error 0.2 m.
  tl::DeckState d;
  d.v_NS_N = tl::Vec3(0.0, 0.0, -0.3);
  d.euler_rate_radps = tl::Vec3(0.1, 0.0, 0.0);
  tl::StateVec x = tl::StateVec::Zero();
  x.segment<3>(tl::idx::kPos) = tl::Vec3(-0.2, 0.0, -0.6);
  const double deg = std::numbers::pi / 180;
  x.segment<3>(tl::idx::kEuler) = tl::Vec3(2 * deg, -1 * deg, 0.0);
  x.segment<3>(tl::idx::kVel) = tl::RotationFromEuler(tl::Euler(x)).transpose() * tl::Vec3(0.2, 0.0, 1.0);
  const tl::TouchScore t = tl::ScoreTouch(x, d);
  EXPECT_NEAR(t.sink_rate_mps, 1.3, 1e-12);
  EXPECT_NEAR(t.lateral_speed_mps, std::hypot(0.2, 0.06), 1e-12);
  EXPECT_NEAR(t.roll_mismatch_rad, 2 * deg, 1e-15);
  EXPECT_NEAR(t.pitch_mismatch_rad, -1 * deg, 1e-15);
  EXPECT_NEAR(t.position_error_m, 0.2, 1e-12);
}

}  // namespace
