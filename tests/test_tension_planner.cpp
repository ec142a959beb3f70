// The robust formulation's tension plan (controller.robust.tension_plan,
// tl/control/tension_planner.h): the tracking dynamics it plans on are the HLC's own solve
// at a held tension, its box-bounded quadratic problem is solved exactly, its plan is the
// closed form where the problem has one, and with it paper-robust's excursion falls. (That
// the autopilot plans without allocating: test_autopilot's StepsWithoutAllocating.)
#include <cmath>
#include <numbers>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "tl/common/rotation.h"
#include "tl/config/scenario.h"
#include "tl/control/bounded_lsq.h"
#include "tl/control/hlc.h"
#include "tl/control/llc.h"
#include "tl/control/tension_planner.h"
#include "tl/sim/simulator.h"

namespace tl {
namespace {

// A tilted, turning, heaving deck state away from any symmetry.
DeckState SomeDeck() {
  DeckState d;
  d.p_NS_N = Vec3(0.3, -0.2, 0.1);
  d.v_NS_N = Vec3(0.05, -0.1, 0.2);
  d.a_NS_N = Vec3(-0.1, 0.2, -0.8);
  d.euler_rad = Vec3(0.07, -0.05, 0.1);
  d.euler_rate_radps = Vec3(0.2, 0.15, -0.02);
  d.euler_acc_radps2 = Vec3(-0.5, 0.4, 0.05);
  return d;
}

// A random least-squares problem |A x - y|: each row's y (times y_scale), then its A.
template <int M, int N>
void RandomLsq(std::mt19937* gen, std::normal_distribution<double>* n01, double y_scale,
               Eigen::Matrix<double, M, N>* A, Eigen::Matrix<double, M, 1>* y) {
  for (int i = 0; i < M; ++i) {
    (*y)[i] = y_scale * (*n01)(*gen);
    for (int j = 0; j < N; ++j) (*A)(i, j) = (*n01)(*gen);
  }
}

TEST(TensionPlanner, BoxQpIsTheBoxLeastSquaresOfTheSameProblem) {
  // 1/2 x'A'Ax - (A'y)'x is |Ax - y|^2 / 2 less a constant: both active-set solvers end at
  // its one minimiser in the box, here with bounds active on both sides.
  std::mt19937 gen(7);
  std::normal_distribution<double> n01;
  constexpr int M = 12, N = 6;
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::Matrix<double, M, N> A;
    Eigen::Matrix<double, M, 1> y;
    RandomLsq<M, N>(&gen, &n01, 3.0, &A, &y);
    const Eigen::Matrix<double, N, 1> lo = Eigen::Matrix<double, N, 1>::Constant(-0.3);
    const Eigen::Matrix<double, N, 1> hi = Eigen::Matrix<double, N, 1>::Constant(0.4);
    Eigen::Matrix<double, N, 1> x_lsq = Eigen::Matrix<double, N, 1>::Zero(), x_qp = x_lsq;
    const Eigen::Matrix<double, N, N> H = A.transpose() * A;
    const Eigen::Matrix<double, N, 1> b = A.transpose() * y;
    EXPECT_TRUE((SolveBoxLsq<M, N>(A, y, lo, hi, &x_lsq).converged));
    EXPECT_TRUE((SolveBoxQp<N>(H, b, lo, hi, &x_qp).converged));
    EXPECT_LT((x_lsq - x_qp).cwiseAbs().maxCoeff(), 1e-10) << trial;
  }
}

TEST(TensionPlanner, BoxQpMeetsItsOptimalityConditionsAtThePlansSize) {
  // The plan's size, 40, with a third to a half of the box active and warm starts from a
  // point on the bounds, so that the factor is appended to and deleted from many times.
  // Checked against the conditions that define the minimiser (KKT: a free variable's
  // gradient is zero, a held one's points outward), and against the box least squares
  // of the same problem (BVLS, refactored each iteration).
  std::mt19937 gen(11);
  std::normal_distribution<double> n01;
  std::uniform_int_distribution<int> side(-1, 1);
  constexpr int M = 60, N = 40;
  int changes = 0;
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::Matrix<double, M, N> A;
    Eigen::Matrix<double, M, 1> y;
    RandomLsq<M, N>(&gen, &n01, 4.0, &A, &y);
    const Eigen::Matrix<double, N, 1> lo = Eigen::Matrix<double, N, 1>::Constant(-0.2);
    const Eigen::Matrix<double, N, 1> hi = Eigen::Matrix<double, N, 1>::Constant(0.3);
    Eigen::Matrix<double, N, 1> x_qp, x_lsq = Eigen::Matrix<double, N, 1>::Zero();
    for (int i = 0; i < N; ++i) x_qp[i] = side(gen) < 0 ? lo[i] : side(gen) > 0 ? hi[i] : 0.0;
    const Eigen::Matrix<double, N, N> H = A.transpose() * A;
    const Eigen::Matrix<double, N, 1> b = A.transpose() * y;
    const BoxLsqResult r = SolveBoxQp<N>(H, b, lo, hi, &x_qp);
    ASSERT_TRUE(r.converged) << trial;
    changes += r.iterations - 1;
    const Eigen::Matrix<double, N, 1> g = H * x_qp - b;
    const double tol = 1e-9 * (1.0 + b.cwiseAbs().maxCoeff());
    int held = 0;
    for (int i = 0; i < N; ++i) {
      if (x_qp[i] <= lo[i]) {
        EXPECT_GT(g[i], -tol) << trial << " " << i;
        ++held;
      } else if (x_qp[i] >= hi[i]) {
        EXPECT_LT(g[i], tol) << trial << " " << i;
        ++held;
      } else {
        EXPECT_LT(std::abs(g[i]), tol) << trial << " " << i;
      }
    }
    EXPECT_GE(held, N / 4) << trial;
    EXPECT_TRUE((SolveBoxLsq<M, N>(A, y, lo, hi, &x_lsq).converged));
    EXPECT_LT((x_lsq - x_qp).cwiseAbs().maxCoeff(), 1e-9) << trial;
  }
  EXPECT_GE(changes, 200);  // the updates were exercised: about 10 or more a solve
}

