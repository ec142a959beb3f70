// The analysis loader (trajectory.csv by column name, summary.json) and the report's data
// and page: what is read, what is refused and how the error names the file.
#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "temp_dir.h"
#include "tl/analysis/report.h"
#include "tl/analysis/run_data.h"

namespace {

using tl::testing::TempDir;

// The message LoadRun throws for dir, or "" if it loads.
std::string LoadError(const std::string& dir) {
  try {
    tl::LoadRun(dir);
  } catch (const tl::AnalysisError& e) {
    return e.what();
  }
  return "";
}

TEST(LoadRun, ReadsColumnsByNameAndKeepsExtraColumns) {
  TempDir d;
  d.Write("trajectory.csv", "t,x_s_est,z,F\n0,1.5,-2,nan\n0.02,1.25,-2.5,10\n");
  const tl::RunData run = tl::LoadRun(d.path().string());
  ASSERT_EQ(run.rows(), 2u);
  EXPECT_EQ(run.names, (std::vector<std::string>{"t", "x_s_est", "z", "F"}));
  EXPECT_EQ(run.Column("z")[1], -2.5);
  EXPECT_EQ(run.Column("x_s_est")[0], 1.5);
  EXPECT_TRUE(std::isnan(run.Column("F")[0]));
  EXPECT_EQ(run.Find("phi"), nullptr);
  EXPECT_EQ(run.settle_s, 4.0);  // no summary.json: the default window
  EXPECT_FALSE(run.limits.has_value());
  try {
    run.Column("phi");
    FAIL() << "no throw";
  } catch (const tl::AnalysisError& e) {
    EXPECT_NE(std::string(e.what()).find("trajectory.csv: no column 'phi'"), std::string::npos);
  }
}

TEST(LoadRun, ReadsTheSummaryFieldsTheFiguresUse) {
  TempDir d;
  d.Write("trajectory.csv", "t,z\n0,1\n");
  d.Write("summary.json",
          R"({"scenario":"paper","settle_s":2.5,"h_d_m":3,"r_hc_m":[0,0,0.25],"limits":{
          "flap_max_rad":0.2,"dcol_min":-2,"dcol_max":0.4,"dped_min":-0.3,"dped_max":0.3,
          "tension_min_N":5,"tension_max_N":200},"estimation":{"any":1}})");
  const tl::RunData run = tl::LoadRun(d.path().string());
  EXPECT_EQ(run.scenario, "paper");
  EXPECT_EQ(run.settle_s, 2.5);
  EXPECT_EQ(run.h_d_m, 3.0);
  EXPECT_EQ(run.r_hc_m[2], 0.25);
  ASSERT_TRUE(run.limits.has_value());
  EXPECT_EQ(run.limits->tension_max_N, 200.0);
  EXPECT_EQ(run.limits->dcol_min, -2.0);
}

TEST(LoadRun, BadInputNamesTheFileAndWhatIsWrong) {
  TempDir d;
  EXPECT_NE(LoadError((d.path() / "none").string()).find("none: no such folder"), std::string::npos);
  EXPECT_NE(LoadError(d.path().string()).find("trajectory.csv: no such file"), std::string::npos);
  d.Write("trajectory.csv", "");
  EXPECT_NE(LoadError(d.path().string()).find("trajectory.csv: empty file"), std::string::npos);
  d.Write("trajectory.csv", "t,z\n");
  EXPECT_NE(LoadError(d.path().string()).find("trajectory.csv: no data rows"), std::string::npos);
  d.Write("trajectory.csv", "t,z\n0,1\n0.02,abc\n");
  EXPECT_NE(LoadError(d.path().string()).find("trajectory.csv: line 3: column 'z': 'abc' is not a number"),
            std::string::npos);
  d.Write("trajectory.csv", "t,z\n0,1\n0.02\n");
  EXPECT_NE(LoadError(d.path().string()).find("line 3: 1 fields, the header has 2"), std::string::npos);
  d.Write("trajectory.csv", "t,z,z\n0,1,2\n");
  EXPECT_NE(LoadError(d.path().string()).find("column 'z' appears twice"), std::string::npos);
  d.Write("trajectory.csv", "t,z\n0,1\n0,2\n");
  EXPECT_NE(LoadError(d.path().string()).find("t does not increase"), std::string::npos);
  d.Write("trajectory.csv", "t,z\n0,1\n");
  d.Write("summary.json", "{\"settle_s\": ");
  EXPECT_NE(LoadError(d.path().string()).find("summary.json: not valid JSON"), std::string::npos);
  d.Write("summary.json", R"({"settle_s": "4"})");
  EXPECT_NE(LoadError(d.path().string()).find("summary.json: 'settle_s' is not a number"),
            std::string::npos);
}

