// `tetherland plot` and `tetherland report` on real runs, through the command line: the
// three figures are images of the expected size and not blank, the report stays small,
// bad input exits 2 with one line naming the file.
#include <png.h>

#include <chrono>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli_runner.h"
#include "temp_dir.h"
#include "tl/analysis/figures.h"

namespace fs = std::filesystem;

namespace {

using tl::testing::ExpectOneLine;
using tl::testing::ReadFile;
using tl::testing::RunCli;
using tl::testing::TempDir;

// A decoded PNG, 8-bit RGB.
struct Image {
  int width = 0, height = 0;
  std::vector<unsigned char> rgb;
};

bool DecodePng(const std::string& path, Image* img) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&png, path.c_str())) return false;
  png.format = PNG_FORMAT_RGB;
  img->width = static_cast<int>(png.width);
  img->height = static_cast<int>(png.height);
  img->rgb.resize(PNG_IMAGE_SIZE(png));
  return png_image_finish_read(&png, nullptr, img->rgb.data(), 0, nullptr) != 0;
}

// One `paper` run shared by the tests of this file.
class PaperRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    const auto r = RunCli({"run", "paper", "--out", Out()}, dir_->path());
    ASSERT_EQ(r.rc, 0) << r.err;
  }
  static void TearDownTestSuite() { delete dir_; }
  static std::string Out() { return (dir_->path() / "paper").string(); }
  static TempDir* dir_;
};
TempDir* PaperRun::dir_ = nullptr;

TEST_F(PaperRun, PlotWritesThreeNonBlankPngsOfTheExpectedSizeInUnderASecond) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = RunCli({"plot", Out()}, dir_->path());
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_LT(wall_s, 1.0) << "plotting 20 s of the paper case must take under a second";
  const std::pair<const char*, tl::FigureSize> figures[] = {{"fig4_states", tl::Fig4Size()},
                                                            {"fig5_inputs", tl::Fig5Size()},
                                                            {"tracking_errors", tl::TrackingErrorsSize()}};
  for (const auto& [stem, size] : figures) {
    const std::string path = Out() + "/" + stem + ".png";
    Image img;
    ASSERT_TRUE(DecodePng(path, &img)) << path << " is not a PNG";
    EXPECT_EQ(img.width, size.width_px) << path;
    EXPECT_EQ(img.height, size.height_px) << path;
    // Not blank: a white page with a fair share of ink in several colours.
    size_t ink = 0;
    std::set<int> colours;
    for (size_t k = 0; k + 2 < img.rgb.size(); k += 3) {
      const int r8 = img.rgb[k], g8 = img.rgb[k + 1], b8 = img.rgb[k + 2];
      if (r8 + g8 + b8 < 3 * 200) ++ink;
      colours.insert((r8 >> 4) << 8 | (g8 >> 4) << 4 | (b8 >> 4));
    }
    const double ink_fraction = static_cast<double>(ink) / (img.width * img.height);
    EXPECT_GT(ink_fraction, 0.01) << path;
    EXPECT_LT(ink_fraction, 0.5) << path;
    EXPECT_GE(colours.size(), 20u) << path;
    EXPECT_FALSE(fs::exists(path + ".partial"));
  }
}

TEST_F(PaperRun, PlotWritesSvgAndPdf) {
  ASSERT_EQ(RunCli({"plot", Out(), "--format", "svg"}, dir_->path()).rc, 0);
  ASSERT_EQ(RunCli({"plot", Out(), "--format", "pdf"}, dir_->path()).rc, 0);
  for (const char* stem : {"fig4_states", "fig5_inputs", "tracking_errors"}) {
    const std::string svg = ReadFile(Out() + "/" + stem + ".svg");
    EXPECT_NE(svg.find("<svg"), std::string::npos) << stem;
    EXPECT_GT(svg.size(), 20000u) << stem;
    const std::string pdf = ReadFile(Out() + "/" + stem + ".pdf");
    EXPECT_EQ(pdf.substr(0, 5), "%PDF-") << stem;
    EXPECT_GT(pdf.size(), 10000u) << stem;
  }
}

TEST_F(PaperRun, ReportIsOneSelfContainedFile) {
  const auto r = RunCli({"report", Out()}, dir_->path());
  ASSERT_EQ(r.rc, 0) << r.err;
  const std::string html = ReadFile(Out() + "/report.html");
  EXPECT_EQ(html.substr(0, 15), "<!doctype html>");
  EXPECT_NE(html.find("\"kind\":\"run\""), std::string::npos);
  EXPECT_EQ(html.find("src=\"http"), std::string::npos);
  EXPECT_FALSE(fs::exists(Out() + "/report.html.partial"));
}

TEST(Report, SixtySecondsAtFiftyHertzStaysUnderFiveMegabytes) {
  TempDir d;
  const std::string out = (d.path() / "r60").string();
  ASSERT_EQ(RunCli({"run", "paper", "--set", "sim.duration_s=60", "--out", out}, d.path()).rc, 0);
  ASSERT_EQ(RunCli({"report", out}, d.path()).rc, 0);
  const auto bytes = fs::file_size(out + "/report.html");
  EXPECT_LT(bytes, 5'000'000u);
  EXPECT_GT(bytes, 1'000'000u);  // 3001 rows of 29 columns are in it
}

TEST(PlotAndReport, BadInputExitsTwoWithOneLineNamingTheFile) {
  TempDir d;
  struct Case {
    std::vector<std::string> args;
    std::string message;
  };
  d.Write("bad/trajectory.csv", "t,z\n0,1\n0.02,x\n");
  d.Write("empty/.keep", "");
  const std::string base = d.path().string();
  const std::vector<Case> cases = {
      {{"plot", base + "/missing"}, "missing: no such folder"},
      {{"report", base + "/missing"}, "missing: no such folder"},
      {{"plot", base + "/empty"}, "empty/trajectory.csv: no such file"},
      {{"report", base + "/empty"}, "empty/trajectory.csv: no such file"},
      {{"plot", base + "/bad"}, "bad/trajectory.csv: line 3: column 'z': 'x' is not a number"},
      {{"report", base + "/bad"}, "bad/trajectory.csv: line 3"},
      {{"plot", base + "/bad", "--format", "gif"}, "--format: 'gif' is not png, svg or pdf"},
  };
  for (const Case& c : cases) {
    const auto r = RunCli(c.args, d.path());
    EXPECT_EQ(r.rc, 2) << c.args[0] << " " << c.args[1];
    EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
    ExpectOneLine(r.err);
  }
  // A CSV without the columns the figures draw: the missing one is named.
  d.Write("few/trajectory.csv", "t,z\n0,1\n0.02,2\n");
  const auto r = RunCli({"plot", base + "/few"}, d.path());
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("few/trajectory.csv: no column 'x_s'"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(base + "/few/fig4_states.png"));
  // An output PLplot cannot open (a folder where its temporary file goes; chmod does not
  // stop root): one line, exit 2, instead of PLplot's own exit.
  ASSERT_EQ(RunCli({"run", "paper", "--set", "sim.duration_s=1", "--out", base + "/blocked"}, d.path()).rc, 0);
  fs::create_directories(base + "/blocked/fig4_states.png.partial");
  const auto w = RunCli({"plot", base + "/blocked"}, d.path());
  EXPECT_EQ(w.rc, 2);
  EXPECT_NE(w.err.find("fig4_states.png: cannot write"), std::string::npos) << w.err;
  ExpectOneLine(w.err);
}

}  // namespace
