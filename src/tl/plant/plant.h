// The paper's plant (docs/model.md sections 2-5): the 13-state rigid-body helicopter with the
// identified force/moment model and a straight, taut tether to the deck anchor.
// Pure functions over (params, state, input, deck motion); no allocation, no throw.
#pragma once

#include "tl/common/types.h"
#include "tl/model/helicopter_model.h"
#include "tl/ship/deck_motion.h"

namespace tl {

// Parameters of the plant: the truth model of the helicopter.
struct PlantParams {
  HelicopterParams heli;
};

// Straight cable from the attachment point A_H = p_NH_N + R_NH r_HC to the anchor A_S.
struct CableGeometry {
  double length_m = 0.0;
  Vec3 l_H = Vec3::UnitZ();  // unit vector helicopter -> deck, body axes
};

enum class [[nodiscard]] PlantStatus { kOk, kNonFinite, kSingularAttitude, kCableCollapsed };
const char* ToString(PlantStatus s);

// What the plant applied besides the state derivative.
struct PlantOutputs {
  CableGeometry cable;
  double applied_tension_N = 0.0;  // max(command, 0): the cable only pulls
};

CableGeometry ComputeCable(const HelicopterParams& p, const Vec3& p_NH_N, const Mat3& R_NH,
                           const Vec3& p_NS_N);

// State derivative for inputs u with the deck anchor at p_NS_N.
// Returns kSingularAttitude within 1e-9 rad of theta = +-pi/2, kCableCollapsed when the
// attachment point reaches the anchor (direction undefined), kNonFinite on NaN/Inf.
PlantStatus PlantDerivative(const PlantParams& params, const StateVec& x, const Inputs& u,
                            const Vec3& p_NS_N, StateVec* x_dot, PlantOutputs* out = nullptr);

// One classical RK4 step of dt_s from t_s, inputs held (zero-order hold), deck anchor
// evaluated at t, t + dt/2, t + dt. On a non-ok status x is left unchanged.
PlantStatus Rk4Step(const PlantParams& params, const DeckMotionParams& deck, double t_s,
                    double dt_s, const Inputs& u, StateVec* x);

}  // namespace tl
