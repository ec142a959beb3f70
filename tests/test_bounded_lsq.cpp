// Unit tests of the bounded least-squares solvers (tl/control/bounded_lsq.h) against a
// brute-force reference: every one of the 3^N active sets (free / at lo / at hi) is
// solved in long double, the feasible candidate with the least objective is the optimum
// (the problems are strictly convex, so the optimum is one of the candidates and every
// candidate is a feasible point).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <Eigen/Core>
#include <Eigen/QR>

#include "tl/control/bounded_lsq.h"

namespace {

constexpr int M = 7, N = 4;
using MatA = Eigen::Matrix<double, M, N>;
using VecM = Eigen::Matrix<double, M, 1>;
using VecN = Eigen::Matrix<double, N, 1>;
using LMat = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
using LVec = Eigen::Matrix<long double, Eigen::Dynamic, 1>;

// Brute force over all 3^N active sets of min |A x - b|^2, lo <= x <= hi, in long double.
template <int Rows>
VecN BruteForce(const Eigen::Matrix<double, Rows, N>& A, const Eigen::Matrix<double, Rows, 1>& b,
                const VecN& lo, const VecN& hi) {
  const LMat Al = A.template cast<long double>();
  const LVec bl = b.template cast<long double>();
  long double best = std::numeric_limits<long double>::infinity();
  VecN best_x = VecN::Constant(std::numeric_limits<double>::quiet_NaN());
  int total = 1;
  for (int i = 0; i < N; ++i) total *= 3;
  for (int code = 0; code < total; ++code) {
    int state[N];
    for (int i = 0, c = code; i < N; ++i, c /= 3) state[i] = c % 3;  // 0 free, 1 lo, 2 hi
    LVec x = LVec::Zero(N);
    bool skip = false;
    std::vector<int> free;
    for (int i = 0; i < N; ++i) {
      if (state[i] == 0) {
        if (lo[i] == hi[i]) skip = true;  // a pinned variable is never free
        free.push_back(i);
      } else {
        x[i] = state[i] == 1 ? lo[i] : hi[i];
      }
    }
    if (skip) continue;
    if (!free.empty()) {
      LMat Af(Al.rows(), free.size());
      for (size_t j = 0; j < free.size(); ++j) Af.col(j) = Al.col(free[j]);
      const LVec rhs = bl - Al * x;
      const LVec z = Af.colPivHouseholderQr().solve(rhs);
      bool feasible = true;
      for (size_t j = 0; j < free.size(); ++j) {
        const int i = free[j];
        const long double slack = 1e-14L * (1.0L + std::abs(lo[i]) + std::abs(hi[i]));
        if (z[j] < lo[i] - slack || z[j] > hi[i] + slack) feasible = false;
        x[i] = z[j];
      }
      if (!feasible) continue;
    }
    const long double f = (Al * x - bl).squaredNorm();
    if (f < best) {
      best = f;
      best_x = x.cast<double>();
    }
  }
  return best_x;
}

double Objective(const MatA& A, const VecM& b, const VecN& x) { return (A * x - b).squaredNorm(); }

// KKT of the box problem at x with gradient g: g_i = 0 where free, >= 0 at lo, <= 0 at hi.
// Returns the largest violation.
double KktViolation(const VecN& g, const VecN& x, const VecN& lo, const VecN& hi) {
  double worst = 0.0;
  for (int i = 0; i < N; ++i) {
    if (lo[i] == hi[i]) continue;  // pinned: any multiplier
    if (x[i] == lo[i]) worst = std::max(worst, -g[i]);
    else if (x[i] == hi[i]) worst = std::max(worst, g[i]);
    else worst = std::max(worst, std::abs(g[i]));
  }
  return worst;
}

enum class Kind { kInside, kRandomBox, kAllOutside, kPinned };

struct Problem {
  MatA A;
  VecM b;
  VecN lo, hi, x0;
};

Problem MakeProblem(std::mt19937& rng, Kind kind) {
  std::normal_distribution<double> G(0.0, 1.0);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  Problem p;
  for (int i = 0; i < M; ++i) {
    for (int j = 0; j < N; ++j) p.A(i, j) = G(rng);
    p.b[i] = 3.0 * G(rng);
  }
  const VecN x_ls = p.A.colPivHouseholderQr().solve(p.b);
  for (int i = 0; i < N; ++i) {
    switch (kind) {
      case Kind::kInside:  // the unconstrained optimum strictly inside
        p.lo[i] = x_ls[i] - 0.1 - U(rng);
        p.hi[i] = x_ls[i] + 0.1 + U(rng);
        break;
      case Kind::kRandomBox:  // some bounds active, some not
      case Kind::kPinned:
        p.lo[i] = -0.05 - U(rng);
        p.hi[i] = 0.05 + U(rng);
        break;
      case Kind::kAllOutside:  // a small box away from the optimum on one side or the other
        if (U(rng) < 0.5) {
          p.lo[i] = x_ls[i] + 0.5 + U(rng);
          p.hi[i] = p.lo[i] + 0.2;
        } else {
          p.hi[i] = x_ls[i] - 0.5 - U(rng);
          p.lo[i] = p.hi[i] - 0.2;
        }
        break;
    }
  }
  if (kind == Kind::kPinned) {
    const int i = static_cast<int>(U(rng) * N) % N;
    p.lo[i] = p.hi[i] = 0.5 * (p.lo[i] + p.hi[i]);
  }
  // Warm start: a third at zero, a third inside the box, a third outside (clamped on entry).
  const double w = U(rng);
  for (int i = 0; i < N; ++i) {
    p.x0[i] = w < 1.0 / 3 ? 0.0 : w < 2.0 / 3 ? p.lo[i] + U(rng) * (p.hi[i] - p.lo[i]) : 5.0 * G(rng);
  }
  return p;
}

void CheckAgainstBruteForce(Kind kind, int seed, int count) {
  std::mt19937 rng(seed);
  int active_seen = 0;
  for (int k = 0; k < count; ++k) {
    const Problem p = MakeProblem(rng, kind);
    VecN x = p.x0;
    const tl::BoxLsqResult res = tl::SolveBoxLsq<M, N>(p.A, p.b, p.lo, p.hi, &x);
    EXPECT_TRUE(res.converged) << "problem " << k << " iterations " << res.iterations;
    // Feasible by construction (clamped / set exactly onto bounds): no tolerance.
    for (int i = 0; i < N; ++i) {
      EXPECT_GE(x[i], p.lo[i]) << k;
      EXPECT_LE(x[i], p.hi[i]) << k;
      if (x[i] == p.lo[i] || x[i] == p.hi[i]) ++active_seen;
    }
    const VecN xb = BruteForce<M>(p.A, p.b, p.lo, p.hi);
    ASSERT_TRUE(xb.allFinite());
    // Gaussian 7x4 problems: cond(A) rarely above ~30, |x| ~ 1, so the double solve is
    // good to ~1e-14; 1e-9 (the bound) is loose on that and tight on any wrong
    // active set (which moves x by O(0.01-1)).
    EXPECT_LT((x - xb).cwiseAbs().maxCoeff(), 1e-9) << "problem " << k << "\n" << x.transpose()
                                                    << "\n" << xb.transpose();
    // Not worse than the optimum: the gap is second order in |x - xb| (<= 1e-18 |A|^2) plus
    // rounding of the objective (~1e-15 relative); 1e-12 relative is loose on both.
    EXPECT_LE(Objective(p.A, p.b, x), Objective(p.A, p.b, xb) * (1 + 1e-12) + 1e-15);
    const VecN g = p.A.transpose() * (p.A * x - p.b);
    // Gradient entries of |A|^2 |x| + |A||b| ~ 30 are computed to ~1e-14: 1e-9 is the issue's.
    EXPECT_LT(KktViolation(g, x, p.lo, p.hi), 1e-9) << "problem " << k;
    if (kind == Kind::kInside) {
      // Inside: exactly the plain least-squares solution, all variables free.
      const VecN x_ls = p.A.colPivHouseholderQr().solve(p.b);
      EXPECT_LT((x - x_ls).cwiseAbs().maxCoeff(), 1e-12) << k;  // two QR solves, cond <~ 30
      EXPECT_LT(g.cwiseAbs().maxCoeff(), 1e-9);
    }
    if (kind == Kind::kAllOutside) {
      // With no bound active x would be an interior stationary point, i.e. the unconstrained
      // optimum, which lies >= 0.5 outside the box: at least one bound must be active.
      int n_at = 0;
      for (int i = 0; i < N; ++i) n_at += (x[i] == p.lo[i] || x[i] == p.hi[i]);
      EXPECT_GE(n_at, 1) << k;
    }
  }
  if (kind != Kind::kInside) {
    EXPECT_GT(active_seen, count / 2);  // the bounds really mattered
  }
}

}  // namespace