TEST(TensionPlanner, TrackingAccelerationIsTheHlcsSolveAtThatTension) {
  // A second formulation: the HLC's per-tick solve, the tension held at F by a stiff
  // preference, on the helicopter at the deck's attitude and rates, on the reference's
  // height, with the cable's direction from the geometry. The LLC's acceleration for its
  // set-points must be a0 + s F (exact but for the solve's rounding and the stiff
  // preference's 1e-8 N of give: 1e-6 m/s^2).
  const Scenario sc = LoadScenario("paper-robust");
  ControllerParams p = sc.controller;
  const DeckState deck = SomeDeck();
  const Eigen::Vector4d rel(0.15, -0.25, 0.1, -0.05);
  HelicopterEstimate est;
  est.euler_rad = deck.euler_rad;
  est.w_NH_H = EulerRateMatrixInverse(deck.euler_rad) * deck.euler_rate_radps;
  est.p_NH_N = Vec3(deck.p_NS_N[0] + rel[0], deck.p_NS_N[1] + rel[1], deck.p_NS_N[2] - p.h_d_m);
  est.v_NH_N = Vec3(deck.v_NS_N[0] + rel[2], deck.v_NS_N[1] + rel[3], deck.v_NS_N[2]);
  est.r_fb = 0.01;
  const Mat3 R = RotationFromEuler(est.euler_rad);
  const Vec3 l_H = R.transpose() * (deck.p_NS_N - (est.p_NH_N + R * p.model.r_HC_H)).normalized();
  CableMeasurement cable;
  AnglesFromUnit(l_H, &cable.alpha_rad, &cable.beta_rad);
  p.hlc.xy_hold.max_offset_rad = 0.0;  // the attitude law about the deck itself
  p.hlc.max_setpoint_offset_m = 100.0;
  Eigen::Vector2d a0, s;
  ASSERT_TRUE(TrackingAcceleration(p, nullptr, deck, rel, est.r_fb, &a0, &s));
  for (const double F : {20.0, 80.0, 250.0}) {
    HigherLevelController hlc(p);
    hlc.Reset(est, deck);
    const TensionPreference hold{F, 1e12};
    ASSERT_TRUE(hlc.Update(est, deck, cable, nullptr, &hold));
    ASSERT_EQ(hlc.output().status, HlcStatus::kMet);
    ASSERT_NEAR(hlc.output().tension_N, F, 1e-6);
    const Vec3 a = LlcAcceleration(p.llc, est, hlc.output().llc_ref);
    EXPECT_NEAR(a[0], a0[0] + s[0] * F, 1e-6) << F;
    EXPECT_NEAR(a[1], a0[1] + s[1] * F, 1e-6) << F;
  }
  // The tension steers x and y at this tilt: s is not negligible (m/s^2 per 100 N).
  EXPECT_GT(100.0 * s.norm(), 0.05);
}

