// Lower-level controller (E16, E17): inverts the force model so that, on the paper's
// plant, the translation obeys p_ddot = v with v a PD law on the position reference.
// Inputs: helicopter estimate, position reference, commanded tension, measured cable
// direction. Outputs: flapping a, b and collective dcol, clamped to the input limits.
#pragma once

#include "tl/control/controller_types.h"

namespace tl {

// The unclamped LLC law: [a, b, dcol] for the commanded acceleration v_N (m/s^2), the
// tension_N pulling along l_B. Shared by the LLC and the HLC's moment model.
Vec3 LlcInversion(const HelicopterParams& model, const Mat3& R_NH, const Vec3& v_B,
                  const Vec3& w_B, double dped, double tension_N, const Vec3& l_B,
                  const Vec3& v_N);

// E17: commanded acceleration from a PD law on the position error.
Vec3 LlcAcceleration(const LlcParams& gains, const HelicopterEstimate& est,
                     const PositionReference& ref);

struct LlcOutput {
  Vec3 abc = Vec3::Zero();          // a, b, dcol after clamping
  Vec3 v_cmd_N = Vec3::Zero();      // commanded acceleration (m/s^2)
  bool saturated[3] = {false, false, false};
};

class LowLevelController {
 public:
  // Throws std::invalid_argument on a non-invertible force model or bad gains.
  LowLevelController(const ControllerParams& params);
  // Computes the output; false when it is not usable (non-finite inputs).
  bool Update(const HelicopterEstimate& est, const PositionReference& ref, double dped,
              double tension_N, const Vec3& l_B);
  const LlcOutput& output() const { return out_; }

 private:
  ControllerParams params_;
  LlcOutput out_;
};

}  // namespace tl
