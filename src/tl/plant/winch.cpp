#include "tl/plant/winch.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Eigenvalues>

#include "tl/common/bad_value.h"

namespace tl {

namespace {

constexpr double kMinPaidOut_m = 1e-3;  // below this the drum has reeled in the whole cable

// Refuses a non-finite value, or one not above (strict) / not at least (!strict) lo.
void Check(const char* key, double value, double lo, bool strict) {
  if (!std::isfinite(value)) ThrowBadValue(key, value, "must be finite");
  if (strict ? !(value > lo) : !(value >= lo)) {
    ThrowBadValue(key, value, strict ? (lo == 0.0 ? "must be > 0" : "out of range")
                           : (lo == 0.0 ? "must be >= 0" : "out of range"));
  }
}

// Torque limit for a demand tau (reel-in positive) at drum speed w (payout positive):
// full tau_max when braking (tau w >= 0); while motoring (tau w < 0) tau_max cut back
// linearly to 0 over the band below the speed limit. Continuous in w and tau.
double TorqueLimit(const WinchParams& p, double tau, double w) {
  if (tau * w >= 0.0) return p.torque_max_Nm;
  const double margin = (p.speed_max_radps - std::abs(w)) / p.speed_cutback_radps;
  return p.torque_max_Nm * std::clamp(margin, 0.0, 1.0);
}

}  // namespace

const char* ToString(WinchStatus s) {
  switch (s) {
    case WinchStatus::kOk: return "ok";
    case WinchStatus::kNonFinite: return "non-finite winch state";
    case WinchStatus::kNoCablePaidOut: return "winch reeled in the whole cable";
  }
  return "unknown";
}

WinchPlant MakeWinchPlant(const WinchCableParams& in) {
  const CableParams& c = in.cable;
  const WinchParams& w = in.winch;

  // Each value by its scenario key, in declaration order.
  Check("plant.tether.EA_N", c.EA_N, 0.0, true);
  Check("plant.tether.damping_Ns", c.damping_Ns, 0.0, false);
  Check("plant.winch.drum_radius_m", w.drum_radius_m, 0.0, true);
  Check("plant.winch.inertia_kgm2", w.inertia_kgm2, 0.0, true);
  Check("plant.winch.friction_Nms", w.friction_Nms, 0.0, false);
  Check("plant.winch.torque_max_Nm", w.torque_max_Nm, 0.0, true);
  Check("plant.winch.speed_max_radps", w.speed_max_radps, 0.0, true);
  Check("plant.winch.speed_cutback_radps", w.speed_cutback_radps, 0.0, true);
  if (w.speed_cutback_radps > w.speed_max_radps) {
    ThrowBadValue("plant.winch.speed_cutback_radps", w.speed_cutback_radps,
        "must be <= plant.winch.speed_max_radps");
  }
  Check("plant.winch.loop_bandwidth_radps", w.loop_bandwidth_radps, 0.0, true);
  Check("plant.winch.loop_damping", w.loop_damping, 0.0, true);
  Check("plant.winch.loop_integrator_radps", w.loop_integrator_radps, 0.0, true);
  Check("plant.winch.design_length_m", w.design_length_m, 0.0, true);
  Check("plant.winch.antiwindup_s", w.antiwindup_s, 0.0, true);
  Check("plant.winch.slack_takeup_mps", w.slack_takeup_mps, 0.0, false);
  if (w.slack_takeup_mps > w.drum_radius_m * (w.speed_max_radps - w.speed_cutback_radps)) {
    ThrowBadValue("plant.winch.slack_takeup_mps", w.slack_takeup_mps,
        "must be <= plant.winch.drum_radius_m * (speed_max_radps - speed_cutback_radps): below the speed cut-back");
  }

  // Pole placement on the drum + cable with the anchor and helicopter held (docs/winch.md
  // section 3): J s^3 + (D + r c (r+Kp)) s^2 + (r k (r+Kp) + r c Ki) s + r k Ki
  //   = J (s + p)(s^2 + 2 zeta wn s + wn^2),  k = EA/L0, c = eta/L0, D = b + Dc.
  const double r = w.drum_radius_m, J = w.inertia_kgm2;
  const double k = c.EA_N / w.design_length_m, cd = c.damping_Ns / w.design_length_m;
  const double wn = w.loop_bandwidth_radps, z = w.loop_damping, p = w.loop_integrator_radps;
  const double a2 = p + 2.0 * z * wn, a1 = wn * wn + 2.0 * z * wn * p, a0 = p * wn * wn;
  WinchPlant out{in, {}};
  out.gains.ki = J * a0 / (r * k);
  out.gains.kp = (J * a1 - r * cd * out.gains.ki) / (r * k) - r;
  out.gains.dc_Nms = J * a2 - r * cd * (r + out.gains.kp) - w.friction_Nms;
  if (!(r + out.gains.kp > 0.0)) {
    ThrowBadValue("plant.winch.loop_bandwidth_radps", wn,
        "too low for this cable and drum: the loop would need Kp <= -r (raise it, or lower "
        "plant.tether.damping_Ns)");
  }
  if (!std::isfinite(out.gains.kp + out.gains.ki + out.gains.dc_Nms)) {
    ThrowBadValue("plant.winch.loop_bandwidth_radps", wn, "gives non-finite loop gains");
  }
  return out;
}

namespace {

// The taut law's numerator EA s + eta s' (N m) and the stretch s (m) of the state.
struct Stretch {
  double s_m, law_Nm;
};
Stretch StretchOf(const WinchPlant& w, const WinchStateVec& s, double length_m, double length_rate_mps) {
  const double stretch_m = length_m - s[widx::kPaidOut];
  const double stretch_rate_mps = length_rate_mps - w.params.winch.drum_radius_m * s[widx::kDrumSpeed];
  return {stretch_m, w.params.cable.EA_N * stretch_m + w.params.cable.damping_Ns * stretch_rate_mps};
}

}  // namespace

double CableTension(const WinchPlant& w, const WinchStateVec& s, double length_m,
                    double length_rate_mps) {
  const double L0 = s[widx::kPaidOut];
  if (!(L0 > 0.0)) return 0.0;
  // Slack: no force at all, the damping term included (a slack rope carries nothing).
  const Stretch st = StretchOf(w, s, length_m, length_rate_mps);
  if (!(st.s_m > 0.0)) return 0.0;
  // Taut: Kelvin-Voigt on the strain; the max keeps a fast recoil from pushing.
  return std::max(st.law_Nm / L0, 0.0);
}

double CableTension(const WinchPlant& w, const WinchStateVec& s, double length_m,
                    double length_rate_mps, CableRegime regime) {
  // Held: the taut law continued past slack, or nothing.
  switch (regime) {
    case CableRegime::kFromState: return CableTension(w, s, length_m, length_rate_mps);
    case CableRegime::kFree: return 0.0;
    case CableRegime::kPulling: break;
  }
  const double L0 = s[widx::kPaidOut];
  if (!(L0 > 0.0)) return 0.0;
  return StretchOf(w, s, length_m, length_rate_mps).law_Nm / L0;
}

double CableSwitch(const WinchPlant& w, const WinchStateVec& s, double length_m, double length_rate_mps) {
  const double L0 = s[widx::kPaidOut];
  if (!(L0 > 0.0)) return 0.0;
  const Stretch st = StretchOf(w, s, length_m, length_rate_mps);
  return std::min(w.params.cable.EA_N * st.s_m, st.law_Nm) / L0;
}

WinchStatus WinchDerivative(const WinchPlant& w, const WinchStateVec& s, const WinchInputs& in,
                            WinchStateVec* s_dot, WinchOutputs* out) {
  const WinchParams& p = w.params.winch;
  if (!s.allFinite() || !std::isfinite(in.length_m) || !std::isfinite(in.length_rate_mps) ||
      !std::isfinite(in.tension_cmd_N) || !std::isfinite(in.loadcell_N)) {
    return WinchStatus::kNonFinite;
  }
  if (s[widx::kPaidOut] < kMinPaidOut_m) return WinchStatus::kNoCablePaidOut;

  // The cable's true tension acts on the drum; the loop sees the load cell.
  const double omega = s[widx::kDrumSpeed];
  const double tension = CableTension(w, s, in.length_m, in.length_rate_mps, in.regime.cable);
  const double cmd = std::max(in.tension_cmd_N, 0.0);
  const double err = cmd - in.loadcell_N;

  // Motor: feedforward r T_cmd + PI on the error + encoder speed damping, then the torque
  // limit with its speed cut-back (or the held regime's). While slack the error is the
  // whole command: the integral then winds the reel-in speed up (the loop's own slack
  // take-up), or, with a take-up speed, a speed loop reels in at it. The rope's regime
  // decides slack (its tension is 0 exactly where CableSwitch <= 0, or held free), so the
  // mode switches where the integrator steps to the rope's switch.
  const bool takeup = p.slack_takeup_mps > 0.0 && in.regime.cable != CableRegime::kPulling && tension <= 0.0;
  double tau = 0.0, tau_unsat = 0.0, lim = 0.0, integral_rate = 0.0, torque_stay_Nm = 0.0;
  if (in.drive_enabled) {
    if (takeup) {
      const double b = p.friction_Nms;
      tau_unsat = (w.gains.dc_Nms + b) * (omega + p.slack_takeup_mps / p.drum_radius_m) - b * omega;
    } else {
      tau_unsat = p.drum_radius_m * cmd + w.gains.kp * err + w.gains.ki * s[widx::kIntegral] +
                  w.gains.dc_Nms * omega;
    }
    lim = TorqueLimit(p, tau_unsat, omega);
    // The held regime's torque, and the margin to its boundary.
    switch (in.regime.torque) {
      case TorqueRegime::kFromState:
        tau = std::clamp(tau_unsat, -lim, lim);
        torque_stay_Nm = std::abs(lim - std::abs(tau_unsat));
        break;
      case TorqueRegime::kUnlimited:
        tau = tau_unsat;
        torque_stay_Nm = lim - std::abs(tau_unsat);
        break;
      case TorqueRegime::kHigh:
        tau = TorqueLimit(p, 1.0, omega);
        torque_stay_Nm = tau_unsat - tau;
        break;
      case TorqueRegime::kLow:
        tau = -TorqueLimit(p, -1.0, omega);
        torque_stay_Nm = tau - tau_unsat;
        break;
    }
    // Back-calculation: while limited, the integrator is pulled toward the applied torque.
    integral_rate = takeup ? -s[widx::kIntegral] / p.antiwindup_s
                           : err + (tau - tau_unsat) / (w.gains.ki * p.antiwindup_s);
  }

  // Drum and paid-out length.
  WinchStateVec d;
  d[widx::kDrumSpeed] = (p.drum_radius_m * tension - tau - p.friction_Nms * omega) / p.inertia_kgm2;
  d[widx::kPaidOut] = p.drum_radius_m * omega;
  d[widx::kIntegral] = integral_rate;
  if (!d.allFinite()) return WinchStatus::kNonFinite;
  *s_dot = d;
  if (out != nullptr) {
    const double g = CableSwitch(w, s, in.length_m, in.length_rate_mps);
    out->tension_N = tension;
    out->motor_torque_Nm = tau;
    out->taut = tension > 0.0;
    out->torque_limited = tau != tau_unsat;
    out->state_regime.cable = g > 0.0 ? CableRegime::kPulling : CableRegime::kFree;
    out->state_regime.torque = !in.drive_enabled ? TorqueRegime::kUnlimited
                               : tau_unsat > lim ? TorqueRegime::kHigh
                               : tau_unsat < -lim ? TorqueRegime::kLow
                                                  : TorqueRegime::kUnlimited;
    out->cable_stay_N = in.regime.cable == CableRegime::kFree ? -g
                        : in.regime.cable == CableRegime::kPulling ? g
                                                                    : std::abs(g);
    out->torque_stay_Nm = torque_stay_Nm;
  }
  return WinchStatus::kOk;
}

WinchStateVec WinchStateAtTension(const WinchPlant& w, double length_m, double tension_N) {
  const double ea = w.params.cable.EA_N;
  WinchStateVec s;
  s[widx::kDrumSpeed] = 0.0;
  s[widx::kPaidOut] = length_m * ea / (ea + std::max(tension_N, 0.0));
  s[widx::kIntegral] = 0.0;
  return s;
}

double CableElasticEnergy(const WinchPlant& w, const WinchStateVec& s, double length_m) {
  const double L0 = s[widx::kPaidOut], stretch = length_m - L0;
  if (!(L0 > 0.0) || !(stretch > 0.0)) return 0.0;
  return w.params.cable.EA_N * stretch * stretch / (2.0 * L0);
}

WinchModes ComputeWinchModes(const WinchPlant& w, double L0_m, double heli_mass_kg,
                             double heli_damping_Nspm) {
  const WinchParams& p = w.params.winch;
  const double r = p.drum_radius_m, J = p.inertia_kgm2, m = heli_mass_kg;
  const double k = w.params.cable.EA_N / L0_m, c = w.params.cable.damping_Ns / L0_m;
  WinchModes modes;
  modes.axial_radps = std::sqrt(k / m);
  modes.drum_radps = std::sqrt(r * r * k / J);
  modes.coupled_radps = std::sqrt(k * (1.0 / m + r * r / J));

  // Linearised loop about a taut equilibrium, x = [l, l', w, L0, I] (deviations):
  // T = k (l - L0) + c (l' - r w);  m l'' = -T - d l';  J w' = (r + Kp) T - Ki I - D w;
  // L0' = r w;  I' = -T (T_cmd held). Open loop (torque held, as when it is limited):
  // Kp = -0 (no tension feedback), Ki = 0, D = b.
  const auto eig = [&](double kp, double ki, double D) {
    const Eigen::Matrix<double, 1, 5> T(k, c, -c * r, -k, 0.0);
    Eigen::Matrix<double, 5, 5> A = Eigen::Matrix<double, 5, 5>::Zero();
    A(0, 1) = 1.0;
    A.row(1) = -T / m;
    A(1, 1) -= heli_damping_Nspm / m;
    A.row(2) = (r + kp) * T / J;
    A(2, 2) -= D / J;
    A(2, 4) -= ki / J;
    A(3, 2) = r;
    A.row(4) = -T;
    Eigen::EigenSolver<Eigen::Matrix<double, 5, 5>> es(A, false);
    Eigen::Matrix<std::complex<double>, 5, 1> ev = es.eigenvalues();
    std::sort(ev.data(), ev.data() + 5, [](const std::complex<double>& a,
                                           const std::complex<double>& b) {
      return std::abs(a) > std::abs(b);
    });
    return ev;
  };
  modes.closed_loop = eig(w.gains.kp, w.gains.ki, p.friction_Nms + w.gains.dc_Nms);
  modes.open_loop = eig(0.0, 0.0, p.friction_Nms);
  modes.fastest_radps = std::abs(modes.closed_loop[0]);
  modes.fastest_open_radps = std::abs(modes.open_loop[0]);
  return modes;
}

double Rk4Amplification(std::complex<double> lambda, double h_s) {
  const std::complex<double> z = lambda * h_s;
  return std::abs(1.0 + z * (1.0 + z * (0.5 + z * (1.0 / 6.0 + z / 24.0))));
}

int Rk4SubstepsNeeded(const WinchModes& modes, double dt_s, double max_lambda_h) {
  const double fastest = std::max(modes.fastest_radps, modes.fastest_open_radps);
  return std::max(1, static_cast<int>(std::ceil(fastest * dt_s / max_lambda_h)));
}

void AccumulateWinchCounters(double dt_s, double tension_N, double tension_cmd_N,
                             WinchCounters* c) {
  c->peak_tension_N = std::max(c->peak_tension_N, tension_N);
  if (tension_N > 0.0) {
    const double e = std::max(tension_cmd_N, 0.0) - tension_N;
    c->taut_s += dt_s;
    c->tracking_sq_N2s += e * e * dt_s;
  } else {
    c->slack_s += dt_s;
  }
}

double TensionTrackingRms(const WinchCounters& c) {
  return c.taut_s > 0.0 ? std::sqrt(c.tracking_sq_N2s / c.taut_s) : 0.0;
}

}  // namespace tl