TEST(BoxLsq, UnconstrainedOptimumInside) { CheckAgainstBruteForce(Kind::kInside, 31, 100); }
TEST(BoxLsq, RandomBoxes) { CheckAgainstBruteForce(Kind::kRandomBox, 32, 100); }
TEST(BoxLsq, OptimumOutsideTheBox) { CheckAgainstBruteForce(Kind::kAllOutside, 33, 100); }
TEST(BoxLsq, PinnedVariable) { CheckAgainstBruteForce(Kind::kPinned, 34, 100); }

// A hand-checkable case: A = I (4x4 part), b = (2, -2, 0.5, 0): the solution is b clamped
// into [-1, 1]^4, with the multipliers showing on the clamped variables.
TEST(BoxLsq, IdentityIsClamp) {
  MatA A = MatA::Zero();
  A.topRows<N>().setIdentity();
  VecM b = VecM::Zero();
  b.head<N>() << 2.0, -2.0, 0.5, 0.0;
  const VecN lo = VecN::Constant(-1.0), hi = VecN::Constant(1.0);
  VecN x = VecN::Zero();
  const tl::BoxLsqResult res = tl::SolveBoxLsq<M, N>(A, b, lo, hi, &x);
  EXPECT_TRUE(res.converged);
  EXPECT_EQ(x[0], 1.0);   // set exactly onto the bound
  EXPECT_EQ(x[1], -1.0);
  EXPECT_NEAR(x[2], 0.5, 1e-15);  // one QR solve of an identity column: 1 ulp
  EXPECT_NEAR(x[3], 0.0, 1e-15);
}

