// Lower-level controller (E16, E17): inverts the force model so that, on the paper's
// plant, the translation obeys p_ddot = a_cmd_N with a_cmd_N a PD law on the position
// reference (the paper's virtual input v of E16-E17).
// Inputs: helicopter estimate, position reference, commanded tension, measured cable
// direction. Outputs: flapping a, b and collective dcol, clamped to the input limits.
#pragma once

#include "tl/control/controller_types.h"

namespace tl {

// The unclamped LLC law: [a, b, dcol] for the commanded acceleration a_cmd_N (m/s^2), the
// tension_N pulling along l_H (unit vector helicopter -> deck, H axes). v_H = v_NH_H (m/s),
// w_H = w_NH_H (rad/s). Shared by the LLC and the HLC's moment model. corr (may be null:
// the model as it is) corrects the model's forces as ModelCorrection says.
Vec3 LlcInversion(const HelicopterParams& model, const Mat3& R_NH, const Vec3& v_H,
                  const Vec3& w_H, double dped, double tension_N, const Vec3& l_H,
                  const Vec3& a_cmd_N, const ModelCorrection* corr = nullptr);

// E17: commanded acceleration from a PD law on the position error.
Vec3 LlcAcceleration(const LlcParams& gains, const HelicopterEstimate& est,
                     const PositionReference& ref);

// The LLC's reference for the set-points (x_d, y_d) over the deck (E17): h_d_m above the
// anchor, with the anchor's vertical velocity and acceleration fed forward. The HLC's
// moment model assumes exactly this reference, and publishes it with its solution.
PositionReference DeckFollowingReference(double x_d_m, double y_d_m, const DeckState& deck, double h_d_m);
// The same at a height changing as h commands: its rate and acceleration fed forward too.
PositionReference DeckFollowingReference(double x_d_m, double y_d_m, const DeckState& deck, const HeightCommand& h);

// Checks that the controller's model can be inverted by LlcInversion: m > 0 and the
// force input matrix J (Xa, Yb, Zcol on its diagonal) invertible, all finite. Throws
// std::invalid_argument naming every offending parameter by its scenario name, e.g.
// "controller model: Xa, Yb: must be finite and non-zero (the force input matrix J is not
// invertible)", so a loader can point at the key. Used by the LLC's and the HLC's constructors.
void ValidateInvertibleForceModel(const HelicopterParams& model);

// The LLC's output at one update.
struct LlcOutput {
  Vec3 abc = Vec3::Zero();          // a, b, dcol after clamping
  Vec3 a_cmd_N = Vec3::Zero();      // commanded acceleration (m/s^2)
  bool saturated[3] = {false, false, false};
};

class LowLevelController {
 public:
  // Throws std::invalid_argument on a non-invertible force model (ValidateInvertibleForceModel)
  // or a negative gain, naming the parameter ("controller llc: kp_per_s2: ...").
  LowLevelController(const ControllerParams& params);
  // Computes the output; false when it is not usable (non-finite inputs). corr: as LlcInversion's.
  [[nodiscard]] bool Update(const HelicopterEstimate& est, const PositionReference& ref,
                            double dped, double tension_N, const Vec3& l_H,
                            const ModelCorrection* corr = nullptr);
  const LlcOutput& output() const { return out_; }

 private:
  ControllerParams params_;
  LlcOutput out_;
};

}  // namespace tl
