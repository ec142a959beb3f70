// The paper's plant (docs/model.md sections 2-5): the 13-state rigid-body helicopter with the
// identified force/moment model and a straight, taut tether to the deck anchor.
// Pure functions over (params, state, input, deck motion); no allocation, no throw.
#pragma once

#include "tl/common/types.h"
#include "tl/model/helicopter_model.h"
#include "tl/model/rotor.h"
#include "tl/plant/contact.h"
#include "tl/plant/servos.h"
#include "tl/plant/winch.h"
#include "tl/ship/deck_motion.h"

namespace tl {

// The rotor's response to the cyclic (plant.rotor): instantaneous as the paper's E1
// (the flapping angles are the cyclic, a = dlon, b = dlat), or the identified first-order
// flapping and stabilizer bar (tl/model/rotor.h, docs/truth-plant.md).
enum class RotorModel { kQuasiStatic, kFlapping };
// The tether (plant.cable): an ideal tension source (the commanded tension, clamped at 0),
// or an elastic rope paid out by the deck winch, which follows the commanded tension with
// its own loop (tl/plant/winch.h, docs/winch.md).
enum class CableModel { kIdeal, kElastic };

// The truth plant's integrator (sim.plant_integrator): classical RK4 at a fixed
// sim.plant_substeps steps a tick, or Dormand-Prince 5(4), its step adapted to keep the
// local error under sim.plant_tolerance and at most sim.dt_s / sim.plant_substeps.
enum class PlantIntegrator { kRk4, kDopri5 };

// Parameters of the plant: the truth model of the helicopter, its rotor, servos and tether.
struct PlantParams {
  HelicopterParams heli;
  RotorModel rotor = RotorModel::kQuasiStatic;
  CableModel cable = CableModel::kIdeal;
  WinchPlant winch;        // the elastic cable and the winch, validated (MakeWinchPlant)
  bool servos_enabled = false;  // plant.servos.enabled: the commands pass through ServoStep
  ServoParams servos;
  SkidContactParams contact;  // plant.contact: the skids against the deck (off: no contact)
  int substeps = 1;        // RK4 sub-steps per sim.dt_s (sim.plant_substeps)
  PlantIntegrator integrator = PlantIntegrator::kRk4;
  double tolerance = 1e-8;  // Dormand-Prince: local error per step, max over the states of
                            // |error| / (1 + |state|) (sim.plant_tolerance)
};

// The truth plant's states beyond the rigid body's 13: the rotor's [a, b, c, d] (rad;
// zero and unused with the quasi-static rotor), the winch's [drum speed (rad/s),
// paid-out length (m), tension-error integral (N s)] (zero and unused with the ideal cable)
// and the skids' stick anchors (StickAnchors, m in deck axes; zero and unused without
// contact; discrete: held over a step, slipped between steps).
using ExtraVec = Eigen::Matrix<double, 7 + 2 * kSkidPoints, 1>;
namespace xidx {
inline constexpr int kRotor = 0, kWinch = 4, kContact = 7;
}
// True when the plant has states beyond the rigid body's or sub-steps (TruthRk4Step).
bool IsTruthPlant(const PlantParams& p);

// The truth plant's own states held by a command at the rigid-body state x over the anchor
// p_NS_N: the rotor at its steady state for the cyclic dlon, dlat at x's body rates
// (flapping), the winch at rest holding tension_N (> 0) at x's cable length (elastic);
// the stick anchors under the skids (contact, over surface, which must then be given);
// zero where the plant has no such states.
ExtraVec ExtraStatesHeldBy(const PlantParams& params, const StateVec& x, const Vec3& p_NS_N, double dlon, double dlat,
                           double tension_N, const DeckSurface* surface = nullptr);

// Straight cable from the attachment point A_H = p_NH_N + R_NH r_HC to the anchor A_S.
struct CableGeometry {
  double length_m = 0.0;
  Vec3 l_H = Vec3::UnitZ();  // unit vector helicopter -> deck, body axes
};

enum class [[nodiscard]] PlantStatus { kOk, kNonFinite, kSingularAttitude, kCableCollapsed, kStepLimit };
const char* ToString(PlantStatus s);

// What the plant applied besides the state derivative.
struct PlantOutputs {
  CableGeometry cable;
  double applied_tension_N = 0.0;  // max(command, 0), or the elastic cable's: it only pulls
  WinchOutputs winch;              // the elastic cable's winch at this state (else default)
  int cable_switches = 0;          // TruthRk4Step: the rope's switches it stepped to (slack, taut)
  int torque_switches = 0;         // TruthRk4Step: the motor's torque limit's switches
  int steps = 0;                   // TruthRk4Step: accepted steps (RK4: sub-steps, one more a switch)
  int rejected_steps = 0;          // TruthRk4Step: Dormand-Prince's steps redone smaller
  double next_step_s = 0.0;        // TruthRk4Step, Dormand-Prince: the step to try first next tick
  SkidContactResult contact;       // the skids' contact at the step's end (plant.contact; else none)
  // TruthRk4Step, plant.contact: the sub-steps (accepted steps) that began with no skid
  // touching and ended with one, and the first one's start: its time and state (the
  // helicopter just before the touch, no contact force yet).
  int touches = 0;
  double touch_t_s = 0.0;
  StateVec touch_x = StateVec::Zero();
};

CableGeometry ComputeCable(const HelicopterParams& p, const Vec3& p_NH_N, const Mat3& R_NH,
                           const Vec3& p_NS_N);

// The air at rest (the plant's wind arguments' default).
inline const Vec3 kStillAir = Vec3::Zero();

// State derivative for inputs u with the deck anchor at p_NS_N and the air moving at
// v_wind_N (m/s, N: the aerodynamic terms see the air-relative velocity).
// Returns kSingularAttitude within 1e-9 rad of theta = +-pi/2, kCableCollapsed when the
// attachment point reaches the anchor (direction undefined), kNonFinite on NaN/Inf.
PlantStatus PlantDerivative(const PlantParams& params, const StateVec& x, const Inputs& u,
                            const Vec3& p_NS_N, StateVec* x_dot, PlantOutputs* out = nullptr,
                            const Vec3& v_wind_N = kStillAir);

// One classical RK4 step of dt_s from t_s, inputs held (zero-order hold), deck anchor
// evaluated at t, t + dt/2, t + dt, the wind v_wind_N held. On a non-ok status x is left
// unchanged.
PlantStatus Rk4Step(const PlantParams& params, const DeckMotionParams& deck, double t_s,
                    double dt_s, const Inputs& u, StateVec* x, const Vec3& v_wind_N = kStillAir);

// The truth plant's derivative: the rigid body (as PlantDerivative) driven by the rotor's
// flapping states (plant.rotor flapping; the cyclic u.a = dlon, u.b = dlat drives them)
// and the elastic cable's tension (plant.cable elastic; the winch follows u.tension_N),
// and the derivative of the extra states. v_NS_N: the anchor's velocity (m/s); regime:
// the winch's, from the state or held over a step (WinchRegime).
// surface: the deck's plane (its anchor the same as p_NS_N), which the skids touch
// (plant.contact; with it null or contact off, no contact force).
// Statuses as PlantDerivative, and kNonFinite for a winch that cannot go on.
PlantStatus TruthDerivative(const PlantParams& params, const StateVec& x, const ExtraVec& e, const Inputs& u,
                            const Vec3& p_NS_N, const Vec3& v_NS_N, StateVec* x_dot, ExtraVec* e_dot,
                            PlantOutputs* out = nullptr, const WinchRegime& regime = {},
                            const Vec3& v_wind_N = kStillAir, const DeckSurface* surface = nullptr);

// The tension the tether applies at the state (x, e) with the command u held (N, >= 0):
// the rope's (plant.cable elastic, from its stretch and stretch rate), or the command
// clamped at zero. v_NS_N: the anchor's velocity (m/s).
double AppliedTension(const PlantParams& params, const StateVec& x, const ExtraVec& e, const Inputs& u,
                      const Vec3& p_NS_N, const Vec3& v_NS_N);
// The same with the state's rotation R_NH and cable geometry already at hand.
double AppliedTension(const PlantParams& params, const StateVec& x, const Mat3& R_NH, const CableGeometry& cable,
                      const ExtraVec& e, const Inputs& u, const Vec3& v_NS_N);

// params.substeps classical RK4 steps of dt_s / substeps from t_s over the full truth
// state (x, e), inputs held. On the elastic cable each sub-step holds the winch's regimes
// (the rope pulling or free, the motor's torque limited or not) and ends at the first
// switch, located on the step's cubic Hermite interpolant to 1e-12 of the sub-step, then
// goes on in the new regime (at most kMaxWinchSwitches a sub-step; beyond that the next
// sub-step takes the regime its start is in), so that the snap-taut jump, the slack kink
// and the torque limit's kinks keep RK4's fourth order (docs/truth-plant.md).
// out (may be null) receives what the plant applied at the end of the step. On a non-ok
// status x and e are left unchanged. first_step_s: Dormand-Prince's first step to try
// (0: dt / substeps), as out->next_step_s of the tick before proposes it. v_wind_N: the
// wind held over the step (m/s, N). With plant.contact, each stage sees the deck's whole
// surface at its time, the skids' stick anchors slip between sub-steps (SlipStickAnchors;
// after each accepted Dormand-Prince step), and out counts the steps that began clear of
// the deck and ended touching (touches, with the first one's start).
inline constexpr int kMaxWinchSwitches = 8;
PlantStatus TruthRk4Step(const PlantParams& params, const DeckMotionParams& deck, double t_s, double dt_s,
                         const Inputs& u, StateVec* x, ExtraVec* e, PlantOutputs* out = nullptr,
                         double first_step_s = 0.0, const Vec3& v_wind_N = kStillAir);

}  // namespace tl
