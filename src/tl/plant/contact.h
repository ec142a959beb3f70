// Skid-deck contact (issue 14, part 3; docs/contact.md): the skids' four ends as contact
// points in body axes against the deck's plane through the anchor.
// - Normal: compliant, Kelvin-Voigt per point, F_n = max(0, k d + c d') while the point is
//   d > 0 below the plane (it pushes, never pulls).
// - Tangential: Coulomb friction regularised by a stick spring per point: the point is tied
//   to a stick anchor on the deck by a spring and damper (k_t, c_t), the force capped at
//   mu F_n; after each integration step an anchor whose spring exceeds mu F_n slips to
//   where it holds mu F_n exactly (an elasto-plastic stick-slip). Below the cap a point
//   sticks (no creep); above it the force is mu F_n against the slip.
// The anchors are the truth plant's discrete states: held over a step (their derivative
// is zero), changed only between steps by SlipStickAnchors.
// Pure functions; no allocation, no throw.
#pragma once

#include <array>

#include "tl/common/types.h"

namespace tl {

// The contact points: the two skids' front and back ends.
inline constexpr int kSkidPoints = 4;

// The skids and the deck's surface (plant.contact). Geometry in body axes from the CoM (m);
// each number per contact point. Defaults for this 69 kg class [decision], docs/contact.md.
struct SkidContactParams {
  bool enabled = false;
  double half_track_m = 0.35;    // skids at y = +-half_track_m
  double front_m = 0.55;         // skids' front ends at x = front_m
  double back_m = -0.55;         // back ends at x = back_m (< front_m)
  double height_m = 0.6;         // skids' bottom at z = height_m below the CoM (body z down)
  double stiffness_N_per_m = 2.5e4;   // normal stiffness k per point
  double damping_Ns_per_m = 250.0;    // normal damping c per point
  double friction = 0.5;              // Coulomb coefficient mu
  double stick_stiffness_N_per_m = 2.5e4;  // stick spring k_t per point
  double stick_damping_Ns_per_m = 250.0;   // stick damper c_t per point
};

// Throws std::invalid_argument naming the key (plant.contact.back_m ...) when the skids'
// ends are not in order.
void ValidateSkidContact(const SkidContactParams& p);

// The contact points r_HP_H (m, body axes from the CoM): left front, left back, right front,
// right back.
std::array<Vec3, kSkidPoints> SkidPoints_H(const SkidContactParams& p);

// The deck's plane at one time: through the anchor p_NS_N, its normal R_NS's z axis (down,
// into the deck), moving at v_NS_N (m/s) and turning at w_NS_N (rad/s, N).
struct DeckSurface {
  Vec3 p_NS_N = Vec3::Zero();
  Vec3 v_NS_N = Vec3::Zero();
  Mat3 R_NS = Mat3::Identity();
  Vec3 w_NS_N = Vec3::Zero();
};
DeckSurface DeckSurfaceOf(const DeckState& deck);

// Each point's stick anchor on the deck, in deck axes: [x_S, y_S] per point (m).
using StickAnchors = Eigen::Matrix<double, 2 * kSkidPoints, 1>;

// The contact at one state: the wrench on the helicopter (force_H, N, and moment_H about
// the CoM, N m, body axes) and each point's normal force (N, >= 0) and depth below the
// plane (m, negative above it).
struct SkidContactResult {
  Vec3 force_H = Vec3::Zero();
  Vec3 moment_H = Vec3::Zero();
  std::array<double, kSkidPoints> normal_N{};
  std::array<double, kSkidPoints> depth_m{};
  double normal_total_N = 0.0;
  int touching = 0;  // points with a normal force
};

// The contact wrench with the helicopter at p_NH_N, R_NH, moving at v_NH_H and w_NH_H
// (body axes), against the deck's surface, the stick anchors held.
SkidContactResult SkidContact(const SkidContactParams& p, const Vec3& p_NH_N, const Mat3& R_NH, const Vec3& v_NH_H,
                              const Vec3& w_NH_H, const DeckSurface& surface, const StickAnchors& anchors);

// Between steps: each point not pushing (normal_N 0) has its anchor where the point is over
// the deck; each pushing point whose stick spring pulls harder than mu F_n has its anchor
// slipped toward the point until the spring pulls mu F_n. contact: SkidContact's at this
// state. Returns true when a pushing point's anchor moved (the friction force changed).
bool SlipStickAnchors(const SkidContactParams& p, const Vec3& p_NH_N, const Mat3& R_NH, const DeckSurface& surface,
                      const SkidContactResult& contact, StickAnchors* anchors);

}  // namespace tl
