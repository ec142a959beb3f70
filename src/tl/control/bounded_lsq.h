// Bounded least squares for small fixed sizes by a primal active-set method
// (Lawson-Hanson / Stark-Parker BVLS). Fixed-size Eigen storage: no allocation.
//  - SolveBoxLsq:          min |A x - b|^2                          lo <= x <= hi
//  - SolveBoxQp:           min 1/2 x'H x - b'x                      lo <= x <= hi
//  - SolvePenalizedBoxLsq: min rho |J x - r|^2 + |W (x - p)|^2       lo <= x <= hi
//    (W diagonal > 0), the form of the HLC's E21 solve: a moment target J x = r held
//    with weight rho, and a preference p that picks one point of a redundant set.
#pragma once

#include <cmath>

#include <Eigen/Core>
#include <Eigen/QR>

namespace tl {

struct [[nodiscard]] BoxLsqResult {
  int iterations = 0;
  bool converged = false;  // false: iteration cap reached (x is feasible regardless)
};

// The active-set loop shared by the problems. Problem provides, for a mask of free
// variables (bound[i] == 0) and the held values in x, SolveFree(bound, x) -> minimiser
// over the free variables (held entries returned unchanged), and Gradient(x). A problem
// that keeps state across iterations (a factorisation) may also provide Start(bound, x)
// (the first free set; false: it cannot be solved), Hold(i, x) (i has just met its bound,
// at x[i]) and Release(i, x) (i has just been freed; false: it cannot be solved).
template <int N, class Problem>
BoxLsqResult ActiveSetBox(Problem&& prob, const Eigen::Matrix<double, N, 1>& lo,
                          const Eigen::Matrix<double, N, 1>& hi, Eigen::Matrix<double, N, 1>* x,
                          int max_iterations) {
  using VecN = Eigen::Matrix<double, N, 1>;
  // bound[i]: 0 free, -1 held at lo, +1 held at hi, 2 pinned (lo == hi).
  int bound[N];
  *x = x->cwiseMax(lo).cwiseMin(hi);
  for (int i = 0; i < N; ++i) {
    bound[i] = lo[i] >= hi[i] ? 2 : (*x)[i] <= lo[i] ? -1 : (*x)[i] >= hi[i] ? 1 : 0;
  }
  BoxLsqResult res;
  if constexpr (requires { prob.Start(bound, *x); }) {
    if (!prob.Start(bound, *x)) return res;
  }
  for (res.iterations = 1; res.iterations <= max_iterations; ++res.iterations) {
    const VecN z = prob.SolveFree(bound, *x);
    // Step toward z, stopping at the first bound that a free variable meets.
    double step = 1.0;
    int blocking = -1;
    for (int i = 0; i < N; ++i) {
      if (bound[i] != 0) continue;
      const double d = z[i] - (*x)[i];
      if (z[i] > hi[i] && d > 0.0 && (hi[i] - (*x)[i]) / d < step) {
        step = (hi[i] - (*x)[i]) / d;
        blocking = i;
      } else if (z[i] < lo[i] && d < 0.0 && (lo[i] - (*x)[i]) / d < step) {
        step = (lo[i] - (*x)[i]) / d;
        blocking = i;
      }
    }
    for (int i = 0; i < N; ++i) {
      if (bound[i] == 0) (*x)[i] += step * (z[i] - (*x)[i]);
    }
    if (blocking >= 0) {
      (*x)[blocking] = z[blocking] > hi[blocking] ? hi[blocking] : lo[blocking];
      bound[blocking] = z[blocking] > hi[blocking] ? 1 : -1;
      if constexpr (requires { prob.Hold(blocking, *x); }) prob.Hold(blocking, *x);
      continue;
    }
    // Free set optimal: release the held variable whose gradient points most inward.
    const VecN g = prob.Gradient(*x);
    const double tol = 1e-12 * (1.0 + g.cwiseAbs().maxCoeff());
    int release = -1;
    double worst = tol;
    for (int i = 0; i < N; ++i) {
      const double inward = bound[i] == -1 ? -g[i] : bound[i] == 1 ? g[i] : 0.0;
      if (inward > worst) {
        worst = inward;
        release = i;
      }
    }
    if (release < 0) {
      res.converged = true;
      return res;
    }
    bound[release] = 0;
    if constexpr (requires { prob.Release(release, *x); }) {
      if (!prob.Release(release, *x)) return res;
    }
  }
  res.iterations = max_iterations;
  return res;
}

// Dense problem |A x - b|^2; A must have full column rank. Free columns are packed into
// max-size storage (no heap) and solved by Householder QR.
template <int M, int N>
struct DenseBoxLsq {
  using VecN = Eigen::Matrix<double, N, 1>;
  const Eigen::Matrix<double, M, N>& A;
  const Eigen::Matrix<double, M, 1>& b;
  VecN SolveFree(const int* bound, const VecN& x) const {
    using MatFree = Eigen::Matrix<double, M, Eigen::Dynamic, 0, M, N>;
    using VecFree = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, N, 1>;
    int nfree = 0, cols[N];
    Eigen::Matrix<double, M, 1> rhs = b;
    for (int i = 0; i < N; ++i) {
      if (bound[i] == 0) cols[nfree++] = i; else rhs -= A.col(i) * x[i];
    }
    VecN z = x;
    if (nfree == 0) return z;
    MatFree Af(M, nfree);
    for (int j = 0; j < nfree; ++j) Af.col(j) = A.col(cols[j]);
    const VecFree zf = Eigen::HouseholderQR<MatFree>(Af).solve(rhs);
    for (int j = 0; j < nfree; ++j) z[cols[j]] = zf[j];
    return z;
  }
  VecN Gradient(const VecN& x) const { return A.transpose() * (A * x - b); }
};

template <int M, int N>
BoxLsqResult SolveBoxLsq(const Eigen::Matrix<double, M, N>& A, const Eigen::Matrix<double, M, 1>& b,
                         const Eigen::Matrix<double, N, 1>& lo, const Eigen::Matrix<double, N, 1>& hi,
                         Eigen::Matrix<double, N, 1>* x, int max_iterations = 4 * N + 4) {
  return ActiveSetBox<N>(DenseBoxLsq<M, N>{A, b}, lo, hi, x, max_iterations);
}

// Quadratic problem 1/2 x'Hx - b'x, H symmetric positive definite, with the free block's
// Cholesky factor kept from one iteration to the next instead of refactored: a variable
// released appends a row to the factor and one that meets its bound deletes its row, the
// triangle restored by Givens rotations; each is O(n^2) where a refactorisation is O(n^3).
// The held variables' part of the right side is kept too. Fixed-size storage.
template <int N>
class FactoredBoxQp {
 public:
  using VecN = Eigen::Matrix<double, N, 1>;
  using MatN = Eigen::Matrix<double, N, N>;
  FactoredBoxQp(const MatN& H, const VecN& b) : H_(H), b_(b) {}

