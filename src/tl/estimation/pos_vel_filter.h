// One axis of a Kalman filter on position and velocity driven by a known acceleration
// (a double integrator with white acceleration noise): the helicopter filter's translation
// per N axis, and the navigator's relative state from the tether. Units follow the caller
// (m, m/s, m/s^2 here). Header-only, no allocation, no throw.
#pragma once

namespace tl {

struct PosVelFilter {
  double p_m = 0.0, v_mps = 0.0;
  double Ppp = 0.0, Ppv = 0.0, Pvv = 0.0;  // covariance: m^2, m^2/s, m^2/s^2

  // Mean and covariance over dt_s with the acceleration a held; q = noise density squared
  // (m^2/s^3): P <- F P F^T + Q with F = [1 dt; 0 1] and the exact white-noise Q.
  void Predict(double dt_s, double a, double q) {
    const double dt2 = dt_s * dt_s;
    p_m += v_mps * dt_s + 0.5 * a * dt2;
    v_mps += a * dt_s;
    const double pp = Ppp + 2.0 * dt_s * Ppv + dt2 * Pvv;
    const double pv = Ppv + dt_s * Pvv;
    Ppp = pp + q * dt2 * dt_s / 3.0;
    Ppv = pv + q * dt2 / 2.0;
    Pvv += q * dt_s;
  }
  // Scalar update with a position sample z of variance r2 (H = [1 0]).
  void FusePosition(double z, double r2) {
    const double S = Ppp + r2;
    const double k0 = Ppp / S, k1 = Ppv / S, nu = z - p_m;
    p_m += k0 * nu;
    v_mps += k1 * nu;
    Pvv -= k1 * Ppv;
    Ppv -= k0 * Ppv;
    Ppp -= k0 * Ppp;
  }
  // Scalar update with a position sample z measured late_s before now (s, >= 0), of variance
  // r2, the acceleration over the delay accounted for by the caller: z = p - late_s v, so
  // H = [1 -late_s] (the sample is not moved by the velocity estimate, whose error it
  // would then carry without the covariance knowing). At late_s = 0 it is FusePosition to
  // the bit.
  void FuseDelayedPosition(double z, double late_s, double r2) {
    const double h0 = Ppp - late_s * Ppv, h1 = Ppv - late_s * Pvv;  // P H^T
    const double S = h0 - late_s * h1 + r2;
    const double k0 = h0 / S, k1 = h1 / S, nu = z - (p_m - late_s * v_mps);
    p_m += k0 * nu;
    v_mps += k1 * nu;
    Ppp -= k0 * h0;
    Ppv -= k0 * h1;
    Pvv -= k1 * h1;
  }
  // Scalar update with a velocity sample z of variance r2 (H = [0 1]).
  void FuseVelocity(double z, double r2) {
    const double S = Pvv + r2;
    const double k0 = Ppv / S, k1 = Pvv / S, nu = z - v_mps;
    p_m += k0 * nu;
    v_mps += k1 * nu;
    Ppp -= k0 * Ppv;
    Ppv -= k1 * Ppv;
    Pvv -= k1 * Pvv;
  }
};

}  // namespace tl
