// The robust formulation's model of its actuators (controller.robust.rotor_dynamics;
// docs/robust.md, "The rotor and the servos"): between the commands the autopilot sends and
// what moves the helicopter stand the four servos and the flapping rotor with its
// stabilizer bar. The autopilot's HLC and LLC think in flapping (a, b), collective and
// pedal: this layer sends the commands whose tick ends at what they asked (the flapping at
// the tick's end, the servos' positions, which act over the whole tick), and tells them
// what will act (the flapping's mean over that tick), so the model-error estimator and the
// latency prediction see what acts, not what was asked.
//
// Model, per tick of dt_s with the commands u = [dlon, dlat, dcol, dped] (Table I units) and
// the body rates [p, q] (rad/s) held over it:
//   servos   s+ = s + clamp(alpha (u - s), -rate dt, +rate dt),  alpha = 1 - exp(-dt / tau),
//            then within the travel (the truth plant's servos, tl/plant/servos.h, stepped
//            once a tick, their position held over it); with tau = 0, s+ = u;
//   rotor    the linear flapping and bar model of tl/model/rotor.h, driven by the cyclic
//            servos' s+ held over the tick: its exact discretisation (the matrix
//            exponential), and the exact mean of a and b over the tick.
// Its parameters are the autopilot's own (controller.model's rotor; controller.robust's
// servo_tau_s, servo_rate_per_s, servo_rate_dcol_per_s, servo_rate_dped_per_s and
// cyclic_max; controller.limits' collective and pedal travel); it never includes the plant.
// Step and CommandFor allocate nothing and never throw; the constructor validates and throws.
#pragma once

#include "tl/control/controller_types.h"
#include "tl/model/rotor.h"

namespace tl {

using Vec2 = Eigen::Vector2d;
using Vec4 = Eigen::Vector4d;

// The actuators' state: the servos' positions [dlon, dlat, dcol, dped] (Table I units) and
// the rotor's [a, b, c, d] (rad).
struct ActuatorState {
  Vec4 servo = Vec4::Zero();
  RotorState rotor = RotorState::Zero();
};

class ActuatorModel {
 public:
  // Validates the rotor model (ValidateRotorModel) and the servo parameters; throws
  // std::invalid_argument naming the key (model.X, robust.servo_tau_s, ...).
  ActuatorModel(const HelicopterParams& model, const RobustParams& params, const InputLimits& limits,
                double dt_s);

  // At rest under the commands u with the helicopter not rotating.
  ActuatorState SteadyState(const Vec4& u) const;

  // One tick under the commands u and the rates pq = [p, q]: *s moves to the tick's end
  // (its servos to the positions held over the tick); returns the mean flapping [a, b]
  // (rad) over the tick.
  Vec2 Step(const Vec4& u, const Vec2& pq, ActuatorState* s) const;

  // The commands (Table I units) whose tick, from s under the rates pq, ends with the
  // flapping ab_end (rad) and the collective and pedal servos at dcol, dped: the exact
  // inverse where the servos' rate and travel allow it, the nearest commands within them
  // where they do not.
  Vec4 CommandFor(const ActuatorState& s, const Vec2& pq, const Vec2& ab_end, double dcol, double dped) const;

 private:
  // Servo positions after one tick's commands u (the lag, the rate, the travel).
  Vec4 ServoAfter(const Vec4& u, const Vec4& servo) const;
  HelicopterParams model_;
  double alpha_ = 1.0;  // the servos' lag over a tick (1: none)
  Vec4 max_move_;       // the most each moves in a tick (Table I units)
  Vec4 lo_, hi_;        // each one's travel
  // Rotor over a tick, inputs [dlon, dlat, p, q] held: end state and mean flapping.
  Mat4 phi_;                                    // end state per start state
  Eigen::Matrix<double, 4, 4> gamma_;           // end state per input
  Eigen::Matrix<double, 2, 4> mean_phi_;        // mean [a, b] per start state
  Eigen::Matrix<double, 2, 4> mean_gamma_;      // mean [a, b] per input
  Mat2 end_cyclic_inv_;                         // ([a, b] at the end per cyclic)^-1
};

}  // namespace tl