  bool Start(const int* bound, const VecN& x) {
    nfree_ = 0;
    rhs_ = b_;
    for (int i = 0; i < N; ++i) {
      if (bound[i] == 0) {
        free_[nfree_++] = i;
      } else {
        rhs_ -= H_.col(i) * x[i];
      }
    }
    return Refactor();
  }
  void Hold(int i, const VecN& x) {
    rhs_ -= H_.col(i) * x[i];
    int p = 0;
    while (free_[p] != i) ++p;
    Remove(p);
  }
  bool Release(int i, const VecN& x) {
    rhs_ += H_.col(i) * x[i];
    if (Append(i)) return true;
    free_[nfree_++] = i;  // refactor the whole free set, i last
    return Refactor();
  }
  // The minimiser over the free variables, the held ones at x: H_FF z_F = b_F - H_FB x_B
  // (rhs_'s free entries) by the factor's two triangular solves.
  VecN SolveFree(const int* /*bound*/, const VecN& x) const {
    const int n = nfree_;
    double y[N];
    for (int j = 0; j < n; ++j) {
      double v = rhs_[free_[j]];
      for (int k = 0; k < j; ++k) v -= L_(j, k) * y[k];
      y[j] = v / L_(j, j);
    }
    for (int j = n - 1; j >= 0; --j) {
      double v = y[j];
      for (int k = j + 1; k < n; ++k) v -= L_(k, j) * y[k];
      y[j] = v / L_(j, j);
    }
    VecN z = x;
    for (int j = 0; j < n; ++j) z[free_[j]] = y[j];
    return z;
  }
  VecN Gradient(const VecN& x) const { return H_ * x - b_; }

