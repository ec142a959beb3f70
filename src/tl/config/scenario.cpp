#include "tl/config/scenario.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "tl/config/builtin_scenarios.h"

namespace tl {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// Ticks of dt_s in period_s; the period must be a whole multiple (>= min_ticks) of dt_s.
long long TicksOf(const YamlSection& sec, const char* key, double period_s, double dt_s,
                  long long min_ticks = 1) {
  const double n = period_s / dt_s;
  const double r = std::round(n);
  if (r < static_cast<double>(min_ticks) || std::abs(n - r) > 1e-9 * std::max(1.0, r)) {
    std::ostringstream s;
    s << (min_ticks > 0 ? "period " : "time ") << period_s
      << " s is not a whole multiple of sim.dt_s = " << dt_s << " s";
    if (min_ticks > 1) s << " of at least " << min_ticks << " steps";
    sec.FailAtKey(key, s.str());
  }
  return static_cast<long long>(r);
}

// Keys of one sensor: timing, dropout and, in the sensor's unit u (values converted to SI
// by to_si), sigma_u, bias_u, bias_walk_u_per_sqrt_s, quantum_u.
template <int N>
void ReadSensor(YamlSection sec, const std::string& u, double to_si, double dt_s,
                SensorChannelParams<N>* p) {
  double rate_hz = 1.0 / p->sample_dt_s(), latency_s = p->latency_ticks * dt_s;
  sec.Number("rate_hz", &rate_hz, Range::Positive());
  if (sec.Has("rate_hz")) p->every_ticks = static_cast<int>(TicksOf(sec, "rate_hz", 1.0 / rate_hz, dt_s));
  sec.Number("latency_s", &latency_s, Range::NonNegative());
  if (sec.Has("latency_s")) {
    const long long n = TicksOf(sec, "latency_s", latency_s, dt_s, 0);
    if (n > kSensorMaxLatencyTicks) {
      sec.FailAtKey("latency_s", "more than " + std::to_string(kSensorMaxLatencyTicks) + " steps of sim.dt_s");
    }
    p->latency_ticks = static_cast<int>(n);
  }
  // Noise figures in the sensor's unit.
  const auto read = [&](const std::string& key, Eigen::Matrix<double, N, 1>* v, Range r) {
    Eigen::Matrix<double, N, 1> in = *v / to_si;
    sec.Numbers(key.c_str(), in.data(), N, r);
    *v = in * to_si;
  };
  read("sigma_" + u, &p->sigma, Range::NonNegative());
  read("bias_" + u, &p->bias, Range::Any());
  read("bias_walk_" + u + "_per_sqrt_s", &p->bias_walk_sigma_per_sqrt_s, Range::NonNegative());
  read("quantum_" + u, &p->quantum, Range::NonNegative());
  sec.Number("dropout_prob", &p->dropout_prob, Range::Closed(0.0, 1.0));
  sec.Boolean("ideal", &p->ideal);
  // Scripted dropout windows [start_s, end_s), on the measurement tick.
  const YAML::Node wins = sec.List("dropout_windows_s");
  if (wins.size() > static_cast<size_t>(kSensorMaxDropoutWindows)) {
    sec.FailAtKey("dropout_windows_s", "at most " + std::to_string(kSensorMaxDropoutWindows) + " windows");
  }
  if (wins.size() > 0) p->num_dropout_windows = 0;
  for (size_t i = 0; i < wins.size(); ++i) {
    const std::string key = sec.KeyPath("dropout_windows_s") + "[" + std::to_string(i) + "]";
    if (!wins[i].IsSequence() || wins[i].size() != 2) {
      sec.Fail(wins[i], key, "expected [start_s, end_s]");
    }
    const double a = sec.ToNumber(wins[i][0], wins[i], key, Range::NonNegative());
    const double b = sec.ToNumber(wins[i][1], wins[i], key, Range::NonNegative());
    if (!(b > a)) sec.Fail(wins[i], key, "end_s must be after start_s");
    p->dropout_windows[i] = {std::llround(a / dt_s), std::llround(b / dt_s)};
    ++p->num_dropout_windows;
  }
  sec.Finish();
}

// sensing and estimation: the sensors' defaults for the hardware class at sim.dt_s, the
// per-sensor keys, then the navigator's filters, whose noise figures follow the sensors.
void ReadSensing(YamlSection sec, YamlSection est, Scenario* s) {
  SensingConfig& c = s->sensing;
  const double dt = s->sim.dt_s;
  std::string mode = "truth";
  sec.Choice("mode", &mode, {"truth", "measured"});
  c.mode = mode == "measured" ? SensingMode::kMeasured : SensingMode::kTruth;
  sec.Boolean("ideal", &c.ideal);
  sec.Number("noise_scale", &c.noise_scale, Range::NonNegative());
  SensorSuiteParams& p = c.sensors;
  try {
    p = c.ideal ? IdealSensorSuiteParams(dt) : DefaultSensorSuiteParams(dt);
  } catch (const std::invalid_argument& e) {
    // Only a measured run needs the defaults (a latency beyond the delay line at a tiny dt).
    if (c.mode == SensingMode::kMeasured) sec.FailAtKey("mode", e.what());
  }
  ReadSensor(sec.Child("gnss_position"), "m", 1.0, dt, &p.gnss_position);
  ReadSensor(sec.Child("gnss_velocity"), "mps", 1.0, dt, &p.gnss_velocity);
  ReadSensor(sec.Child("ahrs_euler"), "deg", kDeg, dt, &p.ahrs_euler);
  ReadSensor(sec.Child("body_rates"), "degps", kDeg, dt, &p.body_rates);
  ReadSensor(sec.Child("cable_length"), "m", 1.0, dt, &p.cable_length);
  ReadSensor(sec.Child("cable_angles_heli"), "deg", kDeg, dt, &p.cable_angles_heli);
  ReadSensor(sec.Child("cable_angles_deck"), "deg", kDeg, dt, &p.cable_angles_deck);
  ReadSensor(sec.Child("ship_heading"), "deg", kDeg, dt, &p.ship_heading);
  const auto scale = [&](auto& ch) {
    ch.sigma *= c.noise_scale;
    ch.bias *= c.noise_scale;
    ch.bias_walk_sigma_per_sqrt_s *= c.noise_scale;
  };
  scale(p.gnss_position), scale(p.gnss_velocity), scale(p.ahrs_euler), scale(p.body_rates);
  scale(p.cable_length), scale(p.cable_angles_heli), scale(p.cable_angles_deck), scale(p.ship_heading);
  sec.Finish();
  if (c.mode == SensingMode::kMeasured) {
    try {
      p.Validate();
    } catch (const std::invalid_argument& e) {
      sec.FailAtKey("mode", e.what());
    }
  }

  // The navigator: its assumed noise is the sensors' (floored: a filter needs some).
  NavigatorParams& n = c.navigator;
  n.tick_s = n.heli.tick_s = n.deck.tick_s = dt;
  n.r_HC_H = s->controller.model.r_HC_H;
  n.heli_passthrough = c.ideal;
  const auto floor = [](double v, double lo) { return std::max(v, lo); };
  for (int i = 0; i < 3; ++i) {
    n.heli.gnss_pos_sigma_m[i] = floor(p.gnss_position.sigma[i], 1e-3);
    n.heli.gnss_vel_sigma_mps[i] = floor(p.gnss_velocity.sigma[i], 1e-3);
    n.deck.meas_sigma[kDeckX + i] = floor(p.gnss_position.sigma[i], 1e-3);
  }
  const double tilt = std::sqrt(p.ahrs_euler.sigma.head<2>().squaredNorm() / 2.0 +
                                p.cable_angles_heli.sigma.squaredNorm() / 2.0 +
                                p.cable_angles_deck.sigma.squaredNorm() / 2.0);
  n.deck.meas_sigma[kDeckRoll] = n.deck.meas_sigma[kDeckPitch] = floor(tilt, 1e-4);
  n.deck.meas_sigma[kDeckYaw] = floor(p.ship_heading.sigma[0], 1e-4);
  // One tether vector sample: cable angles over the cable, attitude over the lever arm
  // r_HC + l l_hat (about h_d), and the length.
  const double lever_m = s->controller.h_d_m, cable_m = s->controller.h_d_m - n.r_HC_H.norm();
  const double ang = std::sqrt(p.cable_angles_heli.sigma.squaredNorm() / 2.0 +
                               p.cable_angles_heli.quantum.squaredNorm() / 24.0);
  n.rel_meas_sigma_m = floor(std::hypot(cable_m * ang, lever_m * p.ahrs_euler.sigma.head<2>().norm() / std::sqrt(2.0),
                                        p.cable_length.sigma[0]), 1e-4);
  est.Number("degenerate_tol", &n.degenerate_tol, Range::Closed(0.0, 0.99));
  YamlSection h = est.Child("heli");
  h.Number("attitude_tau_s", &n.heli.attitude_tau_s, Range::Positive());
  h.Vector3("accel_noise_psd", &n.heli.accel_noise_psd, Range::Positive());
  h.Number("max_gnss_age_s", &n.heli.max_gnss_age_s, Range::Positive());
  h.Number("max_ahrs_age_s", &n.heli.max_ahrs_age_s, Range::Positive());
  h.Finish();
  YamlSection d = est.Child("deck");
  d.Integer("num_modes", &n.deck.num_modes, 1, kDeckMaxModes);
  std::array<double, kDeckMaxModes> f_hz;
  for (int i = 0; i < kDeckMaxModes; ++i) f_hz[i] = n.deck.initial_freq_radps[i] / (2.0 * std::numbers::pi);
  if (d.Has("initial_freq_hz")) {
    const YAML::Node v = d.List("initial_freq_hz");
    if (static_cast<int>(v.size()) != n.deck.num_modes) {
      d.FailAtKey("initial_freq_hz", "expected a list of num_modes = " + std::to_string(n.deck.num_modes) + " numbers");
    }
    d.Numbers("initial_freq_hz", f_hz.data(), n.deck.num_modes, Range::Positive());
  }
  for (int i = 0; i < kDeckMaxModes; ++i) n.deck.initial_freq_radps[i] = 2.0 * std::numbers::pi * f_hz[i];
  double fmin = n.deck.min_freq_radps / (2.0 * std::numbers::pi), fmax = n.deck.max_freq_radps / (2.0 * std::numbers::pi);
  d.Number("min_freq_hz", &fmin, Range::Positive());
  d.Number("max_freq_hz", &fmax, Range::Positive());
  n.deck.min_freq_radps = 2.0 * std::numbers::pi * fmin;
  n.deck.max_freq_radps = 2.0 * std::numbers::pi * fmax;
  d.Number("gate_sigma", &n.deck.gate_sigma, Range::Positive());
  d.Number("max_coast_s", &n.deck.max_coast_s, Range::Positive());
  d.Integer("warmup_samples", &n.deck.warmup_samples, 1, 1000000);
  YamlSection rel = est.Child("relative");
  rel.Boolean("from_tether", &n.relative_from_tether);
  rel.Number("accel_psd", &n.rel_accel_psd, Range::Positive());
  rel.Number("max_age_s", &n.rel_max_age_s, Range::Positive());
  rel.Finish();
  d.Finish();
  // Ranges between fields (frequencies within their bounds, ...) as the filters check them.
  try {
    n.Validate();
  } catch (const std::invalid_argument& e) {
    est.Fail(YAML::Node(), "estimation", e.what());
  }
  est.Finish();
}

void ReadHelicopter(YamlSection sec, HelicopterParams* p) {
  for (const NamedParam& np : HelicopterParamTable()) {
    const bool must_be_positive = np.name == "m" || np.name == "Ixx" || np.name == "Iyy" ||
                                  np.name == "Izz" || np.name.starts_with("tau");
    sec.Number(np.name.data(), &(p->*np.member), must_be_positive ? Range::Positive() : Range::Any());
  }
  sec.Vector3("r_hc_m", &p->r_HC_H, Range::Closed(-10.0, 10.0));
  sec.Finish();
}

void ReadShip(YamlSection sec, DeckMotionParams* ship) {
  std::string kind = "paper";
  sec.Choice("kind", &kind, {"static", "paper", "multisine"});
  YamlSection ms = sec.Child("multisine");
  if (kind == "multisine") {
    ship->kind = DeckKind::kMultisine;
    for (auto& t : ship->terms) t.clear();
    for (int d = 0; d < kNumDeckDof; ++d) {
      const YAML::Node list = ms.List(kDeckDofNames[d]);
      for (size_t i = 0; i < list.size(); ++i) {
        YamlSection term(list[i], ms.KeyPath(kDeckDofNames[d]) + "[" + std::to_string(i) + "]", &sec.file());
        SineTerm st;
        term.Number("amp", &st.amp, Range::Any());
        term.Number("freq_hz", &st.freq_hz, Range::NonNegative());
        term.Number("phase_rad", &st.phase_rad, Range::Any());
        term.Finish();
        ship->terms[d].push_back(st);
      }
    }
  } else if (ms.Has("surge") || ms.Has("sway") || ms.Has("heave") || ms.Has("roll") ||
             ms.Has("pitch") || ms.Has("yaw")) {
    sec.FailAtKey("multisine", "given, but ship.kind is '" + kind + "', not 'multisine'");
  } else {
    *ship = kind == "static" ? DeckMotionParams{DeckKind::kStatic, {}} : PaperDeckMotion();
  }
  ms.Finish();
  sec.Finish();
}

void ReadController(YamlSection sec, Scenario* s) {
  ControllerParams& c = s->controller;
  // The autopilot's own model of the vehicle: the helicopter's values unless overridden
  // here (model mismatch, for robustness studies).
  c.model = s->plant.heli;
  ReadHelicopter(sec.Child("model"), &c.model);
  std::string hlc = "transient_aware";
  sec.Choice("hlc", &hlc, {"paper", "transient_aware"});
  c.hlc.formulation = hlc == "paper" ? HlcFormulation::kPaper : HlcFormulation::kTransientAware;
  sec.Number("dt_llc_s", &s->dt_llc_s, Range::Positive());
  sec.Number("dt_hlc_s", &s->dt_hlc_s, Range::Positive());
  sec.Number("h_d_m", &c.h_d_m, Range::Positive());
  sec.Number("tension_pref_N", &c.hlc.tension_pref_N, Range::NonNegative());
  sec.Number("max_setpoint_offset_m", &c.hlc.max_setpoint_offset_m, Range::NonNegative());
  sec.Number("weight_x_d", &c.hlc.weight_x_d, Range::NonNegative());
  sec.Number("weight_y_d", &c.hlc.weight_y_d, Range::NonNegative());
  sec.Number("weight_tension", &c.hlc.weight_tension, Range::NonNegative());
  sec.Integer("max_iterations", &c.hlc.max_iterations, 1, 1000);
  sec.Number("residual_tol_Nm", &c.hlc.residual_tol_Nm, Range::Positive());
  YamlSection llc = sec.Child("llc");
  llc.Vector3("kp_per_s2", &c.llc.kp_per_s2, Range::NonNegative());
  llc.Vector3("kd_per_s", &c.llc.kd_per_s, Range::NonNegative());
  llc.Finish();
  YamlSection att = sec.Child("attitude");
  att.Vector3("kp_per_s2", &c.hlc.kp_att_per_s2, Range::NonNegative());
  att.Vector3("kd_per_s", &c.hlc.kd_att_per_s, Range::NonNegative());
  att.Finish();
  YamlSection xy = sec.Child("xy_hold");
  double max_offset_deg = c.hlc.xy_hold.max_offset_rad * 180.0 / std::numbers::pi;
  xy.Number("max_offset_deg", &max_offset_deg, Range::Closed(0.0, 30.0));
  c.hlc.xy_hold.max_offset_rad = max_offset_deg * std::numbers::pi / 180.0;
  xy.Number("kp_per_s2", &c.hlc.xy_hold.kp_per_s2, Range::NonNegative());
  xy.Number("kd_per_s", &c.hlc.xy_hold.kd_per_s, Range::NonNegative());
  xy.Finish();
  YamlSection lim = sec.Child("limits");
  InputLimits& L = c.limits;
  lim.Number("flap_max_rad", &L.flap_max_rad, Range::Positive());
  lim.Number("dcol_min", &L.dcol_min);
  lim.Number("dcol_max", &L.dcol_max);
  lim.Number("dped_min", &L.dped_min);
  lim.Number("dped_max", &L.dped_max);
  lim.Number("tension_min_N", &L.tension_min_N, Range::NonNegative());
  lim.Number("tension_max_N", &L.tension_max_N, Range::NonNegative());
  if (L.dcol_min > L.dcol_max) lim.FailAtKey("dcol_min", "must be <= dcol_max");
  if (L.dped_min > L.dped_max) lim.FailAtKey("dped_min", "must be <= dped_max");
  if (L.tension_min_N > L.tension_max_N) lim.FailAtKey("tension_min_N", "must be <= tension_max_N");
  lim.Finish();
  if (c.hlc.tension_pref_N < L.tension_min_N || c.hlc.tension_pref_N > L.tension_max_N) {
    sec.FailAtKey("tension_pref_N", "must lie within the tension limits");
  }
  sec.Finish();
}

// A copy of n without source marks: an override has no line in the scenario file.
YAML::Node WithoutMarks(const YAML::Node& n) {
  if (n.IsScalar()) return YAML::Node(n.Scalar());
  YAML::Node out(n.Type());
  if (n.IsSequence()) {
    for (const YAML::Node& item : n) out.push_back(WithoutMarks(item));
  } else if (n.IsMap()) {
    for (const auto& kv : n) out[kv.first.Scalar()] = WithoutMarks(kv.second);
  }
  return out;
}

// Applies one --set override "a.b.c=VALUE" to the document.
void ApplyOverride(YAML::Node root, const std::string& kv) {
  const size_t eq = kv.find('=');
  if (eq == std::string::npos || eq == 0) throw ConfigError("--set " + kv + ": expected KEY=VALUE");
  const std::string key = kv.substr(0, eq);
  YAML::Node value;
  try {
    value = WithoutMarks(YAML::Load(kv.substr(eq + 1)));
  } catch (const YAML::Exception& e) {
    throw ConfigError("--set " + kv + ": malformed value: " + e.msg);
  }
  YAML::Node cur = root;
  size_t start = 0;
  for (size_t dot; (dot = key.find('.', start)) != std::string::npos; start = dot + 1) {
    const std::string part = key.substr(start, dot - start);
    if (part.empty()) throw ConfigError("--set " + kv + ": empty part in key '" + key + "'");
    if (cur[part] && !cur[part].IsMap()) {
      throw ConfigError("--set " + kv + ": '" + key.substr(0, dot) + "' is not a section");
    }
    if (!cur[part]) cur[part] = YAML::Node(YAML::NodeType::Map);
    cur.reset(cur[part]);
  }
  if (start == key.size()) throw ConfigError("--set " + kv + ": empty part in key '" + key + "'");
  cur[key.substr(start)] = value;
}

}  // namespace

