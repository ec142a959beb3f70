// The Autopilot component (issue 11): the unit a flight computer would host. It sees
// measurements only (no include of plant/, ship/, sim/ or config/, checked on its sources),
// steps without allocating, flies the hover trim until its navigator is ready, holds its
// commands between updates, and reports each failure as a status.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "allocation_counter.h"
#include "truth_input.h"
#include "tl/autopilot/autopilot.h"
#include "tl/common/units.h"
#include "tl/config/scenario.h"
#include "tl/estimation/tether_geometry.h"
#include "tl/plant/plant.h"
#include "tl/sensors/sensor_suite.h"
#include "tl/sim/simulator.h"
#include "tl/sim/truth_adapter.h"

namespace fs = std::filesystem;

namespace {

// The CoM's height above the deck's anchor at the end of a run of s from state x (m).
double in_height(const tl::StateVec& x, const tl::Scenario& s) {
  return tl::DeckAt(s.ship, static_cast<double>(s.steps) * s.sim.dt_s).p_NS_N[2] - x[2];
}

tl::AutopilotParams ParamsOf(const tl::Scenario& s) {
  tl::AutopilotParams p = tl::AutopilotParamsOf(s);
  if (s.sensing.mode == tl::SensingMode::kMeasured) p.navigator = s.sensing.navigator;
  return p;
}

using tl::testing::TruthInput;

// The sensors' truth for a truth-mode input at state x: the helicopter, both ends of the
// cable, the ship's heading, and the tether taut (at the paper's preferred 50 N).
tl::SensorTruth SensorTruthOf(const tl::AutopilotInput& in, const tl::StateVec& x) {
  tl::SensorTruth t;
  t.tension_N = 50.0;
  t.p_NH_N = in.heli.p_NH_N;
  t.v_NH_N = in.heli.v_NH_N;
  t.euler_rad = in.heli.euler_rad;
  t.w_NH_H = in.heli.w_NH_H;
  t.cable_length_m = in.cable.length_m;
  t.alpha_rad = in.cable.alpha_rad;
  t.beta_rad = in.cable.beta_rad;
  const tl::Mat3 R = tl::RotationFromEuler(tl::Euler(x));
  const tl::Vec3 l_N = R * tl::UnitFromAngles(in.cable.alpha_rad, in.cable.beta_rad);
  tl::DeckEndAngles(tl::RotationFromEuler(in.deck.euler_rad), l_N, &t.alpha_s_rad, &t.beta_s_rad);
  t.psi_s_rad = in.deck.euler_rad[2];
  return t;
}

// The autopilot's input on sensors at state x: this tick's frame (sampled into *frame) and
// the yaw damper's state; the truth beside it for comparison.
tl::AutopilotInput MeasuredInput(const tl::Scenario& s, const tl::StateVec& x, long long k,
                                 tl::SensorSuiteState* sensors, tl::SensorFrame* frame) {
  tl::AutopilotInput in = TruthInput(s, x, k);
  (void)tl::StepSensorSuite(s.sensing.sensors, sensors, k, SensorTruthOf(in, x), frame);
  in.frame = frame;
  in.r_fb = x[12];
  return in;
}

TEST(Autopilot, IncludesNothingOfThePlantShipSimOrLoader) {
  // Every header reached from src/tl/autopilot/, followed through the project's includes.
  const fs::path src = fs::path(TL_SOURCE_DIR) / "src";
  std::vector<fs::path> todo = {src / "tl/autopilot/autopilot.h", src / "tl/autopilot/autopilot.cpp"};
  std::set<std::string> seen;
  const std::regex include_re(R"re(#include\s+"(tl/[^"]+)")re");
  while (!todo.empty()) {
    const fs::path f = todo.back();
    todo.pop_back();
    std::ifstream in(f);
    ASSERT_TRUE(in) << f;
    for (std::string line; std::getline(in, line);) {
      std::smatch m;
      if (!std::regex_search(line, m, include_re)) continue;
      const std::string inc = m[1];
      for (const char* banned : {"tl/plant/", "tl/ship/", "tl/sim/", "tl/config/", "tl/sensors/"}) {
        EXPECT_NE(inc.rfind(banned, 0), 0u) << f << " includes " << inc;
      }
      if (seen.insert(inc).second) todo.push_back(src / inc);
    }
  }
  EXPECT_TRUE(seen.count("tl/estimation/navigator.h"));
  EXPECT_TRUE(seen.count("tl/control/hlc.h"));
}

TEST(Autopilot, StepsWithoutAllocating) {
  // The tension plan (controller.robust.tension_plan) in truth mode (its own deck
  // estimator) and on sensors (the navigator's), with 40 ms of latency.
  const std::vector<std::string> plan = {"controller.hlc=robust", "controller.robust.tension_plan.enabled=true",
                                         "controller.latency_s=0.04"};
  for (const auto& [name, sets] : std::vector<std::pair<const char*, std::vector<std::string>>>{
           {"paper", {}}, {"paper-measured", {}}, {"paper-robust", {}}, {"paper-robust", plan},
           {"paper-measured", plan}}) {
    const tl::Scenario s = tl::LoadScenario(name, sets);
    tl::Autopilot ap(ParamsOf(s));
    tl::SensorSuiteState sensors;
    sensors.Seed(s.seed);
    tl::SensorFrame frame;
    tl::StateVec x = tl::InitialState(s);
    long long allocations = 0, not_ok = 0;
    for (long long k = 0; k < 400; ++k) {
      tl::AutopilotInput in = TruthInput(s, x, k);
      if (ap.measured()) {
        (void)tl::StepSensorSuite(s.sensing.sensors, &sensors, k, SensorTruthOf(in, x), &frame);
        in.frame = &frame;
      }
      tl::AutopilotStatus st = tl::AutopilotStatus::kOk;
      allocations += tl::testing::AllocationsDuring([&] { st = ap.Step(in); });
      not_ok += st != tl::AutopilotStatus::kOk;
      (void)tl::Rk4Step(s.plant, s.ship, static_cast<double>(k) * s.sim.dt_s, s.sim.dt_s, ap.output().command, &x);
    }
    EXPECT_EQ(allocations, 0) << name;
    EXPECT_EQ(not_ok, 0) << name;
    EXPECT_TRUE(ap.output().engaged) << name;
    EXPECT_EQ(ap.tension_planner() != nullptr && ap.tension_planner()->planned(),
              s.controller.hlc.robust.tension_plan.enabled)
        << name;
  }
}

TEST(Autopilot, FliesACommandedHeightProfileWithItsRateFedForward) {
  // The height command a landing supervisor will give (SetHeightCommand): paper-robust in
  // truth, 2 m held to 5 s, then down to 1 m by a half cosine over 10 s (at most 0.16 m/s),
  // held to 25 s. With the profile's rate and acceleration fed forward the height stays
  // within 1 cm of it and the attitude within the paper's 0.5 deg; with its height alone
  // (rate and acceleration zero) the height lags by several centimetres. Without a command
  // the autopilot holds controller.h_d_m (every built-in's outputs bit for bit).
  const tl::Scenario s = tl::LoadScenario("paper-robust", {"sim.duration_s=25"});
  const double pi = 3.14159265358979323846;
  const auto profile = [&](double t) {
    if (t < 5.0) return tl::HeightCommand{2.0, 0.0, 0.0};
    if (t > 15.0) return tl::HeightCommand{1.0, 0.0, 0.0};
    const double w = pi / 10.0, ph = w * (t - 5.0);
    return tl::HeightCommand{2.0 - 0.5 * (1 - std::cos(ph)), -0.5 * w * std::sin(ph), -0.5 * w * w * std::cos(ph)};
  };
  const auto fly = [&](bool feed_forward, double* worst_z_m, double* worst_att_rad) {
    tl::Autopilot ap(ParamsOf(s));
    EXPECT_DOUBLE_EQ(ap.height_command().h_m, s.controller.h_d_m);
    tl::StateVec x = tl::InitialState(s);
    *worst_z_m = *worst_att_rad = 0.0;
    for (long long k = 0; k < s.steps; ++k) {
      const double t = static_cast<double>(k) * s.sim.dt_s;
      tl::HeightCommand h = profile(t);
      if (!feed_forward) h.rate_mps = h.acc_mps2 = 0.0;
      ap.SetHeightCommand(h);
      const tl::AutopilotInput in = TruthInput(s, x, k);
      ASSERT_EQ(ap.Step(in), tl::AutopilotStatus::kOk) << k;
      if (t >= 4.0) {
        *worst_z_m = std::max(*worst_z_m, std::abs(x[2] - (in.deck.p_NS_N[2] - h.h_m)));
        const tl::Vec3 att = tl::Euler(x) - in.deck.euler_rad;
        *worst_att_rad = std::max(*worst_att_rad, std::max(std::abs(att[0]), std::abs(att[1])));
      }
      ASSERT_EQ(tl::Rk4Step(s.plant, s.ship, t, s.sim.dt_s, ap.output().command, &x), tl::PlantStatus::kOk) << k;
    }
    EXPECT_NEAR(in_height(x, s), 1.0, 0.01);
  };
  double z_ff = 0, att_ff = 0, z_no = 0, att_no = 0;
  fly(true, &z_ff, &att_ff);
  fly(false, &z_no, &att_no);
  std::printf("height profile: worst height error %.4f m fed forward, %.4f m without; attitude %.3f deg\n", z_ff, z_no,
              att_ff * 180 / pi);
  EXPECT_LT(z_ff, 0.01);
  EXPECT_LT(att_ff, 0.5 * pi / 180);
  EXPECT_GT(z_no, 2.0 * z_ff);
}

TEST(Autopilot, RobustCarriesLateGyroSamplesToTheTickTheyAreUsedAt) {
  // The robust formulation on noise-free sensors with the gyros 40 ms (two ticks) late:
  // the rates it flies on are compared with the truth of the same tick, against the late
  // samples themselves, over 2-6 s (engaged, the estimator warmed up). The compensation
  // adds the model's change of the rates over each tick since the sample (one RK4 step a
  // tick, the cable along its measured direction), so what is left is the state
  // estimate's own error in that model (chiefly the velocity estimate through Lv, Mu):
  // measured 0.042 of the late samples' RMS error (1 exactly with the compensation off);
  // asserted below 0.1.
  const tl::Scenario s = tl::LoadScenario(
      "paper-measured", {"controller.hlc=robust", "sensing.noise_scale=0", "sensing.body_rates.latency_s=0.04",
                         "sensing.body_rates.quantum_degps=0", "sensing.ahrs_euler.quantum_deg=0"});
  tl::Autopilot ap(ParamsOf(s));
  ASSERT_TRUE(ap.measured());
  tl::SensorSuiteState sensors;
  sensors.Seed(s.seed);
  tl::SensorFrame frame;
  tl::StateVec x = tl::InitialState(s);
  double late = 0, compensated = 0;
  for (long long k = 0; k < 300; ++k) {
    const tl::AutopilotInput in = MeasuredInput(s, x, k, &sensors, &frame);
    ASSERT_EQ(ap.Step(in), tl::AutopilotStatus::kOk) << k;
    if (k >= 100) {
      late += (frame.body_rates.value - in.heli.w_NH_H).squaredNorm();
      compensated += (ap.output().heli.w_NH_H - in.heli.w_NH_H).squaredNorm();
    }
    (void)tl::Rk4Step(s.plant, s.ship, static_cast<double>(k) * s.sim.dt_s, s.sim.dt_s, ap.output().command, &x);
  }
  ASSERT_GT(late, 0.0);
  std::printf("compensated rates: %.4f of the late samples' RMS error\n", std::sqrt(compensated / late));
  EXPECT_LT(std::sqrt(compensated / late), 0.1);
}

TEST(Autopilot, MomentObserverPairsLateGyrosWithTheCommandThatActedThen) {
  // The moment observer with the gyros' age not compensated: every sensor and the loop 20 ms
  // late (robust-latency's cell), the default noise, 20 s. Its residual is the gyros'
  // difference quotient less the model under a command; paired with the command of the
  // tick before rather than of the tick the gyros were measured at, it held the observer's
  // own correction, late, and 19 of robust-latency's 20 seeds were lost within 20 s (the
  // attitude 86-90 deg). Paired by the gyros' age, seed 1 holds 0.54 deg; asserted 1 deg.
  std::vector<std::string> set = {"controller.hlc=robust", "controller.robust.moment_observer_hz=8",
                                  "controller.robust.compensate_sensor_latency=false",
                                  "controller.attitude.kp_per_s2=[25, 25, 25]",
                                  "controller.attitude.kd_per_s=[10, 10, 10]", "controller.latency_s=0.02"};
  for (const char* sensor : {"ahrs_euler", "gnss_position", "gnss_velocity", "body_rates", "cable_length",
                             "cable_angles_heli", "cable_angles_deck", "ship_heading"}) {
    set.push_back(std::string("sensing.") + sensor + ".latency_s=0.02");
  }
  const tl::RunResult r = tl::Simulate(tl::LoadScenario("paper-measured", set), nullptr);
  ASSERT_TRUE(r.ok) << r.reason;
  std::printf("worst attitude error: %.3f deg\n", r.settled.max_abs_att_err_rad.maxCoeff() / tl::kRadPerDeg);
  EXPECT_LT(r.settled.max_abs_att_err_rad.maxCoeff(), 1.0 * tl::kRadPerDeg);
}

// The worst z acceleration of the robust formulation's model correction over 5-20 s of
// paper-measured at this loop latency (its offset plus its rotor gain times the rotor's part
// at the command flown): the loop by hand, the autopilot on the sensors, its command
// through a delay line of controller.latency_s, one RK4 step a tick.
double WorstZCorrection(const std::string& latency_s) {
  const tl::Scenario s = tl::LoadScenario("paper-measured", {"controller.hlc=robust", "controller.latency_s=" + latency_s});
  tl::AutopilotParams p = ParamsOf(s);
  p.latency_ticks = s.latency_ticks;
  p.dt_s = s.sim.dt_s;
  tl::Autopilot ap(p);
  tl::SensorSuiteState sensors;
  sensors.Seed(s.seed);
  tl::SensorFrame frame;
  tl::StateVec x = tl::InitialState(s);
  std::deque<tl::Inputs> line(static_cast<size_t>(s.latency_ticks), ap.trim());
  double worst = 0.0;
  for (long long k = 0; k < 1000; ++k) {
    const tl::AutopilotInput in = MeasuredInput(s, x, k, &sensors, &frame);
    EXPECT_EQ(ap.Step(in), tl::AutopilotStatus::kOk) << k;
    if (k >= 250) {
      const tl::ModelCorrection& c = ap.model_error()->estimate();
      const tl::Inputs& u = ap.output().command;
      const tl::Vec3 rotor = tl::ForceInputMatrix(s.controller.model) * tl::Vec3(u.a, u.b, u.dcol);
      worst = std::max(worst, std::abs(c.force_offset_mps2[2] + c.force_rotor[2] * rotor[2]));
    }
    line.push_back(ap.output().command);
    const tl::Inputs u = line.front();
    line.pop_front();
    EXPECT_EQ(tl::Rk4Step(s.plant, s.ship, static_cast<double>(k) * s.sim.dt_s, s.sim.dt_s, u, &x), tl::PlantStatus::kOk);
  }
  return worst;
}

TEST(Autopilot, FeedsItsNavigatorTheAccelerationThatActedOverTheTick) {
  // With controller.latency_s = 40 ms the command made at tick k acts from k + 2. The
  // navigator's filters integrate the commanded acceleration of the interval that ends
  // now, so they must be fed the one made two ticks before; the robust formulation's
  // estimator, which pairs the velocity estimate's increments with the command that acted
  // over them, then finds the model (the plant here) as right as without latency.
  // Measured: 0.263 m/s^2 without latency, 0.509 with 40 ms (1.9x); fed the command just
  // made, 4.63 (17.6x). Asserted within 4x.
  const double without = WorstZCorrection("0"), with = WorstZCorrection("0.04");
  std::printf("worst z correction: %.3g m/s^2 without latency, %.3g with 40 ms\n", without, with);
  EXPECT_LT(with, 4.0 * without);
}

TEST(Autopilot, FliesTheTrimUntilTheNavigatorIsReadyThenEngagesOnce) {
  const tl::Scenario s = tl::LoadScenario("paper-measured");
  tl::Autopilot ap(ParamsOf(s));
  ASSERT_TRUE(ap.measured());
  ASSERT_TRUE(ap.trim_usable());
  // No samples at all: never ready, the command stays the trim, nothing is solved.
  tl::SensorFrame empty;
  tl::AutopilotInput in;
  in.frame = &empty;
  for (long long k = 0; k < 50; ++k) {
    in.tick = k;
    ASSERT_EQ(ap.Step(in), tl::AutopilotStatus::kOk);
    EXPECT_FALSE(ap.output().engaged);
    EXPECT_FALSE(ap.output().hlc_updated || ap.output().llc_updated);
    EXPECT_EQ(ap.output().command.a, ap.trim().a);
    EXPECT_EQ(ap.output().command.dcol, ap.trim().dcol);
    EXPECT_EQ(ap.output().command.tension_N, s.controller.hlc.tension_pref_N);
  }
  // The trim: the LLC's own model hovers there, cable straight down at the preferred
  // tension: vertical force balance m g = -m Zcol dcol + F (level, a = b = 0 up to the
  // pedal's side force, zero here).
  const tl::HelicopterParams& m = s.controller.model;
  EXPECT_NEAR(ap.trim().a, 0.0, 1e-12);
  EXPECT_NEAR(ap.trim().b, 0.0, 1e-12);
  EXPECT_NEAR(m.Zcol * ap.trim().dcol * m.m + m.m * m.g_mps2 + s.controller.hlc.tension_pref_N, 0.0, 1e-9);
}

TEST(Autopilot, HoldsItsCommandBetweenUpdatesAndSolvesOnItsTicks) {
  tl::Scenario s = tl::LoadScenario("paper-literal");  // HLC every 10 ticks, LLC every tick
  ASSERT_EQ(s.hlc_every, 10);
  s.llc_every = 2;
  tl::Autopilot ap(ParamsOf(s));
  tl::StateVec x = tl::InitialState(s);
  for (long long k = 0; k < 40; ++k) {
    const tl::Inputs before = ap.output().command;
    ASSERT_EQ(ap.Step(TruthInput(s, x, k)), tl::AutopilotStatus::kOk) << k;
    const tl::AutopilotOutput& o = ap.output();
    EXPECT_EQ(o.hlc_updated, k % 10 == 0) << k;
    EXPECT_EQ(o.llc_updated, k % 2 == 0) << k;
    EXPECT_EQ(o.engaged_now, k == 0) << k;
    if (!o.llc_updated) {
      EXPECT_EQ(o.command.a, before.a) << k;
      EXPECT_EQ(o.command.dcol, before.dcol) << k;
      EXPECT_EQ(o.command.tension_N, before.tension_N) << k;
    }
    // At a solve, the LLC's reference is the one the HLC published; its set-point is h_d
    // above the deck it saw.
    if (o.hlc_updated) {
      EXPECT_EQ(ap.hlc().llc_ref.p_N, o.p_d_N) << k;
      EXPECT_DOUBLE_EQ(o.p_d_N[2], o.deck.p_NS_N[2] - s.controller.h_d_m) << k;
    }
    (void)tl::Rk4Step(s.plant, s.ship, static_cast<double>(k) * s.sim.dt_s, s.sim.dt_s, o.command, &x);
  }
}

TEST(Autopilot, TheLoopIsTheAutopilotThePlantAndTheDelayLine) {
  // Simulate's truth-mode loop, written out by hand: the autopilot on the true state, its
  // command through a queue of controller.latency_s (the hover trim until the first
  // arrives), one RK4 step a tick. The final states agree to the bit.
  for (const char* latency : {"0", "0.06"}) {
    const tl::Scenario s = tl::LoadScenario("paper", {std::string("controller.latency_s=") + latency, "sim.duration_s=3"});
    const tl::RunResult r = tl::Simulate(s, nullptr);
    tl::Autopilot ap(ParamsOf(s));
    tl::StateVec x = tl::InitialState(s);
    std::deque<tl::Inputs> line(static_cast<size_t>(s.latency_ticks), ap.trim());
    for (long long k = 0; k < s.steps; ++k) {
      ASSERT_EQ(ap.Step(TruthInput(s, x, k)), tl::AutopilotStatus::kOk) << k;
      line.push_back(ap.output().command);
      const tl::Inputs u = line.front();
      line.pop_front();
      ASSERT_EQ(tl::Rk4Step(s.plant, s.ship, static_cast<double>(k) * s.sim.dt_s, s.sim.dt_s, u, &x),
                tl::PlantStatus::kOk);
    }
    EXPECT_EQ(s.latency_ticks, std::string(latency) == "0" ? 0 : 3);
    ASSERT_TRUE(r.ok) << r.reason;
    EXPECT_EQ(r.final_state, x) << "latency " << latency;
  }
}

TEST(Autopilot, ReportsEachFailureAsAStatus) {
  const tl::Scenario truth = tl::LoadScenario("paper");
  const tl::StateVec x = tl::InitialState(truth);
  {
    // A non-finite estimate: the HLC refuses its input.
    tl::Autopilot ap(ParamsOf(truth));
    tl::AutopilotInput in = TruthInput(truth, x, 0);
    in.heli.w_NH_H[0] = std::numeric_limits<double>::quiet_NaN();
    EXPECT_EQ(ap.Step(in), tl::AutopilotStatus::kHlcInvalidInput);
  }
  {
    // Ticks that do not increase are the caller's error.
    const tl::Scenario s = tl::LoadScenario("paper-measured");
    tl::Autopilot ap(ParamsOf(s));
    tl::SensorFrame empty;
    tl::AutopilotInput in;
    in.frame = &empty;
    in.tick = 5;
    EXPECT_EQ(ap.Step(in), tl::AutopilotStatus::kOk);
    in.tick = 5;
    EXPECT_EQ(ap.Step(in), tl::AutopilotStatus::kNavigatorTickNotIncreasing);
  }
  // A period of zero ticks is refused at construction.
  tl::AutopilotParams p = ParamsOf(truth);
  p.llc_every = 0;
  EXPECT_THROW(tl::Autopilot{p}, std::invalid_argument);
  for (tl::AutopilotStatus st : {tl::AutopilotStatus::kOk, tl::AutopilotStatus::kTrimNotUsable,
                                 tl::AutopilotStatus::kNavigatorTickNotIncreasing, tl::AutopilotStatus::kHlcInvalidInput,
                                 tl::AutopilotStatus::kHlcNonFinite, tl::AutopilotStatus::kLlcNonFinite}) {
    EXPECT_STRNE(tl::ToString(st), "unknown");
  }
}

}  // namespace

namespace {

// The x/y hold's capture (controller.xy_hold.capture, on in paper-robust): armed on
// engaging 2 m from the anchor or 20 deg off the deck's roll, not over the anchor on the
// deck's attitude; released for good once within near_m for settle_s; and with it
// paper-robust is back within the paper's bounds by 10 s from [2, 2] m, where without it it
// is not (issue 13, item 6; studies/robust-recovery.yaml measures 24 offsets).
TEST(Autopilot, CapturesWhenEngagedAwayAndHandsOverForGood) {
  const tl::XyHoldParams& xy = tl::LoadScenario("paper-robust").controller.hlc.xy_hold;
  ASSERT_GT(xy.capture_offset_rad, 0.0);
  struct Case {
    const char* set;
    bool armed;
  };
  for (const Case& c : {Case{"initial.position_m=[2,2,-2]", true}, Case{"initial.euler_rad=[0.349,0,0]", true},
                        Case{"initial.position_m=[0,0,-2]", false}}) {
    const tl::Scenario s = tl::LoadScenario("paper-robust", {c.set});
    tl::Autopilot ap(ParamsOf(s));
    tl::StateVec x = tl::InitialState(s);
    long long released = -1, inside_since = -1;
    for (long long k = 0; k < s.steps; ++k) {
      ASSERT_EQ(ap.Step(TruthInput(s, x, k)), tl::AutopilotStatus::kOk) << c.set << " " << k;
      const tl::AutopilotOutput& o = ap.output();
      if (k == 0) {
        EXPECT_EQ(o.capturing, c.armed) << c.set;
      }
      // Once released, never again; released no sooner than settle_s within near_m.
      const double r = tl::DistanceFromAnchor(o.heli, o.deck);
      if (o.capturing) {
        ASSERT_LT(released, 0) << c.set << " " << k;
        inside_since = r < xy.capture_near_m ? (inside_since < 0 ? k : inside_since) : -1;
      } else if (released < 0 && k > 0 && c.armed) {
        released = k;
        ASSERT_GE(inside_since, 0) << c.set;
        EXPECT_GE(static_cast<double>(k - inside_since) * s.sim.dt_s, xy.capture_settle_s - 1.5 * s.sim.dt_s) << c.set;
      }
      (void)tl::Rk4Step(s.plant, s.ship, static_cast<double>(k) * s.sim.dt_s, s.sim.dt_s, o.command, &x);
    }
    if (c.armed) {
      EXPECT_GT(released, 0) << c.set;
      EXPECT_LT(static_cast<double>(released) * s.sim.dt_s, 10.0) << c.set;
    }
  }
  // The closed loop from [2, 2] m: the bounds over t >= 10 s with capture, not without.
  for (const bool on : {true, false}) {
    std::vector<std::string> set = {"initial.position_m=[2,2,-2]", "metrics.settle_s=10"};
    if (!on) set.push_back("controller.xy_hold.capture.max_offset_deg=0");
    const tl::RunResult r = tl::Simulate(tl::LoadScenario("paper-robust", set), nullptr);
    ASSERT_TRUE(r.ok) << r.reason;
    const tl::WindowMetrics& m = r.settled;
    const double xy_max = std::max(m.max_abs_x_rel_m, m.max_abs_y_rel_m);
    if (on) {
      EXPECT_LE(m.max_abs_x_rel_m, 0.4);
      EXPECT_LE(m.max_abs_y_rel_m, 0.2);
      EXPECT_LE(m.max_abs_att_err_rad.maxCoeff(), 0.5 * tl::kRadPerDeg);
    } else {
      // Measured 1.16 m until the plan started warm (2026-12-18); 0.49 and 0.41 m since.
      EXPECT_TRUE(m.max_abs_x_rel_m > 0.4 || m.max_abs_y_rel_m > 0.2) << xy_max;
    }
  }
}

}  // namespace
