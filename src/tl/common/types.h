// Plain data shared by every component: the helicopter's state layout, its inputs and
// the deck's pose and motion. Frames and units as in docs/model.md (N inertial NED, H body,
// S deck; metres, seconds, radians, newtons).
#pragma once

#include <Eigen/Core>

#include "tl/common/rotation.h"

namespace tl {

// The paper's 13-state vector: [x y z | phi theta psi | u v w | p q r | r_fb].
// x..z: p_NH_N (m); phi..psi: ZYX Euler angles of H in N (rad); u..w: v_NH_H (m/s);
// p..r: w_NH_H (rad/s); r_fb: yaw-damper feedback state (rad/s).
using StateVec = Eigen::Matrix<double, 13, 1>;
namespace idx {
inline constexpr int kPos = 0, kEuler = 3, kVel = 6, kRate = 9, kRfb = 12;
}

// Views of the state blocks, so call sites name what they take: PosN = p_NH_N,
// VelH = v_NH_H, RateH = w_NH_H.
inline auto PosN(const StateVec& s) { return s.segment<3>(idx::kPos); }
inline auto Euler(const StateVec& s) { return s.segment<3>(idx::kEuler); }
inline auto VelH(const StateVec& s) { return s.segment<3>(idx::kVel); }
inline auto RateH(const StateVec& s) { return s.segment<3>(idx::kRate); }

// The plant's five inputs (docs/model.md section 2): flapping a, b (rad), main and tail
// collective dcol, dped (Table I units), cable tension command (N, >= 0 physically).
struct Inputs {
  double a = 0.0;
  double b = 0.0;
  double dcol = 0.0;
  double dped = 0.0;
  double tension_N = 0.0;
};

// Pose and motion of the deck frame S (origin at the tether anchor) in N.
// Euler rates are time derivatives of the ZYX angles, as the HLC (E20) tracks them.
struct DeckState {
  Vec3 p_NS_N = Vec3::Zero();     // anchor position (m)
  Vec3 v_NS_N = Vec3::Zero();     // anchor velocity (m/s)
  Vec3 a_NS_N = Vec3::Zero();     // anchor acceleration (m/s^2)
  Vec3 euler_rad = Vec3::Zero();  // deck attitude phi_s, theta_s, psi_s (rad)
  Vec3 euler_rate_radps = Vec3::Zero();
  Vec3 euler_acc_radps2 = Vec3::Zero();
};

}  // namespace tl