// A deck estimator fed the paper deck's truth for 8 s (healthy), and the scenario.
struct Fed {
  Scenario s;
  DeckEstimator deck;
  long long tick = 0;
};
Fed FedPaperDeck(const std::vector<std::string>& sets, long long last_tick = 400) {
  std::vector<std::string> all = {"controller.robust.tension_plan.enabled=true"};
  all.insert(all.end(), sets.begin(), sets.end());
  Fed f{LoadScenario("paper-robust", all), DeckEstimator(DeckEstimatorParams{}), 0};
  DeckEstimatorParams dp = f.s.sensing.navigator.deck;
  f.deck = DeckEstimator(dp);
  for (f.tick = 0; f.tick <= last_tick; ++f.tick) {
    const DeckState d = DeckAt(f.s.ship, static_cast<double>(f.tick) * f.s.sim.dt_s);
    for (int c = 0; c < 3; ++c) {
      (void)f.deck.Update(static_cast<DeckChannel>(kDeckX + c), f.tick, d.p_NS_N[c]);
      (void)f.deck.Update(static_cast<DeckChannel>(kDeckRoll + c), f.tick, d.euler_rad[c]);
    }
  }
  --f.tick;
  return f;
}

HelicopterEstimate OverTheAnchor(const Fed& f, double dx_m) {
  DeckState d;
  (void)f.deck.Predict(f.tick, &d);
  HelicopterEstimate est;
  est.p_NH_N = d.p_NS_N + Vec3(dx_m, 0.0, -f.s.controller.h_d_m);
  est.v_NH_N = d.v_NS_N;
  est.euler_rad = d.euler_rad;
  return est;
}

TEST(TensionPlanner, WithoutStateCostsThePlanIsThePreferenceWithinItsBounds) {
  // weight_position = weight_velocity = weight_rate = 0: the problem is weight_pref |F -
  // tension_pref_N|^2 alone, whose minimiser is the preference clipped to [min_tension_N,
  // tension_max_N], at every knot (the preference itself lies within the limits).
  for (const double pref : {20.0, 70.0, 300.0}) {
    const Fed f = FedPaperDeck({"controller.robust.tension_plan.weight_position=0",
                                "controller.robust.tension_plan.weight_velocity=0",
                                "controller.robust.tension_plan.weight_rate=0",
                                "controller.robust.tension_plan.weight_pref=1",
                                "controller.robust.tension_plan.min_tension_N=30",
                                "controller.tension_pref_N=" + std::to_string(pref)});
    ASSERT_TRUE(f.deck.health(f.tick).healthy);
    TensionPlanner planner(f.s.controller, f.s.sim.dt_s);
    EXPECT_TRUE(std::isnan(planner.TensionAt(f.tick)));
    ASSERT_TRUE(planner.Plan(f.tick, OverTheAnchor(f, 0.1), f.deck, nullptr, 50.0));
    const double expect = std::clamp(pref, 30.0, f.s.controller.limits.tension_max_N);
    for (int k = 0; k < kPlanKnots; ++k) {
      EXPECT_NEAR(planner.TensionAt(f.tick + k * planner.knot_ticks()), expect, 1e-9) << pref << " knot " << k;
    }
    EXPECT_TRUE(std::isnan(planner.TensionAt(f.tick + kPlanKnots * planner.knot_ticks())));
  }
}

