#include "tl/sim/simulator.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <sstream>

#include <nlohmann/json.hpp>

#include "tl/control/hlc.h"
#include "tl/control/llc.h"
#include "tl/estimation/navigator.h"
#include "tl/estimation/tether_geometry.h"
#include "tl/common/units.h"
#include "tl/sensors/sensor_suite.h"
#include "tl/sim/truth_adapter.h"

namespace tl {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kPitchLimit_rad = DegToRad(90.0 - 5.0);

std::string At(const char* what, double t) {
  std::ostringstream s;
  s << what << " at t = " << t << " s";
  return s.str();
}

}  // namespace

namespace {

// The sensors and the navigator of a measured run, and what they need between ticks.
struct Sensing {
  SensorSuiteState sensors;
  SensorFrame frame;
  Navigator nav;
  NavigatorCounters prev_counters;  // for the events of each tick
  long long prev_dropped = 0;
  explicit Sensing(const Scenario& s) : nav(s.sensing.navigator) { sensors.Seed(s.seed); }
};

// The sensors' true values on one tick.
SensorTruth TruthForSensors(const HelicopterEstimate& truth, const CableGeometry& cable,
                            const Mat3& R_NH, const DeckState& deck) {
  SensorTruth t;
  t.p_NH_N = truth.p_NH_N;
  t.v_NH_N = truth.v_NH_N;
  t.euler_rad = truth.euler_rad;
  t.w_NH_H = truth.w_NH_H;
  t.cable_length_m = cable.length_m;
  AnglesFromUnit(cable.l_H, &t.alpha_rad, &t.beta_rad);
  DeckEndAngles(RotationFromEuler(deck.euler_rad), R_NH * cable.l_H, &t.alpha_s_rad, &t.beta_s_rad);
  t.psi_s_rad = deck.euler_rad[2];
  return t;
}

// Errors and events of the navigator's output on one tick (truth: the plant and deck).
void RecordEstimation(const Scenario& s, const Sensing& sn, const HelicopterEstimate& truth,
                      const DeckState& deck, EstimationMetrics* m) {
  const NavigatorOutput& o = sn.nav.output();
  const NavigatorCounters& c = sn.nav.counters();
  const NavigatorCounters& p = sn.prev_counters;
  m->dropouts += SamplesDropped(sn.sensors) - sn.prev_dropped;
  m->degenerate += c.tilt_degenerate - p.tilt_degenerate;
  m->inconsistent += c.tilt_inconsistent - p.tilt_inconsistent;
  m->rejected += c.deck_rejected - p.deck_rejected;
  m->stale += c.stale - p.stale;
  m->nonfinite += c.nonfinite - p.nonfinite;
  m->singular_pitch += c.singular_pitch - p.singular_pitch;
  m->missing_history += c.missing_history - p.missing_history;
  if (!o.ready) {
    ++m->not_ready_ticks;
    return;
  }
  m->deck_unhealthy_ticks += !o.deck_healthy;
  m->heli_unhealthy_ticks += !o.heli_healthy;
  // The deck filter against the true deck now.
  m->deck_pos_m.Add((o.deck.p_NS_N - deck.p_NS_N).norm());
  m->deck_vel_mps.Add((o.deck.v_NS_N - deck.v_NS_N).norm());
  m->deck_acc_mps2.Add((o.deck.a_NS_N - deck.a_NS_N).norm());
  for (int i = 0; i < 2; ++i) {
    m->deck_att_rad[i].Add(WrapAngle(o.deck.euler_rad[i] - deck.euler_rad[i]));
    m->deck_rate_radps[i].Add(o.deck.euler_rate_radps[i] - deck.euler_rate_radps[i]);
    m->deck_acc_radps2[i].Add(o.deck.euler_acc_radps2[i] - deck.euler_acc_radps2[i]);
  }
  m->deck_yaw_rad.Add(WrapAngle(o.deck.euler_rad[2] - deck.euler_rad[2]));
  // The helicopter estimate against the plant's state now.
  m->heli_pos_m.Add((o.heli.p_NH_N - truth.p_NH_N).norm());
  m->heli_vel_mps.Add((o.heli.v_NH_N - truth.v_NH_N).norm());
  m->heli_rate_radps.Add((o.heli.w_NH_H - truth.w_NH_H).norm());
  for (int i = 0; i < 3; ++i) m->heli_att_rad[i].Add(WrapAngle(o.heli.euler_rad[i] - truth.euler_rad[i]));
  // The raw E14/E15 pose against the deck at the tick it was measured.
  if (o.deck_pos_fresh) {
    const Vec3 p_true = DeckAnchorAt(s.ship, static_cast<double>(o.deck_pos_meas_tick) * s.sim.dt_s);
    m->meas_pos_m.Add((o.deck_pos_meas_N - p_true).norm());
  }
  if (o.deck_tilt_fresh) {
    const DeckState d = DeckAt(s.ship, static_cast<double>(o.deck_tilt_meas_tick) * s.sim.dt_s);
    m->meas_att_rad[0].Add(WrapAngle(o.deck_roll_meas_rad - d.euler_rad[0]));
    m->meas_att_rad[1].Add(WrapAngle(o.deck_pitch_meas_rad - d.euler_rad[1]));
  }
}

}  // namespace