 private:
  // The free block's factor L L' = H_FF from scratch, in the order of free_. False if a
  // pivot is not positive (H not positive definite to working precision).
  bool Refactor() {
    const int n = nfree_;
    nfree_ = 0;
    for (int j = 0; j < n; ++j) {
      if (!Append(free_[j])) return false;
    }
    return true;
  }
  // Appends variable i as the factor's last row: L l = H_F,i, l_ii = sqrt(H_ii - l'l).
  bool Append(int i) {
    const int n = nfree_;
    double d = H_(i, i);
    for (int j = 0; j < n; ++j) {
      double v = H_(free_[j], i);
      for (int k = 0; k < j; ++k) v -= L_(j, k) * L_(n, k);
      v /= L_(j, j);
      L_(n, j) = v;
      d -= v * v;
    }
    if (!(d > 1e-14 * std::abs(H_(i, i)))) return false;
    L_(n, n) = std::sqrt(d);
    free_[n] = i;
    nfree_ = n + 1;
    return true;
  }
  // Deletes the factor's row p: the rows below move up, one nonzero above the diagonal
  // each, which Givens rotations of columns (k, k+1) remove; the last column drops.
  void Remove(int p) {
    const int n = nfree_ - 1;
    for (int r = p; r < n; ++r) {
      for (int k = 0; k <= r + 1; ++k) L_(r, k) = L_(r + 1, k);
      free_[r] = free_[r + 1];
    }
    for (int k = p; k < n; ++k) {
      const double a = L_(k, k), e = L_(k, k + 1);
      const double r = std::hypot(a, e);
      const double c = a / r, s = e / r;
      for (int j = k; j < n; ++j) {
        const double t1 = L_(j, k), t2 = L_(j, k + 1);
        L_(j, k) = c * t1 + s * t2;
        L_(j, k + 1) = c * t2 - s * t1;
      }
    }
    nfree_ = n;
  }

  const MatN& H_;
  const VecN& b_;
  MatN L_;       // the free block's Cholesky factor, its leading nfree_ x nfree_
  VecN rhs_;     // b - H_.B x_B: b less the held variables' part
  int free_[N];  // the free variables, in the factor's order
  int nfree_ = 0;
};

template <int N>
BoxLsqResult SolveBoxQp(const Eigen::Matrix<double, N, N>& H, const Eigen::Matrix<double, N, 1>& b,
                        const Eigen::Matrix<double, N, 1>& lo, const Eigen::Matrix<double, N, 1>& hi,
                        Eigen::Matrix<double, N, 1>* x, int max_iterations = 4 * N + 4) {
  return ActiveSetBox<N>(FactoredBoxQp<N>(H, b), lo, hi, x, max_iterations);
}

// Penalised problem. On a free set F the minimiser has the closed form
// x_F = p_F + W_F^-2 J_F^T S^-1 (r' - J_F p_F), S = J_F W_F^-2 J_F^T + I/rho, a K x K
// solve (Woodbury identity of the stacked problem), where r' is r less the held columns'
// part. When J_F has rank below K (fewer than K free variables, or dependent columns) S is
// held up only by I/rho and that form loses digits; then the stacked least squares
// [sqrt(rho) J_F; W] x ~ [sqrt(rho) r'; W p] is solved by fixed-size Householder QR
// instead, each held variable pinned by its own W row (full column rank always).
template <int K, int N>
struct PenalizedBoxLsq {
  using VecN = Eigen::Matrix<double, N, 1>;
  using VecK = Eigen::Matrix<double, K, 1>;
  const Eigen::Matrix<double, K, N>& J;
  const VecK& r;
  const VecN& w;  // diagonal of W, > 0
  const VecN& p;
  double rho;

