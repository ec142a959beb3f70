// The elastic tether and the deck winch that pays it out (issue 11 part 4; docs/winch.md).
// A standalone plant component: the integrator supplies the straight geometric length l
// from the attachment point to the anchor and its rate l' (from the helicopter's state),
// and integrates the three winch states inside the same RK4 step as the rigid body.
//
//   cable   T = 0                                        if l <= L0   (slack)
//           T = max(0, EA (l - L0)/L0 + (eta/L0)(l' - L0'))  otherwise (Kelvin-Voigt, never pushes)
//   drum    L0' = r w          (payout positive)
//           J w' = r T - tau_m - b w
//   motor   tau_m = Sat(r T_cmd + Kp e + Ki I + Dc w),   e = T_cmd - T_loadcell
//           Sat: |tau_m| <= tau_max, cut back linearly to 0 over the last band below the
//           speed limit while motoring (tau_m w < 0)
//   PI      I' = e + (tau_m - tau_unsat) / (Ki T_aw)       (back-calculation anti-windup)
//   slack   (plant.winch.slack_takeup_mps v_t > 0, the rope slack) a take-up speed loop in
//           place of the PI: tau_m = Sat((Dc + b) (w + v_t/r) - b w), so J w' = -(Dc + b)
//           (w + v_t/r) unlimited, and I' = -I / T_aw (the tension loop restarts from 0)
//
// The gains Kp, Ki, Dc are not parameters: MakeWinchPlant places the closed-loop poles of
// the drum + cable (anchor and helicopter held) at -p and -zeta wn +- i wn sqrt(1 - zeta^2).
// Pure functions over (WinchPlant, WinchStateVec, WinchInputs); no allocation, no throw
// in the derivative; MakeWinchPlant throws std::invalid_argument naming the scenario key.
#pragma once

#include <complex>

#include <Eigen/Core>

