// Unit tests of the elastic cable and the deck winch (tl/plant/winch.h, docs/winch.md).
// The winch states are integrated here with a small RK4 of the test's own against a
// prescribed geometric length l(t), the load cell reading the true tension at each stage.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <functional>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "allocation_counter.h"
#include "tl/plant/winch.h"

namespace {

using tl::WinchStateVec;
namespace widx = tl::widx;
using Cplx = std::complex<double>;
constexpr double kPi = std::numbers::pi;

// l(t) and l'(t) (m, m/s).
using LengthFn = std::function<std::pair<double, double>(double)>;

// A recorder of every derivative evaluation's outputs.
struct Trace {
  double min_tension_N = std::numeric_limits<double>::infinity();
  double max_abs_torque_Nm = 0.0;
  double max_reel_in_radps = 0.0;  // max of -w over the run
};

// One classical RK4 step of h from t of the winch states, l prescribed, load cell = truth.
tl::WinchStatus Rk4(const tl::WinchPlant& w, const LengthFn& lfn, double t, double h,
                    double cmd_N, WinchStateVec* s, Trace* trace = nullptr,
                    bool drive = true) {
  const auto f = [&](double ts, const WinchStateVec& x, WinchStateVec* dx) {
    const auto [l, ld] = lfn(ts);
    tl::WinchInputs in;
    in.length_m = l;
    in.length_rate_mps = ld;
    in.tension_cmd_N = cmd_N;
    in.loadcell_N = tl::CableTension(w, x, l, ld);
    in.drive_enabled = drive;
    tl::WinchOutputs out;
    const tl::WinchStatus st = tl::WinchDerivative(w, x, in, dx, &out);
    if (trace != nullptr && st == tl::WinchStatus::kOk) {
      trace->min_tension_N = std::min(trace->min_tension_N, out.tension_N);
      trace->max_abs_torque_Nm = std::max(trace->max_abs_torque_Nm, std::abs(out.motor_torque_Nm));
      trace->max_reel_in_radps = std::max(trace->max_reel_in_radps, -x[widx::kDrumSpeed]);
    }
    return st;
  };
  WinchStateVec k1, k2, k3, k4;
  tl::WinchStatus st;
  if ((st = f(t, *s, &k1)) != tl::WinchStatus::kOk) return st;
  if ((st = f(t + 0.5 * h, *s + 0.5 * h * k1, &k2)) != tl::WinchStatus::kOk) return st;
  if ((st = f(t + 0.5 * h, *s + 0.5 * h * k2, &k3)) != tl::WinchStatus::kOk) return st;
  if ((st = f(t + h, *s + h * k3, &k4)) != tl::WinchStatus::kOk) return st;
  *s += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  return tl::WinchStatus::kOk;
}

LengthFn Constant(double l) {
  return [l](double) { return std::make_pair(l, 0.0); };
}

tl::WinchPlant Defaults() { return tl::MakeWinchPlant(tl::WinchCableParams{}); }

// The design polynomial J-normalised: s^3 + a2 s^2 + a1 s + a0 (docs/winch.md section 3).
struct Design {
  double a2, a1, a0;
  Cplx Delta(Cplx s) const { return ((s + a2) * s + a1) * s + a0; }
  Cplx DeltaPrime(Cplx s) const { return (3.0 * s + 2.0 * a2) * s + a1; }
  std::vector<Cplx> Poles(const tl::WinchParams& p) const {
    const double wn = p.loop_bandwidth_radps, z = p.loop_damping;
    const double wd = wn * std::sqrt(1.0 - z * z);
    return {Cplx(-p.loop_integrator_radps, 0.0), Cplx(-z * wn, wd), Cplx(-z * wn, -wd)};
  }
};
Design DesignOf(const tl::WinchParams& p) {
  const double wn = p.loop_bandwidth_radps, z = p.loop_damping, q = p.loop_integrator_radps;
  return {q + 2.0 * z * wn, wn * wn + 2.0 * z * wn * q, q * wn * wn};
}

// ---------------------------------------------------------------------------------------
// The cable never pushes.

// Random (l, l', L0, L0') over and beyond the operating range: tension >= 0 and finite,
// zero whenever l <= L0, and the damping clamp (taut but recoiling fast) is exercised.
TEST(WinchCable, TensionNeverNegativeOverRandomSweep) {
  const tl::WinchPlant w = Defaults();
  const double r = w.params.winch.drum_radius_m;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> ul(0.0, 3.0), ur(-5.0, 5.0), uL0(-0.5, 3.0);
  std::uniform_real_distribution<double> tiny(-1e-3, 1e-3);
  int clamped = 0, taut = 0;
  for (int i = 0; i < 200000; ++i) {
    WinchStateVec s;
    s[widx::kPaidOut] = uL0(rng);
    s[widx::kDrumSpeed] = ur(rng) / r;  // L0' = r w in [-5, 5] m/s
    s[widx::kIntegral] = 0.0;
    // Half the draws within a millimetre of the slack boundary, where the clamp acts.
    const double l = (i % 2 == 0) ? ul(rng) : s[widx::kPaidOut] + tiny(rng);
    const double ld = ur(rng);
    const double t = tl::CableTension(w, s, l, ld);
    ASSERT_TRUE(std::isfinite(t)) << i;
    ASSERT_GE(t, 0.0) << "l " << l << " l' " << ld << " L0 " << s[widx::kPaidOut];
    if (l <= s[widx::kPaidOut]) {
      ASSERT_EQ(t, 0.0) << "slack cable pulls: " << i;
    }
    const double L0 = s[widx::kPaidOut];
    if (L0 > 0.0 && l > L0) {
      ++taut;
      const double raw = (w.params.cable.EA_N * (l - L0) +
                          w.params.cable.damping_Ns * (ld - r * s[widx::kDrumSpeed])) / L0;
      if (raw < 0.0) {
        ++clamped;
        ASSERT_EQ(t, 0.0);
      } else {
        ASSERT_NEAR(t, raw, 1e-12 * std::max(1.0, raw));
      }
    }
  }
  // The sweep reached both sides of the clamp (else the test proves nothing about it).
  EXPECT_GT(clamped, 1000);
  EXPECT_GT(taut, 50000);
}

// A run with large excursions (slack, snaps, commands 10..300 N): no stage ever sees a
// negative tension and the states stay finite.
TEST(WinchCable, TensionNeverNegativeOverSimulatedRun) {
  const tl::WinchPlant w = Defaults();
  const LengthFn lfn = [](double t) {
    const double w1 = 2.0 * kPi * 0.5, w2 = 2.0 * kPi * 3.0;
    return std::make_pair(1.5 + 0.3 * std::sin(w1 * t) + 0.02 * std::sin(w2 * t),
                          0.3 * w1 * std::cos(w1 * t) + 0.02 * w2 * std::cos(w2 * t));
  };
  WinchStateVec s = tl::WinchStateAtTension(w, 1.5, 50.0);
  Trace trace;
  tl::WinchCounters counters;
  const double h = 1e-3;
  for (int i = 0; i < 10000; ++i) {
    const double t = i * h, cmd = 155.0 + 145.0 * std::sin(kPi * t);
    ASSERT_EQ(Rk4(w, lfn, t, h, cmd, &s, &trace), tl::WinchStatus::kOk) << t;
    ASSERT_TRUE(s.allFinite()) << t;
    const auto [l, ld] = lfn(t + h);
    tl::AccumulateWinchCounters(h, tl::CableTension(w, s, l, ld), cmd, &counters);
  }
  EXPECT_GE(trace.min_tension_N, 0.0);
  // 0.3 m at 0.5 Hz is far beyond what a tension-only loop on a stiff rope follows
  // (~500 N per mm at 0.5 Hz, docs/winch.md): the run crossed the slack boundary both ways.
  EXPECT_GT(counters.slack_s, 0.1);
  EXPECT_GT(counters.taut_s, 0.1);
  EXPECT_GT(counters.peak_tension_N, 250.0);
}

// ---------------------------------------------------------------------------------------
// Slack when the helicopter closes faster than the drum can reel in.

// l falls at 3.5 m/s, faster than the 2.4 m/s the drum's speed limit allows. The cable
// goes slack (counted), the loop's integral winds the reel-in speed up, the cable goes
// taut again (a snap) and the loop returns to the command; the states stay finite.
struct HaulIn {
  tl::WinchCounters counters;
  Trace trace;
  double final_tension_N = 0.0;
};
HaulIn RunHaulIn(const tl::WinchPlant& w, double l_start, double v_close, double t0,
                 double t1, double cmd_N) {
  const LengthFn lfn = [&](double t) {
    if (t < t0) return std::make_pair(l_start, 0.0);
    if (t < t1) return std::make_pair(l_start - v_close * (t - t0), -v_close);
    return std::make_pair(l_start - v_close * (t1 - t0), 0.0);
  };
  HaulIn r;
  WinchStateVec s = tl::WinchStateAtTension(w, l_start, cmd_N);
  const double h = 1e-4;
  const int n = 40000;  // 4 s
  for (int i = 0; i < n; ++i) {
    EXPECT_EQ(Rk4(w, lfn, i * h, h, cmd_N, &s, &r.trace), tl::WinchStatus::kOk) << i * h;
    EXPECT_TRUE(s.allFinite());
    if (!s.allFinite()) break;
    const auto [l, ld] = lfn((i + 1) * h);
    tl::AccumulateWinchCounters(h, tl::CableTension(w, s, l, ld), cmd_N, &r.counters);
  }
  const auto [l, ld] = lfn(n * h);
  r.final_tension_N = tl::CableTension(w, s, l, ld);
  return r;
}

// 1.05 m closed in 0.3 s at 50 N. While slack, e = T_cmd and the loop is a speed loop
// (bandwidth D/J = 256 rad/s) on w_ref = -((r + Kp) e + Ki I)/D: the reel-in accelerates
// at a = r Ki T_cmd / D = 1.15 m/s^2 (docs/winch.md section 4) and reaches the closed
// length after sqrt(2 dl / a) = 1.35 s, below the speed limit. That is the slack time,
// within 0.03 s (the speed loop's lag and the small (r + Kp) e term).
TEST(Winch, HaulInFasterThanReelSpeedGoesSlackAndRecovers) {
  const tl::WinchPlant w = Defaults();
  const tl::WinchParams& p = w.params.winch;
  const double v_close = 3.5, t0 = 0.2, t1 = 0.5, cmd = 50.0;
  const HaulIn r = RunHaulIn(w, 1.5, v_close, t0, t1, cmd);
  const double D = p.friction_Nms + w.gains.dc_Nms;
  const double a = p.drum_radius_m * w.gains.ki * cmd / D;
  const double dl = v_close * (t1 - t0);
  EXPECT_NEAR(r.counters.slack_s, std::sqrt(2.0 * dl / a), 0.03) << "a " << a;
  EXPECT_LT(r.trace.max_reel_in_radps, p.speed_max_radps);
  EXPECT_LE(r.trace.max_abs_torque_Nm, p.torque_max_Nm * (1.0 + 1e-12));
  EXPECT_GE(r.trace.min_tension_N, 0.0);
  // Back on the command at the end; the snap on re-tensioning is the peak (docs/winch.md).
  EXPECT_NEAR(r.final_tension_N, cmd, 0.01 * cmd);
  EXPECT_GT(r.counters.peak_tension_N, 300.0);
}

// 2.45 m closed in 0.7 s at 200 N: the take-up accelerates at 4.6 m/s^2 and reaches the
// speed limit; the torque cut-back holds it there (never above, and within the band).
TEST(Winch, SpeedLimitHoldsDuringALongTakeUp) {
  const tl::WinchPlant w = Defaults();
  const tl::WinchParams& p = w.params.winch;
  const HaulIn r = RunHaulIn(w, 3.0, 3.5, 0.2, 0.9, 200.0);
  EXPECT_LE(r.trace.max_reel_in_radps, p.speed_max_radps * (1.0 + 1e-9));
  EXPECT_GE(r.trace.max_reel_in_radps, p.speed_max_radps - p.speed_cutback_radps);
  EXPECT_LE(r.trace.max_abs_torque_Nm, p.torque_max_Nm * (1.0 + 1e-12));
  EXPECT_GE(r.trace.min_tension_N, 0.0);
  EXPECT_GT(r.counters.slack_s, 0.7);
  EXPECT_NEAR(r.final_tension_N, 200.0, 2.0);
}

// The same 1.05 m closed in 0.3 s at 50 N with the drive's slack take-up at v_t: while the
// rope is slack the speed loop J w' = -(Dc + b)(w + v_t/r) reels in at exactly v_t (its time
// constant J/(Dc + b) = 3.9 ms, after 16 ms at the torque limit from rest), so the rope is
// taut again once the paid-out length has caught up the 1.05 m: slack for 1.05 m / v_t
// plus the lag (about 15 ms), within 0.03 s as above, against 1.35 s on the tension loop.
// The tension loop then takes over from a zero integrator and returns to the command. (At
// 2 m/s the rope's snap taut throws the drum back and the rope slackens once more, 44 ms.)
TEST(Winch, SlackTakeUpReelsInAtItsSpeed) {
  for (const double vt : {0.5, 1.0}) {
    tl::WinchCableParams c;
    c.winch.slack_takeup_mps = vt;
    const tl::WinchPlant w = tl::MakeWinchPlant(c);
    const HaulIn r = RunHaulIn(w, 1.5, 3.5, 0.2, 0.5, 50.0);
    EXPECT_NEAR(r.counters.slack_s, 1.05 / vt + 0.015, 0.03) << vt;
    const double w_t = vt / w.params.winch.drum_radius_m;
    EXPECT_NEAR(r.trace.max_reel_in_radps, w_t, 0.01 * w_t) << vt;
    EXPECT_LE(r.trace.max_abs_torque_Nm, w.params.winch.torque_max_Nm * (1.0 + 1e-12));
    EXPECT_GE(r.trace.min_tension_N, 0.0);
    EXPECT_NEAR(r.final_tension_N, 50.0, 0.5) << vt;
  }
  // Off (0), the winch is the tension loop alone, to the bit.
  tl::WinchCableParams off;
  off.winch.slack_takeup_mps = 0.0;
  const HaulIn a = RunHaulIn(tl::MakeWinchPlant(off), 1.5, 3.5, 0.2, 0.5, 50.0);
  const HaulIn b = RunHaulIn(Defaults(), 1.5, 3.5, 0.2, 0.5, 50.0);
  EXPECT_EQ(a.counters.slack_s, b.counters.slack_s);
  EXPECT_EQ(a.final_tension_N, b.final_tension_N);
}

// ---------------------------------------------------------------------------------------
// The tension loop as designed.

// With the anchor and helicopter held the loop's poles are the designed ones: the modes of
// the linearised loop with a helicopter of near-infinite mass include -p and the pair.
TEST(Winch, ClosedLoopPolesAreTheDesignedOnes) {
  const tl::WinchPlant w = Defaults();
  const tl::WinchParams& p = w.params.winch;
  const tl::WinchModes m = tl::ComputeWinchModes(w, p.design_length_m, 1e12, 0.0);
  for (const Cplx& pole : DesignOf(p).Poles(p)) {
    double best = 1e300;
    for (int i = 0; i < 5; ++i) best = std::min(best, std::abs(m.closed_loop[i] - pole));
    EXPECT_LT(best, 1e-6 * std::abs(pole)) << pole;
  }
  // The two textbook modes, from their formulas.
  const double k = w.params.cable.EA_N / p.design_length_m;
  const tl::WinchModes h = tl::ComputeWinchModes(w, p.design_length_m, 69.0, 69.0 * 1.3456);
  EXPECT_NEAR(h.axial_radps, std::sqrt(k / 69.0), 1e-9);
  EXPECT_NEAR(h.drum_radps, std::sqrt(p.drum_radius_m * p.drum_radius_m * k / p.inertia_kgm2), 1e-9);
  // Every closed-loop mode with the real helicopter is stable.
  for (int i = 0; i < 5; ++i) EXPECT_LE(h.closed_loop[i].real(), 1e-9) << h.closed_loop[i];
}

// l = l0 + A sin(ws t): the tension error amplitude is |T/l (j ws)| A with
// T/l = (k + c s) s^2 (J s + D) / (J Delta(s)) (docs/winch.md section 3), ~ A ws^2 k D/(J a0)
// at low frequency. Measured after the transient (the slowest pole, 30 rad/s, is gone by
// 2 s to e^-60) it must agree within 5 % (the only nonlinearity is k = EA/L0 with L0
// moving by A/L0 = 7e-4 relative).
TEST(Winch, TracksConstantCommandUnderSmallSineWithinDerivedBound) {
  const tl::WinchPlant w = Defaults();
  const tl::WinchParams& p = w.params.winch;
  const double A = 1e-3, ws = 2.0 * kPi * 0.5, l0 = 1.5, cmd = 50.0;
  const LengthFn lfn = [&](double t) {
    return std::make_pair(l0 + A * std::sin(ws * t), A * ws * std::cos(ws * t));
  };
  // The derived amplitude.
  const double L0 = tl::WinchStateAtTension(w, l0, cmd)[widx::kPaidOut];
  const double k = w.params.cable.EA_N / L0, c = w.params.cable.damping_Ns / L0;
  const double D = p.friction_Nms + w.gains.dc_Nms, J = p.inertia_kgm2;
  const Cplx jw(0.0, ws);
  const Design d = DesignOf(p);
  const double bound = A * std::abs((k + c * jw) * jw * jw * (J * jw + D) / (J * d.Delta(jw)));
  const double low_freq = A * ws * ws * k * D / (J * d.a0);
  EXPECT_NEAR(bound, low_freq, 0.05 * low_freq);  // the two forms agree at 0.5 Hz

  WinchStateVec s = tl::WinchStateAtTension(w, l0, cmd);
  const double h = 5e-4;
  double max_err = 0.0;
  for (int i = 0; i < 12000; ++i) {  // 6 s
    ASSERT_EQ(Rk4(w, lfn, i * h, h, cmd, &s), tl::WinchStatus::kOk);
    const double t = (i + 1) * h;
    if (t < 2.0) continue;
    const auto [l, ld] = lfn(t);
    max_err = std::max(max_err, std::abs(tl::CableTension(w, s, l, ld) - cmd));
  }
  EXPECT_LE(max_err, 1.05 * bound) << "bound " << bound << " N";
  EXPECT_GE(max_err, 0.95 * bound) << "bound " << bound << " N";
}

// A step of T_cmd from 50 to 100 N at fixed l settles to 1 % of the step when the design
// says: T/T_cmd = r (k + c s)((r + Kp) s + Ki) / (J Delta(s)), whose step response is
// 1 + sum_i N(l_i) / (l_i Delta'(l_i)) e^(l_i t) over the designed poles l_i.
TEST(Winch, StepOfCommandSettlesInPredictedTime) {
  const tl::WinchPlant w = Defaults();
  const tl::WinchParams& p = w.params.winch;
  const double l0 = 1.5, T0 = 50.0, T1 = 100.0, band = 0.01 * (T1 - T0);
  // At the design length (the gains' k and c): the plant's own L0 differs by T/EA = 1e-4.
  const double k = w.params.cable.EA_N / p.design_length_m;
  const double c = w.params.cable.damping_Ns / p.design_length_m;
  const double r = p.drum_radius_m, J = p.inertia_kgm2;
  const Design d = DesignOf(p);
  const auto N = [&](Cplx s) {
    return r * (k + c * s) * ((r + w.gains.kp) * s + w.gains.ki) / J;
  };
  const std::vector<Cplx> poles = d.Poles(p);
  const auto y = [&](double t) {
    Cplx v = N(0.0) / d.a0;
    for (const Cplx& l : poles) v += N(l) / (l * d.DeltaPrime(l)) * std::exp(l * t);
    return v.real();
  };
  EXPECT_NEAR(y(0.0), 0.0, 1e-9);  // the response starts at the old value
  EXPECT_NEAR(y(10.0), 1.0, 1e-12);
  // The predicted 1 % settling time: the last instant outside the band on a 10 us grid.
  double t_pred = 0.0;
  for (double t = 0.0; t < 1.0; t += 1e-5) {
    if (std::abs(y(t) - 1.0) * (T1 - T0) > band) t_pred = t;
  }
  ASSERT_GT(t_pred, 0.01);

  // The winch itself.
  WinchStateVec s = tl::WinchStateAtTension(w, l0, T0);
  const double h = 1e-4;
  double t_sim = 0.0;
  for (int i = 0; i < 10000; ++i) {  // 1 s
    ASSERT_EQ(Rk4(w, Constant(l0), i * h, h, T1, &s), tl::WinchStatus::kOk);
    if (std::abs(tl::CableTension(w, s, l0, 0.0) - T1) > band) t_sim = (i + 1) * h;
  }
  EXPECT_NEAR(t_sim, t_pred, 0.02 * t_pred + 2.0 * h) << "predicted " << t_pred << " s";
}

// ---------------------------------------------------------------------------------------
// Energy.

// Drive off, no damping, no friction, l held. With no motor torque nothing holds the drum
// against the cable, so the taut phase is one bounce: the drum, reeling in at 1 rad/s
// into a cable at 150 N, is stopped and thrown back out until the cable goes slack, after
// (pi - atan(d0 W / v0)) / W = 9.6 ms (stretch d0 = 0.39 mm, v0 = r w = 0.05 m/s). Over it drum kinetic + cable elastic energy is
// conserved once the strain energy that paid-out cable brings along is counted: with
// T = EA (l - L0)/L0 and L0' = r w, d/dt(KE + V) = -T^2/(2 EA) L0' exactly (docs/winch.md
// section 2), so E = KE + V + W with W' = T^2/(2 EA) L0' is the invariant. RK4 on the drum
// mode W = 219 rad/s at h = 1e-4 s loses (W h)^6/72 = 1.6e-12 of the energy per step;
// the bound is 10x that per step taken (the nonlinearity k = EA/L0, rounding). Without W
// the drift is ~1e-4 of E: the test sees it.
TEST(Winch, EnergyConservedWithMotorOffAndNoDampingWhileTaut) {
  tl::WinchCableParams prm;
  prm.cable.damping_Ns = 0.0;
  prm.winch.friction_Nms = 0.0;
  const tl::WinchPlant w = tl::MakeWinchPlant(prm);
  const double l = 1.5, J = prm.winch.inertia_kgm2, EA = prm.cable.EA_N;

  // State [w, L0, I, W]: the winch's three plus the accounted strain energy W.
  using V4 = Eigen::Vector4d;
  const auto f = [&](const V4& x) {
    const WinchStateVec s = x.head<3>();
    tl::WinchInputs in;
    in.length_m = l;
    in.loadcell_N = tl::CableTension(w, s, l, 0.0);
    in.drive_enabled = false;
    WinchStateVec ds;
    tl::WinchOutputs out;
    EXPECT_EQ(tl::WinchDerivative(w, s, in, &ds, &out), tl::WinchStatus::kOk);
    EXPECT_EQ(out.motor_torque_Nm, 0.0);
    V4 dx;
    dx << ds, out.tension_N * out.tension_N / (2.0 * EA) * ds[widx::kPaidOut];
    return dx;
  };
  const auto energy = [&](const V4& x) {
    return 0.5 * J * x[0] * x[0] + tl::CableElasticEnergy(w, x.head<3>(), l);
  };
  V4 x;
  x << tl::WinchStateAtTension(w, l, 150.0), 0.0;
  x[0] = -1.0;  // reeling in at 1 rad/s
  const double E0 = energy(x) + x[3], h = 1e-4;
  const double Wh = tl::ComputeWinchModes(w, l, 1e12, 0.0).drum_radps * h;
  double worst = 0.0, worst_without_W = 0.0, peak_T = 0.0;
  int steps = 0;
  for (; steps < 1000; ++steps) {
    const V4 k1 = f(x), k2 = f(x + 0.5 * h * k1), k3 = f(x + 0.5 * h * k2), k4 = f(x + h * k3);
    const V4 next = x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    const double T = tl::CableTension(w, next.head<3>(), l, 0.0);
    if (T <= 0.0) break;  // the step that reaches slack ends the taut phase
    x = next;
    peak_T = std::max(peak_T, T);
    worst = std::max(worst, std::abs(energy(x) + x[3] - E0) / E0);
    worst_without_W = std::max(worst_without_W, std::abs(energy(x) - E0) / E0);
  }
  EXPECT_GE(steps, 94);    // taut for the 9.6 ms above (96 steps of 0.1 ms)
  EXPECT_LE(steps, 97);
  EXPECT_LT(steps, 1000);  // and then slack: nothing holds the drum
  EXPECT_GT(peak_T, 150.0);
  EXPECT_LT(worst, 10.0 * steps * std::pow(Wh, 6) / 72.0) << "steps " << steps;
  EXPECT_GT(worst_without_W, 1e-5);
}

// ---------------------------------------------------------------------------------------
// Validation, counters, integrator step, allocation.

TEST(WinchParams, DefaultsAreValid) { EXPECT_NO_THROW(Defaults()); }

TEST(WinchParams, ValidatorRefusesBadValuesNamingTheKey) {
  struct Case {
    const char* key;
    std::function<void(tl::WinchCableParams&)> set;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<Case> cases = {
      {"plant.tether.EA_N", [](auto& p) { p.cable.EA_N = 0.0; }},
      {"plant.tether.EA_N", [&](auto& p) { p.cable.EA_N = nan; }},
      {"plant.tether.damping_Ns", [](auto& p) { p.cable.damping_Ns = -1.0; }},
      {"plant.winch.drum_radius_m", [](auto& p) { p.winch.drum_radius_m = 0.0; }},
      {"plant.winch.inertia_kgm2", [](auto& p) { p.winch.inertia_kgm2 = -0.02; }},
      {"plant.winch.friction_Nms", [](auto& p) { p.winch.friction_Nms = -0.1; }},
      {"plant.winch.torque_max_Nm", [](auto& p) { p.winch.torque_max_Nm = 0.0; }},
      {"plant.winch.speed_max_radps", [&](auto& p) { p.winch.speed_max_radps = inf; }},
      {"plant.winch.speed_cutback_radps", [](auto& p) { p.winch.speed_cutback_radps = 0.0; }},
      {"plant.winch.speed_cutback_radps", [](auto& p) { p.winch.speed_cutback_radps = 60.0; }},
      {"plant.winch.loop_bandwidth_radps", [](auto& p) { p.winch.loop_bandwidth_radps = 0.0; }},
      {"plant.winch.loop_bandwidth_radps", [](auto& p) {  // needs Kp <= -r (docs/winch.md)
         p.winch.loop_bandwidth_radps = 5000.0;
         p.winch.loop_integrator_radps = 5000.0;
       }},
      {"plant.winch.loop_damping", [](auto& p) { p.winch.loop_damping = 0.0; }},
      {"plant.winch.loop_integrator_radps", [](auto& p) { p.winch.loop_integrator_radps = -3.0; }},
      {"plant.winch.design_length_m", [](auto& p) { p.winch.design_length_m = 0.0; }},
      {"plant.winch.antiwindup_s", [&](auto& p) { p.winch.antiwindup_s = nan; }},
      {"plant.winch.slack_takeup_mps", [](auto& p) { p.winch.slack_takeup_mps = -1.0; }},
      {"plant.winch.slack_takeup_mps", [](auto& p) { p.winch.slack_takeup_mps = 2.2; }},  // > r (48 - 4.8)
  };
  for (const Case& c : cases) {
    tl::WinchCableParams p;
    c.set(p);
    try {
      (void)tl::MakeWinchPlant(p);
      ADD_FAILURE() << c.key << ": accepted";
    } catch (const std::invalid_argument& e) {
      const std::string msg = e.what();
      EXPECT_EQ(msg.rfind(c.key, 0), 0u) << msg;  // the message starts with the key
    }
  }
}

TEST(WinchCounters, SlackTimePeakAndTautOnlyRms) {
  tl::WinchCounters c;
  tl::AccumulateWinchCounters(0.5, 40.0, 50.0, &c);   // taut, error 10
  tl::AccumulateWinchCounters(0.25, 0.0, 50.0, &c);   // slack: no tracking sample
  tl::AccumulateWinchCounters(0.5, 80.0, 50.0, &c);   // taut, error -30
  EXPECT_DOUBLE_EQ(c.slack_s, 0.25);
  EXPECT_DOUBLE_EQ(c.taut_s, 1.0);
  EXPECT_DOUBLE_EQ(c.peak_tension_N, 80.0);
  EXPECT_DOUBLE_EQ(tl::TensionTrackingRms(c), std::sqrt((100.0 * 0.5 + 900.0 * 0.5) / 1.0));
  EXPECT_EQ(tl::TensionTrackingRms(tl::WinchCounters{}), 0.0);
}

// The step the defaults need (docs/winch.md section 5): the closed loop (162 rad/s) and the
// open-loop drum+cable+helicopter mode (231 rad/s: torque limited or drive off) are both
// unstable for RK4 at the plant's 0.02 s; 2 sub-steps make them stable, 5 (4 ms) accurate.
TEST(Winch, DefaultsNeedRk4SubSteps) {
  const tl::WinchPlant w = Defaults();
  const tl::WinchModes m = tl::ComputeWinchModes(w, 1.5, 69.0, 69.0 * 1.3456);
  EXPECT_GT(tl::Rk4Amplification(m.open_loop[0], 0.02), 1.0);    // unstable at 0.02 s
  EXPECT_GT(tl::Rk4Amplification(m.closed_loop[0], 0.02), 1.0);
  for (int i = 0; i < 5; ++i) {
    for (double h : {0.01, 0.004}) {
      EXPECT_LE(tl::Rk4Amplification(m.closed_loop[i], h), 1.0 + 1e-12) << h;
      EXPECT_LE(tl::Rk4Amplification(m.open_loop[i], h), 1.0 + 1e-12) << h;
    }
  }
  EXPECT_EQ(tl::Rk4SubstepsNeeded(m, 0.02, 1.0), 5);
  EXPECT_EQ(tl::Rk4SubstepsNeeded(m, 0.02, 2.83), 2);
}

TEST(Winch, DerivativeAllocatesNothingAndReportsBadStates) {
  ASSERT_GT(tl::testing::SelfCheckAllocations(), 0);
  const tl::WinchPlant w = Defaults();
  WinchStateVec s = tl::WinchStateAtTension(w, 1.5, 50.0), ds;
  tl::WinchInputs in{1.5, 0.1, 60.0, 50.0, true, {}};
  tl::WinchOutputs out;
  const long n = tl::testing::AllocationsDuring([&] {
    for (int i = 0; i < 100; ++i) (void)tl::WinchDerivative(w, s, in, &ds, &out);
  });
  EXPECT_EQ(n, 0);
  in.length_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(tl::WinchDerivative(w, s, in, &ds), tl::WinchStatus::kNonFinite);
  in.length_m = 1.5;
  s[widx::kPaidOut] = 1e-4;
  EXPECT_EQ(tl::WinchDerivative(w, s, in, &ds), tl::WinchStatus::kNoCablePaidOut);
}

}  // namespace
