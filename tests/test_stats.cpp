// `tetherland stats`: Wilson intervals and percentiles against published and hand-computed
// values, binning (by value, by equal-width range, the NULL bin), one- and two-key tables,
// the text and CSV output, the plot (a PNG of the stated size, coloured as the pass rates
// say), and bad input (one line, exit 2) through the library and the command line. The
// campaign databases are built by hand with the schema of docs/campaigns.md.
#include <png.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli_runner.h"
#include "png_image.h"
#include "temp_dir.h"
#include "tl/campaign/sqlite_db.h"
#include "tl/campaign/stats.h"

namespace fs = std::filesystem;

namespace {

using tl::testing::ExpectOneLine;
using tl::testing::ReadFile;
using tl::testing::RunCli;
using tl::testing::TempDir;

// Published Wilson bounds are given to 4 decimals.
constexpr double kFourDecimals = 5e-5;
// Percentiles of values with one decimal: interpolation is exact to rounding.
constexpr double kRound = 1e-12;

// The ten runs of the test campaign (total_runs 12: a campaign two runs short), run i:
//   helicopter.Xu = i (ten distinct values);  ship.kind = 'paper' (even i), 'static'
//   (odd i), NULL (i = 9);  controller.model.Xu@scale = 0.8, 1.0, 1.2 for i % 3 = 0, 1, 2;
//   status 'ok' but 'diverged' (i = 7), 'error' (i = 8, every metric NULL);
//   max_abs_x_rel_m = 0.1 (i + 1);  max_abs_att_err_deg_phi = i.
// With the bound max_abs_x_rel_m <= 0.5 runs 0 .. 4 pass: 5 of 10.
std::string MakeCampaign(const TempDir& dir, const std::string& name, const std::string& pass_bounds,
                         bool with_runs = true) {
  const std::string path = (dir.path() / name).string();
  tl::SqliteDb db(path, /*read_only=*/false);
  db.Exec(R"(CREATE TABLE campaign(spec_text TEXT, spec_hash TEXT, version TEXT, created TEXT,
               total_runs INTEGER, vary_columns TEXT, metric_columns TEXT, pass_bounds TEXT);
             CREATE TABLE runs(run_index INTEGER PRIMARY KEY, seed INTEGER, "helicopter.Xu" REAL,
               "ship.kind" TEXT, "controller.model.Xu@scale" REAL, status TEXT, reason TEXT,
               max_abs_x_rel_m REAL, max_abs_att_err_deg_phi REAL, whole_run_hlc_failures REAL);)");
  // runs_pass as the sweep defines it: ok and every bound holds (a NULL metric fails).
  std::string pass = "status = 'ok'";
  if (pass_bounds.find("max_abs_x_rel_m") != std::string::npos) pass += " AND max_abs_x_rel_m <= 0.5";
  db.Exec("CREATE VIEW runs_pass AS SELECT *, CASE WHEN " + pass + " THEN 1 ELSE 0 END AS pass FROM runs");
  tl::SqliteStmt c = db.Prepare("INSERT INTO campaign VALUES ('spec', 'hash', '0.1.0', 'now', 12, ?, ?, ?)");
  c.BindText(1, R"(["helicopter.Xu", "ship.kind", "controller.model.Xu@scale"])");
  c.BindText(2, R"(["max_abs_x_rel_m", "max_abs_att_err_deg_phi", "whole_run_hlc_failures"])");
  c.BindText(3, pass_bounds);
  c.Run();
  if (!with_runs) return path;
  tl::SqliteStmt r = db.Prepare("INSERT INTO runs VALUES (?, ?, ?, ?, ?, ?, '', ?, ?, ?)");
  const double scale[] = {0.8, 1.0, 1.2};
  const double x_rel[] = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0};
  for (int i = 0; i < 10; ++i) {
    r.BindInt(1, i);
    r.BindInt(2, 1000 + i);
    r.BindDouble(3, i);
    if (i == 9) {
      r.BindNull(4);
    } else {
      r.BindText(4, i % 2 == 0 ? "paper" : "static");
    }
    r.BindDouble(5, scale[i % 3]);
    r.BindText(6, i == 7 ? "diverged" : i == 8 ? "error" : "ok");
    if (i == 8) {
      r.BindNull(7), r.BindNull(8), r.BindNull(9);
    } else {
      r.BindDouble(7, x_rel[i]), r.BindDouble(8, i), r.BindDouble(9, 0);
    }
    r.Run();
  }
  return path;
}