RunResult Simulate(const Scenario& s, TrajectorySink* sink) {
  const auto t0 = std::chrono::steady_clock::now();
  RunResult res;
  const bool open_loop = !s.open_loop.empty();
  const bool measured = !open_loop && s.sensing.mode == SensingMode::kMeasured;
  const double dt = s.sim.dt_s;
  const HelicopterParams& heli = s.plant.heli;
  const double max_att_err_rad = DegToRad(s.sim.max_att_err_deg);

  // Controllers (closed loop only) and the held commands.
  LowLevelController llc(s.controller);
  HigherLevelController hlc(s.controller);
  StateVec x = InitialState(s);
  Inputs u;
  HlcOutput held;
  held.tension_N = s.controller.hlc.tension_pref_N;
  size_t csv_cursor = 0;
  // Sensing (measured runs): until the navigator is ready the autopilot holds its level-hover
  // trim, computed from its own model alone (at rest, cable straight down, preferred tension).
  std::unique_ptr<Sensing> sensing;
  Inputs trim;
  bool engaged = !measured;  // the controller runs on what it sees
  Vec3 a_cmd_N = Vec3::Zero();  // the LLC's last commanded acceleration
  bool trim_ok = true;          // the hover trim is usable (finite)
  if (measured) {
    sensing = std::make_unique<Sensing>(s);
    trim_ok = llc.Update(HelicopterEstimate{}, PositionReference{}, 0.0, held.tension_N, Vec3::UnitZ());
    const Vec3& abc = llc.output().abc;
    trim = {abc[0], abc[1], abc[2], 0.0, held.tension_N};
    u = trim;
  } else {
    hlc.Reset(TrueEstimate(x, RotationFromEuler(Euler(x))), DeckAt(s.ship, 0.0));
  }

  long long k = 0;
  for (;; ++k) {
    const double t = static_cast<double>(k) * dt;
    res.sim_time_s = t;
    const bool settled = t >= s.settle_s - 1e-12;
    // Applies f to the whole-run metrics and, once settled, to the settled window's.
    const auto record = [&](auto&& f) {
      f(res.whole);
      if (settled) f(res.settled);
    };
    if (!trim_ok) { res.ok = false; res.reason = At("LLC hover trim not usable (non-finite)", t); break; }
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

    // What the autopilot sees: the truth, or the sensors through the navigator.
    const Mat3 R_NH = RotationFromEuler(Euler(x));
    const CableGeometry cable = ComputeCable(heli, PosN(x), R_NH, deck.p_NS_N);
    const HelicopterEstimate truth = TrueEstimate(x, R_NH);
    HelicopterEstimate est = truth;
    DeckState deck_seen = deck;
    CableMeasurement meas = TrueCable(cable);
    bool engage_now = false;
    if (measured) {
      // A non-finite truth loses that sample (a dropout, counted); the other statuses are
      // errors of the loop itself and end the run.
      const SensorStatus ss = StepSensorSuite(s.sensing.sensors, &sensing->sensors, k,
                                              TruthForSensors(truth, cable, R_NH, deck), &sensing->frame);
      if (ss == SensorStatus::kNonFiniteTruth) {
        record([](WindowMetrics& m) { ++m.est.sensor_nonfinite_truth; });
      } else if (ss != SensorStatus::kOk) {
        res.ok = false; res.reason = At((std::string("sensors: ") + ToString(ss)).c_str(), t); break;
      }
      const bool ready = sensing->nav.Step(k, sensing->frame, a_cmd_N, x[idx::kRfb]);
      if (sensing->nav.counters().tick_not_increasing != 0) {  // the loop's own error
        res.ok = false; res.reason = At("navigator: tick not increasing", t); break;
      }
      const NavigatorOutput& o = sensing->nav.output();
      est = o.heli;
      deck_seen = o.deck;
      meas = o.cable;
      if (ready && !engaged) {
        engaged = engage_now = true;
        hlc.Reset(est, deck_seen);
      }
    }
    const Vec3 l_meas_H = UnitFromAngles(meas.alpha_rad, meas.beta_rad);
    const double z_ref_seen = deck_seen.p_NS_N[2] - s.controller.h_d_m;
    if (measured) {
      record([&](WindowMetrics& m) { RecordEstimation(s, *sensing, truth, deck, &m.est); });
      sensing->prev_counters = sensing->nav.counters();
      sensing->prev_dropped = SamplesDropped(sensing->sensors);
    }

    // The control updates due at this tick (the first ones as soon as the autopilot engages).
    bool new_command = false;
    if (open_loop) {
      const size_t before = csv_cursor;
      u = HoldInput(s.open_loop, t, &csv_cursor);
      new_command = k == 0 || csv_cursor != before;
    } else if (engaged) {
      if (k % s.hlc_every == 0 || engage_now) {
        if (!hlc.Update(est, deck_seen, meas)) {
          // A non-finite residual is a solve that failed: counted, and the run says so.
          if (hlc.output().status == HlcStatus::kNonFinite) {
            const double r = hlc.output().residual_Nm;
            record([&](WindowMetrics& m) { m.AddSolve(false, r, hlc.output().iterations); });
            res.ok = false;
            res.reason = At("HLC moment residual not finite (the controller model's or the required moment overflows)", t);
          } else {
            res.ok = false; res.reason = At("HLC output not usable (invalid input)", t);
          }
          break;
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
      if (k % s.llc_every == 0 || engage_now) {
        PositionReference ref;
        ref.p_N = Vec3(held.x_d_m, held.y_d_m, z_ref_seen);
        ref.v_N = Vec3(0.0, 0.0, deck_seen.v_NS_N[2]);
        ref.a_N = Vec3(0.0, 0.0, deck_seen.a_NS_N[2]);
        if (!llc.Update(est, ref, held.dped, held.tension_N, l_meas_H)) {
          res.ok = false; res.reason = At("LLC output not usable (non-finite)", t); break;
        }
        const LlcOutput& lo = llc.output();
        u = {lo.abc[0], lo.abc[1], lo.abc[2], held.dped, held.tension_N};
        a_cmd_N = lo.a_cmd_N;
        record([&](WindowMetrics& m) {
          for (int i = 0; i < 3; ++i) m.saturations[i] += lo.saturated[i];
        });
        new_command = true;
      }
    }
    // The plant clamps a negative tension command to zero; count each such command.
    if (new_command && u.tension_N < 0.0) record([](WindowMetrics& m) { ++m.negative_tension_clamps; });

    // Log and metrics (tracking always against the true deck).
    if (sink != nullptr && k % s.output_every == 0) {
      const Vec3 p_d = open_loop ? Vec3(kNaN, kNaN, kNaN) : Vec3(held.x_d_m, held.y_d_m, z_ref_seen);
      LogRow row{t, x, u, p_d, deck, open_loop ? kNaN : held.residual_Nm, deck_seen, est.p_NH_N,
                 est.euler_rad, 0.0, 0.0, 0.0, 0.0, 0.0};
      if (measured) {
        const SensorFrame& f = sensing->frame;
        const auto raw = [](const auto& smp, int i) { return smp.valid ? smp.value[i] : kNaN; };
        row.alpha_rad = raw(f.cable_angles_heli, 0);
        row.beta_rad = raw(f.cable_angles_heli, 1);
        row.alpha_s_rad = raw(f.cable_angles_deck, 0);
        row.beta_s_rad = raw(f.cable_angles_deck, 1);
        row.cable_length_m = raw(f.cable_length, 0);
      } else {
        const SensorTruth tr = TruthForSensors(truth, cable, R_NH, deck);
        row.alpha_rad = tr.alpha_rad;
        row.beta_rad = tr.beta_rad;
        row.alpha_s_rad = tr.alpha_s_rad;
        row.beta_s_rad = tr.beta_s_rad;
        row.cable_length_m = tr.cable_length_m;
      }
      sink->Add(row);
    }
    record([&](WindowMetrics& m) { m.AddTick(err, u); });
    if (k == s.steps) break;

    // Integrate one step with the inputs held.
    const PlantStatus ps = Rk4Step(s.plant, s.ship, t, dt, u, &x);
    if (ps != PlantStatus::kOk) { res.ok = false; res.reason = At(ToString(ps), t); break; }
  }
  res.steps = k;
  res.final_state = x;
  if (sensing) {
    const Navigator& nav = sensing->nav;
    for (int c = 0; c < kNumDeckChannels; ++c) {
      for (int i = 0; i < nav.params().deck.num_modes; ++i) {
        res.deck_freq_hz[c][i] =
            RadpsToHz(nav.deck().frequency_radps(static_cast<DeckChannel>(c), i));
      }
    }
  }
  if (res.ok) res.reason = "completed";
  res.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

namespace {
// Metrics of a window; maxima are null when the window holds no sample (a run that
// stopped before the settle time), never a zero that would read as perfect tracking.
nlohmann::json WindowJson(const WindowMetrics& m) {
  const auto val = [&](double v) { return m.samples > 0 ? nlohmann::json(v) : nlohmann::json(nullptr); };
  nlohmann::json j;
  j["max_abs_x_rel_m"] = val(m.max_abs_x_rel_m);
  j["max_abs_y_rel_m"] = val(m.max_abs_y_rel_m);
  j["max_abs_z_err_m"] = val(m.max_abs_z_err_m);
  j["max_abs_att_err_deg"] = {{"phi", val(m.max_abs_att_err_rad[0] * kDegPerRad)},
                              {"theta", val(m.max_abs_att_err_rad[1] * kDegPerRad)},
                              {"psi", val(m.max_abs_att_err_rad[2] * kDegPerRad)}};
  nlohmann::json inputs, sats;
  for (int i = 0; i < 5; ++i) inputs[kInputNames[i]] = {{"min", val(m.input_min[i])}, {"max", val(m.input_max[i])}};
  for (int i = 0; i < 6; ++i) sats[kSaturationNames[i]] = m.saturations[i];
  j["inputs"] = inputs;
  j["hlc"] = {{"solves", m.hlc_solves}, {"failures", m.hlc_failures},
              {"max_residual", m.hlc_max_residual_Nm}, {"max_iterations", m.hlc_max_iterations},
              {"nonfinite", m.hlc_nonfinite}};
  j["saturations"] = sats;
  j["negative_tension_clamps"] = m.negative_tension_clamps;
  j["samples"] = m.samples;
  return j;
}

// The estimation block of a measured run's window (issue 4 keys first).
nlohmann::json EstimationJson(const EstimationMetrics& e) {
  const auto rms = [](const RmsMax& r, double scale = 1.0) {
    return r.n > 0 ? nlohmann::json(r.rms() * scale) : nlohmann::json(nullptr);
  };
  const auto max = [](const RmsMax& r, double scale = 1.0) {
    return r.n > 0 ? nlohmann::json(r.max_abs * scale) : nlohmann::json(nullptr);
  };
  const auto pair = [&](const std::array<RmsMax, 2>& a, bool use_max) {
    return nlohmann::json{{"phi", use_max ? max(a[0], kDegPerRad) : rms(a[0], kDegPerRad)},
                          {"theta", use_max ? max(a[1], kDegPerRad) : rms(a[1], kDegPerRad)}};
  };
  nlohmann::json j;
  j["deck_pos_rms_m"] = rms(e.deck_pos_m);
  j["deck_att_rms_deg"] = pair(e.deck_att_rad, false);
  j["deck_pos_max_m"] = max(e.deck_pos_m);
  j["deck_att_max_deg"] = pair(e.deck_att_rad, true);
  j["dropouts"] = e.dropouts;
  j["degenerate"] = e.degenerate;
  j["deck_vel_rms_mps"] = rms(e.deck_vel_mps);
  j["deck_acc_rms_mps2"] = rms(e.deck_acc_mps2);
  j["deck_att_rate_rms_degps"] = pair(e.deck_rate_radps, false);
  j["deck_att_acc_rms_degps2"] = pair(e.deck_acc_radps2, false);
  j["deck_yaw_rms_deg"] = rms(e.deck_yaw_rad, kDegPerRad);
  j["heli_pos_rms_m"] = rms(e.heli_pos_m);
  j["heli_pos_max_m"] = max(e.heli_pos_m);
  j["heli_vel_rms_mps"] = rms(e.heli_vel_mps);
  j["heli_att_rms_deg"] = {{"phi", rms(e.heli_att_rad[0], kDegPerRad)}, {"theta", rms(e.heli_att_rad[1], kDegPerRad)},
                           {"psi", rms(e.heli_att_rad[2], kDegPerRad)}};
  j["heli_rate_rms_degps"] = rms(e.heli_rate_radps, kDegPerRad);
  j["deck_meas_pos_max_m"] = max(e.meas_pos_m);
  j["deck_meas_att_max_deg"] = pair(e.meas_att_rad, true);
  j["deck_meas_att_rms_deg"] = pair(e.meas_att_rad, false);
  j["deck_meas_samples"] = e.meas_att_rad[0].n;
  j["inconsistent"] = e.inconsistent;
  j["rejected"] = e.rejected;
  j["not_ready_ticks"] = e.not_ready_ticks;
  j["deck_unhealthy_ticks"] = e.deck_unhealthy_ticks;
  j["heli_unhealthy_ticks"] = e.heli_unhealthy_ticks;
  j["stale_samples"] = e.stale;
  j["nonfinite_samples"] = e.nonfinite;
  j["heli_singular_pitch_ticks"] = e.singular_pitch;
  j["missing_history"] = e.missing_history;
  j["sensor_nonfinite_truth"] = e.sensor_nonfinite_truth;
  return j;
}

// The sensing block: mode, seed and each sensor's effective timing.
nlohmann::json SensingJson(const Scenario& s, const RunResult& r) {
  nlohmann::json j;
  const SensingConfig& c = s.sensing;
  j["mode"] = c.mode == SensingMode::kMeasured ? "measured" : "truth";
  if (c.mode != SensingMode::kMeasured) return j;
  j["ideal"] = c.ideal;
  j["seed"] = s.seed;
  j["noise_scale"] = c.noise_scale;
  const auto timing = [&](const auto& ch) {
    return nlohmann::json{{"rate_hz", ch.ideal ? 1.0 / s.sim.dt_s : 1.0 / ch.sample_dt_s()},
                          {"latency_s", ch.ideal ? 0.0 : ch.latency_ticks * s.sim.dt_s}};
  };
  const SensorSuiteParams& p = c.sensors;
  j["sensors"] = {{"gnss_position", timing(p.gnss_position)}, {"gnss_velocity", timing(p.gnss_velocity)},
                  {"ahrs_euler", timing(p.ahrs_euler)}, {"body_rates", timing(p.body_rates)},
                  {"cable_length", timing(p.cable_length)}, {"cable_angles_heli", timing(p.cable_angles_heli)},
                  {"cable_angles_deck", timing(p.cable_angles_deck)}, {"ship_heading", timing(p.ship_heading)}};
  nlohmann::json f;
  for (int ch = 0; ch < kNumDeckChannels; ++ch) {
    nlohmann::json modes = nlohmann::json::array();
    for (int i = 0; i < c.navigator.deck.num_modes; ++i) modes.push_back(r.deck_freq_hz[ch][i]);
    f[kDeckChannelNames[ch]] = modes;
  }
  j["deck_freq_hz"] = f;
  return j;
}

// Appends the numbers of j under prefix (see SummaryMetrics).
void Flatten(const nlohmann::json& j, const std::string& prefix, std::vector<std::pair<std::string, double>>* out) {
  if (j.is_object()) {
    for (const auto& [k, v] : j.items()) {
      if (prefix.empty() && (k == "wall_time_s" || k == "real_time_factor")) continue;
      Flatten(v, prefix.empty() ? k : prefix + "_" + k, out);
    }
  } else if (j.is_array()) {
    for (size_t i = 0; i < j.size(); ++i) Flatten(j[i], prefix + "_" + std::to_string(i), out);
  } else if (j.is_number()) {
    // summary.json writes a non-finite number as null.
    const double v = j.get<double>();
    out->emplace_back(prefix, std::isfinite(v) ? v : std::numeric_limits<double>::quiet_NaN());
  } else if (j.is_null()) {
    out->emplace_back(prefix, std::numeric_limits<double>::quiet_NaN());
  }
}

nlohmann::json SummaryObject(const Scenario& s, const RunResult& r) {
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
  j["sensing"] = SensingJson(s, r);
  j["whole_run"] = WindowJson(r.whole);
  if (s.sensing.mode == SensingMode::kMeasured && s.open_loop.empty()) {
    j["estimation"] = EstimationJson(r.settled.est);
    j["whole_run"]["estimation"] = EstimationJson(r.whole.est);
  }
  // What the figures and the report draw beside the trajectory: limits, geometry.
  const InputLimits& lim = s.controller.limits;
  j["limits"] = {{"flap_max_rad", lim.flap_max_rad}, {"dcol_min", lim.dcol_min},
                 {"dcol_max", lim.dcol_max},         {"dped_min", lim.dped_min},
                 {"dped_max", lim.dped_max},         {"tension_min_N", lim.tension_min_N},
                 {"tension_max_N", lim.tension_max_N}};
  j["h_d_m"] = s.controller.h_d_m;
  j["r_hc_m"] = {s.plant.heli.r_HC_H[0], s.plant.heli.r_HC_H[1], s.plant.heli.r_HC_H[2]};
  // The loader's warnings (settings with no effect), one line each.
  j["warnings"] = s.warnings;
  return j;
}
}  // namespace

std::string SummaryJson(const Scenario& s, const RunResult& r) {
  // Text from the user is valid UTF-8 (the loader checks it); replace, never throw.
  return SummaryObject(s, r).dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

std::vector<std::pair<std::string, double>> SummaryMetrics(const Scenario& s, const RunResult& r) {
  std::vector<std::pair<std::string, double>> out;
  Flatten(SummaryObject(s, r), "", &out);
  return out;
}

std::vector<std::pair<std::string, double>> FlattenSummaryMetrics(const std::string& summary_json) {
  std::vector<std::pair<std::string, double>> out;
  try {
    Flatten(nlohmann::json::parse(summary_json), "", &out);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(std::string("summary.json: ") + e.what());
  }
  return out;
}

}  // namespace tl
