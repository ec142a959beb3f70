// The analysis loader (trajectory.csv by column name, summary.json) and the report's data
// and page: what is read, what is refused and how the error names the file.
#include <cmath>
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
