// Campaigns (issue 10): the sweep spec's checks, what each run is made of, the draws'
// distributions, model mismatch, the flattened metrics and the SQLite store.
#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "runs_table.h"
#include "temp_dir.h"
#include "tl/campaign/campaign.h"
#include "tl/campaign/sqlite_db.h"
#include "tl/campaign/store.h"
#include "tl/campaign/sweep.h"
#include "tl/sim/simulator.h"

namespace tl {
namespace {

using testing::TempDir;

Campaign Make(const std::string& yaml) { return Campaign(yaml, "spec.yaml", ""); }

// The error of a spec that must be refused.
std::string ErrorOf(const std::string& yaml) {
  try {
    Make(yaml);
  } catch (const SpecError& e) {
    return e.what();
  }
  return "(accepted)";
}

double Value(const RunPlan& p, const Campaign& c, const std::string& column) {
  const std::vector<std::string> cols = c.vary_columns();
  for (size_t i = 0; i < cols.size(); ++i) {
    if (cols[i] == column) return p.values[i].number;
  }
  ADD_FAILURE() << "no column " << column;
  return std::nan("");
}

TEST(CampaignSpec, MalformedSpecsGetOneLineNamingFileLineAndKey) {
  struct Case {
    const char* yaml;
    const char* expect;
  } cases[] = {
      {"base: paper\nvaryy: {}\n", "spec.yaml:2: 'varyy': unknown key; did you mean vary?"},
      {"vary:\n  helicopter.Xuu: {grid: [1]}\n", "spec.yaml:2: vary: 'helicopter.Xuu': not a scenario key; did you mean helicopter.Xu?"},
      {"vary:\n  helicopter.Xu: {grid: []}\n", "spec.yaml:2: vary: helicopter.Xu: grid: expected a non-empty list"},
      {"vary:\n  helicopter.Xu: {uniform: [2, 1]}\n", "lo (2) must be less than hi (1)"},
      {"vary:\n  helicopter.Xu: {uniform: [1, 1]}\n", "empty range"},
      {"vary:\n  helicopter.Xu: {poisson: 3}\n", "spec.yaml:2: vary: helicopter.Xu: 'poisson': unknown distribution"},
      {"vary:\n  helicopter.Xu: {normal: [1, -1]}\n", "the standard deviation must be positive"},
      {"vary:\n  helicopter.Xu: {log_uniform: [-1, 1]}\n", "lo must be positive"},
      {"vary:\n  helicopter.Xu: {uniform: [1]}\n", "expected a list of two numbers"},
      {"vary:\n  helicopter.m: {uniform: [-1, 1]}\n", "the value '-1' does not load"},
      {"vary:\n  controller.hlc: {choice: [paper, nope]}\n", "'nope' is not one of: paper, transient_aware"},
      {"vary:\n  controller.model.Xu: {same_as: helicopter.Xu}\n", "'helicopter.Xu' is not a varied key"},
      {"vary:\n  seed: {grid: [1, 2]}\n", "seed: each run's scenario seed is drawn"},
      {"vary:\n  controller.hlc: {scale: {grid: [1]}}\n", "scale needs a key that holds numbers"},
      {"set:\n  helicopter.Xu: 1\nvary:\n  helicopter.Xu: {grid: [1]}\n", "also in set"},
      {"pass:\n  max_abs_x_rel: 0.3\n", "spec.yaml:2: pass: 'max_abs_x_rel': not a metric of these runs; did you mean max_abs_x_rel_m?"},
      {"seeds: 0\n", "seeds: expected a whole number"},
      {"base: no-such\n", "base: 'no-such' is neither a built-in scenario nor a scenario file"},
      {"vary: [1, 2]\n", "vary: expected a mapping"},
      {"- 1\n", "expected a mapping"},
      {"vary: {a: [\n", "malformed YAML"},
  };
  for (const Case& c : cases) {
    const std::string err = ErrorOf(c.yaml);
    EXPECT_NE(err.find(c.expect), std::string::npos) << c.yaml << "\ngot: " << err;
    EXPECT_EQ(err.find('\n'), std::string::npos) << err;
  }
}

TEST(CampaignSpec, GridIsTheProductTimesSeedsLastKeyFastest) {
  const Campaign c = Make(
      "base: paper\nseeds: 3\nvary:\n  controller.h_d_m: {grid: [2.0, 2.5]}\n"
      "  controller.dt_hlc_s: {grid: [0.02, 0.04, 0.06]}\n");
  ASSERT_EQ(c.total_runs(), 18);
  // Run i: grid point i / seeds; the second grid key moves fastest.
  EXPECT_EQ(Value(c.Plan(0), c, "controller.h_d_m"), 2.0);
  EXPECT_EQ(Value(c.Plan(2), c, "controller.dt_hlc_s"), 0.02);
  EXPECT_EQ(Value(c.Plan(3), c, "controller.dt_hlc_s"), 0.04);
  EXPECT_EQ(Value(c.Plan(8), c, "controller.dt_hlc_s"), 0.06);
  EXPECT_EQ(Value(c.Plan(9), c, "controller.h_d_m"), 2.5);
  EXPECT_EQ(Value(c.Plan(17), c, "controller.dt_hlc_s"), 0.06);
  // The replicates of one point differ in their scenario seed only.
  std::set<std::uint64_t> seeds;
  for (long long i = 0; i < 3; ++i) seeds.insert(c.Plan(i).seed);
  EXPECT_EQ(seeds.size(), 3u);
}

TEST(CampaignSpec, RunIDependsOnCampaignSeedAndIAlone) {
  const std::string spec = "seed: 11\nseeds: 50\nvary:\n  helicopter.Xu: {uniform: [-0.1, -0.01]}\n";
  const Campaign a = Make(spec), b = Make(spec);
  for (long long i : {0LL, 7LL, 49LL}) {
    EXPECT_EQ(a.Plan(i).overrides, b.Plan(i).overrides);
    EXPECT_EQ(a.Plan(i).seed, b.Plan(i).seed);
  }
  // Another campaign seed draws other values; another entry leaves this one's draws alone.
  EXPECT_NE(Value(Make("seed: 12\nseeds: 50\nvary:\n  helicopter.Xu: {uniform: [-0.1, -0.01]}\n").Plan(7), a,
                  "helicopter.Xu"),
            Value(a.Plan(7), a, "helicopter.Xu"));
  const Campaign more = Make(spec + "  helicopter.Yv: {uniform: [-0.1, -0.01]}\n");
  EXPECT_EQ(Value(more.Plan(7), more, "helicopter.Xu"), Value(a.Plan(7), a, "helicopter.Xu"));
}

TEST(CampaignSpec, CommonSeedsGiveEveryGridPointTheSameSeedsAndDraws) {
  // Two grid points of 5 seeds: with common_seeds run 5 + j is run j again but for the grid
  // value (the scenario seed and the uniform draw); without, the second point draws anew.
  const std::string body = "seeds: 5\nvary:\n  controller.h_d_m: {grid: [2.0, 2.5]}\n"
                           "  helicopter.Xu: {uniform: [-0.1, -0.01]}\n";
  const Campaign common = Make("common_seeds: true\n" + body), apart = Make(body);
  const Campaign off = Make("common_seeds: false\n" + body);
  for (long long j = 0; j < 5; ++j) {
    EXPECT_EQ(common.Plan(5 + j).seed, common.Plan(j).seed) << j;
    EXPECT_EQ(Value(common.Plan(5 + j), common, "helicopter.Xu"), Value(common.Plan(j), common, "helicopter.Xu"));
    EXPECT_EQ(Value(common.Plan(5 + j), common, "controller.h_d_m"), 2.5);
    EXPECT_EQ(Value(common.Plan(j), common, "controller.h_d_m"), 2.0);
    EXPECT_NE(apart.Plan(5 + j).seed, apart.Plan(j).seed) << j;
    // The first grid point is the same run either way, and false is the default.
    EXPECT_EQ(common.Plan(j).overrides, apart.Plan(j).overrides);
    EXPECT_EQ(off.Plan(5 + j).overrides, apart.Plan(5 + j).overrides);
  }
  EXPECT_NE(ErrorOf("common_seeds: yes please\n" + body).find("spec.yaml:1: common_seeds: expected true or false"),
            std::string::npos)
      << ErrorOf("common_seeds: yes please\n" + body);
}

TEST(CampaignSpec, DrawsFollowTheirDistributions) {
  const int n = 4000;
  const Campaign c = Make("seeds: 4000\nvary:\n  helicopter.Xu: {uniform: [-2, -1]}\n"
                          "  helicopter.Yv: {normal: [-3, 0.5]}\n  helicopter.m: {log_uniform: [1, 100]}\n"
                          "  controller.hlc: {choice: [paper, transient_aware]}\n");
  double su = 0, sn = 0, sn2 = 0, slog = 0;
  int paper = 0;
  for (int i = 0; i < n; ++i) {
    const RunPlan p = c.Plan(i);
    const double u = Value(p, c, "helicopter.Xu"), g = Value(p, c, "helicopter.Yv"), m = Value(p, c, "helicopter.m");
    ASSERT_GE(u, -2.0);
    ASSERT_LT(u, -1.0);
    ASSERT_GE(m, 1.0);
    ASSERT_LE(m, 100.0);
    su += u, sn += g, sn2 += g * g, slog += std::log10(m);
    paper += p.values[3].text == "paper";
  }
  // Means within 4 standard errors: uniform sd 1/sqrt(12), log10 of log-uniform [0, 2] sd 2/sqrt(12).
  const double se = 1.0 / std::sqrt(static_cast<double>(n));
  EXPECT_NEAR(su / n, -1.5, 4 * se / std::sqrt(12.0));
  EXPECT_NEAR(sn / n, -3.0, 4 * 0.5 * se);
  EXPECT_NEAR(std::sqrt(sn2 / n - (sn / n) * (sn / n)), 0.5, 4 * 0.5 * se / std::sqrt(2.0));
  EXPECT_NEAR(slog / n, 1.0, 4 * 2.0 * se / std::sqrt(12.0));
  EXPECT_NEAR(paper / static_cast<double>(n), 0.5, 4 * 0.5 * se);
}

TEST(CampaignSpec, HelicopterKeysVaryThePlantAloneUnlessSameAs) {
  KeyValues base;
  LoadScenario("paper", {}, &base);
  const double xu = base.at("helicopter.Xu")[0];
  // The plant moves, the autopilot's model keeps the base value: mismatch.
  const Campaign c = Make("seeds: 2\nvary:\n  helicopter.Xu: {scale: {grid: [1.25]}}\n");
  const Scenario s = c.LoadPlan(c.Plan(0));
  EXPECT_DOUBLE_EQ(s.plant.heli.Xu, 1.25 * xu);
  EXPECT_DOUBLE_EQ(s.controller.model.Xu, xu);
  EXPECT_DOUBLE_EQ(Value(c.Plan(0), c, "helicopter.Xu@scale"), 1.25);
  // same_as: both with one draw.
  const Campaign both = Make("vary:\n  helicopter.Xu: {scale: {uniform: [0.5, 0.9]}}\n"
                             "  controller.model.Xu: {same_as: helicopter.Xu}\n");
  const Scenario t = both.LoadPlan(both.Plan(0));
  EXPECT_EQ(t.plant.heli.Xu, t.controller.model.Xu);
  EXPECT_LT(t.plant.heli.Xu / xu, 0.9);
  EXPECT_EQ(Value(both.Plan(0), both, "controller.model.Xu"), t.controller.model.Xu);
  // A scale multiplies a list element-wise.
  const Campaign v = Make("vary:\n  helicopter.r_hc_m: {scale: {grid: [2]}}\n");
  EXPECT_EQ(v.LoadPlan(v.Plan(0)).plant.heli.r_HC_H[2], 2 * base.at("helicopter.r_hc_m")[2]);
  EXPECT_EQ(v.vary_columns(), (std::vector<std::string>{"helicopter.r_hc_m@scale", "helicopter.r_hc_m[0]",
                                                        "helicopter.r_hc_m[1]", "helicopter.r_hc_m[2]"}));
}

TEST(CampaignSpec, OneAtATimeGridMovesOneKeyWithTheOthersAtBase) {
  KeyValues base;
  LoadScenario("paper", {}, &base);
  const Campaign c = Make("grid_mode: one_at_a_time\nvary:\n  controller.model.Xu: {scale: {grid: [0.5, 2]}}\n"
                          "  controller.model.Yv: {scale: {grid: [0.5, 1.5, 2]}}\n");
  ASSERT_EQ(c.total_runs(), 5);
  const RunPlan p3 = c.Plan(3);
  EXPECT_EQ(p3.values[0].text, "controller.model.Yv");
  EXPECT_EQ(p3.values[1].number, 1.5);
  const Scenario s = c.LoadPlan(p3);
  EXPECT_EQ(s.controller.model.Xu, base.at("helicopter.Xu")[0]);
  EXPECT_DOUBLE_EQ(s.controller.model.Yv, 1.5 * base.at("helicopter.Yv")[0]);
  EXPECT_EQ(Value(p3, c, "controller.model.Xu@scale"), 1.0);
}

TEST(CampaignSpec, SameAsOffTheActiveGridEntryKeepsItsOwnBaseValue) {
  // Found by the studies: the column took the target's base value while the run flew
  // the key's own.
  const Campaign c = Make(
      "grid_mode: one_at_a_time\nset:\n  ship.kind: multisine\n"
      "  ship.multisine.roll: [{amp: 0.1, freq_hz: 0.5, phase_rad: 0}]\n"
      "  ship.multisine.pitch: [{amp: 0.05, freq_hz: 0.5, phase_rad: 0}]\n"
      "vary:\n  ship.multisine.roll[0].amp: {grid: [0.2]}\n"
      "  'ship.multisine.pitch[0].amp': {same_as: 'ship.multisine.roll[0].amp'}\n"
      "  controller.h_d_m: {grid: [2.5]}\n");
  ASSERT_EQ(c.total_runs(), 2);
  for (long long i : {0LL, 1LL}) {
    const RunPlan p = c.Plan(i);
    const Scenario s = c.LoadPlan(p);
    EXPECT_EQ(Value(p, c, "ship.multisine.pitch[0].amp"), s.ship.terms[4][0].amp) << "run " << i;
  }
  EXPECT_EQ(c.LoadPlan(c.Plan(1)).ship.terms[4][0].amp, 0.05);
  EXPECT_EQ(c.LoadPlan(c.Plan(0)).ship.terms[4][0].amp, 0.2);
}

TEST(CampaignSpec, ListItemKeysAndSetSections) {
  const Campaign c = Make(
      "set:\n  ship.kind: multisine\n  ship.multisine.roll: [{amp: 0.05, freq_hz: 0.2, phase_rad: 0}]\n"
      "vary:\n  ship.multisine.roll[0].freq_hz: {grid: [0.1, 0.3]}\n");
  const Scenario s = c.LoadPlan(c.Plan(1));
  ASSERT_EQ(s.ship.terms[3].size(), 1u);
  EXPECT_EQ(s.ship.terms[3][0].freq_hz, 0.3);
  EXPECT_EQ(s.ship.terms[3][0].amp, 0.05);
  EXPECT_NE(ErrorOf("vary:\n  ship.multisine.roll[3].amp: {grid: [0.1]}\n").find("no such list item"),
            std::string::npos);
}

TEST(CampaignMetrics, SummaryFlattensToNamedNumbers) {
  const std::string json =
      R"({"max_abs_att_err_deg": {"phi": 0.5, "theta": null}, "r_hc_m": [0, 0, 0.5], "status": "ok",
          "wall_time_s": 3, "real_time_factor": 9, "hlc": {"solves": 10}, "sensing": {"ideal": true}})";
  const auto m = tl::FlattenSummaryMetrics(json);
  std::map<std::string, double> by(m.begin(), m.end());
  EXPECT_EQ(by.at("max_abs_att_err_deg_phi"), 0.5);
  EXPECT_TRUE(std::isnan(by.at("max_abs_att_err_deg_theta")));
  EXPECT_EQ(by.at("r_hc_m_2"), 0.5);
  EXPECT_EQ(by.at("hlc_solves"), 10);
  EXPECT_EQ(by.count("wall_time_s") + by.count("real_time_factor") + by.count("status") + by.count("sensing_ideal"), 0u);
}

