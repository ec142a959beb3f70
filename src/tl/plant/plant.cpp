#include "tl/plant/plant.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace tl {

const char* ToString(PlantStatus s) {
  switch (s) {
    case PlantStatus::kOk: return "ok";
    case PlantStatus::kNonFinite: return "non-finite state";
    case PlantStatus::kSingularAttitude: return "singular attitude (pitch at +-90 deg)";
    case PlantStatus::kCableCollapsed: return "cable length reached zero";
    case PlantStatus::kStepLimit:
      return "plant integrator's step fell below 1e-12 s or a tick took over 100000 steps (sim.plant_tolerance too "
             "tight?)";
  }
  return "unknown";
}

CableGeometry ComputeCable(const HelicopterParams& p, const Vec3& p_NH_N, const Mat3& R_NH,
                           const Vec3& p_NS_N) {
  const Vec3 d_N = p_NS_N - (p_NH_N + R_NH * p.r_HC_H);
  CableGeometry c;
  c.length_m = d_N.norm();
  if (c.length_m > 0.0) c.l_H = R_NH.transpose() * (d_N / c.length_m);
  return c;
}

namespace {

// The state's attitude trigonometry, rotation and straight cable to the anchor.
struct StateGeometry {
  EulerTrig trig;
  Mat3 R_NH;
  CableGeometry cable;
  StateGeometry(const HelicopterParams& p, const StateVec& x, const Vec3& p_NS_N)
      : trig(Euler(x)), R_NH(RotationFromEuler(trig)), cable(ComputeCable(p, PosN(x), R_NH, p_NS_N)) {}
};

// The statuses that stop a derivative before its geometry (non-finite, pitch at +-90 deg)
// and after it (the cable collapsed).
PlantStatus CheckState(const StateVec& x) {
  if (!x.allFinite()) return PlantStatus::kNonFinite;
  if (std::abs(std::cos(Euler(x)[1])) < 1e-9) return PlantStatus::kSingularAttitude;
  return PlantStatus::kOk;
}

// The rigid body's derivative for the inputs applied (the flapping and tension the plant
// applies): the wrench, Newton-Euler in body axes (E2), the kinematics (E3) and the yaw
// damper. trig, R_NH: the state's attitude; l_H: the cable's direction; v_wind_N: the
// air's velocity (m/s, N), which the aerodynamic terms see the helicopter's relative to;
// contact: the skids' wrench (may be null: none).
void RigidBodyDerivative(const HelicopterParams& p, const StateVec& x, const EulerTrig& trig, const Mat3& R_NH,
                         const Vec3& l_H, const Inputs& applied, const Vec3& v_wind_N, StateVec* x_dot,
                         const SkidContactResult* contact = nullptr) {
  const Vec3 v_H = VelH(x), w_H = RateH(x);
  const double r_fb = x[idx::kRfb];
  // The aerodynamic terms see the air-relative velocity; still air leaves v_H as it is.
  const Vec3 v_air_H = v_wind_N.isZero(0.0) ? v_H : Vec3(v_H - R_NH.transpose() * v_wind_N);
  Wrench wr = BodyWrench(p, R_NH, v_air_H, w_H, r_fb, applied, l_H);
  if (contact != nullptr) {
    wr.force_H += contact->force_H;
    wr.moment_H += contact->moment_H;
  }
  *x_dot = RigidBodyStateDerivative(p, trig, R_NH, v_H, w_H, r_fb, wr);
}

}  // namespace

PlantStatus PlantDerivative(const PlantParams& params, const StateVec& x, const Inputs& u,
                            const Vec3& p_NS_N, StateVec* x_dot, PlantOutputs* out, const Vec3& v_wind_N) {
  const HelicopterParams& p = params.heli;
  if (const PlantStatus st = CheckState(x); st != PlantStatus::kOk) return st;

  // Geometry: rotation and the straight cable to the anchor.
  const StateGeometry g(p, x, p_NS_N);
  const CableGeometry& cable = g.cable;
  if (cable.length_m < 1e-9) return PlantStatus::kCableCollapsed;

  // Wrench with the tension clamped at zero: the cable only pulls.
  Inputs applied = u;
  applied.tension_N = std::max(u.tension_N, 0.0);
  RigidBodyDerivative(p, x, g.trig, g.R_NH, cable.l_H, applied, v_wind_N, x_dot);

  if (out != nullptr) {
    out->cable = cable;
    out->applied_tension_N = applied.tension_N;
  }
  return x_dot->allFinite() ? PlantStatus::kOk : PlantStatus::kNonFinite;
}