TEST(TensionPlanner, StartWhenWarmPlansBeforeTheDecksFrequenciesAreConfirmed) {
  // The deck estimator is warm once every channel has fused warmup_samples (25, 0.48 s at
  // 50 Hz) and healthy once the frequencies' hold, one period of the slowest guess (2.09 s
  // at 3 rad/s), is over as well. The plan waits for healthy unless start_when_warm
  // (paper-robust's since 2026-12-18).
  const std::string key = "controller.robust.tension_plan.start_when_warm=";
  for (const long long last : {10LL, 40LL, 120LL}) {
    const Fed f = FedPaperDeck({key + "false"}, last);
    const DeckEstimatorHealth h = f.deck.health(f.tick);
    const bool want_warm = last >= 24, want_healthy = last >= 105;
    EXPECT_EQ(h.warm, want_warm) << last;
    EXPECT_EQ(h.healthy, want_healthy) << last;
    TensionPlanner waits(f.s.controller, f.s.sim.dt_s);
    EXPECT_EQ(waits.Plan(f.tick, OverTheAnchor(f, 0.1), f.deck, nullptr, 50.0), want_healthy) << last;
    const Fed g = FedPaperDeck({key + "true"}, last);
    TensionPlanner early(g.s.controller, g.s.sim.dt_s);
    EXPECT_EQ(early.Plan(g.tick, OverTheAnchor(g, 0.1), g.deck, nullptr, 50.0), want_warm) << last;
  }
}

TEST(TensionPlanner, ItsPlanIsNoWorseThanHoldingTheTensionInItsOwnModel) {
  // The plan's predicted states (its linearisation about its rollout) against the rollout of
  // the same dynamics under the preference held, from 0.3 m off the anchor: its cost is
  // lower (it is the minimiser, and the held preference is feasible).
  const Fed f = FedPaperDeck({});
  const TensionPlanParams& t = f.s.controller.hlc.robust.tension_plan;
  TensionPlanner planner(f.s.controller, f.s.sim.dt_s);
  const HelicopterEstimate est = OverTheAnchor(f, 0.3);
  ASSERT_TRUE(planner.Plan(f.tick, est, f.deck, nullptr, f.s.controller.hlc.tension_pref_N));
  // The held preference's cost, rolled out at the plan's knots with its substeps (one or two).
  const long long kt = planner.knot_ticks();
  const long long n_sub = kt > 3 ? 2 : 1, sub = kt / n_sub;
  const double hs = static_cast<double>(sub) * f.s.sim.dt_s;
  DeckState d;
  (void)f.deck.Predict(f.tick, &d);
  Eigen::Vector4d x(est.p_NH_N[0] - d.p_NS_N[0], est.p_NH_N[1] - d.p_NS_N[1], 0.0, 0.0);
  const double F = f.s.controller.hlc.tension_pref_N;
  double held = 0.0, planned = 0.0;
  for (int k = 0; k < kPlanKnots; ++k) {
    for (long long i = 0; i < n_sub; ++i) {
      (void)f.deck.Predict(f.tick + k * kt + i * sub, &d);
      Eigen::Vector2d a0, s;
      ASSERT_TRUE(TrackingAcceleration(f.s.controller, nullptr, d, x, 0.0, &a0, &s));
      const Eigen::Vector2d a = a0 + s * F - d.a_NS_N.head<2>();
      x << x.head<2>() + hs * x.tail<2>() + 0.5 * hs * hs * a, x.tail<2>() + hs * a;
    }
    const Eigen::Vector4d& p = planner.predicted(k);
    held += t.weight_position * x.head<2>().squaredNorm() + t.weight_velocity * x.tail<2>().squaredNorm();
    planned += t.weight_position * p.head<2>().squaredNorm() + t.weight_velocity * p.tail<2>().squaredNorm();
  }
  EXPECT_LT(planned, held);
  // And the plan uses the tension: it is not the preference held.
  double spread = 0.0;
  for (int k = 0; k < kPlanKnots; ++k) spread = std::max(spread, std::abs(planner.TensionAt(f.tick + k * kt) - F));
  EXPECT_GT(spread, 10.0);
}

