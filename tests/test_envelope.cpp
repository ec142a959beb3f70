// The robust autopilot's envelope (issue 13; CTest label "envelope", and for its 100-seed
// campaigns and sea studies "studies", as test_envelope_studies: tests/CMakeLists.txt):
// the shipped studies of items 1 to 8 (studies/robust-mismatch-single.yaml,
// robust-mismatch-joint-10 and -20, robust-deck-band.yaml and -parts, robust-plan-start,
// robust-deck-amplitude and -heave, robust-noise.yaml, robust-plan-state-noise.yaml and
// robust-plan-state-latency.yaml,
// robust-estimator-noise, -latency and -sea, robust-recovery.yaml,
// robust-recovery-attitude.yaml, robust-sea-hold, robust-sea-memory, robust-attitude,
// -attitude-100, robust-latency-fine and -50, and paper-real) are run whole, in process, on
// two threads: 6,926 runs, about 65 s on a 2-core VM (150-215 s on a 2.0 GHz one).
// Most are before and after: the tension plan, its state_gain, the estimator's forgetting
// and filter, the x/y hold's capture, the sea's hold, height gains and memory, or the
// attitude loop's gains, each off and on. Each test asserts the envelope those studies
// measured on 2026-12-17 and -18 (docs/robust.md, "What it measures") as
// a floor, so a change that loses any of it fails here. Where the bar is stricter
// and not yet met, the floor is today's count and the message says what the issue asks:
// the floors are raised as the autopilot improves, never lowered to let a change through.
// The exceptions are recorded where they stand: the estimator's forgetting and filter
// (robust-estimator-*) cost three floors a few runs each while winning more on the same
// seeds, the attitude loop's gains cost one (item 6 without capture, 8 -> 6), and
// paper-robust's moment observer one (the deck band's last 10 s, 11 -> 10); each message
// says what it was.
#include <string>

#include <gtest/gtest.h>

#include "temp_dir.h"
#include "tl/campaign/campaign.h"
#include "tl/campaign/sqlite_db.h"
#include "tl/campaign/store.h"
#include "tl/campaign/sweep.h"

namespace tl {
namespace {

// The worst attitude error of a run over its three axes (deg), as SQL.
const std::string kAtt =
    "max(max(max_abs_att_err_deg_phi, max_abs_att_err_deg_theta), max_abs_att_err_deg_psi)";

// One shipped study, run into a fresh database; its runs_pass view queried.
class Study {
 public:
  explicit Study(const std::string& name)
      : campaign_(Campaign::FromFile(std::string(TL_SOURCE_DIR) + "/studies/" + name + ".yaml")),
        db_path_((dir_.path() / "study.sqlite").string()) {
    CampaignStore store(db_path_, campaign_);
    SweepOptions opt;
    opt.jobs = 2;
    const SweepOutcome out = RunSweep(campaign_, &store, opt);
    EXPECT_EQ(out.stored, campaign_.total_runs()) << name;
  }
  long long total() const { return campaign_.total_runs(); }
  // Runs satisfying an SQL condition on the runs_pass view's columns.
  long long Count(const std::string& where) const {
    SqliteDb db(db_path_, true);
    SqliteStmt q = db.Prepare("SELECT COUNT(*) FROM runs_pass WHERE " + where);
    return q.Step() ? q.ColumnInt(0) : -1;
  }

