#include "tl/estimation/tether_geometry.h"

#include <cmath>

namespace tl {

Vec3 DeckPositionFromTether(const Vec3& p_NH_N, const Mat3& R_NH, const Vec3& r_HC_H,
                            double length_m, double alpha_rad, double beta_rad) {
  return p_NH_N + R_NH * (r_HC_H + length_m * UnitFromAngles(alpha_rad, beta_rad));
}

const char* ToString(DeckTiltStatus s) {
  switch (s) {
    case DeckTiltStatus::kOk: return "ok";
    case DeckTiltStatus::kDegenerate: return "degenerate";
    case DeckTiltStatus::kInconsistent: return "inconsistent";
  }
  return "unknown";
}

namespace {

DeckTiltResult Previous(double roll_prev, double pitch_prev, DeckTiltStatus status,
                        double conditioning) {
  DeckTiltResult r;
  // Never hand back a NaN: a non-finite previous value becomes 0.
  r.roll_rad = std::isfinite(roll_prev) ? roll_prev : 0.0;
  r.pitch_rad = std::isfinite(pitch_prev) ? pitch_prev : 0.0;
  r.status = status;
  r.conditioning = conditioning;
  return r;
}

}  // namespace

DeckTiltResult DeckTiltFromTether(const Mat3& R_NH, double alpha_rad, double beta_rad,
                                  double alpha_s_rad, double beta_s_rad, double psi_s_rad,
                                  double roll_prev_rad, double pitch_prev_rad,
                                  double degenerate_tol) {
  if (!R_NH.allFinite() || !std::isfinite(alpha_rad) || !std::isfinite(beta_rad) ||
      !std::isfinite(alpha_s_rad) || !std::isfinite(beta_s_rad) ||
      !std::isfinite(psi_s_rad) || std::isnan(degenerate_tol)) {
    return Previous(roll_prev_rad, pitch_prev_rad, DeckTiltStatus::kInconsistent, 0.0);
  }
  // n: the cable direction in N with the deck yaw undone; s: the same direction in S.
  const Vec3 d_N = R_NH * UnitFromAngles(alpha_rad, beta_rad);
  const double cy = std::cos(psi_s_rad), sy = std::sin(psi_s_rad);
  const Vec3 n(cy * d_N.x() + sy * d_N.y(), -sy * d_N.x() + cy * d_N.y(), d_N.z());
  const Vec3 s = UnitFromAngles(alpha_s_rad, beta_s_rad);

  // Roll keeps s_x: (Ry(theta)^T n)_x = n_x cos(theta) - n_z sin(theta)
  //                                  = rho cos(theta + gamma) = s_x.
  const double rho = std::hypot(n.x(), n.z());
  const double sx_abs = std::abs(s.x());
  if (sx_abs > rho + kDeckTiltRoundingTol) {
    return Previous(roll_prev_rad, pitch_prev_rad, DeckTiltStatus::kInconsistent, 0.0);
  }
  // |m_z| = rho |sin(theta + gamma)|, the same for both roots; factored for precision.
  const double diff = rho - sx_abs;
  const double cond = diff > 0.0 ? std::sqrt(diff * (rho + sx_abs)) : 0.0;
  if (!(cond > degenerate_tol)) {
    return Previous(roll_prev_rad, pitch_prev_rad, DeckTiltStatus::kDegenerate, cond);
  }
  // theta + gamma = +-delta with cos(delta) = s_x / rho, sin(delta) = cond / rho.
  const double gamma = std::atan2(n.z(), n.x());
  const double delta = std::atan2(cond, s.x());
  const double t1 = WrapAngle(delta - gamma), t2 = WrapAngle(-delta - gamma);
  const double prev = std::isfinite(pitch_prev_rad) ? pitch_prev_rad : 0.0;
  const double theta =
      std::abs(WrapAngle(t1 - prev)) <= std::abs(WrapAngle(t2 - prev)) ? t1 : t2;

  // m = Ry(theta)^T n = Rx(phi) s: phi is the rotation taking (s_y, s_z) to (m_y, m_z).
  const double ct = std::cos(theta), st = std::sin(theta);
  const double my = n.y(), mz = st * n.x() + ct * n.z();
  const double phi = std::atan2(s.y() * mz - s.z() * my, s.y() * my + s.z() * mz);

  DeckTiltResult r;
  r.roll_rad = WrapAngle(phi);
  r.pitch_rad = theta;
  r.status = DeckTiltStatus::kOk;
  r.conditioning = cond;
  return r;
}

void DeckEndAngles(const Mat3& R_NS, const Vec3& dir_N, double* alpha_s, double* beta_s) {
  double a = 0.0, b = 0.0;
  AnglesFromUnit(R_NS.transpose() * dir_N, &a, &b);  // atan2-based: length-free
  if (alpha_s != nullptr) *alpha_s = a;
  if (beta_s != nullptr) *beta_s = b;
}

}  // namespace tl