class Campaign : public ::testing::Test {
 protected:
  void SetUp() override { path_ = MakeCampaign(dir_, "results.sqlite", R"({"max_abs_x_rel_m": 0.5})"); }
  tl::StatsTable Stats(std::vector<std::string> by, std::vector<std::string> metrics = {}, int bins = 10) {
    return tl::ComputeStats(path_, {std::move(by), std::move(metrics), bins});
  }
  // The message of the StatsError that ComputeStats throws (empty: none thrown).
  std::string ErrorOf(const std::string& path, const tl::StatsOptions& options) {
    try {
      tl::ComputeStats(path, options);
    } catch (const tl::StatsError& e) {
      return e.what();
    }
    return "";
  }
  TempDir dir_;
  std::string path_;
};

// The row of a one-key table whose bin has this label.
const tl::StatsRow& RowOf(const tl::StatsTable& t, const std::string& label) {
  for (const tl::StatsRow& r : t.rows) {
    if (t.keys[0].bins[r.bin[0]].label == label) return r;
  }
  throw std::runtime_error("no bin labelled " + label);
}

TEST(Wilson, MatchesPublishedIntervals) {
  // Wilson score intervals, z = 1.96 (e.g. Newcombe 1998, Table I; any Wilson calculator).
  const struct {
    int k, n;
    double lo, hi;
  } cases[] = {{8, 10, 0.4902, 0.9433}, {0, 10, 0.0, 0.2775}, {10, 10, 0.7225, 1.0}, {5, 10, 0.2366, 0.7634},
               {1, 29, 0.0061, 0.1718}};
  for (const auto& c : cases) {
    const tl::ProportionInterval w = tl::WilsonInterval(c.k, c.n);
    EXPECT_NEAR(w.lo, c.lo, kFourDecimals) << c.k << " of " << c.n;
    EXPECT_NEAR(w.hi, c.hi, kFourDecimals) << c.k << " of " << c.n;
  }
  // The ends are exact: none passing cannot have a lower bound above 0.
  EXPECT_EQ(tl::WilsonInterval(0, 10).lo, 0.0);
  EXPECT_EQ(tl::WilsonInterval(10, 10).hi, 1.0);
  const tl::ProportionInterval none = tl::WilsonInterval(0, 0);
  EXPECT_TRUE(std::isnan(none.lo) && std::isnan(none.hi));
}

TEST(Percentile, LinearInterpolationBetweenOrderStatistics) {
  const std::vector<double> x = {1, 2, 3, 4};
  EXPECT_DOUBLE_EQ(tl::Percentile(x, 0), 1.0);
  EXPECT_DOUBLE_EQ(tl::Percentile(x, 25), 1.75);  // h = 0.75
  EXPECT_DOUBLE_EQ(tl::Percentile(x, 50), 2.5);
  EXPECT_DOUBLE_EQ(tl::Percentile(x, 95), 3.85);  // h = 2.85
  EXPECT_DOUBLE_EQ(tl::Percentile(x, 100), 4.0);
  EXPECT_DOUBLE_EQ(tl::Percentile({7}, 5), 7.0);
  EXPECT_TRUE(std::isnan(tl::Percentile({}, 50)));
  // A metric can be infinite (SQLite stores inf): between two infinities, not NaN.
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(tl::Percentile({1, inf, inf}, 75), inf);
  EXPECT_EQ(tl::Percentile({1, inf}, 50), inf);
}

TEST_F(Campaign, WholeCampaignIsOneRow) {
  const tl::StatsTable t = Stats({});
  EXPECT_EQ(t.runs_in_db, 10);
  EXPECT_EQ(t.total_runs, 12);
  EXPECT_EQ(tl::StatsRunCountLine(t), path_ + ": 10 of 12 runs (incomplete)");
  ASSERT_EQ(t.rows.size(), 1u);
  const tl::StatsRow& r = t.rows[0];
  EXPECT_EQ(r.runs, 10);
  EXPECT_EQ(r.passes, 5);
  EXPECT_DOUBLE_EQ(r.pass_rate, 0.5);
  EXPECT_NEAR(r.pass_ci.lo, 0.2366, kFourDecimals);
  EXPECT_NEAR(r.pass_ci.hi, 0.7634, kFourDecimals);
  // Default metrics: the pass bounds'.
  ASSERT_EQ(t.metrics, std::vector<std::string>{"max_abs_x_rel_m"});
  // x over the nine runs with a value {0.1 .. 0.8, 1.0}: h = 8 p / 100.
  const tl::MetricSummary& m = r.metrics[0];
  EXPECT_EQ(m.n, 9);
  EXPECT_NEAR(m.p5, 0.14, kRound);   // h = 0.4
  EXPECT_NEAR(m.p50, 0.5, kRound);   // h = 4
  EXPECT_NEAR(m.p95, 0.92, kRound);  // h = 7.6: 0.8 + 0.6 (1.0 - 0.8)
  EXPECT_DOUBLE_EQ(m.max, 1.0);
}

