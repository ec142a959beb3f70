// The navigator (tl/estimation/navigator.h) on a prescribed flight over the paper's deck
// with the default sensors: readiness, the relative state from the tether against the
// GNSS-based one, exact passthrough with ideal sensors, and parameter validation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "tl/config/scenario.h"
#include "tl/estimation/navigator.h"
#include "tl/estimation/pos_vel_filter.h"
#include "tl/estimation/tether_geometry.h"
#include "tl/plant/plant.h"
#include "tl/sensors/sensor_suite.h"

namespace {

using tl::Vec3;

// A smooth flight h_d above the deck with small x/y/z excursions and a gentle attitude
// oscillation; returns position, velocity, acceleration (N) and Euler angles, rates.
struct Flight {
  Vec3 p, v, a, euler, w;
};
Flight FlightAt(double t) {
  Flight f;
  const double hz = 0.2 * std::sin(std::numbers::pi * t);
  f.p = Vec3(0.1 * std::sin(0.8 * t), 0.1 * std::cos(0.6 * t), -2.0 + hz);
  f.v = Vec3(0.08 * std::cos(0.8 * t), -0.06 * std::sin(0.6 * t), 0.2 * std::numbers::pi * std::cos(std::numbers::pi * t));
  f.a = Vec3(-0.064 * std::sin(0.8 * t), -0.036 * std::cos(0.6 * t),
             -0.2 * std::numbers::pi * std::numbers::pi * std::sin(std::numbers::pi * t));
  // Small constant-rate-free attitude: Euler rates equal body rates to first order.
  const double a = 0.05;
  f.euler = Vec3(a * std::sin(std::numbers::pi * t), a * std::sin(std::numbers::pi * t + 0.5), 0.0);
  const Vec3 e_dot(a * std::numbers::pi * std::cos(std::numbers::pi * t),
                   a * std::numbers::pi * std::cos(std::numbers::pi * t + 0.5), 0.0);
  f.w = tl::EulerRateMatrixInverse(f.euler) * e_dot;
  return f;
}

// What the sensors measure of that flight over the deck: the helicopter, both ends of the
// cable, the ship's heading, and the tether taut at the preferred tension.
tl::SensorTruth TruthOf(const tl::Scenario& s, const Flight& f, const tl::DeckState& deck) {
  const tl::Mat3 R = tl::RotationFromEuler(f.euler);
  const tl::CableGeometry cable = tl::ComputeCable(s.plant.heli, f.p, R, deck.p_NS_N);
  tl::SensorTruth truth{f.p, f.v, f.euler, f.w, cable.length_m, 0.0, 0.0, 0.0, 0.0, deck.euler_rad[2],
                        s.controller.hlc.tension_pref_N};
  tl::AnglesFromUnit(cable.l_H, &truth.alpha_rad, &truth.beta_rad);
  tl::DeckEndAngles(tl::RotationFromEuler(deck.euler_rad), R * cable.l_H, &truth.alpha_s_rad, &truth.beta_s_rad);
  return truth;
}

struct RelativeErrors {
  double pos_rms_m = 0.0, vel_rms_mps = 0.0, abs_pos_rms_m = 0.0;
  bool ready_by_0p2s = false;
};

// Flies 20 s through the sensors and the navigator; errors over t >= 5 s of the relative
// state the controller gets (deck minus helicopter) and of the absolute deck position.
RelativeErrors Fly(const tl::Scenario& s) {
  tl::SensorSuiteState sensors;
  sensors.Seed(s.seed);
  tl::Navigator nav(s.sensing.navigator);
  tl::SensorFrame frame;
  const double dt = s.sim.dt_s;
  RelativeErrors e;
  double sp = 0.0, sv = 0.0, sa = 0.0;
  int n = 0;
  Vec3 a_prev = Vec3::Zero();
  for (long long k = 0; k <= 1000; ++k) {
    const double t = static_cast<double>(k) * dt;
    const Flight f = FlightAt(t);
    const tl::DeckState deck = tl::DeckAt(s.ship, t);
    EXPECT_EQ(tl::StepSensorSuite(s.sensing.sensors, &sensors, k, TruthOf(s, f, deck), &frame), tl::SensorStatus::kOk) << k;
    // The commanded acceleration of the interval that ends now: the true one at its start.
    const bool ready = nav.Step(k, frame, a_prev, 0.0);
    a_prev = f.a;
    if (t <= 0.2 + 1e-9 && ready) e.ready_by_0p2s = true;
    if (t < 5.0) continue;
    const tl::NavigatorOutput& o = nav.output();
    sp += (o.deck.p_NS_N - o.heli.p_NH_N - (deck.p_NS_N - f.p)).squaredNorm();
    sv += (o.deck.v_NS_N - o.heli.v_NH_N - (deck.v_NS_N - f.v)).squaredNorm();
    sa += (o.deck.p_NS_N - deck.p_NS_N).squaredNorm();
    ++n;
  }
  e.pos_rms_m = std::sqrt(sp / n);
  e.vel_rms_mps = std::sqrt(sv / n);
  e.abs_pos_rms_m = std::sqrt(sa / n);
  return e;
}

// The tether measures the relative position to millimetres: the relative filter keeps that,
// where the difference of two GNSS-based filters' positions carries the GNSS's centimetre
// (measured: 1.8 mm against 14 mm RMS). Its velocity gains less (40 against 63 mm/s): the
// filter follows the tether closely (rel_accel_psd 0.5) because the deck filter's
// acceleration error, its input, is slow and would otherwise bias it.
TEST(Navigator, RelativeStateFromTheTetherBeatsTheGnssBasedOne) {
  const tl::Scenario tether = tl::LoadScenario("paper-measured");
  const tl::Scenario gnss = tl::LoadScenario("paper-measured", {"estimation.relative.from_tether=false"});
  const RelativeErrors a = Fly(tether), b = Fly(gnss);
  EXPECT_TRUE(a.ready_by_0p2s);
  RecordProperty("tether_rel_pos_rms_m", std::to_string(a.pos_rms_m));
  RecordProperty("tether_rel_vel_rms_mps", std::to_string(a.vel_rms_mps));
  RecordProperty("gnss_rel_pos_rms_m", std::to_string(b.pos_rms_m));
  RecordProperty("gnss_rel_vel_rms_mps", std::to_string(b.vel_rms_mps));
  // One tether sample is good to about 3 mm per axis (navigator's rel_meas_sigma_m).
  EXPECT_LT(a.pos_rms_m, 0.004);
  EXPECT_LT(a.pos_rms_m, 0.5 * b.pos_rms_m);
  EXPECT_LT(a.vel_rms_mps, 0.8 * b.vel_rms_mps);
  // The absolute deck position still carries the GNSS's centimetre.
  EXPECT_GT(a.abs_pos_rms_m, 2.0 * a.pos_rms_m);
  EXPECT_LT(a.abs_pos_rms_m, 0.05);
}

// Exact sensors: the helicopter estimate is the truth and the relative state exact to
// rounding once the filter has taken its first tether sample.
TEST(Navigator, IdealSensorsPassTheHelicopterStateThrough) {
  const tl::Scenario s = tl::LoadScenario("paper-measured", {"sensing.ideal=true"});
  const RelativeErrors e = Fly(s);
  EXPECT_TRUE(e.ready_by_0p2s);
  // The relative filter still predicts between fixes with the deck filter's acceleration;
  // fused every tick with a 0.1 mm sigma it stays within a fraction of a millimetre.
  EXPECT_LT(e.pos_rms_m, 2e-4);
}

// E14 and E15 take the cable's samples measured at one tick. Exact sensors but for the
// cable's three (noise-free, unquantised, at their own latencies): when a sample arrives
// before its partner of the same tick, the solve waits for it. The anchor (E14) and the
// deck's roll and pitch (E15) are then the true ones at that tick to rounding. Paired with
// the partner held at that tick instead (as before), E15 was off by 5.0e-3, 1.5e-2 and
// 9.9e-3 rad in the first three cases, and E14 by 0.21, 0.62, 0.41 and 0.41 mm.
TEST(Navigator, CableSolvesPairTheSamplesOfOneTick) {
  struct Case {
    const char* heli_s;
    const char* deck_s;
    const char* length_s;
  };
  for (const Case c : {Case{"0.02", "0.04", "0"}, Case{"0.06", "0.02", "0"}, Case{"0.04", "0.04", "0"},
                       Case{"0", "0.04", "0.04"}}) {
    const std::string where = std::string("heli ") + c.heli_s + " s, deck " + c.deck_s + " s, length " + c.length_s + " s";
    std::vector<std::string> set = {"sensing.ideal=true"};
    for (const auto& [key, latency] : {std::pair{"cable_angles_heli", c.heli_s}, std::pair{"cable_angles_deck", c.deck_s}}) {
      for (const std::string& kv : {std::string(".ideal=false"), std::string(".sigma_deg=0"), std::string(".quantum_deg=0"),
                                   std::string(".latency_s=") + latency}) {
        set.push_back(std::string("sensing.") + key + kv);
      }
    }
    for (const std::string& kv : {std::string(".ideal=false"), std::string(".sigma_m=0"), std::string(".quantum_m=0"),
                                 std::string(".latency_s=") + c.length_s}) {
      set.push_back("sensing.cable_length" + kv);
    }
    const tl::Scenario s = tl::LoadScenario("paper-measured", set);
    tl::SensorSuiteState sensors;
    sensors.Seed(s.seed);
    tl::Navigator nav(s.sensing.navigator);
    tl::SensorFrame frame;
    const double dt = s.sim.dt_s;
    double worst_tilt = 0.0, worst_pos = 0.0;
    int tilts = 0, positions = 0;
    for (long long k = 0; k <= 250; ++k) {
      const double t = static_cast<double>(k) * dt;
      const Flight f = FlightAt(t);
      const tl::DeckState deck = tl::DeckAt(s.ship, t);
      ASSERT_EQ(tl::StepSensorSuite(s.sensing.sensors, &sensors, k, TruthOf(s, f, deck), &frame), tl::SensorStatus::kOk)
          << k;
      (void)nav.Step(k, frame, f.a, 0.0);
      const tl::NavigatorOutput& o = nav.output();
      if (t < 1.0) continue;
      if (o.deck_tilt_fresh) {
        const tl::DeckState then = tl::DeckAt(s.ship, static_cast<double>(o.deck_tilt_meas_tick) * dt);
        worst_tilt = std::max({worst_tilt, std::abs(o.deck_roll_meas_rad - then.euler_rad[0]),
                               std::abs(o.deck_pitch_meas_rad - then.euler_rad[1])});
        ++tilts;
      }
      if (o.deck_pos_fresh) {
        const tl::DeckState then = tl::DeckAt(s.ship, static_cast<double>(o.deck_pos_meas_tick) * dt);
        worst_pos = std::max(worst_pos, (o.deck_pos_meas_N - then.p_NS_N).norm());
        ++positions;
      }
    }
    std::printf("%s: worst E15 error %.3g rad, E14 %.3g m\n", where.c_str(), worst_tilt, worst_pos);
    EXPECT_GT(tilts, 100) << where;
    EXPECT_GT(positions, 100) << where;
    EXPECT_LT(worst_tilt, 1e-9) << where;
    EXPECT_LT(worst_pos, 1e-9) << where;
  }
}

// A late position sample is the position of its own tick, r(now) - late v(now) (H = [1,
// -late]): noise-free samples of a uniformly accelerated track, three ticks late, bring the
// filter onto the track (the acceleration over the delay given as the navigator gives it);
// at no delay it is FusePosition to the bit. (The navigator used to move the sample by the
// velocity estimate and fuse it as a sample of now: with the cable length 60 ms late, its
// deck position diverged on paper-measured, 3.6e16 m RMS.)
TEST(PosVelFilter, DelayedPositionIsTheSampleOfItsTick) {
  const double dt = 0.02, a = 0.3, r2 = 1e-8, q = 0.25;
  const auto truth = [&](double t) { return 0.5 + 0.2 * t + 0.5 * a * t * t; };
  tl::PosVelFilter f{truth(0.0), 0.0, r2, 0.0, 1.0};
  const int late = 3;
  for (int k = 1; k <= 500; ++k) {
    f.Predict(dt, a, q);
    if (k < late) continue;
    const double tau = late * dt;
    f.FuseDelayedPosition(truth((k - late) * dt) - 0.5 * tau * tau * a, tau, r2);
  }
  EXPECT_NEAR(f.p_m, truth(500 * dt), 1e-6);
  EXPECT_NEAR(f.v_mps, 0.2 + a * 500 * dt, 1e-5);
  tl::PosVelFilter g{1.0, 0.5, 0.3, 0.1, 0.7}, h = g;
  g.FusePosition(1.2, r2);
  h.FuseDelayedPosition(1.2, 0.0, r2);
  EXPECT_EQ(g.p_m, h.p_m);
  EXPECT_EQ(g.v_mps, h.v_mps);
  EXPECT_EQ(g.Ppp, h.Ppp);
  EXPECT_EQ(g.Ppv, h.Ppv);
  EXPECT_EQ(g.Pvv, h.Pvv);
}

TEST(Navigator, ParametersAreValidated) {
  const tl::Scenario s = tl::LoadScenario("paper-measured");
  const auto bad = [&](auto edit, const std::string& field) {
    tl::NavigatorParams p = s.sensing.navigator;
    edit(p);
    try {
      tl::Navigator nav(p);
      ADD_FAILURE() << "accepted bad " << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  bad([](tl::NavigatorParams& p) { p.tick_s = 0.0; }, "tick_s");
  bad([](tl::NavigatorParams& p) { p.degenerate_tol = 1.0; }, "degenerate_tol");
  bad([](tl::NavigatorParams& p) { p.rel_meas_sigma_m = 0.0; }, "rel_meas_sigma_m");
  bad([](tl::NavigatorParams& p) { p.rel_accel_psd = -1.0; }, "rel_accel_psd");
  bad([](tl::NavigatorParams& p) { p.heli.tick_s = 0.01; }, "tick_s");
  bad([](tl::NavigatorParams& p) { p.r_HC_H[0] = std::nan(""); }, "r_HC_H");
}

}  // namespace

// A slack tether: the winch's encoder reads the rope paid out, longer than the distance, and
// a slack rope's ends do not point at each other. While the load cell reads it slack
// (below estimation.slack_tension_N), E14 and E15 solve nothing from it, so the deck is not
// placed that much farther down (which, flown on, pulls the helicopter after it: the
// measured paper-real loss, docs/robust.md item 7); taut again, they solve as before.
TEST(Navigator, ASlackTethersSamplesAreNotSolved) {
  const tl::Scenario s = tl::LoadScenario("paper-measured", {"sensing.ideal=true"});
  const auto fly = [&](double slack_tension_N) {
    tl::NavigatorParams np = s.sensing.navigator;
    np.slack_tension_N = slack_tension_N;
    tl::SensorSuiteState sensors;
    sensors.Seed(s.seed);
    tl::Navigator nav(np);
    tl::SensorFrame frame;
    double worst_anchor_m = 0.0;
    for (long long k = 0; k <= 500; ++k) {
      const double t = static_cast<double>(k) * s.sim.dt_s;
      const Flight f = FlightAt(t);
      const tl::DeckState deck = tl::DeckAt(s.ship, t);
      tl::SensorTruth truth = TruthOf(s, f, deck);
      // From 4 s to 6 s the tether is slack: 0.3 m more rope paid out than the distance.
      const bool slack = t >= 4.0 && t < 6.0;
      if (slack) {
        truth.cable_length_m += 0.3;
        truth.tension_N = 0.0;
      }
      (void)tl::StepSensorSuite(s.sensing.sensors, &sensors, k, truth, &frame);
      (void)nav.Step(k, frame, f.a, 0.0);
      const tl::NavigatorOutput& o = nav.output();
      if (t >= 3.0 && o.deck_pos_fresh) worst_anchor_m = std::max(worst_anchor_m, (o.deck_pos_meas_N - deck.p_NS_N).norm());
    }
    return std::pair(worst_anchor_m, nav.counters().slack_samples);
  };
  const auto [gated_m, gated_count] = fly(1.0);
  const auto [off_m, off_count] = fly(0.0);
  // Gated: the anchors E14 solves stay exact (the ideal sensors), and the 2 s of slack
  // samples are counted (100 Hz helicopter-end angles, 50 Hz deck-end: 300 at most).
  EXPECT_LT(gated_m, 1e-9);
  EXPECT_GT(gated_count, 150);
  EXPECT_LE(gated_count, 300);
  // Off: E14 takes the paid-out length for the distance, 0.3 m off.
  EXPECT_NEAR(off_m, 0.3, 0.01);
  EXPECT_EQ(off_count, 0);
}
