// Latency compensation (the robust formulation): what the autopilot flies on, predicted to
// the tick its new command will act. With latency_ticks L from the sampling to the
// actuators, the command made at t_k acts from t_{k+L}; the L commands sent before it act
// over [t_k, t_{k+L}) and are known. The prediction steps the autopilot's own model of the
// rigid body (its HelicopterParams, corrected by the model-error estimator's
// ModelCorrection) over those L ticks, one classical RK4 step a tick with each command held,
// the cable pulling toward the anchor predicted at constant jerk; the deck's attitude and
// anchor likewise at constant jerk (the deck's acceleration, which the HLC feeds forward,
// would otherwise be L ticks old). The measured cable direction is
// carried forward by the change of the geometric direction over the horizon, so that at
// L = 0 the prediction is the input itself. On the model's own plant and a deck at rest the
// prediction is the plant's state L ticks on, to rounding (tests/test_predictor.cpp).
#pragma once

#include "tl/control/controller_types.h"

namespace tl {

// What the autopilot flies on: the helicopter, the deck and the cable at one time, and the
// deck's jerk (its acceleration's rate: the anchor's in m/s^3, the attitude's in rad/s^3),
// with which the deck is extrapolated.
struct FlightState {
  HelicopterEstimate heli;
  DeckState deck;
  CableMeasurement cable;
  Vec3 deck_jerk_N = Vec3::Zero();
  Vec3 deck_euler_jerk = Vec3::Zero();
};

// The derivative of the model's state x (the plant's layout: p_NH_N, euler, v_NH_H, w_NH_H,
// r_fb) under the command u held, the cable pulling toward the anchor p_NS_N: the plant's
// equations through BodyWrench, plus the correction (corr may be null).
StateVec CorrectedModelDerivative(const HelicopterParams& model, const ModelCorrection* corr, const StateVec& x,
                                  const SentCommand& u, const Vec3& p_NS_N);

// The unit cable direction from the helicopter's attachment toward the anchor p_NS_N, in H,
// for the state x (the plant's layout).
Vec3 GeometricCable(const HelicopterParams& model, const StateVec& x, const Vec3& p_NS_N);

// The state `count` ticks of dt_s after `now`, under commands[0 .. count-1] in order (one a
// tick); corr may be null (the nominal model). Writes *ahead and returns true; false (and
// *ahead = now) when the prediction is not finite or meets the Euler singularity.
// Allocates nothing.
bool PredictAhead(const HelicopterParams& model, const ModelCorrection* corr, const FlightState& now,
                  const SentCommand* commands, int count, double dt_s, FlightState* ahead);

}  // namespace tl