TEST_F(Campaign, WithoutPassBoundsTheDefaultMetricsThatExistAreShown) {
  const std::string path = MakeCampaign(dir_, "nobounds.sqlite", "{}");
  const tl::StatsTable t = tl::ComputeStats(path, {});
  EXPECT_EQ(t.metrics, (std::vector<std::string>{"max_abs_x_rel_m", "max_abs_att_err_deg_phi"}));
  EXPECT_EQ(t.rows[0].passes, 8);  // every ok run passes: all but the diverged and the error
}

TEST_F(Campaign, TextColumnIsCategoricalWithANullBin) {
  const tl::StatsTable t = Stats({"ship.kind"}, {"max_abs_att_err_deg_phi"});
  ASSERT_EQ(t.keys.size(), 1u);
  EXPECT_FALSE(t.keys[0].continuous);
  ASSERT_EQ(t.rows.size(), 3u);
  EXPECT_EQ(t.keys[0].bins[0].label, "paper");
  EXPECT_EQ(t.keys[0].bins[1].label, "static");
  EXPECT_EQ(t.keys[0].bins[2].label, "(none)");
  EXPECT_EQ(t.keys[0].bins[2].kind, tl::StatsBin::Kind::kNull);
  const tl::StatsRow& paper = RowOf(t, "paper");  // runs 0 2 4 6 8, passes 0 2 4
  EXPECT_EQ(paper.runs, 5);
  EXPECT_EQ(paper.passes, 3);
  // phi over 0 2 4 6 (run 8 has none): h = 3 p / 100.
  EXPECT_EQ(paper.metrics[0].n, 4);
  EXPECT_NEAR(paper.metrics[0].p5, 0.3, kRound);
  EXPECT_NEAR(paper.metrics[0].p50, 3.0, kRound);
  EXPECT_NEAR(paper.metrics[0].p95, 5.7, kRound);
  EXPECT_DOUBLE_EQ(paper.metrics[0].max, 6.0);
  EXPECT_EQ(RowOf(t, "static").runs, 4);
  EXPECT_EQ(RowOf(t, "static").passes, 2);
  EXPECT_EQ(RowOf(t, "(none)").runs, 1);
  EXPECT_EQ(RowOf(t, "(none)").passes, 0);
}

TEST_F(Campaign, FewDistinctNumbersAreCategorical) {
  const tl::StatsTable t = Stats({"controller.model.Xu@scale"});
  EXPECT_FALSE(t.keys[0].continuous);
  ASSERT_EQ(t.rows.size(), 3u);
  EXPECT_EQ(RowOf(t, "0.8").runs, 4);  // 0 3 6 9
  EXPECT_EQ(RowOf(t, "0.8").passes, 2);
  EXPECT_EQ(RowOf(t, "1").runs, 3);    // 1 4 7
  EXPECT_EQ(RowOf(t, "1").passes, 2);
  EXPECT_EQ(RowOf(t, "1.2").runs, 3);  // 2 5 8
  EXPECT_EQ(RowOf(t, "1.2").passes, 1);
  // Ten distinct values and ten bins: still one bin per value.
  EXPECT_FALSE(Stats({"helicopter.Xu"}).keys[0].continuous);
  EXPECT_EQ(Stats({"helicopter.Xu"}).rows.size(), 10u);
}