// The penalised form used by the HLC, min rho |J x - r|^2 + |W (x - p)|^2, with the HLC's
// scalings (rho = 1e6, W = diag(1, 1, 1, 1e-3), moment columns like its scaled Jacobian),
// against the brute force of the stacked problem [sqrt(rho) J; W] x ~ [sqrt(rho) r; W p]
// in long double. As a control, the dense SolveBoxLsq on the same stacked problem in double
// must reach the same tolerance: that shows the tolerance is what the problem's
// conditioning allows, not a wish.
namespace {

struct PenalizedStats {
  int min_free = N, max_free = 0;
};

// tension_rp scales the tension column's roll/pitch entries (0: cable along body z, where
// the tension acts on yaw only); y_box, when > 0, makes the y_d box that narrow.
PenalizedStats CheckPenalized(int seed, double box_min, double box_spread, double pref_scale,
                              double target_scale, double tension_rp = 1.0, double y_box = 0.0) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> G(0.0, 1.0);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const double rho = 1e6;
  const VecN w(1.0, 1.0, 1.0, 1e-3);
  PenalizedStats st;
  for (int k = 0; k < 100; ++k) {
    Eigen::Matrix<double, 3, N> J;
    // Like the HLC's scaled Jacobian (moment / 10 N m per m, per 100 N, per 0.1 of pedal):
    // set-points strong on roll and pitch (K kp ~ 1600 N m/m), weak on yaw (via dcol), tension
    // weak, pedal on yaw only (Izz Nped ~ -1030 per unit).
    for (int i = 0; i < 3; ++i) {
      J(i, 0) = (i == 2 ? 1 : 100) * G(rng);
      J(i, 1) = (i == 2 ? 1 : 100) * G(rng);
      J(i, 2) = (i == 2 ? 1.0 : tension_rp) * G(rng);
      J(i, 3) = i == 2 ? -10 + G(rng) : 0.0;
    }
    const Eigen::Vector3d r = target_scale * Eigen::Vector3d(20 * G(rng), 20 * G(rng), 5 * G(rng));
    const VecN p = pref_scale * VecN(G(rng), G(rng), G(rng), G(rng));
    VecN lo, hi;
    for (int i = 0; i < N; ++i) {
      lo[i] = -box_min - box_spread * U(rng);
      hi[i] = box_min + box_spread * U(rng);
    }
    if (y_box > 0.0) {
      lo[1] = -y_box;
      hi[1] = y_box;
    }
    VecN x = VecN::Zero();
    const tl::BoxLsqResult res = tl::SolvePenalizedBoxLsq<3, N>(J, r, w, p, rho, lo, hi, &x);
    EXPECT_TRUE(res.converged) << k;
    for (int i = 0; i < N; ++i) {
      EXPECT_GE(x[i], lo[i]);
      EXPECT_LE(x[i], hi[i]);
    }
    Eigen::Matrix<double, 3 + N, N> S;
    Eigen::Matrix<double, 3 + N, 1> s;
    S.topRows<3>() = std::sqrt(rho) * J;
    S.bottomRows<N>() = w.asDiagonal();
    s.head<3>() = std::sqrt(rho) * r;
    s.tail<N>() = w.cwiseProduct(p);
    const VecN xb = BruteForce<3 + N>(S, s, lo, hi);
    EXPECT_TRUE(xb.allFinite());
    if (!xb.allFinite()) continue;
    int nfree = 0;
    for (int i = 0; i < N; ++i) nfree += xb[i] > lo[i] && xb[i] < hi[i];
    st.min_free = std::min(st.min_free, nfree);
    st.max_free = std::max(st.max_free, nfree);
    VecN xd = VecN::Zero();
    EXPECT_TRUE((tl::SolveBoxLsq<3 + N, N>(S, s, lo, hi, &xd).converged));
    // |x| <= ~2. The brute force in long double is good to ~1e-12 (condition of the stacked
    // matrix <= ~1e8, eps 1e-19); the dense double QR solve (the control) reaches ~1e-15 on
    // well-posed free sets and ~1e-9 on rank-deficient ones (the weak directions are then
    // fixed by the preference alone, weight down to 1e-3 against 1e5). The bound is the
    // issue's 1e-9, or 100 times the control's own error where the problem is that badly
    // conditioned: a backward-stable solver's error shows the conditioning.
    const double e_ctrl = (xd - xb).cwiseAbs().maxCoeff();
    EXPECT_LT(e_ctrl, 1e-8) << "control, problem " << k;
    const double tol = std::max(1e-9, 100 * e_ctrl);
    EXPECT_LT((x - xb).cwiseAbs().maxCoeff(), tol)
        << "problem " << k << " (" << nfree << " free of " << N << ", K = 3 moment rows)\n"
        << " penalized " << x.transpose() << "\n brute     " << xb.transpose();
    // KKT in long double, relative to the Hessian's scale H |x| (H = |rho J^T J + W^2|
    // ~ 1e10): the exactly rounded solution has a gradient error ~ eps H |x| ~ 1e-6, so
    // an absolute bound is meaningless; 1e-9 H (1 + |x|) allows 10^7 times that rounding.
    const Eigen::Matrix<long double, N, 1> xl = x.cast<long double>();
    const Eigen::Matrix<long double, 3, N> Jl = J.cast<long double>();
    const Eigen::Matrix<long double, N, 1> wl = w.cast<long double>();
    const Eigen::Matrix<long double, N, 1> gl =
        (long double)rho * Jl.transpose() * (Jl * xl - r.cast<long double>()) +
        wl.cwiseProduct(wl).cwiseProduct(xl - p.cast<long double>());
    const double H = (rho * J.transpose() * J + Eigen::Matrix4d(w.cwiseProduct(w).asDiagonal())).norm();
    EXPECT_LT(KktViolation(gl.cast<double>(), x, lo, hi),
              std::max(1e-9, 100 * e_ctrl) * H * (1 + x.cwiseAbs().maxCoeff()))
        << "problem " << k << " (" << nfree << " free)";
  }
  return st;
}

}  // namespace

