// The robust autopilot's envelope (issue 13; CTest label "envelope"): the shipped studies
// of items 1, 3 and 5 (studies/robust-mismatch-single.yaml, robust-deck-band.yaml,
// robust-noise.yaml) are run whole, in process, on two threads: 194 runs, a second or two
// on this 2-core VM. Each test asserts the envelope those studies measured on 2026-12-17
// (docs/robust.md, "What it measures") as a floor, so a change that loses any of it fails
// here. Where the bar is stricter and not yet met, the floor is today's count and
// the message says what the issue asks: the floors are raised as the autopilot improves,
// never lowered to let a change through.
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

// Item 1: each Table I parameter and r_hc of the plant singly at x0.8 ... x1.2 against the
// nominal model, paper-robust (60 s, truth), the paper's bounds. The issue asks all 110.
TEST(Envelope, Item1OnePlantParameterAtATime) {
  const Study s("robust-mismatch-single");
  ASSERT_EQ(s.total(), 110);
  EXPECT_EQ(s.Count("status = 'ok'"), 110) << "a run diverged or stopped";
  EXPECT_GE(s.Count("pass"), 92) << "every bound (the issue asks 110 of 110)";
  EXPECT_GE(s.Count(kAtt + " <= 0.5"), 109) << "attitude within 0.5 deg (the issue asks 110)";
  EXPECT_EQ(s.Count("max_abs_z_err_m <= 0.01"), 110) << "|z - z_d| within 1 cm";
  EXPECT_GE(s.Count("max_abs_x_rel_m <= 0.4"), 109) << "|x| within 0.4 m (the issue asks 110)";
  EXPECT_GE(s.Count("max_abs_y_rel_m <= 0.2"), 92) << "|y| within 0.2 m (the issue asks 110)";
}

// Item 3: the deck band, 5 deg of roll and pitch and 0.2 m of heave at one frequency from
// 0.07 to 1.5 Hz, at h_d = 2 m and 1 m (24 runs). The issue asks attitude <= 0.5 deg,
// |z - z_d| <= 1 cm and excursion_ratio <= 1.25 at every one.
TEST(Envelope, Item3DeckBand) {
  const Study s("robust-deck-band");
  ASSERT_EQ(s.total(), 24);
  EXPECT_EQ(s.Count("status = 'ok'"), 24);
  // The attitude holds away from the tethered pendulum's resonance (0.15-0.3 Hz at 2 m,
  // 0.2-0.4 Hz at 1 m) and below 1.5 Hz.
  EXPECT_GE(s.Count(kAtt + " <= 0.5"), 13) << "attitude within 0.5 deg (the issue asks 24)";
  EXPECT_EQ(s.Count(kAtt + " <= 0.5 AND \"ship.multisine.roll[0].freq_hz\" IN (0.07, 0.1, 0.5, 0.75, 1.0)"), 10)
      << "attitude within 0.5 deg at 0.07, 0.1, 0.5, 0.75 and 1 Hz, both heights";
  // The height holds at every frequency but 1.5 Hz (15 and 7.5 cm there).
  EXPECT_EQ(s.Count("max_abs_z_err_m <= 0.01 AND \"ship.multisine.roll[0].freq_hz\" <= 1.0"), 22)
      << "|z - z_d| within 1 cm up to 1 Hz (the issue asks 1.5 Hz too)";
  EXPECT_GE(s.Count("excursion_ratio <= 1.25"), 1) << "excursion_ratio <= 1.25 (the issue asks 24)";
  EXPECT_EQ(s.Count("excursion_ratio <= 2.3 AND \"ship.multisine.roll[0].freq_hz\" IN (0.07, 0.1, 0.5)"), 5)
      << "within 2.3 times the reference at 0.07, 0.1 and 0.5 Hz (but 0.5 Hz at 1 m: 2.9)";
}

// Item 5: measured sensors at noise x1, x2 and x4, 20 seeds each, paper-measured on the
// robust formulation, the measured bounds (attitude 1 deg, |z - z_d| 3 cm, 0.4/0.2 m). The
// issue asks every bound on all 20 seeds at x1 and x2, and the attitude within 1 deg at x4.
TEST(Envelope, Item5SensorNoise) {
  const Study s("robust-noise");
  ASSERT_EQ(s.total(), 60);
  EXPECT_EQ(s.Count("status = 'ok'"), 60);
  const auto at = [&](int scale, const std::string& where) {
    return s.Count("\"sensing.noise_scale\" = " + std::to_string(scale) + " AND " + where);
  };
  EXPECT_EQ(at(1, kAtt + " <= 1"), 20) << "noise x1: attitude within 1 deg";
  EXPECT_EQ(at(1, "max_abs_z_err_m <= 0.03 AND max_abs_x_rel_m <= 0.4"), 20) << "noise x1: z and x";
  EXPECT_GE(at(1, "pass"), 5) << "noise x1: every bound (the issue asks 20; y decides)";
  EXPECT_EQ(at(2, kAtt + " <= 1"), 20) << "noise x2: attitude within 1 deg";
  EXPECT_GE(at(2, "max_abs_z_err_m <= 0.03"), 18) << "noise x2: |z - z_d| within 3 cm (the issue asks 20)";
  EXPECT_GE(at(2, "pass"), 2) << "noise x2: every bound (the issue asks 20)";
  EXPECT_GE(at(4, kAtt + " <= 1"), 9) << "noise x4: attitude within 1 deg (the issue asks 20)";
}

}  // namespace
}  // namespace tl