TEST_F(Campaign, ManyDistinctNumbersGetEqualWidthBins) {
  // Xu = 0 .. 9 in 3 bins over [0, 9]: [0, 3) {0 1 2}, [3, 6) {3 4 5}, [6, 9] {6 7 8 9}.
  const tl::StatsTable t = Stats({"helicopter.Xu"}, {}, 3);
  ASSERT_TRUE(t.keys[0].continuous);
  ASSERT_EQ(t.rows.size(), 3u);
  const std::vector<tl::StatsBin>& b = t.keys[0].bins;
  EXPECT_EQ(b[0].label, "1.5 [0, 3)");
  EXPECT_EQ(b[1].label, "4.5 [3, 6)");
  EXPECT_EQ(b[2].label, "7.5 [6, 9]");
  EXPECT_DOUBLE_EQ(b[2].lo, 6.0);
  EXPECT_DOUBLE_EQ(b[2].hi, 9.0);
  EXPECT_EQ(t.rows[0].runs, 3);
  EXPECT_EQ(t.rows[0].passes, 3);
  EXPECT_EQ(t.rows[1].runs, 3);
  EXPECT_EQ(t.rows[1].passes, 2);
  EXPECT_EQ(t.rows[2].runs, 4);
  EXPECT_EQ(t.rows[2].passes, 0);
  EXPECT_DOUBLE_EQ(t.rows[2].pass_ci.lo, 0.0);
}

TEST_F(Campaign, TwoKeysGiveEveryPairOfBins) {
  const tl::StatsTable t = Stats({"ship.kind", "controller.model.Xu@scale"});
  ASSERT_EQ(t.rows.size(), 9u);  // {paper, static, (none)} x {0.8, 1, 1.2}, first key outer
  const struct {
    const char* kind;
    const char* scale;
    int runs, passes;
  } want[] = {{"paper", "0.8", 2, 1},  {"paper", "1", 1, 1},  {"paper", "1.2", 2, 1},
              {"static", "0.8", 1, 1}, {"static", "1", 2, 1}, {"static", "1.2", 1, 0},
              {"(none)", "0.8", 1, 0}, {"(none)", "1", 0, 0}, {"(none)", "1.2", 0, 0}};
  for (size_t i = 0; i < 9; ++i) {
    const tl::StatsRow& r = t.rows[i];
    EXPECT_EQ(t.keys[0].bins[r.bin[0]].label, want[i].kind) << i;
    EXPECT_EQ(t.keys[1].bins[r.bin[1]].label, want[i].scale) << i;
    EXPECT_EQ(r.runs, want[i].runs) << i;
    EXPECT_EQ(r.passes, want[i].passes) << i;
  }
  // An empty pair has no rate, no interval and no percentiles.
  EXPECT_TRUE(std::isnan(t.rows[7].pass_rate));
  EXPECT_TRUE(std::isnan(t.rows[7].pass_ci.lo));
  EXPECT_EQ(t.rows[7].metrics[0].n, 0);
  EXPECT_TRUE(std::isnan(t.rows[7].metrics[0].p50));
}

// Splits CSV text (no quoted fields) into rows of fields.
std::vector<std::vector<std::string>> ParseCsv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    size_t start = 0;
    for (size_t comma; (comma = line.find(',', start)) != std::string::npos; start = comma + 1) {
      f.push_back(line.substr(start, comma - start));
    }
    f.push_back(line.substr(start));
    rows.push_back(std::move(f));
  }
  return rows;
}

TEST_F(Campaign, CsvHasAHeaderAndFullPrecision) {
  const tl::StatsTable t = Stats({"ship.kind"}, {"max_abs_x_rel_m"});
  const auto rows = ParseCsv(tl::StatsCsv(t));
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0], (std::vector<std::string>{"ship.kind", "ship.kind.lo", "ship.kind.hi", "runs", "passes",
                                                "pass_rate", "pass_lo", "pass_hi", "max_abs_x_rel_m.n",
                                                "max_abs_x_rel_m.p5", "max_abs_x_rel_m.p50",
                                                "max_abs_x_rel_m.p95", "max_abs_x_rel_m.max"}));
  EXPECT_EQ((std::vector<std::string>(rows[1].begin(), rows[1].begin() + 5)),
            (std::vector<std::string>{"paper", "", "", "5", "3"}));
  // The numbers read back exactly (shortest round-trip text).
  EXPECT_EQ(std::strtod(rows[1][5].c_str(), nullptr), 0.6);
  EXPECT_EQ(std::strtod(rows[1][6].c_str(), nullptr), tl::WilsonInterval(3, 5).lo);
  EXPECT_EQ(std::strtod(rows[1][7].c_str(), nullptr), tl::WilsonInterval(3, 5).hi);
  // The NULL bin's value is an empty field.
  EXPECT_EQ(rows[3][0], "");
  EXPECT_EQ(rows[3][3], "1");
  // A range's centre and edges.
  const auto ranges = ParseCsv(tl::StatsCsv(Stats({"helicopter.Xu"}, {}, 3)));
  EXPECT_EQ((std::vector<std::string>(ranges[3].begin(), ranges[3].begin() + 3)),
            (std::vector<std::string>{"7.5", "6", "9"}));
}