namespace tl {

// The elastic cable: a straight Kelvin-Voigt rope between drum and attachment point.
struct CableParams {
  double EA_N = 575e3;        // axial stiffness E*A (N): 4 mm Dyneema SK78, MBL 20.1 kN / 3.5 %
  double damping_Ns = 770.0;  // strain-rate damping eta (N s): T_damp = eta * d(strain)/dt,
                              // i.e. c = eta / L0 (N s/m) on (l' - L0'); zeta ~ 0.05 at defaults
};

// The deck winch: drum, geared motor, and its tension loop from a load cell.
struct WinchParams {
  double drum_radius_m = 0.05;          // r (m), cable wound at this radius
  double inertia_kgm2 = 0.02;           // J (kg m^2), drum + motor rotor reflected through the gear
  double friction_Nms = 0.01;           // b (N m s/rad), viscous drum/gear friction
  double torque_max_Nm = 20.0;          // motor torque limit at the drum (N m)
  double speed_max_radps = 48.0;        // drum speed limit (rad/s): 2.4 m/s of cable at r
  double speed_cutback_radps = 4.8;     // band below the speed limit over which torque falls to 0
  double loop_bandwidth_radps = 150.0;  // wn: natural frequency of the loop's complex pole pair
  double loop_damping = 0.7;            // zeta of that pair
  double loop_integrator_radps = 100.0;  // p: the loop's real pole (integral action)
  double design_length_m = 1.5;         // L0 at which the gains are placed (m)
  double antiwindup_s = 0.02;           // T_aw: back-calculation tracking time (s)
  double slack_takeup_mps = 0.0;        // v_t: while the rope is slack the drive reels in at this
                                        // cable speed (m/s) on its speed damping, the integrator
                                        // pulled to 0 over T_aw; 0: off (the tension loop alone)
};

// Both, as a scenario would give them (plant.cable.*, plant.winch.*).
struct WinchCableParams {
  CableParams cable;
  WinchParams winch;
};

// The tension loop's gains, derived from WinchParams by pole placement.
struct WinchGains {
  double kp = 0.0;      // N m per N of tension error (may be negative, > -r)
  double ki = 0.0;      // N m per N s of integrated error
  double dc_Nms = 0.0;  // N m s/rad of drum-speed damping from the encoder
};

// Validated parameters with their gains: build once with MakeWinchPlant, then read only.
struct WinchPlant {
  WinchCableParams params;
  WinchGains gains;
};

// Validates p (throws std::invalid_argument "plant.tether.EA_N: ..." naming the first bad
// key) and places the loop's poles. Also refuses gains that need Kp <= -r (no loop).
WinchPlant MakeWinchPlant(const WinchCableParams& p);

// The winch's three states: drum speed w (rad/s, payout positive), paid-out unstretched
// length L0 (m), integral of the tension error I (N s).
using WinchStateVec = Eigen::Vector3d;
namespace widx {
inline constexpr int kDrumSpeed = 0, kPaidOut = 1, kIntegral = 2;
}

// The winch's regimes: the rope's and the motor's torque limit's, each either from the
// state or held over a step, so that the integrator can step up to a switch between them
// and across it (TruthRk4Step: RK4 keeps its order only where the derivative is smooth).
// kFromState: as the state says. Held, each regime's law is continued smoothly past its
// boundary: kPulling, the taut law T = (EA s + eta s')/L0 even where that is <= 0; kFree,
// T = 0; kUnlimited, the loop's torque demand as it is; kHigh, kLow, the limit +-tau_lim(w)
// (TorqueLimit) whatever the demand.
enum class CableRegime { kFromState, kPulling, kFree };
enum class TorqueRegime { kFromState, kUnlimited, kHigh, kLow };
struct WinchRegime {
  CableRegime cable = CableRegime::kFromState;
  TorqueRegime torque = TorqueRegime::kFromState;
  bool operator==(const WinchRegime&) const = default;
};

// What the integrator hands the winch at one derivative evaluation.
struct WinchInputs {
  double length_m = 0.0;          // l: straight distance attachment point -> anchor (m)
  double length_rate_mps = 0.0;   // l' (m/s), > 0 when the helicopter moves away
  double tension_cmd_N = 0.0;     // T_cmd, the autopilot's F (N); negative taken as 0
  double loadcell_N = 0.0;        // the loop's tension measurement (N); the true tension
                                  // at this stage models an ideal kHz-rate drive loop
  bool drive_enabled = true;      // false: motor torque 0 (drive off, drum free), I frozen
  WinchRegime regime;             // kFromState but inside an integrator's step
};

enum class [[nodiscard]] WinchStatus { kOk, kNonFinite, kNoCablePaidOut };
const char* ToString(WinchStatus s);

// What the winch produced besides the derivative.
struct WinchOutputs {
  double tension_N = 0.0;        // cable tension on the helicopter and the drum (N), >= 0
  double motor_torque_Nm = 0.0;  // applied motor torque, reel-in positive (N m)
  bool taut = false;             // tension_N > 0
  bool torque_limited = false;   // the torque or speed limit cut the loop's demand
  WinchRegime state_regime;      // the regimes the state is in (never kFromState)
  // How far the state is inside the input's held regimes: > 0 inside, <= 0 across the
  // boundary; continuous along a trajectory (the integrator locates their zeros).
  // CableSwitch (N) or its negative; the torque limit's margin (N m) for the demand.
  double cable_stay_N = 0.0;
  double torque_stay_Nm = 0.0;
};

// Cable tension (N, >= 0) for winch state s, geometric length l (m) and its rate l' (m/s).
// Slack (0) when l <= L0; the damping term never makes it negative. L0 <= 0 gives 0.
double CableTension(const WinchPlant& w, const WinchStateVec& s, double length_m,
                    double length_rate_mps);
// The same in a regime held over a step (CableRegime); kFromState is CableTension.
double CableTension(const WinchPlant& w, const WinchStateVec& s, double length_m,
                    double length_rate_mps, CableRegime regime);

// The rope's switching function (N): min(EA s, EA s + eta s')/L0, s = l - L0 the stretch
// and s' = l' - L0' its rate. The rope pulls iff it is > 0 (then the tension is the taut
// law's); it is continuous along a trajectory, where the tension may jump (snap taut).
// L0 <= 0 gives 0 (no rope).
double CableSwitch(const WinchPlant& w, const WinchStateVec& s, double length_m,
                   double length_rate_mps);

// Time derivative of the winch states for inputs in. kNoCablePaidOut when L0 < 1 mm
// (the drum has reeled in all the cable), kNonFinite on NaN/Inf; *s_dot untouched then.
WinchStatus WinchDerivative(const WinchPlant& w, const WinchStateVec& s, const WinchInputs& in,
                            WinchStateVec* s_dot, WinchOutputs* out = nullptr);

// The equilibrium holding tension_N (N, > 0) at rest with the helicopter at length_m (m):
// L0 = l EA / (EA + T), drum at rest, integrator 0 (the feedforward r T_cmd holds it).
WinchStateVec WinchStateAtTension(const WinchPlant& w, double length_m, double tension_N);

// Elastic energy in the cable (J) at length l (m): EA (l - L0)^2 / (2 L0) when taut, else 0.
double CableElasticEnergy(const WinchPlant& w, const WinchStateVec& s, double length_m);

// The modes of the cable, drum and loop at paid-out length L0_m (m) with a helicopter of
// mass heli_mass_kg (kg) and axial (heave) damping heli_damping_Nspm (N s/m, e.g. -m Zw).
struct WinchModes {
  double axial_radps = 0.0;    // sqrt(EA / (L0 m)): helicopter on the cable, drum held
  double drum_radps = 0.0;     // sqrt(r^2 EA / (L0 J)): drum on the cable, helicopter held
  double coupled_radps = 0.0;  // sqrt(EA/L0 (1/m + r^2/J)): both free, no loop
  // Eigenvalues (1/s) of the linearised loop [l, l', w, L0, I], fastest first: with the
  // tension loop closed, and open (motor torque held, as while it is limited or the
  // drive is off).
  Eigen::Matrix<std::complex<double>, 5, 1> closed_loop;
  Eigen::Matrix<std::complex<double>, 5, 1> open_loop;
  double fastest_radps = 0.0;       // max |eigenvalue| of the closed loop (1/s)
  double fastest_open_radps = 0.0;  // max |eigenvalue| of the open loop (1/s)
};
WinchModes ComputeWinchModes(const WinchPlant& w, double L0_m, double heli_mass_kg,
                             double heli_damping_Nspm);

// Classical RK4 at step h on eigenvalue lambda: |1 + z + z^2/2 + z^3/6 + z^4/24|, z = lambda h.
double Rk4Amplification(std::complex<double> lambda, double h_s);

// The fewest RK4 sub-steps n of dt_s such that every eigenvalue of modes, closed and open
// loop, has |lambda| dt/n <= max_lambda_h (2.83: the stability limit on the imaginary axis).
int Rk4SubstepsNeeded(const WinchModes& modes, double dt_s, double max_lambda_h);

// Counters for the run summary, accumulated once per plant step.
struct WinchCounters {
  double slack_s = 0.0;               // time with no tension (s)
  double taut_s = 0.0;                // time with tension (s)
  double peak_tension_N = 0.0;        // max tension seen (N)
  double tracking_sq_N2s = 0.0;       // integral of (T_cmd - T)^2 over taut time (N^2 s)
};
// Adds one step of dt_s ending with tension_N against the command tension_cmd_N (N).
void AccumulateWinchCounters(double dt_s, double tension_N, double tension_cmd_N,
                             WinchCounters* c);
// RMS of (T_cmd - T) over the taut time (N); 0 when the cable was never taut.
double TensionTrackingRms(const WinchCounters& c);

}  // namespace tl