TEST(TensionPlanner, PredictedAtIsTheStartThenTheKnotEndsAndLinearBetween) {
  const Fed f = FedPaperDeck({});
  TensionPlanner planner(f.s.controller, f.s.sim.dt_s);
  Eigen::Vector4d p;
  EXPECT_FALSE(planner.PredictedAt(f.tick, &p));  // no plan yet
  const HelicopterEstimate est = OverTheAnchor(f, 0.3);
  ASSERT_TRUE(planner.Plan(f.tick, est, f.deck, nullptr, 50.0));
  const long long kt = planner.knot_ticks();
  ASSERT_GE(kt, 2);
  // At the plan's tick: its start, the estimate relative to the anchor.
  DeckState d;
  (void)f.deck.Predict(f.tick, &d);
  ASSERT_TRUE(planner.PredictedAt(f.tick, &p));
  EXPECT_EQ(p, Eigen::Vector4d(est.p_NH_N[0] - d.p_NS_N[0], est.p_NH_N[1] - d.p_NS_N[1],
                               est.v_NH_N[0] - d.v_NS_N[0], est.v_NH_N[1] - d.v_NS_N[1]));
  // At each knot's end its prediction, and a tick into the next knot on the line between.
  for (int k = 0; k < kPlanKnots; ++k) {
    ASSERT_TRUE(planner.PredictedAt(f.tick + (k + 1) * kt, &p));
    EXPECT_LT((p - planner.predicted(k)).norm(), 1e-15) << "knot " << k;
    if (k + 1 < kPlanKnots) {
      ASSERT_TRUE(planner.PredictedAt(f.tick + (k + 1) * kt + 1, &p));
      const Eigen::Vector4d line =
          planner.predicted(k) + (planner.predicted(k + 1) - planner.predicted(k)) / static_cast<double>(kt);
      EXPECT_LT((p - line).norm(), 1e-12) << "knot " << k;
    }
  }
  // Outside the plan: nothing.
  EXPECT_FALSE(planner.PredictedAt(f.tick - 1, &p));
  EXPECT_FALSE(planner.PredictedAt(f.tick + kPlanKnots * kt + 1, &p));
}

TEST(TensionPlanner, StateGainStartsFromThePredictionMovedTowardTheEstimate) {
  // Planned from 0.3 m off, then 10 ticks on from an estimate 0.1 m off in y: with gain g
  // the second plan starts at pr + g (s - pr), pr the first plan's prediction for its tick;
  // with gain 1 at s itself.
  const Fed f = FedPaperDeck({});
  const long long later = f.tick + 10;
  DeckState d;
  (void)f.deck.Predict(later, &d);
  HelicopterEstimate now = OverTheAnchor(f, 0.0);
  now.p_NH_N = d.p_NS_N + Vec3(0.0, 0.1, -f.s.controller.h_d_m);
  now.v_NH_N = d.v_NS_N;
  const Eigen::Vector4d s(0.0, 0.1, 0.0, 0.0);
  for (const double g : {1.0, 0.5, 0.25}) {
    TensionPlanner planner(f.s.controller, f.s.sim.dt_s);
    ASSERT_TRUE(planner.Plan(f.tick, OverTheAnchor(f, 0.3), f.deck, nullptr, 50.0));
    Eigen::Vector4d pr, start;
    ASSERT_TRUE(planner.PredictedAt(later, &pr));
    ASSERT_GT((pr - s).norm(), 0.1);  // the prediction and the estimate differ
    ASSERT_TRUE(planner.Plan(later, now, f.deck, nullptr, 50.0, g));
    ASSERT_TRUE(planner.PredictedAt(later, &start));
    const Eigen::Vector4d expect = g == 1.0 ? s : Eigen::Vector4d(pr + g * (s - pr));
    EXPECT_LT((start - expect).norm(), 1e-12) << "gain " << g;
  }
}