TEST(Report, DataKeepsTenDigitsAndNullsWhatIsNotApplicable) {
  TempDir d;
  d.Write("trajectory.csv", "t,z,x_d\n0,-1.234567891,nan\n0.02,12345.67891,inf\n");
  d.Write("summary.json", R"({"scenario":"a</script>b"})");
  const nlohmann::json j = nlohmann::json::parse(tl::ReportDataJson({tl::LoadRun(d.path().string())}));
  EXPECT_EQ(j["kind"], "run");
  ASSERT_EQ(j["runs"].size(), 1u);
  const nlohmann::json& cols = j["runs"][0]["columns"];
  EXPECT_EQ(cols["z"][0].get<double>(), -1.234567891);
  EXPECT_EQ(cols["z"][1].get<double>(), 12345.67891);
  EXPECT_TRUE(cols["x_d"][0].is_null());
  EXPECT_TRUE(cols["x_d"][1].is_null());
  EXPECT_EQ(j["runs"][0]["summary"]["scenario"], "a</script>b");
}

// A run built in memory: rows rows of the named columns, t = 0.02 i, others from fill.
template <typename Fill>
tl::RunData SyntheticRun(size_t rows, const std::vector<std::string>& names, Fill fill) {
  tl::RunData run;
  run.names = names;
  run.columns.assign(names.size(), std::vector<double>(rows));
  for (size_t i = 0; i < rows; ++i) {
    run.columns[0][i] = 0.02 * static_cast<double>(i);
    for (size_t c = 1; c < names.size(); ++c) run.columns[c][i] = fill(i, c);
  }
  return run;
}

TEST(Report, FrameRowsAreAllRowsWhenTheyFitElseUniformFromFirstToLast) {
  EXPECT_EQ(tl::ReportFrameRows(5, 46), (std::vector<size_t>{0, 1, 2, 3, 4}));
  EXPECT_EQ(tl::ReportFrameRows(tl::kReportMaxFrames, 46).size(), tl::kReportMaxFrames);
  for (size_t rows : {size_t{2001}, size_t{15001}, size_t{150001}, size_t{1234567}}) {
    const std::vector<size_t> f = tl::ReportFrameRows(rows, 46);
    ASSERT_LE(f.size(), tl::kReportMaxFrames) << rows;
    EXPECT_GE(f.size(), tl::kReportMaxFrames / 2) << rows;
    EXPECT_EQ(f.front(), 0u);
    EXPECT_EQ(f.back(), rows - 1) << rows;
    // Uniform: one stride between frames, the last gap no longer.
    const size_t stride = f[1] - f[0];
    for (size_t k = 1; k + 1 < f.size(); ++k) ASSERT_EQ(f[k] - f[k - 1], stride) << rows;
    EXPECT_LE(f.back() - f[f.size() - 2], stride);
  }
  // Many columns: fewer frames, so the values in them stay bounded; never fewer than 2.
  EXPECT_LE(tl::ReportFrameRows(100000, 500).size() * 500, tl::kReportMaxFrameValues);
  EXPECT_EQ(tl::ReportFrameRows(100000, 10000000).size(), 2u);
}

TEST(Report, DecimatedDataKeepsASingleRowSpikeAndMapsFramesToCsvRows) {
  // 100,000 rows of a slow sine with one spike at a row that is no frame.
  const size_t rows = 100000, spike = 31415;
  tl::RunData run = SyntheticRun(rows, {"t", "F"}, [](size_t i, size_t) {
    return i == spike ? 500.0 : std::sin(1e-4 * static_cast<double>(i));
  });
  const std::vector<size_t> frames = tl::ReportFrameRows(rows, 2);
  ASSERT_EQ(std::count(frames.begin(), frames.end(), spike), 0);
  const nlohmann::json j = nlohmann::json::parse(tl::ReportDataJson({run}))["runs"][0];
  EXPECT_EQ(j["rows_total"], rows);
  EXPECT_EQ(j["frame_rows"].get<std::vector<size_t>>(), frames);
  for (size_t k : {size_t{0}, size_t{7}, frames.size() - 1}) {
    // The values of frame k are the CSV row frames[k]'s (10 significant digits).
    EXPECT_NEAR(j["columns"]["F"][k].get<double>(), run.columns[1][frames[k]], 1e-9);
    EXPECT_NEAR(j["columns"]["t"][k].get<double>(), run.columns[0][frames[k]], 1e-9 * rows);
  }
  const std::vector<double> peak_t = j["peaks"]["F"]["t"], peak_v = j["peaks"]["F"]["v"];
  ASSERT_EQ(peak_t.size(), peak_v.size());
  const auto at = std::find(peak_v.begin(), peak_v.end(), 500.0);
  ASSERT_NE(at, peak_v.end()) << "the spike is not among the peaks";
  EXPECT_NEAR(peak_t[at - peak_v.begin()], 0.02 * spike, 1e-6);
  // Each bucket adds at most its minimum and maximum.
  EXPECT_LE(peak_t.size(), 2 * (tl::kReportMaxFrames / 4));
  EXPECT_FALSE(j["peaks"].contains("t"));
}