// Wide boxes, preferences well inside, small targets: the moment is reachable, at least
// K = 3 variables are free.
TEST(BoxLsq, PenalizedMatchesBruteForceWhenMomentReachable) {
  const PenalizedStats st = CheckPenalized(35, 1.0, 1.0, 0.2, 0.1);
  EXPECT_GE(st.min_free, 3);  // the regime this test is about
}

// Narrow boxes: the moment is unreachable, fewer than K = 3 variables are free. There the
// Woodbury matrix S = J_F W_F^-2 J_F^T + I/rho is rank-deficient but for I/rho (condition
// ~ rho |J|^2 / w^2 ~ 1e10) and the closed form lost ~7 digits (errors up to 4e-7 here;
// 59 of these 100 problems failed before 77b05b8 switched such free sets to a stacked QR).
TEST(BoxLsq, PenalizedMatchesBruteForceWhenMomentUnreachable) {
  const PenalizedStats st = CheckPenalized(36, 0.02, 0.3, 1.0, 1.0);
  EXPECT_LE(st.min_free, 2);  // the regime this test is about
}

// K = 3 or more free variables whose columns barely span the moment rows: the cable close
// to the body z axis (tension acts on roll and pitch 1e-6 as much as on yaw; the pedal acts
// on yaw only) and y_d held at a narrow bound leave {x_d, F, dped} free with J_F of rank
// nearly 2. S is then nearly as singular as above although nfree >= K, and the closed
// form loses digits the stacked QR (the control) keeps.
TEST(BoxLsq, PenalizedMatchesBruteForceWithNearlyRankDeficientFreeColumns) {
  const PenalizedStats st = CheckPenalized(37, 2.0, 1.0, 0.2, 1.0, /*tension_rp=*/1e-6, /*y_box=*/1e-3);
  EXPECT_GE(st.max_free, 3);  // the regime this test is about
}