PlantStatus Rk4Step(const PlantParams& params, const DeckMotionParams& deck, double t,
                    double dt, const Inputs& u, StateVec* x, const Vec3& v_wind_N) {
  StateVec k1, k2, k3, k4;
  const Vec3 a0 = DeckAnchorAt(deck, t);
  const Vec3 ah = DeckAnchorAt(deck, t + 0.5 * dt);
  const Vec3 a1 = DeckAnchorAt(deck, t + dt);
  PlantStatus s;
  if ((s = PlantDerivative(params, *x, u, a0, &k1, nullptr, v_wind_N)) != PlantStatus::kOk) return s;
  if ((s = PlantDerivative(params, *x + 0.5 * dt * k1, u, ah, &k2, nullptr, v_wind_N)) != PlantStatus::kOk) return s;
  if ((s = PlantDerivative(params, *x + 0.5 * dt * k2, u, ah, &k3, nullptr, v_wind_N)) != PlantStatus::kOk) return s;
  if ((s = PlantDerivative(params, *x + dt * k3, u, a1, &k4, nullptr, v_wind_N)) != PlantStatus::kOk) return s;
  const StateVec next = *x + (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  if (!next.allFinite()) return PlantStatus::kNonFinite;
  *x = next;
  return PlantStatus::kOk;
}

namespace {

// d/dt of the straight cable's length (m/s): the anchor's velocity against the attachment
// point's, along the cable (helicopter -> deck).
double CableLengthRate(const HelicopterParams& p, const Mat3& R_NH, const Vec3& v_H, const Vec3& w_H,
                       const CableGeometry& cable, const Vec3& v_NS_N) {
  const Vec3 v_attach_N = R_NH * (v_H + w_H.cross(p.r_HC_H));
  return (R_NH * cable.l_H).dot(v_NS_N - v_attach_N);
}

// The winch at the state (x, e) with its rotation R_NH and cable at hand, the command u
// held, in regime: its derivative *ws_dot, the rope's tension *tension_N and the outputs
// *wo (may be null). The load cell reads that tension (an ideal kHz-rate drive loop).
WinchStatus WinchAtState(const PlantParams& params, const StateVec& x, const Mat3& R_NH, const CableGeometry& cable,
                         const ExtraVec& e, const Inputs& u, const Vec3& v_NS_N, const WinchRegime& regime,
                         WinchStateVec* ws_dot, double* tension_N, WinchOutputs* wo) {
  WinchInputs wi;
  wi.length_m = cable.length_m;
  wi.length_rate_mps = CableLengthRate(params.heli, R_NH, VelH(x), RateH(x), cable, v_NS_N);
  wi.tension_cmd_N = u.tension_N;
  wi.regime = regime;
  const WinchStateVec ws = e.segment<3>(xidx::kWinch);
  wi.loadcell_N = CableTension(params.winch, ws, wi.length_m, wi.length_rate_mps, regime.cable);
  *tension_N = wi.loadcell_N;
  return WinchDerivative(params.winch, ws, wi, ws_dot, wo);
}

}  // namespace

bool IsTruthPlant(const PlantParams& p) {
  return p.rotor == RotorModel::kFlapping || p.cable == CableModel::kElastic || p.substeps > 1 ||
         p.integrator == PlantIntegrator::kDopri5 || p.contact.enabled;
}

ExtraVec ExtraStatesHeldBy(const PlantParams& params, const StateVec& x, const Vec3& p_NS_N, double dlon, double dlat,
                           double tension_N, const DeckSurface* surface) {
  ExtraVec e = ExtraVec::Zero();
  if (params.rotor == RotorModel::kFlapping) {
    e.segment<4>(xidx::kRotor) = RotorSteadyState(params.heli, dlat, dlon, RateH(x)[0], RateH(x)[1]);
  }
  if (params.cable == CableModel::kElastic) {
    const StateGeometry g(params.heli, x, p_NS_N);
    e.segment<3>(xidx::kWinch) = WinchStateAtTension(params.winch, g.cable.length_m, tension_N);
  }
  if (params.contact.enabled && surface != nullptr) {
    // Every anchor under its point: the stick springs start unstretched.
    StickAnchors anchors = StickAnchors::Zero();
    SlipStickAnchors(params.contact, PosN(x), RotationFromEuler(Euler(x)), *surface, SkidContactResult{}, &anchors);
    e.segment<2 * kSkidPoints>(xidx::kContact) = anchors;
  }
  return e;
}

PlantStatus TruthDerivative(const PlantParams& params, const StateVec& x, const ExtraVec& e, const Inputs& u,
                            const Vec3& p_NS_N, const Vec3& v_NS_N, StateVec* x_dot, ExtraVec* e_dot,
                            PlantOutputs* out, const WinchRegime& regime, const Vec3& v_wind_N,
                            const DeckSurface* surface) {
  const HelicopterParams& p = params.heli;
  if (!e.allFinite()) return PlantStatus::kNonFinite;
  if (const PlantStatus st = CheckState(x); st != PlantStatus::kOk) return st;

  // Geometry: rotation and the straight cable to the anchor.
  const StateGeometry g(p, x, p_NS_N);
  const Mat3& R_NH = g.R_NH;
  const CableGeometry& cable = g.cable;
  if (cable.length_m < 1e-9) return PlantStatus::kCableCollapsed;
  const Vec3 w_H = RateH(x);
  e_dot->setZero();

  // The rotor: the flapping angles the wrench sees, and their dynamics.
  Inputs applied = u;
  if (params.rotor == RotorModel::kFlapping) {
    const RotorState r = e.segment<4>(xidx::kRotor);
    e_dot->segment<4>(xidx::kRotor) = RotorDerivative(p, r, u.b, u.a, w_H[0], w_H[1]);
    applied.a = r[rotor_idx::kA];
    applied.b = r[rotor_idx::kB];
  }

  // The tether: the commanded tension (clamped at zero), or the elastic rope's in its
  // regime, with the winch's dynamics from the cable's length and its rate.
  if (params.cable == CableModel::kElastic) {
    WinchStateVec ws_dot;
    if (WinchAtState(params, x, R_NH, cable, e, u, v_NS_N, regime, &ws_dot, &applied.tension_N,
                     out != nullptr ? &out->winch : nullptr) != WinchStatus::kOk) {
      return PlantStatus::kNonFinite;
    }
    e_dot->segment<3>(xidx::kWinch) = ws_dot;
  } else {
    applied.tension_N = std::max(u.tension_N, 0.0);
  }

  // The skids against the deck, their stick anchors held.
  SkidContactResult contact;
  const bool skids = params.contact.enabled && surface != nullptr;
  if (skids) {
    contact = SkidContact(params.contact, PosN(x), R_NH, VelH(x), w_H, *surface,
                          e.segment<2 * kSkidPoints>(xidx::kContact));
  }
  RigidBodyDerivative(p, x, g.trig, R_NH, cable.l_H, applied, v_wind_N, x_dot, skids ? &contact : nullptr);

  if (out != nullptr) {
    out->cable = cable;
    out->applied_tension_N = applied.tension_N;
    out->contact = contact;
  }
  return x_dot->allFinite() && e_dot->allFinite() ? PlantStatus::kOk : PlantStatus::kNonFinite;
}

double AppliedTension(const PlantParams& params, const StateVec& x, const Mat3& R_NH, const CableGeometry& cable,
                      const ExtraVec& e, const Inputs& u, const Vec3& v_NS_N) {
  if (params.cable != CableModel::kElastic) return std::max(u.tension_N, 0.0);
  return CableTension(params.winch, e.segment<3>(xidx::kWinch), cable.length_m,
                      CableLengthRate(params.heli, R_NH, VelH(x), RateH(x), cable, v_NS_N));
}

double AppliedTension(const PlantParams& params, const StateVec& x, const ExtraVec& e, const Inputs& u,
                      const Vec3& p_NS_N, const Vec3& v_NS_N) {
  if (params.cable != CableModel::kElastic) return std::max(u.tension_N, 0.0);
  const StateGeometry g(params.heli, x, p_NS_N);
  return AppliedTension(params, x, g.R_NH, g.cable, e, u, v_NS_N);
}

namespace {

// The truth plant's full state (x, e), its derivative there, its cable, and the winch's
// outputs (regimes and their margins; default on the ideal cable).
struct TruthPoint {
  StateVec x;
  ExtraVec e;
  StateVec x_dot;
  ExtraVec e_dot;
  CableGeometry cable;
  WinchOutputs winch;
  SkidContactResult contact;
};

// What surrounds the helicopter over a step: the deck, the wind held over it (m/s, N), and
// whether the skids can touch the deck (plant.contact).
struct Surroundings {
  const DeckMotionParams& deck;
  const Vec3& v_wind_N;
  bool contact = false;
};

// The anchor's position and velocity at one time, and the wind; with contact, the deck's
// whole surface.
struct AnchorAt {
  Vec3 p_NS_N, v_NS_N, v_wind_N;
  bool contact = false;
  DeckSurface surface;
  AnchorAt() = default;
  AnchorAt(const Surroundings& env, double t_s) : v_wind_N(env.v_wind_N), contact(env.contact) {
    if (contact) {
      surface = DeckSurfaceOf(DeckAt(env.deck, t_s));
      p_NS_N = surface.p_NS_N;
      v_NS_N = surface.v_NS_N;
    } else {
      DeckAnchorMotionAt(env.deck, t_s, &p_NS_N, &v_NS_N);
    }
  }
  // The surface TruthDerivative takes (null without contact).
  const DeckSurface* Surface() const { return contact ? &surface : nullptr; }
};

// Fills pt's derivative and winch outputs at its state in regime, the anchor at a.
PlantStatus Evaluate(const PlantParams& params, const Inputs& u, const AnchorAt& a, const WinchRegime& regime,
                     TruthPoint* pt) {
  PlantOutputs po;
  const PlantStatus s =
      TruthDerivative(params, pt->x, pt->e, u, a.p_NS_N, a.v_NS_N, &pt->x_dot, &pt->e_dot, &po, regime, a.v_wind_N,
                      a.Surface());
  pt->cable = po.cable;
  pt->winch = po.winch;
  pt->contact = po.contact;
  return s;
}

// Between steps, at pt (its derivative and contact filled, the anchor at a): the skids'
// stick anchors slipped (SlipStickAnchors), and pt's derivative again when a pushing point's
// anchor moved. Nothing without contact.
PlantStatus SlipAnchors(const PlantParams& params, const Inputs& u, const AnchorAt& a, const WinchRegime& regime,
                        TruthPoint* pt) {
  if (!params.contact.enabled) return PlantStatus::kOk;
  StickAnchors anchors = pt->e.segment<2 * kSkidPoints>(xidx::kContact);
  const bool slipped = SlipStickAnchors(params.contact, PosN(pt->x), RotationFromEuler(Euler(pt->x)), a.surface,
                                        pt->contact, &anchors);
  pt->e.segment<2 * kSkidPoints>(xidx::kContact) = anchors;
  return slipped ? Evaluate(params, u, a, regime, pt) : PlantStatus::kOk;
}

// A step of the skids from `from` (at t0_s) to `to`: a touch when none touched at its start
// and one does at its end; the first of a tick's touches is kept with its start.
struct Touches {
  int count = 0;
  double t_s = 0.0;
  StateVec x = StateVec::Zero();
  void Step(int from_touching, const StateVec& from_x, double t0_s, int to_touching) {
    if (from_touching != 0 || to_touching == 0) return;
    if (count++ == 0) {
      t_s = t0_s;
      x = from_x;
    }
  }
  void Step(const TruthPoint& from, double t0_s, const TruthPoint& to) {
    Step(from.contact.touching, from.x, t0_s, to.contact.touching);
  }
  void Into(PlantOutputs* out) const {
    out->touches = count;
    out->touch_t_s = t_s;
    out->touch_x = x;
  }
};

// The winch's outputs alone at (x, e) in regime, the anchor at a (the geometry and the
// winch, not the rigid body: for the switches' margins), and the cable (may be null).
// false if it cannot be evaluated.
bool WinchAt(const PlantParams& params, const StateVec& x, const ExtraVec& e, const Inputs& u, const AnchorAt& a,
             const WinchRegime& regime, WinchOutputs* out, CableGeometry* cable = nullptr) {
  const StateGeometry g(params.heli, x, a.p_NS_N);
  if (cable != nullptr) *cable = g.cable;
  WinchStateVec ws_dot;
  double tension_N = 0.0;
  return WinchAtState(params, x, g.R_NH, g.cable, e, u, a.v_NS_N, regime, &ws_dot, &tension_N, out) ==
         WinchStatus::kOk;
}

// One classical RK4 step of h from p0 (its derivative filled, in regime) to *x1, *e1,
// the anchor at the step's middle (mid) and end (end).
PlantStatus Rk4Segment(const PlantParams& params, const Inputs& u, const WinchRegime& regime, const TruthPoint& p0,
                       double h, const AnchorAt& mid, const AnchorAt& end, StateVec* x1, ExtraVec* e1) {
  StateVec k2, k3, k4;
  ExtraVec j2, j3, j4;
  PlantStatus s;
  const StateVec& x = p0.x;
  const ExtraVec& e = p0.e;
  if ((s = TruthDerivative(params, x + 0.5 * h * p0.x_dot, e + 0.5 * h * p0.e_dot, u, mid.p_NS_N, mid.v_NS_N, &k2,
                           &j2, nullptr, regime, mid.v_wind_N, mid.Surface())) != PlantStatus::kOk) {
    return s;
  }
  if ((s = TruthDerivative(params, x + 0.5 * h * k2, e + 0.5 * h * j2, u, mid.p_NS_N, mid.v_NS_N, &k3, &j3,
                           nullptr, regime, mid.v_wind_N, mid.Surface())) != PlantStatus::kOk) {
    return s;
  }
  if ((s = TruthDerivative(params, x + h * k3, e + h * j3, u, end.p_NS_N, end.v_NS_N, &k4, &j4, nullptr,
                           regime, end.v_wind_N, end.Surface())) != PlantStatus::kOk) {
    return s;
  }
  *x1 = x + (h / 6.0) * (p0.x_dot + 2.0 * k2 + 2.0 * k3 + k4);
  *e1 = e + (h / 6.0) * (p0.e_dot + 2.0 * j2 + 2.0 * j3 + j4);
  return x1->allFinite() && e1->allFinite() ? PlantStatus::kOk : PlantStatus::kNonFinite;
}

// The margin of one of the winch's held regimes (WinchOutputs' cable_stay_N, torque_stay_Nm).
using StayOf = double (*)(const WinchOutputs&);
double CableStay(const WinchOutputs& w) { return w.cable_stay_N; }
double TorqueStay(const WinchOutputs& w) { return w.torque_stay_Nm; }

// Where in a step of h from p0 (at t0_s) to p1 (derivatives filled, held regime) the
// margin stay crosses zero: the fraction theta in (0, 1] of the step, on the step's cubic
// Hermite interpolant of the state (fourth order, as the step), by Illinois' regula falsi
// to 1e-12. The fraction returned is on p1's side of the switch.
double LocateSwitch(const PlantParams& params, const Surroundings& env, const Inputs& u,
                    const WinchRegime& regime, double t0_s, double h, const TruthPoint& p0, const TruthPoint& p1,
                    StayOf stay) {
  const auto g_at = [&](double th) {
    const double th2 = th * th, th3 = th2 * th;
    const double h00 = 2.0 * th3 - 3.0 * th2 + 1.0, h10 = (th3 - 2.0 * th2 + th) * h;
    const double h01 = 3.0 * th2 - 2.0 * th3, h11 = (th3 - th2) * h;
    const StateVec x = h00 * p0.x + h10 * p0.x_dot + h01 * p1.x + h11 * p1.x_dot;
    const ExtraVec e = h00 * p0.e + h10 * p0.e_dot + h01 * p1.e + h11 * p1.e_dot;
    WinchOutputs w;
    return WinchAt(params, x, e, u, AnchorAt(env, t0_s + th * h), regime, &w) ? stay(w) : 0.0;
  };
  double a = 0.0, b = 1.0, ga = stay(p0.winch), gb = stay(p1.winch);
  int side = 0;
  for (int it = 0; it < 100 && b - a > 1e-12; ++it) {
    double c = (a * gb - b * ga) / (gb - ga);
    if (!(c > a && c < b)) c = 0.5 * (a + b);
    const double gc = g_at(c);
    if ((gc > 0.0) == (gb > 0.0)) {
      b = c;
      gb = gc;
      if (side == -1) ga *= 0.5;
      side = -1;
    } else {
      a = c;
      ga = gc;
      if (side == 1) gb *= 0.5;
      side = 1;
    }
  }
  return b;
}

// A step's counts for PlantOutputs: switches located, steps accepted and redone.
struct StepCounts {
  int cable_switches, torque_switches, steps, rejected;
};

// What the plant applies at a step's end p, the anchor at a: the cable and its tension,
// from p's cable and winch outputs when they are the rope's last evaluation there in the
// regime the state is in (evaluated), else from the state; and the step's counts.
void EndOutputs(const PlantParams& params, const Inputs& u, const TruthPoint& p, const AnchorAt& a, bool evaluated,
                const StepCounts& counts, PlantOutputs* out) {
  if (evaluated) {
    out->cable = p.cable;
    out->applied_tension_N = p.winch.tension_N;
  } else {
    const StateGeometry g(params.heli, p.x, a.p_NS_N);
    out->cable = g.cable;
    out->applied_tension_N = AppliedTension(params, p.x, g.R_NH, g.cable, p.e, u, a.v_NS_N);
  }
  out->winch = p.winch;
  out->contact = p.contact;
  out->cable_switches = counts.cable_switches;
  out->torque_switches = counts.torque_switches;
  out->steps = counts.steps;
  out->rejected_steps = counts.rejected;
}

// The Dormand-Prince 5(4) tableau (Dormand and Prince, J. Comput. Appl. Math. 6, 1980):
// nodes c, stages a, the fifth-order weights b (also stage 7: first same as last) and
// the error weights b - b*, b* the embedded fourth-order ones.
namespace dp {
constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
constexpr double a21 = 1.0 / 5;
constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561, a54 = -212.0 / 729;
constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247, a64 = 49.0 / 176,
                 a65 = -5103.0 / 18656;
constexpr double b1 = 35.0 / 384, b3 = 500.0 / 1113, b4 = 125.0 / 192, b5 = -2187.0 / 6784, b6 = 11.0 / 84;
constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920, e5 = -17253.0 / 339200,
                 e6 = 22.0 / 525, e7 = -1.0 / 40;
}  // namespace dp

// One Dormand-Prince 5(4) step of h from p0 (its derivative filled, in regime) at t0_s:
// the fifth-order end in *p1 with its derivative (first same as last) and winch outputs,
// and *err the local error estimate's max over the states of w |error| / (1 + w |state|),
// w = 1 but for the truth plant's own states, weighed by e_weight.
PlantStatus Dopri5Segment(const PlantParams& params, const Surroundings& env, const Inputs& u,
                          const WinchRegime& regime, const ExtraVec& e_weight, const TruthPoint& p0, double t0_s,
                          double h, TruthPoint* p1, double* err) {
  StateVec k2, k3, k4, k5, k6;
  ExtraVec j2, j3, j4, j5, j6;
  const StateVec& x = p0.x;
  const ExtraVec& e = p0.e;
  const StateVec& k1 = p0.x_dot;
  const ExtraVec& j1 = p0.e_dot;
  PlantStatus s;
  // Stage 6 and the end (stage 7) share the anchor at t0 + h.
  const AnchorAt end(env, t0_s + h);
  const auto stage = [&](double c, const StateVec& xs, const ExtraVec& es, StateVec* k, ExtraVec* j) {
    const AnchorAt a = c == 1.0 ? end : AnchorAt(env, t0_s + c * h);
    return TruthDerivative(params, xs, es, u, a.p_NS_N, a.v_NS_N, k, j, nullptr, regime, a.v_wind_N, a.Surface());
  };
  using namespace dp;
  if ((s = stage(c2, x + h * a21 * k1, e + h * a21 * j1, &k2, &j2)) != PlantStatus::kOk) return s;
  if ((s = stage(c3, x + h * (a31 * k1 + a32 * k2), e + h * (a31 * j1 + a32 * j2), &k3, &j3)) != PlantStatus::kOk) {
    return s;
  }
  if ((s = stage(c4, x + h * (a41 * k1 + a42 * k2 + a43 * k3), e + h * (a41 * j1 + a42 * j2 + a43 * j3), &k4,
                 &j4)) != PlantStatus::kOk) {
    return s;
  }
  if ((s = stage(c5, x + h * (a51 * k1 + a52 * k2 + a53 * k3 + a54 * k4),
                 e + h * (a51 * j1 + a52 * j2 + a53 * j3 + a54 * j4), &k5, &j5)) != PlantStatus::kOk) {
    return s;
  }
  if ((s = stage(1.0, x + h * (a61 * k1 + a62 * k2 + a63 * k3 + a64 * k4 + a65 * k5),
                 e + h * (a61 * j1 + a62 * j2 + a63 * j3 + a64 * j4 + a65 * j5), &k6, &j6)) != PlantStatus::kOk) {
    return s;
  }
  p1->x = x + h * (b1 * k1 + b3 * k3 + b4 * k4 + b5 * k5 + b6 * k6);
  p1->e = e + h * (b1 * j1 + b3 * j3 + b4 * j4 + b5 * j5 + b6 * j6);
  if (!p1->x.allFinite() || !p1->e.allFinite()) return PlantStatus::kNonFinite;
  if ((s = Evaluate(params, u, end, regime, p1)) != PlantStatus::kOk) return s;
  const StateVec ex = h * (e1 * k1 + e3 * k3 + e4 * k4 + e5 * k5 + e6 * k6 + e7 * p1->x_dot);
  const ExtraVec ee = h * (e1 * j1 + e3 * j3 + e4 * j4 + e5 * j5 + e6 * j6 + e7 * p1->e_dot);
  const auto ew = e_weight.array();
  *err = std::max(
      (ex.array().abs() / (1.0 + x.array().abs().max(p1->x.array().abs()))).maxCoeff(),
      (ew * ee.array().abs() / (1.0 + ew * e.array().abs().max(p1->e.array().abs()))).maxCoeff());
  return std::isfinite(*err) ? PlantStatus::kOk : PlantStatus::kNonFinite;
}

// The first of the winch's switches between p0 and p1 (a step of h from t0_s in regime,
// p1 in other regimes, end): the fraction of the step to it and the regimes after it.
double FirstSwitch(const PlantParams& params, const Surroundings& env, const Inputs& u,
                   const WinchRegime& regime, double t0_s, double h, const TruthPoint& p0, const TruthPoint& p1,
                   const WinchRegime& end, WinchRegime* next) {
  double th = 1.0;
  *next = regime;
  if (end.cable != regime.cable) {
    th = LocateSwitch(params, env, u, regime, t0_s, h, p0, p1, CableStay);
    next->cable = end.cable;
  }
  if (end.torque != regime.torque) {
    const double th_t = LocateSwitch(params, env, u, regime, t0_s, h, p0, p1, TorqueStay);
    if (end.cable == regime.cable || th_t < th) {
      *next = regime;
      next->torque = end.torque;
      th = th_t;
    }
  }
  return th;
}

// TruthRk4Step with Dormand-Prince 5(4): steps of at most dt / substeps, each accepted
// when its error is within params.tolerance, grown or shrunk by 0.9 err^(-1/5) (within
// 0.2 and 5); on the rope, a step that ends in other regimes is redone to the first switch
// as in RK4, and the next goes on in the new regimes.
constexpr int kMaxDopri5Steps = 100000;  // a tick's accepted and rejected steps
PlantStatus TruthDopri5Step(const PlantParams& params, const Surroundings& env, double t, double dt,
                            const Inputs& u, double first_step_s, StateVec* x, ExtraVec* e, PlantOutputs* out) {
  const bool rope = params.cable == CableModel::kElastic;
  const double h_max = dt / std::max(params.substeps, 1), t_end = t + dt;
  PlantStatus s;
  TruthPoint points[2];
  TruthPoint *p0 = &points[0], *p1 = &points[1];
  p0->x = *x;
  p0->e = *e;
  const AnchorAt start(env, t);
  if ((s = Evaluate(params, u, start, {}, p0)) != PlantStatus::kOk) return s;
  WinchRegime regime = rope ? p0->winch.state_regime : WinchRegime{};
  if ((s = SlipAnchors(params, u, start, regime, p0)) != PlantStatus::kOk) return s;
  // The error's weights: the drum's speed counts as the cable speed it makes (r w, m/s),
  // like the helicopter's velocity; every other state in its own unit.
  ExtraVec e_weight = ExtraVec::Ones();
  e_weight[xidx::kWinch + widx::kDrumSpeed] = params.winch.params.winch.drum_radius_m;
  int steps = 0, rejected = 0, cable_switches = 0, torque_switches = 0, switches_here = 0;
  // h: the step to try; h_full: the step a switch cut short; h_free: the controller's step
  // before the last was cut to the tick's end (the next tick's first).
  double tt = t, h = first_step_s > 0.0 ? std::min(first_step_s, h_max) : h_max, h_full = h, h_free = h;
  bool to_switch = false, clipped = false;
  WinchRegime next;
  Touches touches;
  // At the switch to next: count it, go on in it from p0 with the step it cut short.
  const auto take_switch = [&]() {
    cable_switches += next.cable != regime.cable;
    torque_switches += next.torque != regime.torque;
    ++switches_here;
    regime = next;
    to_switch = false;
    h = h_full;
    return Evaluate(params, u, AnchorAt(env, tt), regime, p0);
  };
  while (tt < t_end) {
    // The step: to the tick's end when that is near, never past it.
    if (!to_switch && tt + h > t_end - 1e-9 * dt) {
      h_free = h;
      clipped = true;
      h = t_end - tt;
    }
    if (h < 1e-12 || steps + rejected > kMaxDopri5Steps) return PlantStatus::kStepLimit;
    double err = 0.0;
    if ((s = Dopri5Segment(params, env, u, regime, e_weight, *p0, tt, h, p1, &err)) != PlantStatus::kOk) return s;
    const double grow = std::clamp(0.9 * std::pow(std::max(err / params.tolerance, 1e-10), -0.2), 0.2, 5.0);
    if (err > params.tolerance) {
      h *= grow;
      to_switch = clipped = false;
      ++rejected;
      continue;
    }
    // Ending in other regimes: redo it up to the first switch.
    if (!to_switch && rope && p1->winch.state_regime != regime && switches_here < kMaxWinchSwitches) {
      h_full = h;
      h *= FirstSwitch(params, env, u, regime, tt, h, *p0, *p1, p1->winch.state_regime, &next);
      to_switch = true;
      // A switch at the step's start (the last one's location left the state a rounding
      // short of it): take it here.
      if (h < 1e-9 * dt && (s = take_switch()) != PlantStatus::kOk) return s;
      continue;
    }
    if (env.contact) touches.Step(*p0, tt, *p1);
    tt += h;
    ++steps;
    std::swap(p0, p1);
    if (to_switch) {
      if ((s = take_switch()) != PlantStatus::kOk) return s;
      continue;
    }
    switches_here = 0;
    if (rope && p0->winch.state_regime != regime) {
      regime = p0->winch.state_regime;
      if ((s = Evaluate(params, u, AnchorAt(env, tt), regime, p0)) != PlantStatus::kOk) return s;
    }
    if (env.contact && (s = SlipAnchors(params, u, AnchorAt(env, tt), regime, p0)) != PlantStatus::kOk) return s;
    h = std::min(h * grow, h_max);
    h_free = clipped ? std::max(h_free, h) : h;
    clipped = false;
  }
  // What the plant applies at the step's end.
  if (out != nullptr) {
    EndOutputs(params, u, *p0, AnchorAt(env, t_end), rope && p0->winch.state_regime == regime,
               {cable_switches, torque_switches, steps, rejected}, out);
    out->next_step_s = std::min(h_free, h_max);
    touches.Into(out);
  }
  *x = p0->x;
  *e = p0->e;
  return PlantStatus::kOk;
}

}  // namespace

PlantStatus TruthRk4Step(const PlantParams& params, const DeckMotionParams& deck, double t, double dt,
                         const Inputs& u, StateVec* x, ExtraVec* e, PlantOutputs* out, double first_step_s,
                         const Vec3& v_wind_N) {
  const Surroundings env{deck, v_wind_N, params.contact.enabled};
  if (params.integrator == PlantIntegrator::kDopri5) {
    return TruthDopri5Step(params, env, t, dt, u, first_step_s, x, e, out);
  }
  const int n = std::max(params.substeps, 1);
  const double h = dt / n;
  const bool rope = params.cable == CableModel::kElastic;
  PlantStatus s;

  // The start and its derivative; on the rope, the regimes the state is in.
  TruthPoint points[2];  // the step's start and end, swapped by pointer
  TruthPoint *p0 = &points[0], *p1 = &points[1];
  int cable_switches = 0, torque_switches = 0;
  p0->x = *x;
  p0->e = *e;
  AnchorAt a1(env, t);
  if ((s = Evaluate(params, u, a1, {}, p0)) != PlantStatus::kOk) return s;
  WinchRegime regime = rope ? p0->winch.state_regime : WinchRegime{};
  if ((s = SlipAnchors(params, u, a1, regime, p0)) != PlantStatus::kOk) return s;
  Touches touches;
  for (int i = 0; i < n; ++i) {
    // One RK4 step of h from t + i h, the deck's anchor at its start (the last step's
    // end), middle and end.
    const double t0 = t + i * h;
    const bool last = i + 1 == n;
    a1 = AnchorAt(env, t0 + h);
    if ((s = Rk4Segment(params, u, regime, *p0, h, AnchorAt(env, t0 + 0.5 * h), a1, &p1->x, &p1->e)) !=
        PlantStatus::kOk) {
      return s;
    }
    if (!rope) {
      if ((!last || env.contact) && (s = Evaluate(params, u, a1, regime, p1)) != PlantStatus::kOk) return s;
      if (env.contact) touches.Step(*p0, t0, *p1);
      std::swap(p0, p1);
      if ((s = SlipAnchors(params, u, a1, regime, p0)) != PlantStatus::kOk) return s;
      continue;
    }

    // The rope: while the step ends in other regimes, step to the first switch in these
    // and go on from there in the new ones (the end's derivative is the next step's start;
    // the last step's end needs only the winch).
    double t_seg = t0, h_seg = h;
    const int start_touching = p0->contact.touching;
    const StateVec start_x = p0->x;
    for (int switches = 0;; ++switches) {
      if (!last) {
        if ((s = Evaluate(params, u, a1, regime, p1)) != PlantStatus::kOk) return s;
      } else if (!WinchAt(params, p1->x, p1->e, u, a1, regime, &p1->winch, &p1->cable)) {
        return PlantStatus::kNonFinite;
      }
      const WinchRegime end = p1->winch.state_regime;
      if (end == regime || switches == kMaxWinchSwitches) break;
      if (last && (s = Evaluate(params, u, a1, regime, p1)) != PlantStatus::kOk) return s;
      // The first switch, then: step to it in these regimes, and on in the new ones to the
      // sub-step's end.
      WinchRegime next;
      const double h_to = FirstSwitch(params, env, u, regime, t_seg, h_seg, *p0, *p1, end, &next) * h_seg;
      if ((s = Rk4Segment(params, u, regime, *p0, h_to, AnchorAt(env, t_seg + 0.5 * h_to),
                          AnchorAt(env, t_seg + h_to), &p0->x, &p0->e)) != PlantStatus::kOk) {
        return s;
      }
      t_seg += h_to;
      h_seg -= h_to;
      cable_switches += next.cable != regime.cable;
      torque_switches += next.torque != regime.torque;
      regime = next;
      if ((s = Evaluate(params, u, AnchorAt(env, t_seg), regime, p0)) != PlantStatus::kOk) return s;
      if ((s = Rk4Segment(params, u, regime, *p0, h_seg, AnchorAt(env, t_seg + 0.5 * h_seg), a1, &p1->x,
                          &p1->e)) != PlantStatus::kOk) {
        return s;
      }
    }
    std::swap(p0, p1);
    // Past the last switch allowed, the next step takes the regimes its start is in.
    if (!last && p0->winch.state_regime != regime) {
      regime = p0->winch.state_regime;
      if ((s = Evaluate(params, u, a1, regime, p0)) != PlantStatus::kOk) return s;
    }
    // With contact, the end's contact for the anchors' slip (the last step's end has only
    // the winch).
    if (env.contact) {
      if (last && (s = Evaluate(params, u, a1, regime, p0)) != PlantStatus::kOk) return s;
      touches.Step(start_touching, start_x, t0, p0->contact.touching);
      if ((s = SlipAnchors(params, u, a1, regime, p0)) != PlantStatus::kOk) return s;
    }
  }
  // What the plant applies at the step's end: the cable and its tension (for the counters;
  // on the rope, from its last evaluation there when it was in the regime it held).
  if (out != nullptr) {
    EndOutputs(params, u, *p0, a1, rope && p0->winch.state_regime == regime,
               {cable_switches, torque_switches, n + cable_switches + torque_switches, 0}, out);
    touches.Into(out);
  }
  *x = p0->x;
  *e = p0->e;
  return PlantStatus::kOk;
}

}  // namespace tl
