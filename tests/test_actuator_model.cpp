// The robust formulation's model of its servos and rotor (controller.robust.rotor_dynamics,
// tl/control/actuator_model.h): its tick is the rotor's exact discretisation and the truth
// plant's servo update, its inverse ends a tick at the flapping asked, and with it the
// robust autopilot holds the deck on the flapping rotor, where without it it does not.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "allocation_counter.h"
#include "truth_input.h"
#include "tl/autopilot/autopilot.h"
#include "tl/config/scenario.h"
#include "tl/control/actuator_model.h"
#include "tl/model/rotor.h"
#include "tl/plant/servos.h"
#include "tl/sim/simulator.h"

namespace tl {
namespace {

constexpr double kDt = 0.02;
const InputLimits kLimits;  // collective [-2.5, 0.5], pedal [-0.5, 0.5]: the servos' travel

// A rotor state and servo positions away from any symmetry.
ActuatorState SomeState() {
  ActuatorState s;
  s.servo << 0.1, -0.2, -1.0, 0.05;
  s.rotor << 0.01, -0.02, 0.005, 0.003;
  return s;
}

TEST(ActuatorModel, ItsTickIsTheRotorsExactDiscretisation) {
  // No servo lag: the rotor under the command held. Against 20,000 RK4 steps of the rotor's
  // own derivative (RotorDerivative) and the trapezoid of its flapping.
  const HelicopterParams m;
  RobustParams p;
  p.servo_tau_s = 0.0;
  const ActuatorModel am(m, p, kLimits, kDt);
  const Vec4 u(0.3, -0.1, -0.9, 0.02);
  const Vec2 pq(0.2, -0.1);
  ActuatorState s = SomeState();
  const RotorState x0 = s.rotor;
  const Vec2 mean = am.Step(u, pq, &s);
  RotorState x = x0;
  Vec2 sum = Vec2::Zero();
  const int n = 20000;
  const double h = kDt / n;
  const auto f = [&](const RotorState& y) { return RotorDerivative(m, y, u[1], u[0], pq[0], pq[1]); };
  for (int i = 0; i < n; ++i) {
    const RotorState k1 = f(x), k2 = f(x + 0.5 * h * k1), k3 = f(x + 0.5 * h * k2), k4 = f(x + h * k3);
    const RotorState next = x + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    sum += 0.5 * h * (x.head<2>() + next.head<2>());
    x = next;
  }
  // RK4's error at h = 1e-6 s is ~1e-20; the trapezoid's (h^2 / 12) x'' ~1e-13 rad.
  EXPECT_LT((s.rotor - x).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((mean - sum / kDt).cwiseAbs().maxCoeff(), 1e-11);
  EXPECT_EQ(s.servo, u);  // no lag: the servos are at the commands
}

TEST(ActuatorModel, ItsServosMoveAsTheTruthPlantsDo) {
  // The plant's servo update (tl/plant/servos.h) with the same lag, rates and travel, for
  // small moves, rate-limited ones and ones into the travel's ends.
  const HelicopterParams m;
  const RobustParams p;  // 0.027 s; 33.3, 20 and 11.1 units/s
  const ActuatorModel am(m, p, kLimits, kDt);
  const ServoParams plant;
  for (const Vec4& u : {Vec4(0.3, -0.1, -1.1, 0.02), Vec4(3.0, -0.2, 0.8, -0.6), Vec4(2.4, -2.6, -2.4, 0.45)}) {
    for (const Vec4& start : {Vec4(0.1, -0.2, -1.0, 0.0), Vec4(2.3, -2.2, 0.4, -0.45)}) {
      ActuatorState s;
      s.servo = start;
      (void)am.Step(u, Vec2::Zero(), &s);
      ServoState ps = InitialServoState(plant, {start[0], start[1], start[2], start[3]});
      ASSERT_EQ(ServoStep(plant, kDt, {u[0], u[1], u[2], u[3]}, &ps), ServoStatus::kOk);
      for (int i = 0; i < 4; ++i) {
        EXPECT_NEAR(s.servo[i], ps.position[i], 1e-15) << "channel " << i << ", " << u.transpose();
      }
    }
  }
}

TEST(ActuatorModel, ItsInverseEndsTheTickAtWhatWasAsked) {
  const HelicopterParams m;
  const RobustParams p;
  const ActuatorModel am(m, p, kLimits, kDt);
  const ActuatorState s0 = SomeState();
  const Vec2 pq(0.2, -0.1);
  // Within the servos' reach: the flapping at the tick's end, the collective and pedal
  // servos where asked, to rounding.
  const Vec2 want(0.02, -0.01);
  ActuatorState s = s0;
  (void)am.Step(am.CommandFor(s0, pq, want, -1.05, 0.07), pq, &s);
  EXPECT_LT((s.rotor.head<2>() - want).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_NEAR(s.servo[2], -1.05, 1e-14);
  EXPECT_NEAR(s.servo[3], 0.07, 1e-14);
  // Beyond their rate: they move as far as they can towards it, rate * dt.
  ActuatorState far = s0;
  (void)am.Step(am.CommandFor(s0, pq, Vec2(0.2, -0.01), -1.05, 0.07), pq, &far);
  EXPECT_NEAR(std::abs(far.servo[0] - s0.servo[0]), p.servo_rate_per_s * kDt, 1e-12);
  EXPECT_GT(far.rotor[0], s.rotor[0]);
  // At rest at the trim's steady state, asking the steady flapping asks nothing new.
  const Vec4 u_trim(0.2, -0.3, -1.0, 0.0);
  const ActuatorState rest = am.SteadyState(u_trim);
  EXPECT_LT((am.CommandFor(rest, Vec2::Zero(), rest.rotor.head<2>(), -1.0, 0.0) - u_trim).cwiseAbs().maxCoeff(),
            1e-12);
}

TEST(ActuatorModel, RefusesWhatItCannotModelNamingTheKey) {
  const auto error = [](HelicopterParams m, RobustParams p) -> std::string {
    try {
      ActuatorModel am(m, p, kLimits, kDt);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  const HelicopterParams m;
  RobustParams p;
  EXPECT_EQ(error(m, p), "");
  p.servo_rate_per_s = 0.0;
  EXPECT_NE(error(m, p).find("robust.servo_rate_per_s"), std::string::npos);
  HelicopterParams bad;
  bad.tau_f = 0.0;
  EXPECT_NE(error(bad, RobustParams{}).find("model.tau_f"), std::string::npos) << error(bad, RobustParams{});
  // Through the loader: one line naming the key.
  try {
    (void)LoadScenario("paper-flapping", {"controller.hlc=robust", "controller.robust.rotor_dynamics=true",
                                          "controller.model.tau_f=0"});
    ADD_FAILURE() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("tau_f"), std::string::npos) << e.what();
  }
}

TEST(ActuatorModel, TheAutopilotStepsWithItWithoutAllocating) {
  // Every path (engaging, the estimator, the prediction through two ticks in flight, the
  // inverse) on the truth-mode input of a helicopter held at its initial state.
  const Scenario s = LoadScenario("paper-flapping", {"controller.hlc=robust", "controller.robust.rotor_dynamics=true",
                                                     "controller.latency_s=0.04"});
  Autopilot ap(AutopilotParamsOf(s));
  const StateVec x = InitialState(s);
  long allocations = 0, not_ok = 0;
  for (long long k = 0; k < 200; ++k) {
    const AutopilotInput in = testing::TruthInput(s, x, k);
    AutopilotStatus st = AutopilotStatus::kOk;
    allocations += testing::AllocationsDuring([&] { st = ap.Step(in); });
    not_ok += st != AutopilotStatus::kOk;
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(not_ok, 0);
  EXPECT_TRUE(ap.output().engaged);
  EXPECT_EQ(testing::SelfCheckAllocations(), 1);
}

// The worst attitude error over t >= 4 s of a 60 s paper-flapping run (deg).
double WorstAttitudeDeg(const std::vector<std::string>& sets) {
  std::vector<std::string> all = {"controller.hlc=robust", "sim.duration_s=60"};
  all.insert(all.end(), sets.begin(), sets.end());
  const RunResult r = Simulate(LoadScenario("paper-flapping", all), nullptr);
  EXPECT_TRUE(r.ok) << r.reason;
  return r.settled.max_abs_att_err_rad.maxCoeff() * 180.0 / std::numbers::pi;
}

TEST(ActuatorModel, WithItTheRobustAutopilotHoldsTheDeckOnTheFlappingRotor) {
  // paper-flapping: the paper's case on the flapping rotor and stabilizer bar through
  // servos (truth). Measured 2026-12-17: 0.20 deg with the model, 24 deg without (the
  // model-error estimator, fed the flapping asked rather than the flapping that acted,
  // misidentifies the rotor); today's autopilot, 5.1 deg.
  // (The model is the default on a flapping rotor, as controller.cyclic_map's static gain.)
  const double with = WorstAttitudeDeg({});
  EXPECT_EQ(with, WorstAttitudeDeg({"controller.robust.rotor_dynamics=true"}));
  EXPECT_LT(with, 0.5);
  EXPECT_GT(WorstAttitudeDeg({"controller.robust.rotor_dynamics=false"}), 5.0);
  // On sensors, with 20 ms of loop latency: 0.58 deg.
  EXPECT_LT(WorstAttitudeDeg({"controller.robust.rotor_dynamics=true", "sensing.mode=measured",
                              "controller.latency_s=0.02"}),
            1.0);
}

}  // namespace
}  // namespace tl