TEST_F(Campaign, TextTableIsAligned) {
  const std::string text = tl::StatsText(Stats({"ship.kind"}, {"max_abs_x_rel_m"}));
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  ASSERT_EQ(lines.size(), 7u);  // pass bounds, percentile method, groups, heads, 3 rows
  EXPECT_EQ(lines[0], "pass: status ok and max_abs_x_rel_m <= 0.5");
  const std::string& head = lines[3];
  ASSERT_EQ(head.rfind("ship.kind", 0), 0u);
  // Right-aligned numeric columns: every row's cell ends where its heading ends.
  for (const char* col : {"runs", "rate", "p50", "max"}) {
    const size_t end = head.find(std::string(" ") + col) + 1 + std::string(col).size();
    for (size_t i = 4; i < lines.size(); ++i) {
      ASSERT_GE(lines[i].size(), end) << lines[i];
      EXPECT_NE(lines[i][end - 1], ' ') << col << " in " << lines[i];
      EXPECT_TRUE(end == lines[i].size() || lines[i][end] == ' ') << col << " in " << lines[i];
    }
  }
  EXPECT_NE(lines[4].find("0.600"), std::string::npos) << lines[4];
  EXPECT_EQ(lines[6].rfind("(none)", 0), 0u);
  // The metric's name heads its group of columns.
  EXPECT_NE(lines[2].find("max_abs_x_rel_m"), std::string::npos);
}

TEST_F(Campaign, BadInputIsOneLineNamingTheFile) {
  // A --by key that is not varied: named, with the valid ones.
  std::string e = ErrorOf(path_, {{"helicopter.Zw"}, {}, 10});
  EXPECT_NE(e.find(path_), std::string::npos) << e;
  EXPECT_NE(e.find("--by helicopter.Zw"), std::string::npos) << e;
  EXPECT_NE(e.find("helicopter.Xu, ship.kind, controller.model.Xu@scale"), std::string::npos) << e;
  // A --metric that is not a metric column (status is a column, not a metric).
  e = ErrorOf(path_, {{}, {"status"}, 10});
  EXPECT_NE(e.find("--metric status"), std::string::npos) << e;
  EXPECT_NE(e.find("whole_run_hlc_failures"), std::string::npos) << e;
  EXPECT_NE(ErrorOf(path_, {{"ship.kind", "helicopter.Xu", "controller.model.Xu@scale"}, {}, 10}).find("at most two"),
            std::string::npos);
  EXPECT_NE(ErrorOf(path_, {{"ship.kind", "ship.kind"}, {}, 10}).find("--by ship.kind: given twice"), std::string::npos);
  // A missing file, a folder, a file that is not SQLite, a SQLite file without a campaign,
  // a campaign without runs.
  const std::string missing = (dir_.path() / "nope.sqlite").string();
  EXPECT_EQ(ErrorOf(missing, {}), missing + ": no such file");
  EXPECT_NE(ErrorOf(dir_.path().string(), {}).find("is a folder"), std::string::npos);
  const std::string text = dir_.Write("notes.sqlite", "hello, this is not a database at all\n");
  EXPECT_EQ(ErrorOf(text, {}), text + ": not a campaign database (not a SQLite file)");
  const std::string other = (dir_.path() / "other.sqlite").string();
  tl::SqliteDb(other, false).Exec("CREATE TABLE t(x)");
  EXPECT_EQ(ErrorOf(other, {}), other + ": not a campaign database (no campaign table)");
  const std::string empty = MakeCampaign(dir_, "empty.sqlite", "{}", /*with_runs=*/false);
  EXPECT_EQ(ErrorOf(empty, {}), empty + ": no runs yet (the runs table is empty)");
  for (const std::string& m : {e, ErrorOf(missing, {}), ErrorOf(empty, {})}) {
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  }
}

using tl::testing::DecodePng;
using tl::testing::Image;

