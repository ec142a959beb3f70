#include "tl/sim/simulator.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include <nlohmann/json.hpp>

#include "tl/control/hlc.h"
#include "tl/control/llc.h"
#include "tl/sim/truth_adapter.h"

namespace tl {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr double kPitchLimit_rad = (90.0 - 5.0) * kDegToRad;

std::string At(const char* what, double t) {
  std::ostringstream s;
  s << what << " at t = " << t << " s";
  return s.str();
}

}  // namespace

RunResult Simulate(const Scenario& s, TrajectorySink* sink) {
  const auto t0 = std::chrono::steady_clock::now();
  RunResult res;
  const bool open_loop = !s.open_loop.empty();
  const double dt = s.sim.dt_s;
  const HelicopterParams& heli = s.plant.heli;
  const double max_att_err_rad = s.sim.max_att_err_deg * kDegToRad;

  // Controllers (closed loop only) and the held commands.
  LowLevelController llc(s.controller);
  HigherLevelController hlc(s.controller);
  StateVec x = InitialState(s);
  hlc.Reset(TrueEstimate(x, RotationFromEuler(Euler(x))), DeckAt(s.ship, 0.0));
  Inputs u;
  HlcOutput held;
  held.tension_N = s.controller.hlc.tension_pref_N;
  size_t csv_cursor = 0;

  long long k = 0;
  for (;; ++k) {
    const double t = static_cast<double>(k) * dt;
    res.sim_time_s = t;
    // Stop on numerical trouble before anything of this tick is logged.
    if (!x.allFinite()) { res.ok = false; res.reason = At("non-finite state", t); break; }
    if (std::abs(x[idx::kEuler + 1]) > kPitchLimit_rad) {
      res.ok = false; res.reason = At("pitch within 5 deg of +-90 deg (Euler singularity)", t); break;
    }
    const DeckState deck = DeckAt(s.ship, t);
    const double excursion = (PosN(x) - deck.p_NS_N).norm();
    if (excursion > s.sim.max_excursion_m) {
      res.ok = false; res.reason = At("excursion from the anchor beyond sim.max_excursion_m", t); break;
    }
    if (deck.p_NS_N[2] - x[idx::kPos + 2] < s.sim.min_height_m) {
      res.ok = false; res.reason = At("height above the anchor below sim.min_height_m (deck strike)", t); break;
    }
    const double z_ref = deck.p_NS_N[2] - s.controller.h_d_m;
    const TrackingErrors err = ComputeTrackingErrors(PosN(x), Euler(x), deck, z_ref);
    if (!open_loop && err.att_err_rad.cwiseAbs().maxCoeff() > max_att_err_rad) {
      res.ok = false; res.reason = At("attitude error from the deck beyond sim.max_att_err_deg (control lost)", t); break;
    }

    // Measurement (truth adapter) and the control updates due at this tick.
    const Mat3 R_NH = RotationFromEuler(Euler(x));
    const CableGeometry cable = ComputeCable(heli, PosN(x), R_NH, deck.p_NS_N);
    const HelicopterEstimate est = TrueEstimate(x, R_NH);
    const CableMeasurement meas = TrueCable(cable);
    const Vec3 l_meas_B = UnitFromAngles(meas.alpha_rad, meas.beta_rad);
    const bool settled = t >= s.settle_s - 1e-12;
    // Applies f to the whole-run metrics and, once settled, to the settled window's.
    const auto record = [&](auto&& f) {
      f(res.whole);
      if (settled) f(res.settled);
    };
    bool new_command = false;
    if (open_loop) {
      const size_t before = csv_cursor;
      u = HoldInput(s.open_loop, t, &csv_cursor);
      new_command = k == 0 || csv_cursor != before;
    } else {
      if (k % s.hlc_every == 0) {
        if (!hlc.Update(est, deck, meas)) {
          res.ok = false; res.reason = At("HLC output not usable (invalid input)", t); break;
        }
        held = hlc.output();
        // A limit counts as saturating when the solve sits on it (for F: away from
        // its preferred value, which may itself be a limit).
        const bool sat_offset = held.at_bound[0] || held.at_bound[1];
        const bool sat_dped = held.at_bound[3];
        const bool sat_F = held.at_bound[2] && held.tension_N != s.controller.hlc.tension_pref_N;
        record([&](WindowMetrics& m) {
          m.AddSolve(held.status == HlcStatus::kMet, held.residual_Nm, held.iterations);
          m.saturations[5] += sat_offset;  // setpoint_offset
          m.saturations[3] += sat_dped;
          m.saturations[4] += sat_F;
        });
      }
      if (k % s.llc_every == 0) {
        PositionReference ref;
        ref.p_N = Vec3(held.x_d_m, held.y_d_m, z_ref);
        ref.v_N = Vec3(0.0, 0.0, deck.v_NS_N[2]);
        ref.a_N = Vec3(0.0, 0.0, deck.a_NS_N[2]);
        if (!llc.Update(est, ref, held.dped, held.tension_N, l_meas_B)) {
          res.ok = false; res.reason = At("LLC output not usable (non-finite)", t); break;
        }
        const LlcOutput& lo = llc.output();
        u = {lo.abc[0], lo.abc[1], lo.abc[2], held.dped, held.tension_N};
        record([&](WindowMetrics& m) {
          for (int i = 0; i < 3; ++i) m.saturations[i] += lo.saturated[i];
        });
        new_command = true;
      }
    }
    // The plant clamps a negative tension command to zero; count each such command.
    if (new_command && u.tension_N < 0.0) record([](WindowMetrics& m) { ++m.negative_tension_clamps; });

    // Log and metrics.
    if (sink != nullptr && k % s.output_every == 0) {
      const Vec3 p_d = open_loop ? Vec3(kNaN, kNaN, kNaN) : Vec3(held.x_d_m, held.y_d_m, z_ref);
      sink->Add({t, x, u, p_d, deck, open_loop ? kNaN : held.residual_Nm});
    }
    record([&](WindowMetrics& m) { m.AddTick(err, u); });
    if (k == s.steps) break;

    // Integrate one step with the inputs held.
    const PlantStatus ps = Rk4Step(s.plant, s.ship, t, dt, u, &x);
    if (ps != PlantStatus::kOk) { res.ok = false; res.reason = At(ToString(ps), t); break; }
  }
  res.steps = k;
  res.final_state = x;
  if (res.ok) res.reason = "completed";
  res.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

namespace {
// Metrics of a window; maxima are null when the window holds no sample (a run that
// stopped before the settle time), never a zero that would read as perfect tracking.
nlohmann::json WindowJson(const WindowMetrics& m) {
  constexpr double kDeg = 180.0 / std::numbers::pi;
  const auto val = [&](double v) { return m.samples > 0 ? nlohmann::json(v) : nlohmann::json(nullptr); };
  nlohmann::json j;
  j["max_abs_x_rel_m"] = val(m.max_abs_x_rel_m);
  j["max_abs_y_rel_m"] = val(m.max_abs_y_rel_m);
  j["max_abs_z_err_m"] = val(m.max_abs_z_err_m);
  j["max_abs_att_err_deg"] = {{"phi", val(m.max_abs_att_err_rad[0] * kDeg)},
                              {"theta", val(m.max_abs_att_err_rad[1] * kDeg)},
                              {"psi", val(m.max_abs_att_err_rad[2] * kDeg)}};
  nlohmann::json inputs, sats;
  for (int i = 0; i < 5; ++i) inputs[kInputNames[i]] = {{"min", val(m.input_min[i])}, {"max", val(m.input_max[i])}};
  for (int i = 0; i < 6; ++i) sats[kSaturationNames[i]] = m.saturations[i];
  j["inputs"] = inputs;
  j["hlc"] = {{"solves", m.hlc_solves}, {"failures", m.hlc_failures},
              {"max_residual", m.hlc_max_residual_Nm}, {"max_iterations", m.hlc_max_iterations}};
  j["saturations"] = sats;
  j["negative_tension_clamps"] = m.negative_tension_clamps;
  j["samples"] = m.samples;
  return j;
}
}  // namespace

std::string SummaryJson(const Scenario& s, const RunResult& r) {
  nlohmann::json j = WindowJson(r.settled);
  j["status"] = r.ok ? "ok" : "diverged";
  j["reason"] = r.reason;
  j["scenario"] = s.name;
  j["source"] = s.source;
  j["mode"] = s.open_loop.empty() ? "closed_loop" : "open_loop";
  j["hlc_formulation"] = s.controller.hlc.formulation == HlcFormulation::kPaper ? "paper" : "transient_aware";
  j["sim_time_s"] = r.sim_time_s;
  j["duration_s"] = s.sim.duration_s;
  j["wall_time_s"] = r.wall_time_s;
  j["real_time_factor"] = r.wall_time_s > 0.0 ? r.sim_time_s / r.wall_time_s : 0.0;
  j["steps"] = r.steps;
  j["dt_s"] = s.sim.dt_s;
  j["dt_llc_s"] = s.dt_llc_s;
  j["dt_hlc_s"] = s.dt_hlc_s;
  j["settle_s"] = s.settle_s;
  j["whole_run"] = WindowJson(r.whole);
  // What the figures and the report draw beside the trajectory: limits, geometry.
  const InputLimits& lim = s.controller.limits;
  j["limits"] = {{"flap_max_rad", lim.flap_max_rad}, {"dcol_min", lim.dcol_min},
                 {"dcol_max", lim.dcol_max},         {"dped_min", lim.dped_min},
                 {"dped_max", lim.dped_max},         {"tension_min_N", lim.tension_min_N},
                 {"tension_max_N", lim.tension_max_N}};
  j["h_d_m"] = s.controller.h_d_m;
  j["r_hc_m"] = {s.plant.heli.r_HC_H[0], s.plant.heli.r_HC_H[1], s.plant.heli.r_HC_H[2]};
  return j.dump(2) + "\n";
}

}  // namespace tl