const auto Dump = testing::DumpRunsTable;

TEST(CampaignStore, ThreadsGiveTheSameTableAndResumeSkipsFinishedRuns) {
  TempDir dir;
  const std::string spec =
      "base: paper\nset:\n  sim.duration_s: 6\nseeds: 3\nvary:\n  helicopter.Xu: {scale: {uniform: [0.8, 1.2]}}\n"
      "  controller.h_d_m: {grid: [2.0, 2.5]}\npass:\n  max_abs_x_rel_m: 0.3\n";
  const Campaign c = Make(spec);
  std::string one, two;
  for (int jobs : {1, 2}) {
    const std::string db = (dir.path() / ("j" + std::to_string(jobs) + ".sqlite")).string();
    {
      CampaignStore store(db, c);
      SweepOptions opt;
      opt.jobs = jobs;
      const SweepOutcome out = RunSweep(c, &store, opt);
      EXPECT_EQ(out.stored, 6);
      EXPECT_EQ(store.count(), 6);
      // Again: every run is stored already.
      EXPECT_EQ(RunSweep(c, &store, opt).stored, 0);
    }
    (jobs == 1 ? one : two) = Dump(db);
  }
  EXPECT_EQ(one, two);
  EXPECT_EQ(std::count(one.begin(), one.end(), '\n'), 6);

  // The pass view applies the spec's bound (and needs status ok).
  SqliteDb db((dir.path() / "j1.sqlite").string(), true);
  SqliteStmt q = db.Prepare(
      "SELECT COUNT(*) FROM runs_pass WHERE pass = (status = 'ok' AND max_abs_x_rel_m <= 0.3)");
  ASSERT_TRUE(q.Step());
  EXPECT_EQ(q.ColumnInt(0), 6);

  // Another spec against this database is refused, and leaves it as it was.
  EXPECT_THROW(CampaignStore((dir.path() / "j1.sqlite").string(), Make(spec + "seed: 2\n")), StoreMismatch);
  EXPECT_EQ(Dump((dir.path() / "j1.sqlite").string()), one);
}

TEST(CampaignStore, AnInvalidDrawIsARowWithItsReason) {
  TempDir dir;
  // A normal draw can leave a key's range: that run is "invalid", the campaign goes on.
  const Campaign c = Make("set:\n  sim.duration_s: 2\nseeds: 40\nvary:\n  helicopter.m: {normal: [0.5, 1]}\n");
  CampaignStore store((dir.path() / "r.sqlite").string(), c);
  SweepOptions opt;
  opt.jobs = 2;
  RunSweep(c, &store, opt);
  SqliteDb db((dir.path() / "r.sqlite").string(), true);
  SqliteStmt q = db.Prepare("SELECT COUNT(*), MIN(reason) FROM runs WHERE status = 'invalid'");
  ASSERT_TRUE(q.Step());
  EXPECT_GT(q.ColumnInt(0), 5);  // P(m <= 0) = 31% of 40
  EXPECT_NE(q.ColumnText(1).find("helicopter.m"), std::string::npos);
}

}  // namespace
}  // namespace tl
