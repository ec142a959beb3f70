// The deck pose recovered from the tether measurements (docs/model.md section 13, E14, E15).
// Pure functions: no allocation, no exceptions, no plant/ dependency. Frames as in
// docs/model.md section 1 (N inertial NED, H helicopter body, S deck); metres and radians.
// Cable angles follow E12: l_hat(alpha, beta) = [cos a cos b, cos a sin b, sin a], and
// both ends report the direction helicopter -> deck in their own frame.
#pragma once

#include "tl/common/rotation.h"

namespace tl {

// E14 loop closure: the deck anchor p_NS_N = p_NH_N + R_NH r_HC_H + l R_NH l_hat(a, b).
// p_NH_N: helicopter CoM in N (m). R_NH: helicopter attitude (body -> N). r_HC_H: cable
// attachment point from the CoM, body axes (m). length_m: cable length l (m).
// alpha_rad, beta_rad: cable elevation/azimuth at the helicopter end, body axes (rad).
// Returns p_NS_N (m). No failure mode: non-finite inputs give a non-finite result.
Vec3 DeckPositionFromTether(const Vec3& p_NH_N, const Mat3& R_NH, const Vec3& r_HC_H,
                            double length_m, double alpha_rad, double beta_rad);

enum class [[nodiscard]] DeckTiltStatus {
  kOk,            // roll/pitch solved
  kDegenerate,    // conditioning <= degenerate_tol: the direction does not fix them
  kInconsistent,  // no real pitch: the two directions cannot be one line given psi_S
                  // (also non-finite inputs); the previous values are returned
};
const char* ToString(DeckTiltStatus s);

// Result of DeckTiltFromTether. Unless status == kOk, roll/pitch are the previous values.
struct DeckTiltResult {
  double roll_rad = 0.0;   // phi_S, wrapped to (-pi, pi]
  double pitch_rad = 0.0;  // theta_S, wrapped to (-pi, pi]
  DeckTiltStatus status = DeckTiltStatus::kOk;
  // conditioning = |m_z| = sqrt(n_x^2 + n_z^2 - s_x^2) in [0, 1], where m = Rx(phi_S) s is
  // the cable direction in the deck frame with roll undone (the yaw-pitch frame of the
  // deck). It is 1 / |d theta_S / d s_x| and bounds sqrt(s_y^2 + s_z^2) from below, so it
  // goes to 0 at every degeneracy: cable along the pitch axis (n_x^2 + n_z^2 -> 0), along
  // the deck x axis (s_y, s_z -> 0, roll undefined), or in the plane of the deck x axis
  // and the pitch axis (the two pitch roots merge). 0 when kInconsistent.
  double conditioning = 0.0;
};

// E15: deck roll and pitch from the cable direction seen from both ends, with the deck
// yaw psi_s_rad known (ship heading). R_NH: helicopter attitude (body -> N).
// alpha_rad, beta_rad: helicopter-end angles (body axes); alpha_s_rad, beta_s_rad:
// deck-end angles (S axes), all of the direction helicopter -> deck (rad).
// Solves Ry(theta_S) Rx(phi_S) s = n with n = Rz(psi_S)^T R_NH l_hat(a, b),
// s = l_hat(a_S, b_S). Of the two pitch roots, returns the one nearest pitch_prev_rad on
// the circle; roll_prev_rad/pitch_prev_rad (rad) are also returned when not kOk.
// degenerate_tol: kDegenerate when conditioning <= degenerate_tol.
// kInconsistent when |s_x| > sqrt(n_x^2 + n_z^2) + kDeckTiltRoundingTol.
DeckTiltResult DeckTiltFromTether(const Mat3& R_NH, double alpha_rad, double beta_rad,
                                  double alpha_s_rad, double beta_s_rad, double psi_s_rad,
                                  double roll_prev_rad, double pitch_prev_rad,
                                  double degenerate_tol = 1e-6);

// Slack on |s_x| <= sqrt(n_x^2 + n_z^2) for rounding in the unit vectors (a few hundred
// ulps of 1); an excess within it is treated as the double root (kDegenerate).
inline constexpr double kDeckTiltRoundingTol = 1e-13;

// The angles a deck-end sensor reports: elevation/azimuth (rad) of dir_N (direction
// helicopter -> deck in N, any nonzero length) expressed in S, R_NS: deck attitude
// (S -> N). beta is atan2(y, x) (undefined at alpha = +-pi/2). Null outputs are skipped.
void DeckEndAngles(const Mat3& R_NS, const Vec3& dir_N, double* alpha_s, double* beta_s);

}  // namespace tl