// With a moderate rho the two entry points are the same problem and must agree.
TEST(BoxLsq, PenalizedEqualsDenseOnStackedProblem) {
  std::mt19937 rng(36);
  std::normal_distribution<double> G(0.0, 1.0);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  for (int k = 0; k < 100; ++k) {
    Eigen::Matrix<double, 3, N> J;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < N; ++j) J(i, j) = G(rng);
    const Eigen::Vector3d r(G(rng), G(rng), G(rng));
    const VecN p(G(rng), G(rng), G(rng), G(rng));
    const VecN w(0.5 + U(rng), 0.5 + U(rng), 0.5 + U(rng), 0.5 + U(rng));
    const double rho = 10.0;
    VecN lo, hi;
    for (int i = 0; i < N; ++i) {
      lo[i] = -0.05 - U(rng);
      hi[i] = 0.05 + U(rng);
    }
    VecN x1 = VecN::Zero(), x2 = VecN::Zero();
    EXPECT_TRUE((tl::SolvePenalizedBoxLsq<3, N>(J, r, w, p, rho, lo, hi, &x1).converged));
    MatA S;
    VecM s;
    S.topRows<3>() = std::sqrt(rho) * J;
    S.bottomRows<N>() = w.asDiagonal();
    s.head<3>() = std::sqrt(rho) * r;
    s.tail<N>() = w.cwiseProduct(p);
    EXPECT_TRUE((tl::SolveBoxLsq<M, N>(S, s, lo, hi, &x2).converged));
    // Well conditioned (w >= 0.5, rho = 10): both solves to ~1e-14.
    EXPECT_LT((x1 - x2).cwiseAbs().maxCoeff(), 1e-10) << k;
  }
}