  VecN SolveFree(const int* bound, const VecN& x) const {
    VecN z;
    return SolveWoodbury(bound, x, &z) ? z : SolveStackedQr(bound, x);
  }
  VecN Gradient(const VecN& x) const {
    return rho * J.transpose() * (J * x - r) + w.cwiseProduct(w).cwiseProduct(x - p);
  }

 private:
  // False (z untouched) when S is too ill-conditioned for the closed form, judged by the
  // ratio of the smallest to the largest pivot of its LDLT (S is symmetric positive
  // definite; the pivoted factorisation puts a rank deficiency into the last pivot).
  bool SolveWoodbury(const int* bound, const VecN& x, VecN* z) const {
    constexpr double kMinPivotRatio = 1e-6;  // error ~ eps / ratio: ~1e-10 at the limit
    VecK rhs = r;
    Eigen::Matrix<double, K, K> S = Eigen::Matrix<double, K, K>::Identity() / rho;
    VecN winv2 = VecN::Zero();
    for (int i = 0; i < N; ++i) {
      if (bound[i] == 0) {
        winv2[i] = 1.0 / (w[i] * w[i]);
        rhs -= J.col(i) * p[i];
        S += winv2[i] * J.col(i) * J.col(i).transpose();
      } else {
        rhs -= J.col(i) * x[i];
      }
    }
    const Eigen::LDLT<Eigen::Matrix<double, K, K>> ldlt(S);
    const auto d = ldlt.vectorD().cwiseAbs();
    if (ldlt.info() != Eigen::Success || !(d.minCoeff() >= kMinPivotRatio * d.maxCoeff())) return false;
    const VecK y = ldlt.solve(rhs);
    *z = x;
    for (int i = 0; i < N; ++i) {
      if (bound[i] == 0) (*z)[i] = p[i] + winv2[i] * J.col(i).dot(y);
    }
    return true;
  }
  VecN SolveStackedQr(const int* bound, const VecN& x) const {
    const double sr = std::sqrt(rho);
    Eigen::Matrix<double, K + N, N> A = Eigen::Matrix<double, K + N, N>::Zero();
    Eigen::Matrix<double, K + N, 1> b;
    b.template head<K>() = sr * r;
    for (int i = 0; i < N; ++i) {
      A(K + i, i) = w[i];
      if (bound[i] == 0) {
        A.col(i).template head<K>() = sr * J.col(i);
        b[K + i] = w[i] * p[i];
      } else {
        b.template head<K>() -= sr * J.col(i) * x[i];
        b[K + i] = w[i] * x[i];
      }
    }
    VecN z = Eigen::HouseholderQR<Eigen::Matrix<double, K + N, N>>(A).solve(b);
    for (int i = 0; i < N; ++i) {
      if (bound[i] != 0) z[i] = x[i];
    }
    return z;
  }
};

template <int K, int N>
BoxLsqResult SolvePenalizedBoxLsq(const Eigen::Matrix<double, K, N>& J,
                                  const Eigen::Matrix<double, K, 1>& r,
                                  const Eigen::Matrix<double, N, 1>& w,
                                  const Eigen::Matrix<double, N, 1>& p, double rho,
                                  const Eigen::Matrix<double, N, 1>& lo,
                                  const Eigen::Matrix<double, N, 1>& hi,
                                  Eigen::Matrix<double, N, 1>* x, int max_iterations = 4 * N + 4) {
  return ActiveSetBox<N>(PenalizedBoxLsq<K, N>{J, r, w, p, rho}, lo, hi, x, max_iterations);
}

}  // namespace tl