TEST(TensionPlanner, ItsKeysAreValidatedByName) {
  const auto error = [](const std::vector<std::string>& sets) -> std::string {
    std::vector<std::string> all = {"controller.robust.tension_plan.enabled=true"};
    all.insert(all.end(), sets.begin(), sets.end());
    try {
      const Scenario s = LoadScenario("paper-robust", all);
      TensionPlanner planner(s.controller, s.sim.dt_s);
    } catch (const std::exception& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(error({}), "");
  EXPECT_NE(error({"controller.robust.tension_plan.replan_s=3"}).find("replan_s"), std::string::npos);
  EXPECT_NE(error({"controller.robust.tension_plan.min_tension_N=500"}).find("min_tension_N"), std::string::npos);
  EXPECT_NE(error({"controller.robust.tension_plan.weight_rate=0", "controller.robust.tension_plan.weight_pref=0"})
                .find("weight_pref"),
            std::string::npos);
  EXPECT_NE(error({"controller.robust.tension_plan.weight_position=-1"}).find("weight_position"), std::string::npos);
  EXPECT_NE(error({"controller.robust.tension_plan.state_gain=0"}).find("state_gain"), std::string::npos);
  EXPECT_NE(error({"controller.robust.tension_plan.state_gain=1.5"}).find("state_gain"), std::string::npos);
  EXPECT_EQ(error({"controller.robust.tension_plan.state_gain=1"}), "");
}

// max(|x|, |y|) relative to the anchor over t >= 4 s of paper-robust (m).
double Excursion(const std::vector<std::string>& sets) {
  const RunResult r = Simulate(LoadScenario("paper-robust", sets), nullptr);
  EXPECT_TRUE(r.ok) << r.reason;
  return std::max(r.settled.max_abs_x_rel_m, r.settled.max_abs_y_rel_m);
}

TEST(TensionPlanner, WithItPaperRobustsExcursionFalls) {
  // paper-robust's case. Measured 2026-12-17: 0.189 m without the plan (the per-tick
  // solve's tension), 0.147 m with it, against a reference of 0.085 m; one run moves by
  // +-0.02 m with small changes of the plan's settings (docs/robust.md), so asserted: a
  // fall of at least 15%.
  const double without = Excursion({"controller.robust.tension_plan.enabled=false"});
  const double with = Excursion({"controller.robust.tension_plan.enabled=true"});
  EXPECT_LT(with, 0.85 * without) << with << " against " << without;
}

TEST(TensionPlanner, OnSensorsItsStateGainLowersTheExcursion) {
  // paper-measured on the robust formulation with the plan, 20 s, noise x1, scenario seeds
  // 1001 ... 1020, state_gain 1 (the estimate) against the default 0.5. Measured 2026-12-17
  // over the 100 paired seeds of studies/robust-plan-state-noise.yaml: max |y| falls by
  // 0.99 cm on average and on 82 of them. Asserted on these 20: the mean falls by >= 0.5 cm
  // (measured 0.156 against 0.169 m).
  double sum_1 = 0.0, sum_half = 0.0;
  constexpr int kSeeds = 20;
  for (int i = 0; i < kSeeds; ++i) {
    const std::string seed = "seed=" + std::to_string(1001 + i);
    for (const double g : {1.0, 0.5}) {
      const RunResult r = Simulate(LoadScenario("paper-measured", {"controller.hlc=robust",
                                                                   "controller.robust.tension_plan.enabled=true",
                                                                   "controller.robust.tension_plan.state_gain=" +
                                                                       std::to_string(g),
                                                                   seed}),
                                   nullptr);
      ASSERT_TRUE(r.ok) << r.reason;
      (g == 1.0 ? sum_1 : sum_half) += r.settled.max_abs_y_rel_m;
    }
  }
  EXPECT_LT(sum_half / kSeeds, sum_1 / kSeeds - 0.005) << sum_half / kSeeds << " against " << sum_1 / kSeeds;
}

}  // namespace
}  // namespace tl