Scenario LoadScenarioText(const std::string& yaml, const std::string& file,
                          const std::string& base_dir, const std::string& name,
                          const std::vector<std::string>& overrides) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw ConfigError(file + ":" + std::to_string(e.mark.line + 1) + ": malformed YAML: " + e.msg);
  }
  if (!overrides.empty()) {
    if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
    if (!root.IsMap()) throw ConfigError(file + ": expected a mapping of keys at the top");
    for (const std::string& kv : overrides) ApplyOverride(root, kv);
  }
  Scenario s;
  s.name = name;
  s.source = file;
  YamlSection top(root, "", &file);
  top.String("name", &s.name);
  top.String("description", &s.description);

  // sim, initial, helicopter, ship, controller, open_loop, output, metrics.
  YamlSection sim = top.Child("sim");
  sim.Number("duration_s", &s.sim.duration_s, Range::Positive());
  sim.Number("dt_s", &s.sim.dt_s, Range::Closed(1e-6, 1.0));
  sim.Number("max_excursion_m", &s.sim.max_excursion_m, Range::Positive());
  sim.Number("max_att_err_deg", &s.sim.max_att_err_deg, Range::Closed(1.0, 180.0));
  sim.Number("min_height_m", &s.sim.min_height_m, Range::Any());
  sim.Finish();

  YamlSection init = top.Child("initial");
  s.initial.position_given = init.Has("position_m");
  init.Vector3("position_m", &s.initial.position_m);
  init.Vector3("euler_rad", &s.initial.euler_rad, Range::Closed(-4.0, 4.0));
  init.Vector3("velocity_body_mps", &s.initial.velocity_body_mps);
  init.Vector3("rate_body_radps", &s.initial.rate_body_radps);
  init.Number("r_fb", &s.initial.r_fb);
  init.Finish();

  ReadHelicopter(top.Child("helicopter"), &s.plant.heli);
  ReadShip(top.Child("ship"), &s.ship);
  ReadController(top.Child("controller"), &s);
  int seed = 1;
  top.Integer("seed", &seed, 0, 2147483647);
  s.seed = static_cast<std::uint64_t>(seed);
  ReadSensing(top.Child("sensing"), top.Child("estimation"), &s);

  YamlSection ol = top.Child("open_loop");
  ol.String("inputs_csv", &s.open_loop_csv);
  ol.Finish();
  if (!s.open_loop_csv.empty()) {
    std::filesystem::path p(s.open_loop_csv);
    if (p.is_relative() && !base_dir.empty()) p = std::filesystem::path(base_dir) / p;
    s.open_loop_csv = p.string();
    try {
      s.open_loop = LoadInputsCsv(s.open_loop_csv);
    } catch (const ConfigError& e) {
      ol.FailAtKey("inputs_csv", e.what());
    }
  }

  YamlSection out = top.Child("output");
  out.Number("rate_hz", &s.output_rate_hz, Range::Positive());
  out.Finish();
  YamlSection met = top.Child("metrics");
  met.Number("settle_s", &s.settle_s, Range::NonNegative());
  met.Finish();
  top.Finish();

  // Integer schedule: every period a whole number of plant steps.
  s.steps = static_cast<long long>(std::llround(s.sim.duration_s / s.sim.dt_s));
  if (std::abs(s.steps * s.sim.dt_s - s.sim.duration_s) > 1e-9 * s.sim.duration_s) {
    sim.FailAtKey("duration_s", "must be a whole multiple of sim.dt_s");
  }
  const YamlSection ctrl = top.Child("controller");
  s.llc_every = TicksOf(ctrl, "dt_llc_s", s.dt_llc_s, s.sim.dt_s);
  s.hlc_every = TicksOf(ctrl, "dt_hlc_s", s.dt_hlc_s, s.sim.dt_s);
  s.output_every = TicksOf(out, "rate_hz", 1.0 / s.output_rate_hz, s.sim.dt_s);
  return s;
}

