// Bounded linear least squares, min |A x - b|^2 subject to lo <= x <= hi, for small
// fixed sizes, by a primal active-set method (Lawson-Hanson / Stark-Parker BVLS).
// Fixed-size Eigen storage: no allocation. Used by the HLC's E21 solve.
#pragma once

#include <Eigen/Core>
#include <Eigen/QR>

namespace tl {

struct BoxLsqResult {
  int iterations = 0;
  bool converged = false;  // false: iteration cap reached (x is feasible regardless)
};

// x holds the warm start on entry (clamped into the box) and the solution on return.
template <int M, int N>
BoxLsqResult SolveBoxLsq(const Eigen::Matrix<double, M, N>& A,
                         const Eigen::Matrix<double, M, 1>& b,
                         const Eigen::Matrix<double, N, 1>& lo,
                         const Eigen::Matrix<double, N, 1>& hi,
                         Eigen::Matrix<double, N, 1>* x, int max_iterations = 4 * N + 4) {
  using VecN = Eigen::Matrix<double, N, 1>;
  using MatMN = Eigen::Matrix<double, M, N>;
  // bound[i]: 0 free, -1 held at lo, +1 held at hi, 2 pinned (lo == hi).
  int bound[N];
  *x = x->cwiseMax(lo).cwiseMin(hi);
  for (int i = 0; i < N; ++i) {
    bound[i] = lo[i] >= hi[i] ? 2 : (*x)[i] <= lo[i] ? -1 : (*x)[i] >= hi[i] ? 1 : 0;
  }
  BoxLsqResult res;
  Eigen::ColPivHouseholderQR<MatMN> qr;
  for (res.iterations = 1; res.iterations <= max_iterations; ++res.iterations) {
    // Least squares over the free variables with the held ones at their bounds.
    MatMN Af = A;
    VecN xh = *x;
    for (int i = 0; i < N; ++i) {
      if (bound[i] == 0) xh[i] = 0.0; else Af.col(i).setZero();
    }
    qr.compute(Af);
    VecN z = qr.solve(b - A * xh);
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
    const VecN g = A.transpose() * (A * (*x) - b);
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

}  // namespace tl
