// What the autopilot sees and what it is configured with. The controller never reads
// the plant: it gets estimates of the helicopter and the deck and the measured cable.
#pragma once

#include "tl/common/types.h"
#include "tl/model/helicopter_model.h"

namespace tl {

// Estimate of the helicopter's state (truth in truth mode, the estimator's otherwise).
struct HelicopterEstimate {
  Vec3 p_NH_N = Vec3::Zero();
  Vec3 v_NH_N = Vec3::Zero();
  Vec3 euler_rad = Vec3::Zero();
  Vec3 w_NH_H = Vec3::Zero();
  double r_fb = 0.0;  // yaw-damper state: the flight computer's own electronics
};

// Cable measurement at the helicopter end: elevation, azimuth (body axes, E12), length.
struct CableMeasurement {
  double alpha_rad = 0.0;
  double beta_rad = 0.0;
  double length_m = 0.0;
};

// Position reference for the LLC in N: set-point, its velocity and acceleration.
struct PositionReference {
  Vec3 p_N = Vec3::Zero();
  Vec3 v_N = Vec3::Zero();
  Vec3 a_N = Vec3::Zero();
};

// The height commanded of the CoM above the anchor (m), and its rate and acceleration (m/s,
// m/s^2; positive up, away from the deck): controller.h_d_m held, or a supervisor's profile.
struct HeightCommand {
  double h_m = 2.0;
  double rate_mps = 0.0;
  double acc_mps2 = 0.0;
};

// Actuator limits of the autopilot: a, b (rad), dcol and dped (Table I units), F (N).
struct InputLimits {
  double flap_max_rad = 0.25;    // |a|, |b| [decision]
  double dcol_min = -2.5, dcol_max = 0.5;   // [decision] hover needs about -0.93 to -1.2
  double dped_min = -0.5, dped_max = 0.5;   // [decision]
  double tension_min_N = 10.0;   // keeps the cable taut [decision]
  double tension_max_N = 300.0;  // winch limit [decision]
};

// LLC gains (E17): per-axis PD on position in N, as second-order systems.
struct LlcParams {
  Vec3 kp_per_s2{16.0, 16.0, 25.0};
  Vec3 kd_per_s{8.0, 8.0, 10.0};
};

// kRobust: the transient-aware moment model corrected online by the autopilot's model-error
// estimator (tl/control/model_error.h): the same solve over a model whose rotor and cable
// effectiveness and residual accelerations are identified in flight.
enum class HlcFormulation { kPaper, kTransientAware, kRobust };
inline bool TransientAwareModel(HlcFormulation f) { return f != HlcFormulation::kPaper; }

// A correction of the autopilot's model, per body axis, as fractions of its own terms:
// true acceleration = model's + offset + rotor (x) the rotor's part + cable (x) the cable's
// part (+ tail (x) the tail rotor's part, in the moments). Forces per unit mass (m/s^2): the
// rotor's part J [a b dcol], the cable's F l_H / m. Moments as angular accelerations
// (rad/s^2): the main rotor's part M_abdcol [a b dcol] / I, the tail rotor's
// [0, 0, Nped dped], the cable's r_HC x F l_H / I. All zero: the model as it is.
struct ModelCorrection {
  Vec3 force_offset_mps2 = Vec3::Zero();
  Vec3 force_rotor = Vec3::Zero();
  Vec3 force_cable = Vec3::Zero();
  Vec3 moment_offset_radps2 = Vec3::Zero();
  Vec3 moment_rotor = Vec3::Zero();
  Vec3 moment_tail = Vec3::Zero();  // yaw only (the others' tail part is zero)
  Vec3 moment_cable = Vec3::Zero();
};

// One command as the autopilot sent it: the commanded flapping and collective [a, b, dcol],
// the pedal, the tension (N).
struct SentCommand {
  Vec3 abc = Vec3::Zero();
  double dped = 0.0, tension_N = 0.0;
  // With controller.robust.rotor_dynamics: the commands sent to the servos [dlon, dlat,
  // dcol, dped] (Table I units); abc and dped then hold what is expected to act (the mean
  // flapping, the servos' positions; ActuatorModel).
  Eigen::Vector4d servo_cmd = Eigen::Vector4d::Zero();
};

// The robust formulation's model-error estimator (controller.robust): recursive least squares
// with exponential forgetting over the residual of each body axis's translational and
// rotational acceleration, regressed on [1, rotor part, cable part] (and the tail rotor's).
// The tension plan (the robust formulation; tl/control/tension_planner.h): every
// replan_s, the tension over the next horizon_s (or horizon_periods of the deck's slowest
// roll or pitch mode, if longer), piecewise constant on kPlanKnots knots,
// that keeps x and y relative to the anchor small under exact attitude tracking of the deck
// the deck estimator predicts. Cost per knot: weight_position |p|^2 (per m^2) +
// weight_velocity |v|^2 (per (m/s)^2) + weight_rate (per (100 N)^2 of change between knots)
// + weight_pref (per (100 N)^2 from tension_pref_N); tension within [min_tension_N,
// limits.tension_max_N]. The per-tick solve then prefers the plan's tension with
// follow_weight (per (100 N)^2) in place of weight_tension. On measured sensors the plan
// starts from its last prediction of the state now, moved state_gain of the way to the
// navigator's estimate (1: the estimate; truth mode always starts from the estimate).
struct TensionPlanParams {
  bool enabled = false;
  double horizon_s = 2.4;
  double horizon_periods = 1.2;
  double replan_s = 0.2;
  double weight_position = 1.0;
  double weight_velocity = 0.1;
  double weight_rate = 0.01;
  double weight_pref = 1e-4;
  double min_tension_N = 10.0;
  double follow_weight = 10.0;
  double state_gain = 0.5;
  // When the plan starts: once the deck estimator is healthy (false: its frequencies held
  // for one period of the slowest guess after its first sample, then confirmed), or once
  // it is warm (true: every channel has fused warmup_samples consistently, the frequencies
  // still at or near the guess). For a deck whose frequency the guess already has.
  bool start_when_warm = false;
};

struct RobustParams {
  double memory_s = 5.0;          // forgetting time constant (s): lambda = exp(-dt / memory_s)
  double max_gain_error = 0.5;    // |rotor|, |cable| corrections at most this fraction
  double max_force_offset_mps2 = 3.0;     // |force offset| bound (m/s^2)
  double max_moment_offset_radps2 = 3.0;  // |moment offset| bound (rad/s^2)
  double prior_gain_sigma = 0.3;  // initial standard deviation of a gain correction (fraction)
  double prior_offset_sigma = 1.0;  // ... of an offset (m/s^2 or rad/s^2)
  double noise_sigma = 0.1;       // expected residual noise per sample (m/s^2 or rad/s^2)
  double warmup_s = 1.0;          // the correction is applied after this long of data
  // Stabilized forgetting (Kulhavy and Zarrop): the information forgets toward the prior's,
  // Lambda <- lambda Lambda + (1 - lambda) Lambda_0 + phi phi^T / r, so a direction the data
  // do not excite returns to the prior rather than wandering. False: the information forgets
  // toward zero, the covariance bounded by the prior's trace (the estimator until 2026-12-17).
  bool stabilized_forgetting = true;
  // A first-order low-pass of this corner (Hz) on both sides of each translation regression
  // (the measured-minus-model acceleration and its regressors): the relation is linear, so it
  // holds filtered, and the filter keeps most of the velocity estimate's steps at each GNSS
  // fix out, which the commands answer within a tick. 0: unfiltered (the estimator until
  // 2026-12-17).
  double translation_filter_hz = 3.0;
  // The moment observer: a first-order low-pass of this corner (Hz) on what the corrected
  // model leaves of each tick's measured angular acceleration (the rotation regression's
  // residual after its fit), added to the moment offset the HLC and the prediction cancel,
  // each axis within +-max_moment_observer_radps2. It follows a moment faster than the
  // estimator's memory (turbulence through Mu, Mv, Lv; a gust). 0: off (the estimator until
  // 2026-12-18).
  double moment_observer_hz = 0.0;
  double max_moment_observer_radps2 = 20.0;
  // The force observer: the same on the body z axis's translation residual after its fit
  // (low-passed by translation_filter_hz first), added to the force offset the LLC and the
  // prediction cancel (vertical turbulence through Zw). Along x and y the air's force is
  // small (Xu, Yv) and the residual carries the velocity estimate's errors: not there. 0: off.
  double force_observer_hz = 0.0;
  double max_force_observer_mps2 = 5.0;
  // Latency compensation: the HLC and LLC fly on the state predicted to the tick their
  // command acts (tl/control/predictor.h), latency_ticks ahead.
  bool compensate_latency = true;
  // Sensor-age compensation (measured mode): the gyro rates, the attitude integrated from
  // them and the helicopter-end cable angles, each measured some ticks before it arrives
  // (its Sample::measured_tick), are carried to the tick they are used at through the
  // nominal model (its change of the rates and the attitude over each tick since, one RK4
  // step a tick) and the change of the cable's geometric direction (docs/robust.md).
  bool compensate_sensor_latency = true;
  // The rotor and the servos (tl/control/actuator_model.h): with rotor_dynamics the
  // commands sent are those whose tick ends at what the LLC and HLC asked, through the
  // model's flapping rotor and stabilizer bar and four servos of lag servo_tau_s (s), rates
  // servo_rate_per_s (cyclic), servo_rate_dcol_per_s, servo_rate_dped_per_s (Table I units
  // per s) and travel +-cyclic_max (cyclic) and the limits' (collective, pedal); what is
  // expected to act is what the estimator and the prediction see. Off: the static gain map
  // (controller.cyclic_map). The defaults are the truth plant's servos' (docs/truth-plant.md).
  bool rotor_dynamics = false;
  double servo_tau_s = 0.027;
  double servo_rate_per_s = 100.0 / 3.0;
  double servo_rate_dcol_per_s = 20.0;
  double servo_rate_dped_per_s = 100.0 / 9.0;
  double cyclic_max = 2.5;
  TensionPlanParams tension_plan;
};

// x/y hold: an outer loop that trades a bounded attitude offset from the deck for
// position. With the LLC cancelling gravity in body axes, a pitch offset dtheta gives
// x_ddot ~ -g dtheta and a roll offset dphi gives y_ddot ~ +g dphi, so
//   dtheta = +L tanh((kp e_x + kd e_x_dot) / (g L)),  dphi = -L tanh((kp e_y + kd e_y_dot) / (g L)),
// with e the helicopter's position and velocity relative to the anchor in the deck's
// heading axes and L = max_offset_rad, turns the x/y zero dynamics into a damped
// second-order system while |offset| <= L. The attitude law then tracks deck + offset.
// max_offset_rad = 0 turns it off (the core formulations as they were).
// Capture: engaged far from the anchor (beyond capture_near_m) or off the deck's roll or
// pitch (by more than capture_attitude_rad), the bound grows with the
// distance r from the anchor, L + (capture_offset_rad - L) clamp((r - capture_near_m) /
// capture_ramp_m, 0, 1), until the helicopter has stayed within capture_near_m for
// capture_settle_s; then it is L for good (the autopilot keeps the latch). Within
// capture_near_m the bound is L either way, so the hand-over is seamless.
// capture_offset_rad = 0 turns capture off.
struct XyHoldParams {
  double max_offset_rad = 0.0;
  double kp_per_s2 = 0.25;
  double kd_per_s = 1.0;
  double capture_offset_rad = 0.0;
  double capture_near_m = 0.3;
  double capture_ramp_m = 1.0;
  double capture_settle_s = 2.0;
  double capture_attitude_rad = 0.0872664625997164788;  // 5 deg
};

// HLC parameters: attitude PD (E20), the E21 solve's bounds, preference and stopping.
struct HlcParams {
  HlcFormulation formulation = HlcFormulation::kTransientAware;
  Vec3 kp_att_per_s2{100.0, 100.0, 100.0};
  Vec3 kd_att_per_s{20.0, 20.0, 20.0};
  double tension_pref_N = 50.0;        // preferred tension of the redundant solution set
  double max_setpoint_offset_m = 2.0;  // |x_d - x|, |y_d - y| bound
  double weight_x_d = 1.0;             // preference: x_d at the deck anchor (per m^2)
  double weight_y_d = 1.0;             // preference: y_d at the deck anchor (per m^2)
  double weight_tension = 1.0;         // preference: tension at tension_pref_N (per (100 N)^2)
  int max_iterations = 20;
  double residual_tol_Nm = 1e-6;       // a solve meeting the moment within this is 'met'
  XyHoldParams xy_hold;
  RobustParams robust;  // used by kRobust only
};

// How the autopilot turns its commanded flapping (a, b) into the cyclic it sends: as is
// (the paper's E1, a = dlon, b = dlat), or through the inverse of its model's rotor static
// gain (tl/model/rotor.h: CyclicForFlapping), so a rotor with dynamics settles on the
// commanded flapping.
enum class CyclicMap { kIdentity, kStaticGain };

// Everything the autopilot is configured with, including its own model of the vehicle.
struct ControllerParams {
  CyclicMap cyclic_map = CyclicMap::kIdentity;
  HelicopterParams model;
  InputLimits limits;
  LlcParams llc;
  HlcParams hlc;
  double h_d_m = 2.0;  // commanded height of the CoM above the anchor [decision]
};

}  // namespace tl