TEST_F(Campaign, HeatMapIsAPngColouredByPassRate) {
  const tl::StatsTable t = Stats({"ship.kind", "controller.model.Xu@scale"});
  const std::string png = (dir_.path() / "envelope.png").string();
  tl::WriteStatsPlot(t, png);
  const std::string bytes = ReadFile(png);
  ASSERT_GE(bytes.size(), 8u);
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_GT(bytes.size(), 10000u);  // a blank page of this size is about 4 kB
  EXPECT_FALSE(fs::exists(png + ".partial"));
  Image img;
  ASSERT_TRUE(DecodePng(png, &img));
  EXPECT_EQ(img.width, tl::StatsPlotSizeOf(t).width_px);
  EXPECT_EQ(img.height, tl::StatsPlotSizeOf(t).height_px);
  // Cells of rate 1 (viridis yellow), 0.5 (teal) and 0 (dark purple), each at least a
  // few percent of the page (a cell is about 1/12 of it).
  const int page = img.width * img.height;
  EXPECT_GT(img.Count(253, 231, 37, 6), page / 50) << "rate 1";
  EXPECT_GT(img.Count(33, 145, 140, 6), page / 50) << "rate 0.5";
  EXPECT_GT(img.Count(68, 1, 84, 6), page / 50) << "rate 0";
}

TEST_F(Campaign, CurveIsDrawnAsPngAndSvg) {
  const tl::StatsTable t = Stats({"helicopter.Xu"}, {}, 3);
  const std::string png = (dir_.path() / "curve.png").string();
  tl::WriteStatsPlot(t, png);
  Image img;
  ASSERT_TRUE(DecodePng(png, &img));
  EXPECT_EQ(img.width, tl::StatsPlotSizeOf(t).width_px);
  EXPECT_GT(img.Count(31, 119, 180, 30), 200) << "the blue curve and error bars";
  const std::string svg = (dir_.path() / "curve.svg").string();
  tl::WriteStatsPlot(Stats({"ship.kind"}), svg);
  EXPECT_NE(ReadFile(svg).find("<svg"), std::string::npos);
  // No key, or another extension: refused before anything is written.
  EXPECT_THROW(tl::WriteStatsPlot(Stats({}), (dir_.path() / "x.png").string()), tl::StatsError);
  EXPECT_THROW(tl::WriteStatsPlot(t, (dir_.path() / "x.pdf").string()), tl::StatsError);
  EXPECT_FALSE(fs::exists(dir_.path() / "x.png"));
  // A folder that does not exist: an output error.
  EXPECT_THROW(tl::WriteStatsPlot(t, (dir_.path() / "no" / "x.png").string()), tl::StatsOutputError);
}

TEST_F(Campaign, CommandLine) {
  // The table, with the run count first.
  auto r = RunCli({"stats", path_, "--by", "ship.kind", "--by", "controller.model.Xu@scale"}, dir_.path());
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(r.out.substr(0, r.out.find('\n')), path_ + ": 10 of 12 runs (incomplete)");
  EXPECT_EQ(tl::testing::CountLines(r.out), 1 + 4 + 9);
  // CSV on stdout alone (the run count on stderr), and the plot.
  const std::string png = (dir_.path() / "env.png").string();
  r = RunCli({"stats", path_, "--by", "ship.kind", "--csv", "--metric", "max_abs_att_err_deg_phi", "--plot", png},
             dir_.path());
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(r.out.rfind("ship.kind,ship.kind.lo,", 0), 0u) << r.out;
  EXPECT_EQ(tl::testing::CountLines(r.out), 4);
  EXPECT_NE(r.err.find("10 of 12 runs"), std::string::npos);
  EXPECT_EQ(ReadFile(png).substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  // Bad input: exit 2, one line "error: FILE: what".
  const std::string missing = (dir_.path() / "missing.sqlite").string();
  const std::vector<std::vector<std::string>> bad = {
      {"stats", missing},
      {"stats", path_, "--by", "nope"},
      {"stats", path_, "--metric", "nope"},
      {"stats", path_, "--plot", (dir_.path() / "p.png").string()},            // no --by
      {"stats", path_, "--by", "ship.kind", "--plot", (dir_.path() / "p.pdf").string()},
      {"stats", path_, "--bins", "0"}};
  for (const auto& args : bad) {
    r = RunCli(args, dir_.path());
    EXPECT_EQ(r.rc, 2) << args.back() << ": " << r.err;
    ExpectOneLine(r.err);
    EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
  EXPECT_FALSE(fs::exists(dir_.path() / "p.png"));
  // The plot's folder missing: exit 3, one line.
  r = RunCli({"stats", path_, "--by", "ship.kind", "--plot", (dir_.path() / "no" / "p.png").string()}, dir_.path());
  EXPECT_EQ(r.rc, 3) << r.err;
  ExpectOneLine(r.err);
}

}  // namespace
