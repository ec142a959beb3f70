// The truth plant in the loop (issue 11): the flapping rotor hovers where the quasi-static
// one does through the autopilot's static-gain mapping, the servos' limits hold on what the
// plant gets, the elastic cable never pushes, a haul-in faster than the winch goes slack
// (counted) and the run goes on, and the sub-step the cable needs is enforced.
#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tl/common/units.h"
#include "tl/config/scenario.h"
#include "tl/plant/plant.h"
#include "tl/sim/linearize.h"
#include "tl/sim/output.h"
#include "tl/sim/simulator.h"

namespace {

TEST(TruthPlant, FlappingRotorHoversWhereTheQuasiStaticOneDoes) {
  // A static deck, the x/y hold on: both plants settle on the same hover. The mapping
  // makes the flapping rotor's steady flapping the commanded one, so the equilibria agree;
  // what is left after 60 s is the slowest mode's decay (0.22 1/s: e^-13 of a start
  // transient of millimetres), asserted at 1e-6 m and 1e-7 rad.
  const std::vector<std::string> sets = {"ship.kind=static", "sim.duration_s=60"};
  tl::Scenario q = tl::LoadScenario("paper-long", sets);
  std::vector<std::string> f_sets = sets;
  f_sets.push_back("plant.rotor=flapping");
  const tl::Scenario f = tl::LoadScenario("paper-long", f_sets);
  ASSERT_EQ(f.controller.cyclic_map, tl::CyclicMap::kStaticGain);
  const tl::RunResult rq = tl::Simulate(q, nullptr), rf = tl::Simulate(f, nullptr);
  ASSERT_TRUE(rq.ok && rf.ok) << rq.reason << " | " << rf.reason;
  EXPECT_LT((tl::PosN(rq.final_state) - tl::PosN(rf.final_state)).norm(), 1e-6);
  EXPECT_LT((tl::Euler(rq.final_state) - tl::Euler(rf.final_state)).norm(), 1e-7);
  // Its flapping angles settle on the commanded ones: a, b of the rotor state equal the
  // quasi-static plant's inputs at the end (to the same decay).
  tl::MemorySink sq;
  tl::Simulate(q, &sq);
  const tl::Inputs& uq = sq.rows.back().u;
  EXPECT_NEAR(rf.final_extra[tl::xidx::kRotor + tl::rotor_idx::kA], uq.a, 1e-7);
  EXPECT_NEAR(rf.final_extra[tl::xidx::kRotor + tl::rotor_idx::kB], uq.b, 1e-7);
  // Without the mapping the flapping plant flies the commands as cyclic: ~7 times too
  // little flapping at the same command, so the attitude tracks worse.
  // The summary says the inputs a, b are the cyclic (the figures label them so).
  EXPECT_NE(tl::SummaryJson(f, rf).find("\"cyclic_map\": \"static_gain\""), std::string::npos);
  EXPECT_NE(tl::SummaryJson(q, rq).find("\"cyclic_map\": \"identity\""), std::string::npos);
  std::vector<std::string> id_sets = f_sets;
  id_sets.push_back("controller.cyclic_map=identity");
  EXPECT_EQ(tl::LoadScenario("paper-long", id_sets).controller.cyclic_map, tl::CyclicMap::kIdentity);
}

TEST(TruthPlant, ServoLimitsHoldOnWhatThePlantGets) {
  // The servo positions are the plant's inputs: each step moves at most rate dt (exactly)
  // and stays within travel; the summary counts the limited steps.
  tl::Scenario s = tl::LoadScenario("paper-flapping", {"plant.servos.dlon.rate_per_s=2", "plant.servos.dlat.rate_per_s=2",
                                                       "plant.servos.dcol.travel_min=-1.1", "sim.duration_s=8"});
  tl::MemorySink sink;
  const tl::RunResult r = tl::Simulate(s, &sink);
  ASSERT_GT(sink.rows.size(), 100u);
  const double dt = s.sim.dt_s;
  for (size_t i = 1; i < sink.rows.size(); ++i) {
    const tl::Inputs& a = sink.rows[i - 1].u;
    const tl::Inputs& b = sink.rows[i].u;
    EXPECT_LE(std::abs(b.a - a.a), 2.0 * dt) << i;
    EXPECT_LE(std::abs(b.b - a.b), 2.0 * dt) << i;
    EXPECT_GE(b.dcol, -1.1) << i;
  }
  EXPECT_GT(r.servo_saturations[tl::servo_idx::kDlon].rate_limited_steps +
                r.servo_saturations[tl::servo_idx::kDlat].rate_limited_steps,
            0);
  EXPECT_GT(r.servo_saturations[tl::servo_idx::kDcol].travel_limited_steps, 0);
}

TEST(TruthPlant, TheElasticCableNeverPushes) {
  // Commands from -50 to 400 N, a heaving and rolling deck, the helicopter drifting: the
  // tension the plant applies is never negative, at every step.
  const tl::Scenario s = tl::LoadScenario("paper-winch");
  tl::StateVec x = tl::InitialState(s);
  tl::ExtraVec e = tl::ExtraVec::Zero();
  const tl::CableGeometry c0 =
      tl::ComputeCable(s.plant.heli, tl::PosN(x), tl::RotationFromEuler(tl::Euler(x)), tl::Vec3::Zero());
  e.segment<3>(tl::xidx::kWinch) = tl::WinchStateAtTension(s.plant.winch, c0.length_m, 50.0);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> cmd(-50.0, 400.0);
  tl::Inputs u{0.0, 0.0, -1.03, 0.0, 50.0};
  long long taut = 0, slack = 0;
  for (int k = 0; k < 1500; ++k) {
    if (k % 10 == 0) u.tension_N = cmd(rng);
    tl::PlantOutputs po;
    const tl::PlantStatus st = tl::TruthRk4Step(s.plant, s.ship, k * s.sim.dt_s, s.sim.dt_s, u, &x, &e, &po);
    if (st != tl::PlantStatus::kOk) break;
    ASSERT_GE(po.applied_tension_N, 0.0) << k;
    (po.applied_tension_N > 0.0 ? taut : slack) += 1;
  }
  EXPECT_GT(taut, 0);
}

// Open loop on the rope: tension commands from 0 to 300 N and collective from -1.5 to -0.6,
// each held 0.1 s, for 2 s at n RK4 sub-steps a tick, on a motor of 8 N m (it holds 160 N
// at rest). The final state, and the switches the steps located.
struct RopeRun {
  tl::StateVec x;
  tl::ExtraVec e;
  int cable_switches = 0, torque_switches = 0;
};
RopeRun RunRope(int n, double dopri5_tolerance = 0.0) {
  tl::Scenario s = tl::LoadScenario("paper-winch", {"plant.winch.torque_max_Nm=8", "sim.plant_integrator=rk4"});
  s.plant.substeps = n;
  if (dopri5_tolerance > 0.0) {
    s.plant.integrator = tl::PlantIntegrator::kDopri5;
    s.plant.tolerance = dopri5_tolerance;
  }
  RopeRun r;
  r.x = tl::InitialState(s);
  r.e = tl::ExtraVec::Zero();
  const tl::CableGeometry c0 =
      tl::ComputeCable(s.plant.heli, tl::PosN(r.x), tl::RotationFromEuler(tl::Euler(r.x)), tl::Vec3::Zero());
  r.e.segment<3>(tl::xidx::kWinch) = tl::WinchStateAtTension(s.plant.winch, c0.length_m, 50.0);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> cmd(0.0, 300.0), col(-1.5, -0.6);
  tl::Inputs u{0.0, 0.0, -1.03, 0.0, 50.0};
  for (int k = 0; k < 100; ++k) {
    if (k % 5 == 0) u.tension_N = cmd(rng);
    if (k % 5 == 0) u.dcol = col(rng);
    tl::PlantOutputs po;
    const tl::PlantStatus st = tl::TruthRk4Step(s.plant, s.ship, k * s.sim.dt_s, s.sim.dt_s, u, &r.x, &r.e, &po);
    EXPECT_EQ(st, tl::PlantStatus::kOk) << k;
    r.cable_switches += po.cable_switches;
    r.torque_switches += po.torque_switches;
  }
  return r;
}

TEST(TruthPlant, TheRopesSwitchesKeepRk4sFourthOrder) {
  // The rope snaps taut (a jump in the tension: the damping), goes slack (a kink) and the
  // motor hits its torque limit (kinks), many times in these 2 s. RK4 across such points
  // is first order at best; stepped to each switch it stays fourth: halving the step
  // divides the error by about 16. Asserted: more than 8 (order 3) at each halving, against
  // a step 32 times finer, on the position and the winch's paid-out length.
  const RopeRun ref = RunRope(320);
  EXPECT_GE(ref.cable_switches, 8);
  EXPECT_GE(ref.torque_switches, 8);
  double prev_pos = 0.0, prev_L0 = 0.0;
  for (int n : {10, 20, 40}) {
    const RopeRun r = RunRope(n);
    const double pos = (tl::PosN(r.x) - tl::PosN(ref.x)).norm();
    const double L0 = std::abs(r.e[tl::xidx::kWinch + tl::widx::kPaidOut] - ref.e[tl::xidx::kWinch + tl::widx::kPaidOut]);
    std::printf("n %d: position %.3e m, paid-out %.3e m, switches: rope %d, torque %d\n", n, pos, L0,
                r.cable_switches, r.torque_switches);
    if (n > 10) {
      EXPECT_GT(prev_pos / pos, 8.0) << n;
      EXPECT_GT(prev_L0 / L0, 8.0) << n;
    }
    prev_pos = pos;
    prev_L0 = L0;
  }
}

TEST(TruthPlant, DormandPrinceMeetsItsToleranceAcrossTheSwitches) {
  // The same 2 s on Dormand-Prince 5(4) in steps of at most 10 ms: the error against RK4
  // at 320 sub-steps falls with the tolerance (by more than 10 for each factor 100: the
  // local error is fifth order, the step scales as tol^(1/5)), the same switches are
  // found; the loader's tightest tolerance completes a tick, and none at all stops with a
  // status and the state untouched.
  const RopeRun ref = RunRope(320);
  double prev = 0.0;
  for (double tol : {1e-4, 1e-6, 1e-8}) {
    const RopeRun r = RunRope(2, tol);
    const double pos = (tl::PosN(r.x) - tl::PosN(ref.x)).norm();
    std::printf("tol %.0e: position %.3e m, switches: rope %d, torque %d\n", tol, pos, r.cable_switches,
                r.torque_switches);
    EXPECT_EQ(r.cable_switches, ref.cable_switches) << tol;
    EXPECT_EQ(r.torque_switches, ref.torque_switches) << tol;
    if (prev > 0.0) {
      EXPECT_GT(prev / pos, 10.0) << tol;
    }
    prev = pos;
  }
  EXPECT_LT(prev, 1e-8);

  tl::Scenario s = tl::LoadScenario("paper-winch", {"sim.plant_integrator=dopri5", "sim.plant_tolerance=1e-14"});
  tl::StateVec x = tl::InitialState(s);
  tl::ExtraVec e = tl::ExtraVec::Zero();
  const tl::CableGeometry c0 =
      tl::ComputeCable(s.plant.heli, tl::PosN(x), tl::RotationFromEuler(tl::Euler(x)), tl::Vec3::Zero());
  e.segment<3>(tl::xidx::kWinch) = tl::WinchStateAtTension(s.plant.winch, c0.length_m, 50.0);
  const tl::Inputs u{0.0, 0.0, -1.03, 0.0, 300.0};
  const tl::StateVec x0 = x;
  const tl::PlantStatus st = tl::TruthRk4Step(s.plant, s.ship, 0.0, s.sim.dt_s, u, &x, &e);
  EXPECT_EQ(st, tl::PlantStatus::kOk) << tl::ToString(st);
  // No error allowed at all (the loader refuses it): the step shrinks to its floor.
  s.plant.tolerance = 0.0;
  x = x0;
  EXPECT_EQ(tl::TruthRk4Step(s.plant, s.ship, 0.0, s.sim.dt_s, u, &x, &e), tl::PlantStatus::kStepLimit);
  EXPECT_EQ(x, x0);
}

TEST(TruthPlant, AHaulInFasterThanTheWinchGoesSlackAndTheRunGoesOn) {
  // A static deck; the helicopter starts 0.5 m above its hover height and the autopilot
  // brings it down at about 1 m/s. A winch that reels in at most 0.05 m/s (1 rad/s on its
  // 5 cm drum) cannot follow: the cable is slack for most of the 20 s, the summary counts
  // it, and the run goes on to the end. The default winch (2.4 m/s) takes up the cable in
  // under a second.
  const std::vector<std::string> sets = {"ship.kind=static", "initial.position_m=[0, 0, -2.5]",
                                         "sim.plant_integrator=rk4", "sim.plant_substeps=5"};
  std::vector<std::string> slow = sets;
  slow.insert(slow.end(), {"plant.winch.speed_max_radps=1", "plant.winch.speed_cutback_radps=0.1"});
  const tl::Scenario s = tl::LoadScenario("paper-winch", slow);
  const tl::RunResult r = tl::Simulate(s, nullptr);
  const tl::RunResult fast = tl::Simulate(tl::LoadScenario("paper-winch", sets), nullptr);
  EXPECT_TRUE(r.ok) << r.reason;
  EXPECT_TRUE(fast.ok) << fast.reason;
  EXPECT_EQ(r.sim_time_s, s.sim.duration_s);
  EXPECT_GT(r.tether.slack_s, fast.tether.slack_s + 5.0);
  EXPECT_LT(fast.tether.slack_s, 1.0);
  const std::string j = tl::SummaryJson(s, r);
  EXPECT_NE(j.find("\"slack_s\""), std::string::npos);
  EXPECT_NE(j.find("\"tension_tracking_rms_N\""), std::string::npos);
  // The switches the plant's steps were redone to are counted: a slack episode begins and
  // ends with one each (at least); the paper's plant takes one RK4 step a tick.
  EXPECT_GE(r.cable_switches, 2);
  EXPECT_EQ(r.plant_steps, r.steps * s.plant.substeps + r.cable_switches + r.torque_switches);
  EXPECT_NE(j.find("\"switches\""), std::string::npos);
  // The ideal cable is never slack at the autopilot's 10 N floor.
  const tl::RunResult ideal = tl::Simulate(tl::LoadScenario("paper"), nullptr);
  EXPECT_EQ(ideal.tether.slack_s, 0.0);
  EXPECT_EQ(ideal.plant_steps, ideal.steps);
  EXPECT_EQ(ideal.cable_switches + ideal.torque_switches, 0);
  EXPECT_EQ(tl::TensionTrackingRms(ideal.tether), 0.0);
}

TEST(TruthPlant, TheWinchsSlackTakeUpKeepsTheDeckFilterFedAtTheStart) {
  // paper-real's first tick meets the deck moving away at 0.52 m/s with the drum at rest:
  // the rope spikes, the tension loop's integrator winds toward payout, and the drum pays
  // out into a slack rope until it has unwound (1.2 s of the first 2 s). The navigator
  // solves nothing from a slack tether, so the deck filter coasts on its first few samples,
  // 4.5 deg and 6.4 deg off in roll and pitch after 0.6 s. With the take-up (paper-real's
  // 1 m/s) the rope is slack in short spells, the filter is fed, and its roll and pitch stay
  // within 0.2 deg after 0.6 s (the bounds below leave about 2x margin on each).
  const auto start = [](double takeup_mps) {
    const tl::Scenario s = tl::LoadScenario("paper-real", {"sim.duration_s=2", "metrics.settle_s=0.6",
        "plant.winch.slack_takeup_mps=" + std::to_string(takeup_mps)});
    return tl::Simulate(s, nullptr);
  };
  const tl::RunResult off = start(0.0), on = start(1.0);
  ASSERT_TRUE(off.ok && on.ok) << off.reason << " " << on.reason;
  const auto deck_att_deg = [](const tl::RunResult& r) {
    return tl::RadToDeg(std::max(r.settled.est.deck_att_rad[0].max_abs, r.settled.est.deck_att_rad[1].max_abs));
  };
  EXPECT_GT(off.tether.slack_s, 1.0);
  EXPECT_GT(deck_att_deg(off), 3.0);
  EXPECT_LT(on.tether.slack_s, 0.9);
  EXPECT_LT(deck_att_deg(on), 0.4);
}

TEST(TruthPlant, LinearizeTakesTheTruthPlantsStatesAndTheCommandsInFlight) {
  // The loop's state holds the rotor's, winch's and servos' states and a delayed loop's
  // commands; the hover it linearises about is a fixed point of the loop to rounding; and
  // the plant alone's Jacobian holds the rotor's exact linear model (RotorLinearization),
  // to the central differences' rounding (1e-6 on entries of order 25 1/s).
  // paper-real on the transient-aware HLC (its autopilot until 2026-12-17): the robust
  // formulation's own states are not states of the map (the CLI warns of its drift).
  tl::Scenario r = tl::LoadScenario("paper-real", {"sensing.mode=truth", "controller.hlc=transient_aware"});
  const tl::Linearization lin = tl::LinearizeClosedLoop(r);
  EXPECT_EQ(lin.states.size(), 13u + 4u + 3u + 4u + 5u);  // + one command in flight (20 ms)
  EXPECT_EQ(lin.states.back(), "cmd1_F");
  EXPECT_LT(lin.drift, 1e-9);
  const tl::Scenario f = tl::LoadScenario("paper-flapping");
  const tl::PlantLinearization p = tl::LinearizePlant(f);
  EXPECT_LT(p.residual, 1e-9);
  ASSERT_EQ(p.states.size(), 17u);
  EXPECT_EQ(p.states[13], "a");
  const tl::RotorLinearModel m = tl::RotorLinearization(f.plant.heli);
  EXPECT_LT((p.A.block(13, 13, 4, 4) - m.A).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT((p.A.block(13, tl::idx::kRate, 4, 2) - m.B_rates).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(TruthPlant, TheCablesSubStepIsEnforcedAndTheFlappingRotorValidated) {
  const auto error = [](const std::vector<std::string>& sets) -> std::string {
    try {
      tl::LoadScenario("paper", sets);
    } catch (const tl::ConfigError& e) {
      return e.what();
    }
    return "";
  };
  const std::string sub = error({"plant.cable=elastic"});
  EXPECT_NE(sub.find("sim.plant_substeps"), std::string::npos) << sub;
  EXPECT_NE(sub.find("at least 2"), std::string::npos) << sub;
  EXPECT_EQ(error({"plant.cable=elastic", "sim.plant_substeps=2"}), "");
  const std::string tau = error({"plant.rotor=flapping", "helicopter.tau_f=0"});
  EXPECT_NE(tau.find("tau_f"), std::string::npos) << tau;
  // The autopilot's model must give the cyclic map a steady state (the Autopilot's check).
  const std::string map = error({"controller.cyclic_map=static_gain", "controller.model.Ab=2", "controller.model.Ba=1"});
  EXPECT_NE(map.find("controller: cyclic_map static_gain: model.Ab, Ba"), std::string::npos) << map;
  const std::string servo = error({"plant.servos.dlon.travel_min=3"});
  EXPECT_NE(servo.find("plant.servos.dlon"), std::string::npos) << servo;
  const std::string winch = error({"plant.winch.loop_damping=0"});
  EXPECT_NE(winch.find("plant.winch.loop_damping"), std::string::npos) << winch;
  const std::string integrator = error({"sim.plant_integrator=euler"});
  EXPECT_NE(integrator.find("sim.plant_integrator"), std::string::npos) << integrator;
  const std::string tol = error({"sim.plant_integrator=dopri5", "sim.plant_tolerance=0"});
  EXPECT_NE(tol.find("sim.plant_tolerance"), std::string::npos) << tol;
}

}  // namespace