TEST(Report, DataOfAnyLengthStaysUnderItsBoundEvenForNoise) {
  // The worst case for size: 46 columns of full-width random numbers, 60,000 rows (a
  // 1,200 s run at 50 Hz; past 2,000 rows the frames and buckets no longer grow with the
  // length, so more rows only cost time). The page adds its 0.63 MB bundle: data under
  // 4.2 MB keeps the page under 5 MB.
  std::vector<std::string> names{"t"};
  for (int c = 1; c < 46; ++c) names.push_back(std::string("c").append(std::to_string(c)));
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const tl::RunData run = SyntheticRun(60000, names, [&](size_t, size_t) { return u(rng) * 1e-7; });
  const std::string data = tl::ReportDataJson({run});
  EXPECT_LT(data.size(), 4'200'000u);
  EXPECT_LT(tl::ReportHtml(data).size(), 5'000'000u);
}

TEST(Report, DataOfADivergedRunHasItsStop) {
  TempDir d;
  d.Write("trajectory.csv", "t,z\n0,1\n0.02,2\n");
  d.Write("summary.json",
          R"({"status":"diverged","reason":"non-finite state at t = 0.03 s","sim_time_s":0.03})");
  const tl::RunData run = tl::LoadRun(d.path().string());
  EXPECT_TRUE(run.diverged());
  EXPECT_EQ(run.stop_time_s(), 0.03);
  const nlohmann::json j = nlohmann::json::parse(tl::ReportDataJson({run}));
  EXPECT_EQ(j["runs"][0]["stop"]["t_s"].get<double>(), 0.03);
  EXPECT_EQ(j["runs"][0]["stop"]["reason"], "non-finite state at t = 0.03 s");
  d.Write("summary.json", R"({"status":"ok","reason":"completed","sim_time_s":0.02})");
  const tl::RunData ok = tl::LoadRun(d.path().string());
  EXPECT_FALSE(ok.diverged());
  EXPECT_TRUE(nlohmann::json::parse(tl::ReportDataJson({ok}))["runs"][0]["stop"].is_null());
}

TEST(LoadRun, DeckEstimateCountsOnlyWhenPresentFiniteAndNotACopyOfTheTruth) {
  TempDir d;
  // The header, then the rows given.
  const auto csv = [](const char* rows) {
    std::string text = "t,x_s,y_s,z_s,phi_s,theta_s,x_s_est,y_s_est,z_s_est,phi_s_est,theta_s_est\n";
    text += rows;
    return text;
  };
  d.Write("trajectory.csv", csv("0,1,2,3,4,5,nan,nan,nan,nan,nan\n0.02,1,2,3,4,5,1,2,3,4,5\n"));
  EXPECT_FALSE(tl::LoadRun(d.path().string()).has_deck_estimate()) << "a copy of the truth";
  d.Write("trajectory.csv", csv("0,1,2,3,4,5,nan,nan,nan,nan,nan\n"));
  EXPECT_FALSE(tl::LoadRun(d.path().string()).has_deck_estimate()) << "all nan";
  d.Write("trajectory.csv", csv("0,1,2,3,4,5,nan,nan,nan,nan,nan\n0.02,1,2,3,4,5,1.1,2,3,4,5\n"));
  EXPECT_TRUE(tl::LoadRun(d.path().string()).has_deck_estimate());
  d.Write("trajectory.csv", "t,x_s,x_s_est\n0,1,2\n");
  EXPECT_FALSE(tl::LoadRun(d.path().string()).has_deck_estimate()) << "columns missing";
}

TEST(Report, PageEmbedsTheDataWithoutClosingItsElement) {
  const std::string html = tl::ReportHtml(R"({"kind":"run","runs":[{"name":"a</script>"}]})");
  EXPECT_NE(html.find(R"({"kind":"run","runs":[{"name":"a<\/script>"}]})"), std::string::npos);
  EXPECT_EQ(html.find("<!--TL_DATA-->"), std::string::npos);
  EXPECT_NE(html.find("<script type=\"application/json\" id=\"tl-data\">"), std::string::npos);
  // The bundle is inside: three.js and uPlot are in the page, nothing is fetched.
  EXPECT_GT(html.size(), 200000u);
  EXPECT_EQ(html.find("<script src="), std::string::npos);
  EXPECT_EQ(html.find("<link rel=\"stylesheet\""), std::string::npos);
}

}  // namespace