Scenario LoadScenario(const std::string& arg, const std::vector<std::string>& overrides) {
  for (const BuiltinScenario& b : BuiltinScenarios()) {
    if (b.name == arg) return LoadScenarioText(b.yaml, "builtin:" + b.name, "", b.name, overrides);
  }
  const std::filesystem::path path(arg);
  std::ifstream in(path);
  if (!in) {
    std::string names;
    for (const BuiltinScenario& b : BuiltinScenarios()) names += (names.empty() ? "" : ", ") + b.name;
    throw ConfigError(arg + ": no such scenario file, nor a built-in scenario (" + names + ")");
  }
  std::stringstream text;
  text << in.rdbuf();
  return LoadScenarioText(text.str(), arg, path.parent_path().string(), path.stem().string(),
                          overrides);
}

StateVec InitialState(const Scenario& s) {
  StateVec x = StateVec::Zero();
  const DeckState deck0 = DeckAt(s.ship, 0.0);
  x.segment<3>(idx::kPos) = s.initial.position_given
                                ? s.initial.position_m
                                : Vec3(deck0.p_NS_N - Vec3(0.0, 0.0, s.controller.h_d_m));
  x.segment<3>(idx::kEuler) = s.initial.euler_rad;
  x.segment<3>(idx::kVel) = s.initial.velocity_body_mps;
  x.segment<3>(idx::kRate) = s.initial.rate_body_radps;
  x[idx::kRfb] = s.initial.r_fb;
  return x;
}

}  // namespace tl