 private:
  testing::TempDir dir_;
  Campaign campaign_;
  std::string db_path_;
};

// `"key" = value AND `: one grid column at one value, to begin a runs_pass condition.
template <class T>
std::string Is(const std::string& key, T value) {
  return "\"" + key + "\" = " + std::to_string(value) + " AND ";
}
// The same for a text column (a choice).
std::string Is(const std::string& key, const char* value) { return "\"" + key + "\" = '" + value + "' AND "; }
// The same for a boolean key, stored as the text true or false.
std::string Is(const std::string& key, bool value) { return Is(key, value ? "true" : "false"); }

// The attitude law's gains (controller.attitude, roll's; the grids set all three alike).
std::string AttitudeGains(int kp, int kd) {
  return Is("controller.attitude.kp_per_s2[0]", kp) + Is("controller.attitude.kd_per_s[0]", kd);
}

// The runs of the tension plan's arm (controller.robust.tension_plan off: before; on: after).
std::string Plan(bool on, const std::string& where) {
  return Is("controller.robust.tension_plan.enabled", on) + where;
}

// Item 1: each Table I parameter and r_hc of the plant singly at x0.8 ... x1.2 against the
// nominal model, paper-robust (60 s, truth; its tension planned), the paper's bounds. The
// issue asks all 110; before the tension plan 92 passed (y decided).
TEST(Envelope, Item1OnePlantParameterAtATime) {
  const Study s("robust-mismatch-single");
  ASSERT_EQ(s.total(), 110);
  EXPECT_EQ(s.Count("status = 'ok'"), 110) << "a run diverged or stopped";
  EXPECT_EQ(s.Count("pass"), 110) << "every bound";
  EXPECT_EQ(s.Count(kAtt + " <= 0.5"), 110) << "attitude within 0.5 deg";
  EXPECT_EQ(s.Count("max_abs_z_err_m <= 0.01"), 110) << "|z - z_d| within 1 cm";
  EXPECT_EQ(s.Count("max_abs_x_rel_m <= 0.4 AND max_abs_y_rel_m <= 0.2"), 110) << "|x| within 0.4 m, |y| within 0.2 m";
}

// Item 2: every plant parameter drawn at once, 200 draws, the plan off and on. The issue
// asks >= 95% passing at +-10%, >= 80% at +-20% and none diverging.
TEST(Envelope, Item2AllPlantParametersAtOnce) {
  const Study ten("robust-mismatch-joint-10"), twenty("robust-mismatch-joint-20");
  ASSERT_EQ(ten.total(), 400);
  ASSERT_EQ(twenty.total(), 400);
  EXPECT_EQ(ten.Count("status = 'ok'"), 400) << "+-10%: a run diverged or stopped";
  EXPECT_EQ(twenty.Count("status = 'ok'"), 400) << "+-20%: a run diverged or stopped";
  EXPECT_GE(ten.Count(Plan(true, "pass")), 190) << "+-10%, the plan: >= 95% of 200 pass";
  EXPECT_GE(twenty.Count(Plan(true, "pass")), 160) << "+-20%, the plan: >= 80% of 200 pass";
  EXPECT_EQ(twenty.Count(Plan(true, "pass")), 200)
      << "+-20%, the plan: 200 of 200 measured (195 at the paper's attitude gains)";
  // Before the plan (the per-tick solve's tension): y decided (101 and 41 at the paper's
  // attitude gains, 9 and 6).
  EXPECT_GE(ten.Count(Plan(false, "pass")), 118) << "+-10%, no plan (the issue asks 190)";
  EXPECT_GE(twenty.Count(Plan(false, "pass")), 88) << "+-20%, no plan (the issue asks 160)";
}

// Item 3: the deck band, 5 deg of roll and pitch and 0.2 m of heave at one frequency from
// 0.07 to 1.5 Hz, at h_d = 2 m and 1 m (24 runs a arm). The issue asks attitude <= 0.5 deg,
// |z - z_d| <= 1 cm and excursion_ratio <= 1.25 at every one.
TEST(Envelope, Item3DeckBand) {
  const Study s("robust-deck-band");
  ASSERT_EQ(s.total(), 48);
  EXPECT_EQ(s.Count("status = 'ok'"), 48);
  const std::string band = "\"ship.multisine.roll[0].freq_hz\"";
  // The height holds at every frequency but 1.5 Hz (7.5-17 cm there), either arm.
  EXPECT_EQ(s.Count("max_abs_z_err_m <= 0.01 AND " + band + " <= 1.0"), 44)
      << "|z - z_d| within 1 cm up to 1 Hz (the issue asks 1.5 Hz too)";
  // Before the plan: the attitude holds away from the tethered pendulum's resonance
  // (0.15-0.3 Hz at 2 m, 0.2-0.4 Hz at 1 m) and below 1.5 Hz.
  EXPECT_GE(s.Count(Plan(false, kAtt + " <= 0.5")), 17) << "no plan: attitude within 0.5 deg (the issue asks 24; 13 at "
                                                             "the paper's attitude gains)";
  EXPECT_EQ(s.Count(Plan(false, kAtt + " <= 0.5 AND " + band + " IN (0.07, 0.1, 0.5, 0.75, 1.0)")), 10)
      << "no plan: attitude within 0.5 deg at 0.07, 0.1, 0.5, 0.75 and 1 Hz, both heights";
  EXPECT_GE(s.Count(Plan(false, "excursion_ratio <= 1.25")), 2) << "no plan: excursion_ratio <= 1.25 (the issue asks 24)";
  // The plan: the attitude holds at every frequency but 0.2 Hz at 2 m (2.2 deg) and 1.5 Hz
  // (3.9 and 2.9 deg). At the paper's attitude gains it held in 18 (13 of these 16).
  EXPECT_GE(s.Count(Plan(true, kAtt + " <= 0.5")), 21) << "the plan: attitude within 0.5 deg (the issue asks 24)";
  EXPECT_GE(s.Count(Plan(true, kAtt + " <= 0.5 AND " + band + " IN (0.07, 0.1, 0.225, 0.25, 0.3, 0.5, 0.75, 1.0)")),
            16)
      << "the plan: attitude within 0.5 deg at 0.07, 0.1, 0.225, 0.25, 0.3, 0.5, 0.75 and 1 Hz, both heights";
  // Since the plan starts warm (2026-12-18; 2 and 11 before, robust-plan-start below).
  EXPECT_GE(s.Count(Plan(true, "excursion_ratio <= 1.25")), 4) << "the plan: excursion_ratio <= 1.25 (the issue asks 24)";
  EXPECT_GE(s.Count(Plan(true, "excursion_ratio <= 2.0")), 14) << "the plan: excursion_ratio <= 2 (the issue asks 1.25)";

  // What the ratio is made of (robust-deck-band-parts: the plan-on arm with the heave at
  // 0.2 m or none, the metrics over t >= 4 s or the last 10 s). Without the heave and its
  // start, 16 of 24 reach 1.25; with both, 4 (2 before the plan started warm).
  const Study p("robust-deck-band-parts");
  ASSERT_EQ(p.total(), 96);
  const auto parts = [&](double heave, int settle_s) {
    return Is("ship.multisine.heave[0].amp", heave) + Is("metrics.settle_s", settle_s) + "excursion_ratio <= 1.25";
  };
  EXPECT_GE(p.Count(parts(0.2, 4)), 4) << "the deck band as it is (the issue asks 24)";
  // (11 before paper-robust's moment observer, 2026-12-18: at 1 m, 0.2 and 0.25 Hz, the
  // resonance's slow mode then rings into the last 10 s, 1.48 and 2.38; 0.4 Hz gains it.)
  EXPECT_GE(p.Count(parts(0.2, 50)), 10) << "the deck band, its last 10 s";
  EXPECT_GE(p.Count(parts(0.0, 4)), 5) << "without the heave";
  EXPECT_GE(p.Count(parts(0.0, 50)), 16) << "without the heave, the last 10 s";

  // When the plan starts (robust-plan-start: the deck band's plan-on arm, start_when_warm
  // off and on): warm, from 0.5 s, rather than healthy, one period of the guess later.
  const Study w("robust-plan-start");
  ASSERT_EQ(w.total(), 48);
  const auto warm = [](bool on, const std::string& where) {
    return Is("controller.robust.tension_plan.start_when_warm", on) + where;
  };
  EXPECT_GE(w.Count(warm(false, "excursion_ratio <= 1.25")), 2) << "healthy: excursion_ratio <= 1.25";
  EXPECT_GE(w.Count(warm(true, "excursion_ratio <= 1.25")), 4) << "warm: excursion_ratio <= 1.25 (the issue asks 24)";
  EXPECT_GE(w.Count(warm(true, "excursion_ratio <= 2.0")), w.Count(warm(false, "excursion_ratio <= 2.0")) + 3)
      << "warm: excursion_ratio <= 2 at 3 more points (14 against 11)";
  EXPECT_GE(w.Count(warm(true, kAtt + " <= 0.5")), 21) << "warm: attitude within 0.5 deg (the issue asks 24)";
}

// Item 3's amplitudes: at 0.5 Hz the deck's roll and pitch from 2.5 to 15 deg (the issue
// asks 10 deg within the paper's bounds), and at 0.1 Hz its heave from 0.2 to 2 m, level or
// at 5 deg (the issue asks 2 m), each at h_d = 2 m and 1 m, the plan off and on.
TEST(Envelope, Item3DeckAmplitudeAndHeave) {
  const Study a("robust-deck-amplitude");
  ASSERT_EQ(a.total(), 24);
  EXPECT_EQ(a.Count("status = 'ok'"), 24);
  const std::string amp = "\"ship.multisine.roll[0].amp\"";
  // The attitude and the height hold at every amplitude to 15 deg, either arm (0.39 deg and
  // 3.4 mm at worst, 2026-12-18).
  EXPECT_EQ(a.Count(kAtt + " <= 0.5 AND max_abs_z_err_m <= 0.01"), 24) << "attitude 0.5 deg, |z - z_d| 1 cm";
  // The plan passes to 5 deg at both heights and 7.5 deg at 2 m. At 10 deg y is 0.26 and
  // 0.28 m against the paper's 0.2 (the reference 0.17 and 0.18 m): the excursion, 1.5-1.8 x
  // the reference at every amplitude, as on the deck band.
  EXPECT_GE(a.Count(Plan(true, "pass = 1")), 5) << "the plan: the paper's bounds (the issue asks to 10 deg: 8 of 12)";
  EXPECT_GE(a.Count(Plan(true, "pass = 1 AND " + amp + " < 0.1")), 4) << "the plan: the paper's bounds to 5 deg";
  EXPECT_EQ(a.Count(Plan(true, "excursion_ratio <= 2.0")), 12) << "the plan: excursion_ratio <= 2 (the issue asks 1.25)";

  const Study h("robust-deck-heave");
  ASSERT_EQ(h.total(), 40);
  EXPECT_EQ(h.Count("status = 'ok'"), 40);
  const std::string level = amp + " = 0.0 AND ";
  // Every heave to 2 m holds the attitude and the height (0.6 mm at worst), level or not;
  // on the level deck every bound holds.
  EXPECT_EQ(h.Count(kAtt + " <= 0.5 AND max_abs_z_err_m <= 0.01"), 40) << "attitude 0.5 deg, |z - z_d| 1 cm";
  EXPECT_EQ(h.Count(level + "pass = 1"), 20) << "the level deck: the paper's bounds";
  // At 5 deg and 1 m every bound holds, the ratio 1.04-1.09 with the plan; at 2 m the
  // reference, 0.44 m, is beyond the paper's 0.4/0.2 m, and the ratio is 1.09-1.13 with the
  // plan (1.57-1.65 before it started warm), 1.62-1.69 without.
  EXPECT_EQ(h.Count(Is("controller.h_d_m", 1.0) + "pass = 1 AND excursion_ratio <= 1.25 AND " + amp + " > 0"), 10)
      << "5 deg at h_d = 1 m: the paper's bounds and excursion_ratio <= 1.25";
  EXPECT_EQ(h.Count(Plan(true, "excursion_ratio <= 1.25 AND " + amp + " > 0")), 10)
      << "the plan at 5 deg: excursion_ratio <= 1.25 at both heights";
}

// Item 5: measured sensors at noise x1, x2 and x4, 20 seeds each, paper-measured on the
// robust formulation, the plan off and on, the measured bounds (attitude 1 deg, |z - z_d|
// 3 cm, 0.4/0.2 m). The issue asks every bound on all 20 seeds at x1 and x2, and the
// attitude within 1 deg at x4.
TEST(Envelope, Item5SensorNoise) {
  const Study s("robust-noise");
  ASSERT_EQ(s.total(), 120);
  EXPECT_EQ(s.Count("status = 'ok'"), 120);
  const auto at = [&](bool plan, int scale, const std::string& where) {
    return s.Count(Plan(plan, Is("sensing.noise_scale", scale) + where));
  };
  for (const bool plan : {false, true}) {
    const std::string arm = plan ? "the plan: " : "no plan: ";
    EXPECT_EQ(at(plan, 1, kAtt + " <= 1"), 20) << arm << "noise x1: attitude within 1 deg";
    EXPECT_EQ(at(plan, 2, kAtt + " <= 1"), 20) << arm << "noise x2: attitude within 1 deg";
    EXPECT_EQ(at(plan, 2, "max_abs_z_err_m <= 0.03"), 20) << arm << "noise x2: |z - z_d| within 3 cm";
    EXPECT_EQ(at(plan, 4, kAtt + " <= 1"), 20) << arm << "noise x4: attitude within 1 deg (12 and 14 at the paper's "
                                                       "attitude gains)";
  }
  EXPECT_EQ(at(false, 1, "max_abs_z_err_m <= 0.03 AND max_abs_x_rel_m <= 0.4"), 20) << "no plan: noise x1: z and x";
  EXPECT_GE(at(false, 1, "pass"), 11) << "no plan: noise x1: every bound (the issue asks 20; y decides; 4 at the "
                                        "paper's attitude gains)";
  EXPECT_GE(at(false, 2, "pass"), 7) << "no plan: noise x2: every bound (the issue asks 20; 3 at the paper's gains)";
  EXPECT_EQ(at(true, 1, "max_abs_z_err_m <= 0.03"), 20) << "the plan: noise x1: |z - z_d| within 3 cm";
  EXPECT_EQ(at(true, 1, "max_abs_x_rel_m <= 0.4 AND max_abs_y_rel_m <= 0.2"), 20) << "the plan: noise x1: x and y";
  // The item 5, met since the robust built-ins' attitude gains (25, 10; 19 and 14
  // at the paper's 9 and 6).
  EXPECT_EQ(at(true, 1, "pass"), 20) << "the plan: noise x1: every bound on every seed";
  EXPECT_EQ(at(true, 2, "pass"), 20) << "the plan: noise x2: every bound on every seed";
  EXPECT_GE(at(true, 4, "pass"), 6) << "the plan: noise x4: every bound (the issue asks the attitude only)";
}

// Items 5 and 4 on 100 paired seeds (common_seeds; campaign seed 2001): the tension plan's
// start on sensors, controller.robust.tension_plan.state_gain 1 (before: the estimate) and
// 0.5 (the default: the last plan's prediction moved half way to it), at noise x1 and x2
// and at 20 and 40 ms of every latency, the measured bounds.
TEST(Envelope, Items5And4WhereThePlanStartsOnSensors) {
  const Study noise("robust-plan-state-noise"), latency("robust-plan-state-latency");
  ASSERT_EQ(noise.total(), 400);
  ASSERT_EQ(latency.total(), 400);
  const auto gain = [](double g, const std::string& arm, const std::string& where) {
    return std::string("\"controller.robust.tension_plan.state_gain\" = ") + (g == 1.0 ? "1" : "0.5") + " AND " + arm +
           " AND " + where;
  };
  const std::string x1 = "\"sensing.noise_scale\" = 1", x2 = "\"sensing.noise_scale\" = 2";
  const std::string l20 = "\"sensing.ahrs_euler.latency_s\" = 0.02", l40 = "\"sensing.ahrs_euler.latency_s\" = 0.04";
  EXPECT_GE(noise.Count(gain(0.5, x1, "pass")), 96) << "state_gain 0.5: noise x1 (the issue asks every seed)";
  EXPECT_GE(noise.Count(gain(0.5, x2, "pass")), 73) << "state_gain 0.5: noise x2 (the issue asks every seed)";
  EXPECT_GE(latency.Count(gain(0.5, l20, "pass")), 96) << "state_gain 0.5: 20 ms (the issue asks every seed)";
  EXPECT_GE(latency.Count(gain(0.5, l40, "pass")), 72) << "state_gain 0.5: 40 ms (the issue asks 50 ms within 1 deg)";
  EXPECT_GE(latency.Count(gain(0.5, l40, kAtt + " <= 1")), 85)
      << "state_gain 0.5: 40 ms, attitude within 1 deg (90 before the estimator's forgetting and filter; 86 against "
         "88 on robust-estimator-latency's other seeds)";
  // Against the estimate as the start, on the same seeds: 89 and 66 pass.
  EXPECT_GE(noise.Count(gain(0.5, x1, "pass")), noise.Count(gain(1.0, x1, "pass")) + 5) << "noise x1: 0.5 against 1";
  EXPECT_GE(noise.Count(gain(0.5, x2, "pass")), noise.Count(gain(1.0, x2, "pass")) + 5) << "noise x2: 0.5 against 1";
}

// Items 5, 4 and 8 on the estimator: controller.robust.stabilized_forgetting and
// translation_filter_hz, each off (the estimator before 2026-12-17) and on (the defaults),
// on 100 paired seeds (campaign seed 3001, which no design choice saw) at noise x1, x2, x4
// and 20, 40 ms of every latency, and on 20 of sea-state-3 (item 8's bounds).
TEST(Envelope, Items5And4And8TheEstimatorsForgettingAndFilter) {
  const Study noise("robust-estimator-noise"), latency("robust-estimator-latency"), sea("robust-estimator-sea");
  ASSERT_EQ(noise.total(), 1200);
  ASSERT_EQ(latency.total(), 800);
  ASSERT_EQ(sea.total(), 80);
  const auto arm = [](bool on, const std::string& where) {
    return Is("controller.robust.stabilized_forgetting", on) +
           Is("controller.robust.translation_filter_hz", on ? 3 : 0) + where;
  };
  const auto x = [](int k) { return "\"sensing.noise_scale\" = " + std::to_string(k); };
  const std::string l20 = "\"controller.latency_s\" = 0.02", l40 = "\"controller.latency_s\" = 0.04";
  // The defaults, as measured (before: 96, 73, 94, 60).
  EXPECT_GE(noise.Count(arm(true, x(1) + " AND pass")), 98) << "noise x1 (the issue asks every seed)";
  EXPECT_GE(noise.Count(arm(true, x(2) + " AND pass")), 86) << "noise x2 (the issue asks every seed)";
  EXPECT_GE(latency.Count(arm(true, l20 + " AND pass")), 96) << "20 ms (the issue asks every seed)";
  EXPECT_GE(latency.Count(arm(true, l40 + " AND pass")), 78) << "40 ms";
  EXPECT_GE(latency.Count(arm(true, l40 + " AND " + kAtt + " <= 1")), 88) << "40 ms: attitude within 1 deg";
  EXPECT_GE(noise.Count(arm(true, x(4) + " AND " + kAtt + " <= 1")), 67)
      << "noise x4: attitude within 1 deg (the issue asks every seed; 71 before: the change's cost)";
  // Against the estimator before, on the same seeds.
  EXPECT_GE(noise.Count(arm(true, x(2) + " AND pass")), noise.Count(arm(false, x(2) + " AND pass")) + 8)
      << "noise x2: on against off";
  EXPECT_GE(latency.Count(arm(true, l40 + " AND pass")), latency.Count(arm(false, l40 + " AND pass")) + 10)
      << "40 ms: on against off";
  // Sea state 3: before, the height failed on 19 of 20 (up to 35 cm); now it holds on 17.
  EXPECT_GE(sea.Count(arm(true, "max_abs_z_err_m <= 0.03")), 17) << "sea-state-3: |z - z_d| within 3 cm";
  EXPECT_LE(sea.Count(arm(false, "max_abs_z_err_m <= 0.03")), 3) << "sea-state-3 before: the height lost";
  EXPECT_GE(sea.Count(arm(true, "pass")), 4) << "sea-state-3: item 8's bounds (the issue asks 95%)";
}

// Items 5 and 4 on the attitude loop's gains: paper-measured on the robust autopilot with
// its plan, kp 9 or 25 s^-2 and kd 6 or 10 s^-1 (the paper's, and the robust built-ins'
// since 2026-12-17), at noise x1, x2, x4 and every latency at 0, 20, 40, 60 ms, on the
// same 20 seeds (robust-attitude). The issue asks noise x1 and x2 and 20 ms to pass on
// every seed, and x4 and 50 ms to keep the attitude within 1 deg.
TEST(Envelope, Items5And4TheAttitudeLoop) {
  const Study s("robust-attitude");
  ASSERT_EQ(s.total(), 960);
  const auto at = [&](int kp, int kd, int noise, double latency_s, const std::string& where) {
    return s.Count(AttitudeGains(kp, kd) + Is("sensing.noise_scale", noise) + Is("controller.latency_s", latency_s) +
                   where);
  };
  const std::string ok_att = "status = 'ok' AND " + kAtt + " <= 1";
  // The built-ins' gains: items 5 and 4 met on these seeds but 50 ms.
  EXPECT_EQ(at(25, 10, 1, 0.0, "pass"), 20) << "noise x1";
  EXPECT_EQ(at(25, 10, 2, 0.0, "pass"), 20) << "noise x2";
  EXPECT_EQ(at(25, 10, 4, 0.0, ok_att), 20) << "noise x4: attitude within 1 deg";
  EXPECT_EQ(at(25, 10, 1, 0.02, "pass"), 20) << "20 ms";
  EXPECT_EQ(at(25, 10, 1, 0.04, "pass"), 20) << "40 ms";
  EXPECT_GE(at(25, 10, 1, 0.06, ok_att), 10) << "60 ms: attitude within 1 deg (the issue asks 50 ms on every seed)";
  // Against the paper's gains on the same seeds (measured 16, 17, 13 and 1).
  EXPECT_LE(at(9, 6, 2, 0.0, "pass"), 16) << "the paper's gains: noise x2";
  EXPECT_LE(at(9, 6, 4, 0.0, ok_att), 17) << "the paper's gains: noise x4, attitude";
  EXPECT_LE(at(9, 6, 1, 0.04, "pass"), 13) << "the paper's gains: 40 ms";
  EXPECT_LE(at(9, 6, 1, 0.06, ok_att), 2) << "the paper's gains: 60 ms, attitude";
  // 50 ms, at a 10 ms tick (robust-latency-fine): within 1 deg on every seed since the moment
  // observer (worst 0.68 deg; 19 of 20 before it, worst 1.01 deg), against 10 at the paper's
  // gains (8 before it).
  const Study fine("robust-latency-fine");
  ASSERT_EQ(fine.total(), 400);
  const auto fine_at = [&](int kp, int kd, double latency_s, const std::string& where) {
    return fine.Count(AttitudeGains(kp, kd) + Is("controller.latency_s", latency_s) + where);
  };
  EXPECT_EQ(fine_at(25, 10, 0.04, "pass"), 20) << "10 ms tick, 40 ms";
  EXPECT_EQ(fine_at(25, 10, 0.05, ok_att), 20) << "10 ms tick, 50 ms: attitude within 1 deg";
  EXPECT_LE(fine_at(9, 6, 0.05, ok_att), 10) << "the paper's gains, 10 ms tick, 50 ms: attitude";
  // 50 ms on 100 seeds no choice saw (robust-latency-50, campaign seed 3001): the observer
  // holds every one within 1 deg (worst 0.72 deg); without it 99 (worst 1.07 deg).
  const Study fifty("robust-latency-50");
  ASSERT_EQ(fifty.total(), 200);
  EXPECT_EQ(fifty.Count(Is("controller.robust.moment_observer_hz", 4) + ok_att), 100) << "100 seeds, 50 ms: attitude";
  EXPECT_GE(fifty.Count(Is("controller.robust.moment_observer_hz", 0) + ok_att), 99) << "without the observer";
  // On 100 seeds no design choice saw (robust-attitude-100, campaign seed 4001).
  const Study hundred("robust-attitude-100");
  ASSERT_EQ(hundred.total(), 900);
  const auto h_at = [&](int noise, double latency_s, const std::string& where) {
    return hundred.Count(Is("sensing.noise_scale", noise) + Is("controller.latency_s", latency_s) + where);
  };
  EXPECT_EQ(h_at(1, 0.0, "pass"), 100) << "100 seeds: noise x1";
  EXPECT_EQ(h_at(1, 0.02, "pass"), 100) << "100 seeds: 20 ms";
  EXPECT_GE(h_at(1, 0.04, "pass"), 99) << "100 seeds: 40 ms";
  EXPECT_GE(h_at(2, 0.0, "pass"), 97) << "100 seeds: noise x2 (the issue asks every seed; y decides; 95 before the "
                                          "moment observer)";
  EXPECT_EQ(h_at(4, 0.0, ok_att), 100) << "100 seeds: noise x4, attitude within 1 deg";
}

// Item 6: engaged 1, 2 or 3 m from the anchor in 8 directions, or 20 deg off the deck in
// each axis (either sign), paper-robust back within the paper's bounds over t >= 10 s: the
// x/y hold's capture off (before) and on (paper-robust's 8 deg). The issue asks every case.
TEST(Envelope, Item6Recovery) {
  const Study offsets("robust-recovery"), attitudes("robust-recovery-attitude");
  ASSERT_EQ(offsets.total(), 48);
  ASSERT_EQ(attitudes.total(), 12);
  const auto capture = [](bool on, const std::string& where) {
    return Is("controller.xy_hold.capture.max_offset_deg", on ? 8 : 0) + where;
  };
  EXPECT_EQ(offsets.Count(capture(true, "pass")), 24) << "capture: every offset back by 10 s";
  EXPECT_EQ(attitudes.Count(capture(true, "pass")), 6) << "capture: every attitude back by 10 s";
  EXPECT_GE(offsets.Count(capture(false, "pass")), 6)
      << "no capture: offsets back by 10 s (the issue asks 24; 8 at the paper's attitude gains, 9 and 6)";
  EXPECT_EQ(attitudes.Count(capture(false, "pass")), 6)
      << "no capture: attitudes back by 10 s (2 at the paper's attitude gains)";
}

// Item 7: paper-real (the flapping rotor through servos, the elastic tether and its winch,
// sensors, 20 ms, 120 s) on the robust autopilot, 20 seeds (studies/paper-real.yaml, its
// transient-aware arm beside it on the same seeds). Since the winch takes up a slack rope
// and the plan keeps 40 N (2026-12-18; docs/robust.md, "The truth plant's start"), every
// seed holds item 7's bounds (0 of 20 before), and 19 the study's own |y| <= 0.2 m.
TEST(Envelope, Item7TheTruthPlant) {
  const Study real("paper-real");
  ASSERT_EQ(real.total(), 40);
  const std::string robust = Is("controller.hlc", "robust");
  const std::string item7 = kAtt + " <= 1 AND max_abs_z_err_m <= 0.03 AND max_abs_x_rel_m <= 0.4 AND max_abs_y_rel_m <= 0.3";
  EXPECT_EQ(real.Count(robust + "status = 'ok'"), 20) << "a run diverged or stopped";
  EXPECT_EQ(real.Count(robust + item7), 20) << "item 7: every seed";
  EXPECT_GE(real.Count(robust + "pass"), 19) << "the study's bounds (|y| <= 0.2 m)";
  EXPECT_EQ(real.Count(Is("controller.hlc", "transient_aware") + "pass"), 0) << "the transient-aware arm";
}

// Item 8 over the sea: sea-state-4's x/y hold (0 before, 0.5 deg) and the LLC's height gains
// (25 s^-2 and 10 s^-1 before, 64 and 16), each at both values on the same 20 seeds
// (robust-sea-hold), and sea-state-3's estimator memory (5 s before, 20 s;
// robust-sea-memory). The issue asks >= 95% within item 8's bounds on sea-state-4.
TEST(Envelope, Item8TheSeaHoldGainsAndMemory) {
  const Study hold("robust-sea-hold"), memory("robust-sea-memory");
  ASSERT_EQ(hold.total(), 160);
  ASSERT_EQ(memory.total(), 40);
  const auto arm = [](double offset_deg, int kp, int kd, const std::string& where) {
    return Is("controller.xy_hold.max_offset_deg", offset_deg) + Is("controller.llc.kp_per_s2[2]", kp) +
           Is("controller.llc.kd_per_s[2]", kd) + where;
  };
  // The built-in as it flies now, and as it flew before (measured: 19 and 5 of 20; 15 and 4
  // at the paper's attitude gains).
  EXPECT_EQ(hold.Count("status = 'ok'"), 160) << "a run diverged or stopped";
  EXPECT_GE(hold.Count(arm(0.5, 64, 16, "pass")), 19) << "sea-state-4: item 8's bounds on >= 95%";
  EXPECT_LE(hold.Count(arm(0.0, 25, 10, "pass")), 6) << "sea-state-4 before";
  // The hold keeps x and y (20 against 9 without it); the gains keep the height (19 against
  // 12 at 25 s^-2).
  EXPECT_EQ(hold.Count(arm(0.5, 64, 16, "excursion_ratio <= 1.25")), 20) << "the hold: excursion_ratio";
  EXPECT_LE(hold.Count(arm(0.0, 64, 16, "excursion_ratio <= 1.25")), 10) << "no hold: excursion_ratio";
  EXPECT_EQ(hold.Count(arm(0.5, 64, 16, kAtt + " <= 1")), 20) << "the hold: attitude within 1 deg";
  EXPECT_GE(hold.Count(arm(0.5, 64, 16, "max_abs_z_err_m <= 0.03")), 19) << "64 s^-2: |z - z_d| within 3 cm";
  EXPECT_LE(hold.Count(arm(0.5, 25, 10, "max_abs_z_err_m <= 0.03")), 13) << "25 s^-2: |z - z_d| within 3 cm";
  // Sea state 3: the memory of 20 s passes 20 of 20 (12 at 5 s: the height and the yaw).
  const auto mem = [](int s, const std::string& where) {
    return Is("controller.robust.memory_s", s) + where;
  };
  EXPECT_EQ(memory.Count(mem(20, "pass")), 20) << "sea-state-3, 20 s: item 8's bounds";
  EXPECT_LE(memory.Count(mem(5, "pass")), 14) << "sea-state-3, 5 s";
  EXPECT_EQ(memory.Count(mem(20, "max_abs_z_err_m <= 0.03")), 20) << "sea-state-3, 20 s: the height";
}

}  // namespace
}  // namespace tl
