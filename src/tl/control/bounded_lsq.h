// Bounded least squares for small fixed sizes by a primal active-set method
// (Lawson-Hanson / Stark-Parker BVLS). Fixed-size Eigen storage: no allocation.
//  - SolveBoxLsq:          min |A x - b|^2                          lo <= x <= hi
//  - SolveBoxQp:           min 1/2 x'H x - b'x                      lo <= x <= hi
//  - SolvePenalizedBoxLsq: min rho |J x - r|^2 + |W (x - p)|^2       lo <= x <= hi
//    (W diagonal > 0), the form of the HLC's E21 solve: a moment target J x = r held
//    with weight rho, and a preference p that picks one point of a redundant set.
#pragma once

#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/QR>

namespace tl {

struct [[nodiscard]] BoxLsqResult {
  int iterations = 0;
  bool converged = false;  // false: iteration cap reached (x is feasible regardless)
};

// The active-set loop shared by both problems. Problem provides, for a mask of free
// variables (bound[i] == 0) and the held values in x, SolveFree(bound, x) -> minimiser
// over the free variables (held entries returned unchanged), and Gradient(x).
template <int N, class Problem>
BoxLsqResult ActiveSetBox(const Problem& prob, const Eigen::Matrix<double, N, 1>& lo,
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

// Quadratic problem 1/2 x'Hx - b'x, H symmetric positive definite: the free block solved by
// Cholesky in max-size storage (no heap).
template <int N>
struct DenseBoxQp {
  using VecN = Eigen::Matrix<double, N, 1>;
  const Eigen::Matrix<double, N, N>& H;
  const VecN& b;
  VecN SolveFree(const int* bound, const VecN& x) const {
    using MatFree = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, N, N>;
    using VecFree = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, N, 1>;
    int nfree = 0, cols[N];
    for (int i = 0; i < N; ++i) {
      if (bound[i] == 0) cols[nfree++] = i;
    }
    VecN z = x;
    if (nfree == 0) return z;
    MatFree Hf(nfree, nfree);
    VecFree rhs(nfree);
    for (int j = 0; j < nfree; ++j) {
      rhs[j] = b[cols[j]];
      for (int i = 0; i < N; ++i) {
        if (bound[i] != 0) rhs[j] -= H(cols[j], i) * x[i];
      }
      for (int k = 0; k < nfree; ++k) Hf(j, k) = H(cols[j], cols[k]);
    }
    const VecFree zf = Eigen::LLT<MatFree>(Hf).solve(rhs);
    for (int j = 0; j < nfree; ++j) z[cols[j]] = zf[j];
    return z;
  }
  VecN Gradient(const VecN& x) const { return H * x - b; }
};

template <int N>
BoxLsqResult SolveBoxQp(const Eigen::Matrix<double, N, N>& H, const Eigen::Matrix<double, N, 1>& b,
                        const Eigen::Matrix<double, N, 1>& lo, const Eigen::Matrix<double, N, 1>& hi,
                        Eigen::Matrix<double, N, 1>* x, int max_iterations = 4 * N + 4) {
  return ActiveSetBox<N>(DenseBoxQp<N>{H, b}, lo, hi, x, max_iterations);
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
