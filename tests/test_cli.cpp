// The tetherland command line, run as a subprocess: exit codes, the one-line error on
// stderr, the output files of a run and the cleanup of stale results after bad input.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli_runner.h"
#include "temp_dir.h"
#include <nlohmann/json.hpp>

#include "tl/config/scenario.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// The contract's trajectory.csv columns, in order.
const std::vector<std::string> kColumns = {
    "t",   "x",   "y",   "z",   "phi", "theta", "psi", "u",   "v",   "w",       "p",     "q",
    "r",   "r_fb", "a",  "b",   "dcol", "dped", "F",   "x_d", "y_d", "z_d",     "x_s",   "y_s",
    "z_s", "phi_s", "theta_s", "psi_s", "hlc_residual"};

using tl::testing::TempDir;
using tl::testing::CliResult;
using tl::testing::ExpectOneLine;
using tl::testing::CountLines;
using tl::testing::ReadFile;
using tl::testing::RunCli;

std::vector<std::string> Split(const std::string& s, char sep) {
  std::vector<std::string> parts;
  std::string cur;
  std::istringstream in(s);
  while (std::getline(in, cur, sep)) parts.push_back(cur);
  if (!s.empty() && s.back() == sep) parts.emplace_back();
  return parts;
}

std::vector<std::string> Lines(const std::string& s) {
  std::vector<std::string> lines;
  std::istringstream in(s);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

bool Contains(const std::string& s, const std::string& sub) { return s.find(sub) != std::string::npos; }

constexpr const char* kCsvHeader = "t,a,b,dcol,dped,F\n";

// A short closed-loop scenario that runs in milliseconds.
const std::string kShortYaml =
    "sim:\n  duration_s: 0.5\n  dt_s: 0.01\nship:\n  kind: static\nmetrics:\n  settle_s: 0.1\n";

// Hover trim of the default helicopter (m 69, Zcol 10.6, Ncol 4.5, Nped -103, g 9.81)
// with the cable pulling F = 50 N straight down.
struct Trim {
  double a = 0, b = 0, dcol, dped, F = 50;
  Trim() {
    dcol = -(9.81 + 50.0 / 69.0) / 10.6;
    dped = -4.5 * dcol / -103.0;
  }
};

std::string Num(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

std::string TrimRow(double t, double F) {
  const Trim u;
  return Num(t) + "," + Num(u.a) + "," + Num(u.b) + "," + Num(u.dcol) + "," + Num(u.dped) + "," + Num(F) + "\n";
}

// Checks a trajectory.csv: the contract's columns in order, rows of as many numbers.
// Returns the rows (parsed) keyed by column index.
std::vector<std::vector<double>> CheckTrajectory(const fs::path& file, std::vector<std::string>* header_out) {
  const std::vector<std::string> lines = Lines(ReadFile(file));
  EXPECT_GE(lines.size(), 2u) << file;
  if (lines.empty()) return {};
  const std::vector<std::string> header = Split(lines[0], ',');
  size_t next = 0;
  for (const std::string& want : kColumns) {
    size_t i = next;
    while (i < header.size() && header[i] != want) ++i;
    EXPECT_LT(i, header.size()) << "column '" << want << "' missing or out of order in: " << lines[0];
    if (i < header.size()) next = i + 1;
  }
  std::vector<std::vector<double>> rows;
  for (size_t l = 1; l < lines.size(); ++l) {
    const std::vector<std::string> cells = Split(lines[l], ',');
    EXPECT_EQ(cells.size(), header.size()) << "line " << l + 1 << ": " << lines[l];
    std::vector<double> row;
    for (const std::string& c : cells) {
      char* end = nullptr;
      const double v = std::strtod(c.c_str(), &end);
      EXPECT_TRUE(!c.empty() && *end == '\0') << "line " << l + 1 << ": not a number '" << c << "'";
      row.push_back(v);
    }
    rows.push_back(row);
  }
  if (header_out != nullptr) *header_out = header;
  return rows;
}

size_t Col(const std::vector<std::string>& header, const std::string& name) {
  for (size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return i;
  }
  ADD_FAILURE() << "no column " << name;
  return 0;
}

// Checks a summary.json against the contract's keys; returns it.
json CheckSummary(const fs::path& file) {
  json j;
  try {
    j = json::parse(ReadFile(file));
  } catch (const std::exception& e) {
    ADD_FAILURE() << file << ": not JSON: " << e.what();
    return j;
  }
  EXPECT_TRUE(j.contains("status") && j["status"].is_string());
  if (j.contains("status")) {
    EXPECT_TRUE(j["status"] == "ok" || j["status"] == "diverged") << j["status"];
  }
  EXPECT_TRUE(j.contains("reason") && j["reason"].is_string());
  for (const char* k : {"sim_time_s", "wall_time_s", "real_time_factor", "max_abs_x_rel_m", "max_abs_y_rel_m",
                        "max_abs_z_err_m"}) {
    EXPECT_TRUE(j.contains(k) && j[k].is_number()) << "summary key " << k;
  }
  EXPECT_TRUE(j.contains("max_abs_att_err_deg") && j["max_abs_att_err_deg"].is_object());
  for (const char* k : {"phi", "theta", "psi"}) {
    EXPECT_TRUE(j["max_abs_att_err_deg"].contains(k) && j["max_abs_att_err_deg"][k].is_number())
        << "max_abs_att_err_deg." << k;
  }
  EXPECT_TRUE(j.contains("inputs") && j["inputs"].is_object());
  for (const char* in : {"a", "b", "dcol", "dped", "F"}) {
    const bool has = j["inputs"].contains(in);
    EXPECT_TRUE(has) << "inputs." << in;
    if (!has) continue;
    const json& m = j["inputs"][in];
    EXPECT_TRUE(m.contains("min") && m["min"].is_number()) << "inputs." << in << ".min";
    EXPECT_TRUE(m.contains("max") && m["max"].is_number()) << "inputs." << in << ".max";
    if (m.contains("min") && m.contains("max")) {
      EXPECT_LE(m["min"].get<double>(), m["max"].get<double>()) << in;
    }
  }
  EXPECT_TRUE(j.contains("hlc") && j["hlc"].is_object());
  for (const char* k : {"solves", "failures", "max_residual", "max_iterations"}) {
    EXPECT_TRUE(j["hlc"].contains(k) && j["hlc"][k].is_number()) << "hlc." << k;
  }
  EXPECT_TRUE(j.contains("saturations"));
  EXPECT_TRUE(j.contains("negative_tension_clamps") && j["negative_tension_clamps"].is_number_integer());
  return j;
}

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    cwd_ = dir_.path() / "cwd";
    fs::create_directories(cwd_);
  }
  CliResult Run(const std::vector<std::string>& args) { return RunCli(args, cwd_); }
  TempDir dir_;
  fs::path cwd_;
};

}  // namespace

// ---------------------------------------------------------------- scenarios

TEST_F(Cli, ScenariosListsTheBuiltins) {
  const CliResult r = Run({"scenarios"});
  EXPECT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(r.err, "");
  bool paper = false, literal = false;
  for (const std::string& line : Lines(r.out)) {
    std::istringstream in(line);
    std::string first;
    in >> first;
    paper = paper || first == "paper";
    literal = literal || first == "paper-literal";
  }
  EXPECT_TRUE(paper) << r.out;
  EXPECT_TRUE(literal) << r.out;
}

TEST_F(Cli, ScenariosShowPrintsTheYaml) {
  const CliResult r = Run({"scenarios", "--show", "paper-literal"});
  EXPECT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(r.out, ReadFile(fs::path(TL_SOURCE_DIR) / "scenarios" / "paper-literal.yaml"));
  const CliResult bad = Run({"scenarios", "--show", "nosuch"});
  EXPECT_EQ(bad.rc, 2);
  ExpectOneLine(bad.err);
  EXPECT_TRUE(Contains(bad.err, "nosuch")) << bad.err;
}

// ---------------------------------------------------------------- good runs

TEST_F(Cli, RunBuiltinWritesTrajectoryAndSummary) {
  const fs::path out = dir_.path() / "res";
  const CliResult r = Run({"run", "paper", "--out", out.string()});
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(r.err, "");
  // A short human summary.
  EXPECT_GE(CountLines(r.out), 1);
  EXPECT_LE(CountLines(r.out), 12) << r.out;
  EXPECT_TRUE(Contains(r.out, "paper")) << r.out;

  std::vector<std::string> header;
  const auto rows = CheckTrajectory(out / "trajectory.csv", &header);
  // One row per output period, both ends included.
  const tl::Scenario paper = tl::LoadScenario("paper");
  const double period = paper.output_every * paper.sim.dt_s;
  ASSERT_EQ(rows.size(), static_cast<size_t>(paper.steps / paper.output_every + 1));
  EXPECT_EQ(rows.front()[0], 0.0);
  EXPECT_NEAR(rows.back()[0], paper.sim.duration_s, 1e-9);
  for (size_t i = 1; i < rows.size(); ++i) ASSERT_NEAR(rows[i][0] - rows[i - 1][0], period, 1e-9);
  for (const auto& row : rows) {
    for (double v : row) ASSERT_TRUE(std::isfinite(v));  // closed loop: every column applies
  }

  const json j = CheckSummary(out / "summary.json");
  EXPECT_EQ(j.value("status", ""), "ok");
  EXPECT_DOUBLE_EQ(j.value("sim_time_s", 0.0), paper.sim.duration_s);
  EXPECT_GT(j.value("real_time_factor", 0.0), 0.0);
  EXPECT_GT(j["hlc"].value("solves", 0), 0);
  // Results only: no temporary files left in the folder.
  for (const auto& e : fs::directory_iterator(out)) {
    const std::string name = e.path().filename().string();
    EXPECT_TRUE(name == "trajectory.csv" || name == "summary.json") << "unexpected file " << name;
  }
}

// Issue 4: a measured run adds the estimated deck pose, the raw cable measurements and the
// estimation block to the contract.
TEST_F(Cli, RunPaperMeasuredWritesTheEstimationColumnsAndKeys) {
  const fs::path out = dir_.path() / "res";
  const CliResult r = Run({"run", "paper-measured", "--out", out.string()});
  ASSERT_EQ(r.rc, 0) << r.err;
  std::vector<std::string> header;
  const auto rows = CheckTrajectory(out / "trajectory.csv", &header);
  ASSERT_GT(rows.size(), 100u);
  for (const char* c : {"x_s_est", "y_s_est", "z_s_est", "phi_s_est", "theta_s_est", "alpha", "beta",
                        "alpha_s", "beta_s", "cable_length"}) {
    const size_t i = Col(header, c);
    // Raw samples may be missing only before the first one arrives (t < 0.1 s).
    for (const auto& row : rows) {
      if (row[0] >= 0.1) {
        ASSERT_TRUE(std::isfinite(row[i])) << c << " at t = " << row[0];
      }
    }
  }
  // The estimate follows the deck: within 1 deg of the true roll after 4 s.
  const size_t phi = Col(header, "phi_s"), phi_est = Col(header, "phi_s_est");
  for (const auto& row : rows) {
    if (row[0] >= 4.0) {
      ASSERT_NEAR(row[phi_est], row[phi], 1.0 * 3.14159265358979323846 / 180.0) << row[0];
    }
  }
  const json j = CheckSummary(out / "summary.json");
  EXPECT_EQ(j.value("status", ""), "ok");
  ASSERT_TRUE(j.contains("estimation") && j["estimation"].is_object());
  const json& e = j["estimation"];
  for (const char* k : {"deck_pos_rms_m", "deck_pos_max_m", "dropouts", "degenerate"}) {
    EXPECT_TRUE(e.contains(k) && e[k].is_number()) << "estimation." << k;
  }
  for (const char* k : {"deck_att_rms_deg", "deck_att_max_deg"}) {
    for (const char* a : {"phi", "theta"}) {
      EXPECT_TRUE(e.contains(k) && e[k].contains(a) && e[k][a].is_number()) << "estimation." << k << "." << a;
    }
  }
  EXPECT_TRUE(e["dropouts"].is_number_integer());
  EXPECT_TRUE(e["degenerate"].is_number_integer());
  EXPECT_EQ(j["sensing"].value("mode", ""), "measured");
}

TEST_F(Cli, RunWithoutScenarioIsPaperInOutPaper) {
  const CliResult r = Run({"run"});
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_TRUE(fs::exists(cwd_ / "out" / "paper" / "trajectory.csv"));
  const json j = CheckSummary(cwd_ / "out" / "paper" / "summary.json");
  if (j.contains("scenario")) {
    EXPECT_EQ(j["scenario"], "paper");
  }
}

TEST_F(Cli, RunYamlFileDefaultsToOutStem) {
  dir_.Write("cwd/short.yaml", kShortYaml);
  const CliResult r = Run({"run", "short.yaml"});
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_TRUE(fs::exists(cwd_ / "out" / "short" / "trajectory.csv"));
  const json j = CheckSummary(cwd_ / "out" / "short" / "summary.json");
  EXPECT_EQ(j.value("status", ""), "ok");
  EXPECT_DOUBLE_EQ(j.value("sim_time_s", 0.0), 0.5);
}

TEST_F(Cli, DivergedRunExitsZeroAndSaysDiverged) {
  // Open loop, collective far from trim: the helicopter climbs away from the anchor.
  dir_.Write("d/up.csv", std::string(kCsvHeader) + "0,0,0,-5,0,0\n");
  const std::string yaml = dir_.Write(
      "d/up.yaml", "sim:\n  duration_s: 3\n  max_excursion_m: 4\nship:\n  kind: static\n"
                   "open_loop:\n  inputs_csv: up.csv\nmetrics:\n  settle_s: 0\n");
  const fs::path out = dir_.path() / "res";
  const CliResult r = Run({"run", yaml, "--out", out.string()});
  ASSERT_EQ(r.rc, 0) << r.err;
  const json j = CheckSummary(out / "summary.json");
  EXPECT_EQ(j.value("status", ""), "diverged");
  EXPECT_TRUE(Contains(j.value("reason", ""), "excursion")) << j.value("reason", "");
  EXPECT_LT(j.value("sim_time_s", 99.0), 3.0);
  EXPECT_TRUE(fs::exists(out / "trajectory.csv"));
}

TEST_F(Cli, OpenLoopRunReplaysTheCsv) {
  const Trim trim;
  // Scenario in a subfolder, CSV path relative to it, run from another folder.
  dir_.Write("sc/trim.csv", std::string(kCsvHeader) + TrimRow(0.0, 50.0) + TrimRow(0.5, 60.0) +
                                TrimRow(0.7, 50.0));
  dir_.Write("sc/hover.yaml",
             "sim:\n  duration_s: 1\n  dt_s: 0.01\nship:\n  kind: static\n"
             "open_loop:\n  inputs_csv: trim.csv\noutput:\n  rate_hz: 100\nmetrics:\n  settle_s: 0\n");
  const fs::path out = dir_.path() / "res";
  const CliResult r = RunCli({"run", "../sc/hover.yaml", "--out", out.string()}, cwd_);
  ASSERT_EQ(r.rc, 0) << r.err;
  std::vector<std::string> header;
  const auto rows = CheckTrajectory(out / "trajectory.csv", &header);
  ASSERT_EQ(rows.size(), 101u);
  const size_t t = Col(header, "t"), z = Col(header, "z"), F = Col(header, "F"), dcol = Col(header, "dcol"),
               x_d = Col(header, "x_d");
  for (const auto& row : rows) {
    // trajectory.csv carries 10 significant digits: half a unit of the 10th is 5e-10.
    EXPECT_NEAR(row[dcol], trim.dcol, 5e-10 * std::abs(trim.dcol));
    const double want_F = row[t] >= 0.5 - 1e-9 && row[t] < 0.7 - 1e-9 ? 60.0 : 50.0;
    EXPECT_EQ(row[F], want_F) << "t = " << row[t];
    EXPECT_TRUE(std::isnan(row[x_d]));  // no controller, no set-point
  }
  EXPECT_NEAR(rows.front()[z], -2.0, 1e-12);
  EXPECT_NEAR(rows[50][z], -2.0, 1e-9);  // trim held until t = 0.5
  EXPECT_GT(rows.back()[z], -2.0 + 1e-4);  // the extra 10 N for 0.2 s pulled it down
  const json j = CheckSummary(out / "summary.json");
  EXPECT_EQ(j.value("status", ""), "ok");
  EXPECT_EQ(j["hlc"].value("solves", -1), 0);
  EXPECT_EQ(j.value("negative_tension_clamps", -1), 0);
  EXPECT_EQ(j["inputs"]["F"].value("max", 0.0), 60.0);
  EXPECT_EQ(j["inputs"]["F"].value("min", 0.0), 50.0);
}

TEST_F(Cli, OpenLoopNegativeTensionIsCountedInTheSummary) {
  dir_.Write("sc/neg.csv", std::string(kCsvHeader) + TrimRow(0.0, 50.0) + TrimRow(0.3, -5.0) + TrimRow(0.4, 50.0));
  const std::string yaml = dir_.Write(
      "sc/neg.yaml", "sim:\n  duration_s: 1\nship:\n  kind: static\nopen_loop:\n  inputs_csv: neg.csv\n"
                     "metrics:\n  settle_s: 0\n");
  const fs::path out = dir_.path() / "res";
  const CliResult r = Run({"run", yaml, "--out", out.string()});
  ASSERT_EQ(r.rc, 0) << r.err;
  const json j = CheckSummary(out / "summary.json");
  EXPECT_EQ(j.value("negative_tension_clamps", -1), 1);
}

// ---------------------------------------------------------------- bad input

namespace {

// Every file under dir with its bytes: a refused run must leave the folder as it was.
std::map<std::string, std::string> Snapshot(const fs::path& dir) {
  std::map<std::string, std::string> files;
  if (!fs::exists(dir)) return files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.is_regular_file()) files[fs::relative(e.path(), dir).string()] = ReadFile(e.path());
  }
  return files;
}

struct BadCase {
  std::string what;                  // for the trace
  std::string yaml;                  // scenario text (written to bad.yaml) unless empty
  std::string csv;                   // text of in.csv beside it, when non-empty
  std::vector<std::string> needles;  // stderr must contain each; "@" is the scenario path,
                                     // "%" the CSV path
};

class CliBad : public Cli {
 protected:
  // A good run into out_, then the bad one into the same folder.
  void Check(const BadCase& c, std::string scenario_arg = "") {
    SCOPED_TRACE(c.what);
    const std::string good = dir_.Write("good.yaml", kShortYaml);
    const CliResult g = Run({"run", good, "--out", out_.string()});
    ASSERT_EQ(g.rc, 0) << g.err;
    ASSERT_TRUE(fs::exists(out_ / "summary.json"));
    const auto before = Snapshot(out_);

    const std::string csv = (dir_.path() / "in.csv").string();
    fs::remove(csv);
    if (!c.csv.empty()) dir_.Write("in.csv", c.csv);
    if (scenario_arg.empty()) scenario_arg = dir_.Write("bad.yaml", c.yaml);
    const CliResult r = Run({"run", scenario_arg, "--out", out_.string()});
    EXPECT_EQ(r.rc, 2) << "stdout:\n" << r.out << "stderr:\n" << r.err;
    ExpectOneLine(r.err);
    for (std::string n : c.needles) {
      for (size_t p; (p = n.find('@')) != std::string::npos;) n.replace(p, 1, scenario_arg);
      for (size_t p; (p = n.find('%')) != std::string::npos;) n.replace(p, 1, csv);
      EXPECT_TRUE(Contains(r.err, n)) << "stderr must contain '" << n << "': " << r.err;
    }
    EXPECT_EQ(Snapshot(out_), before) << "a refused run changed the output folder";
  }
  fs::path out_ = dir_.path() / "res";
};

const std::string kOpenLoop = "ship:\n  kind: static\nopen_loop:\n  inputs_csv: in.csv\n";

}  // namespace

TEST_F(CliBad, UnknownKeys) {
  Check({"top level", "sim:\n  duration_s: 1\nfoo: 1\n", "", {"@:3:", "foo", "unknown key"}});
  Check({"nested", "sim:\n  duration_s: 1\n  dt: 0.01\n", "", {"@:3:", "sim.dt:", "unknown key"}});
  Check({"two levels", "controller:\n  limits:\n    foo: 1\n", "", {"@:3:", "controller.limits.foo", "unknown key"}});
}

TEST_F(CliBad, WrongTypes) {
  Check({"string for number", "sim:\n  duration_s: abc\n", "", {"@:2:", "sim.duration_s", "expected a number"}});
  Check({"scalar for 3-list", "initial:\n  position_m: 3\n", "", {"@:2:", "initial.position_m", "list of 3"}});
  Check({"2-list for 3-list", "initial:\n  euler_rad: [0, 1]\n", "", {"@:2:", "initial.euler_rad", "list of 3"}});
  Check({"map for scalar", "sim:\n  dt_s: {a: 1}\n", "", {"@:2:", "sim.dt_s", "expected a number"}});
}

TEST_F(CliBad, OutOfRange) {
  Check({"negative duration", "sim:\n  duration_s: -1\n", "", {"@:2:", "sim.duration_s", "out of range"}});
  Check({"zero dt", "sim:\n  dt_s: 0\n", "", {"@:2:", "sim.dt_s", "out of range"}});
  Check({"negative settle", "metrics:\n  settle_s: -1\n", "", {"@:2:", "metrics.settle_s", "out of range"}});
  Check({"ship kind", "ship:\n  kind: boat\n", "", {"@:2:", "ship.kind", "boat"}});
  Check({"hlc", "controller:\n  hlc: magic\n", "", {"@:2:", "controller.hlc", "magic"}});
}

TEST_F(CliBad, PeriodNotAMultipleOfDt) {
  Check({"hlc period", "controller:\n  dt_hlc_s: 0.015\n", "", {"@", "controller.dt_hlc_s", "multiple"}});
  Check({"output rate", "output:\n  rate_hz: 30\n", "", {"@", "output.rate_hz", "multiple"}});
}

TEST_F(CliBad, MalformedYaml) {
  Check({"unclosed list", "sim:\n  duration_s: [1, 2\n", "", {"@", "malformed YAML"}});
}

TEST_F(CliBad, MissingScenarioFile) {
  Check({"missing file", "", "", {"@", "no such scenario file"}}, (dir_.path() / "nope.yaml").string());
}

TEST_F(CliBad, MissingInputsCsv) { Check({"missing csv", kOpenLoop, "", {"%", "cannot open"}}); }

TEST_F(CliBad, CsvWrongHeader) {
  Check({"header", kOpenLoop, "t,a,b,c,d,F\n0,0,0,-1,0,50\n", {"%:1:", "header"}});
}

TEST_F(CliBad, CsvNonNumericCell) {
  Check({"cell", kOpenLoop, std::string(kCsvHeader) + "0,0,0,-1,0,50\n0.2,0,0,-1,zz,50\n", {"%:3:", "zz"}});
}

TEST_F(CliBad, CsvShortRow) {
  Check({"short row", kOpenLoop, std::string(kCsvHeader) + "0,0,0,-1,0\n", {"%:2:", "6 comma-separated"}});
}

TEST_F(CliBad, CsvNonIncreasingTime) {
  Check({"time", kOpenLoop, std::string(kCsvHeader) + "0.1,0,0,-1,0,50\n0.1,0,0,-1,0,50\n", {"%:3:", "increase"}});
}

TEST_F(Cli, OutFolderThatIsAFileIsBadInput) {
  const std::string file = dir_.Write("plain", "x");
  const CliResult r = Run({"run", "paper", "--out", file});
  EXPECT_EQ(r.rc, 2);
  ExpectOneLine(r.err);
  EXPECT_TRUE(Contains(r.err, file)) << r.err;
}

// A refused run leaves the last good results of that scenario as they were (before issue
// 9 a typo in --set deleted them).
TEST_F(Cli, BadRunLeavesTheDefaultFolderAsItWas) {
  dir_.Write("cwd/case.yaml", "name: renamed\n" + kShortYaml);
  const CliResult g = Run({"run", "case.yaml"});
  ASSERT_EQ(g.rc, 0) << g.err;
  const auto before = Snapshot(cwd_ / "out");
  ASSERT_TRUE(before.count("case/summary.json"));
  dir_.Write("cwd/case.yaml", "name: renamed\nsim:\n  duration_s: -1\n");
  const CliResult b = Run({"run", "case.yaml"});
  EXPECT_EQ(b.rc, 2);
  ExpectOneLine(b.err);
  EXPECT_EQ(Snapshot(cwd_ / "out"), before);
  const CliResult t = Run({"run", "case.yaml", "--set", "sim.dt=0.01"});
  EXPECT_EQ(t.rc, 2);
  EXPECT_EQ(Snapshot(cwd_ / "out"), before);
}

// Gap: a command-line error (CLI11) prints two lines on stderr (the error, then
// "Run with --help for more information.").
TEST_F(Cli, BadCommandLineIsOneLineAndExitTwo) {
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"run", "paper", "--bogus"}, std::vector<std::string>{"run", "paper", "extra"},
        std::vector<std::string>{"run", "--out"}, std::vector<std::string>{"frobnicate"}}) {
    std::string joined;
    for (const auto& a : args) joined += a + " ";
    SCOPED_TRACE(joined);
    const CliResult r = Run(args);
    EXPECT_EQ(r.rc, 2);
    ExpectOneLine(r.err);
  }
}

TEST_F(Cli, SetOverridesAKeyAndABadOneIsBadInput) {
  const std::string yaml = dir_.Write("short.yaml", kShortYaml);
  const fs::path out = dir_.path() / "res";
  const CliResult g = Run({"run", yaml, "--out", out.string(), "--set", "sim.duration_s=0.3"});
  ASSERT_EQ(g.rc, 0) << g.err;
  const json j = CheckSummary(out / "summary.json");
  EXPECT_DOUBLE_EQ(j.value("sim_time_s", 0.0), 0.3);
  for (const std::string set : {"sim.dt=0.01", "sim.duration_s=-1", "sim.duration_s"}) {
    SCOPED_TRACE("--set " + set);
    const auto before = Snapshot(out);
    ASSERT_TRUE(before.count("summary.json"));
    const CliResult b = Run({"run", yaml, "--out", out.string(), "--set", set});
    EXPECT_EQ(b.rc, 2) << b.err;
    ExpectOneLine(b.err);
    EXPECT_TRUE(Contains(b.err, set.substr(0, set.find('=')))) << b.err;
    EXPECT_EQ(Snapshot(out), before) << "a refused run changed the output folder";
    ASSERT_EQ(Run({"run", yaml, "--out", out.string()}).rc, 0);
  }
}

// ---------------------------------------------------------------- issue 9: hardening

TEST_F(Cli, ShowOfAnUnknownBuiltinListsTheBuiltins) {
  const CliResult r = Run({"scenarios", "--show", "papr"});
  EXPECT_EQ(r.rc, 2);
  ExpectOneLine(r.err);
  EXPECT_TRUE(Contains(r.err, "paper, paper-literal")) << r.err;
}

TEST_F(Cli, AFolderAsTheScenarioIsBadInput) {
  fs::create_directories(cwd_ / "scenarios");
  const CliResult r = Run({"run", "scenarios/"});
  EXPECT_EQ(r.rc, 2) << r.out;
  ExpectOneLine(r.err);
  EXPECT_TRUE(Contains(r.err, "is a folder")) << r.err;
  EXPECT_FALSE(fs::exists(cwd_ / "out"));
}

TEST_F(Cli, ASequenceAsAKeyIsOneLineAndExitTwoNotAnAbort) {
  for (const std::string& yaml : {std::string("[a, b]: 1\n"), std::string("sim:\n  {a: 1}: 2\n"), std::string("~: 1\n")}) {
    SCOPED_TRACE(yaml);
    const CliResult r = Run({"run", dir_.Write("k.yaml", yaml)});
    EXPECT_EQ(r.rc, 2);
    ExpectOneLine(r.err);
    EXPECT_TRUE(Contains(r.err, "a key must be a plain name")) << r.err;
  }
}

TEST_F(Cli, AnEmptyScenarioFileRunsThePapersCase) {
  const fs::path a = dir_.path() / "a", b = dir_.path() / "b";
  ASSERT_EQ(Run({"run", dir_.Write("empty.yaml", "# nothing\n"), "--out", a.string()}).rc, 0);
  ASSERT_EQ(Run({"run", "paper", "--out", b.string()}).rc, 0);
  EXPECT_EQ(ReadFile(a / "trajectory.csv"), ReadFile(b / "trajectory.csv"));
}

TEST_F(Cli, WarningsArePrintedAndInTheSummary) {
  const fs::path out = dir_.path() / "res";
  const std::string yaml = dir_.Write("w.yaml", kShortYaml + "sensing:\n  gnss_position:\n    sigma_m: 0.5\n");
  const CliResult r = Run({"run", yaml, "--out", out.string()});
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_TRUE(Contains(r.err, "warning: " + yaml + ":")) << r.err;
  EXPECT_TRUE(Contains(r.err, "sensing.gnss_position.sigma_m: has no effect with sensing.mode truth")) << r.err;
  const json j = json::parse(ReadFile(out / "summary.json"));
  ASSERT_TRUE(j["warnings"].is_array());
  EXPECT_EQ(j["warnings"].size(), 1u);
}

TEST_F(Cli, ARunReplacesEveryEarlierOutputOfTheFolder) {
  const fs::path out = dir_.path() / "res";
  for (const char* stale : {"fig4_states.png", "fig5_inputs.svg", "tracking_errors.pdf", "report.html"}) {
    dir_.Write(std::string("res/") + stale, "old");
  }
  dir_.Write("res/notes.txt", "mine");
  ASSERT_EQ(Run({"run", dir_.Write("s.yaml", kShortYaml), "--out", out.string()}).rc, 0);
  const auto after = Snapshot(out);
  std::vector<std::string> names;
  for (const auto& [name, bytes] : after) names.push_back(name);
  EXPECT_EQ(names, (std::vector<std::string>{"notes.txt", "summary.json", "trajectory.csv"}));
}

TEST_F(Cli, ResultsAppearTogetherOrNotAtAll) {
  const std::string yaml = dir_.Write("s.yaml", kShortYaml);
  // summary.json cannot be written (its temporary is a folder): exit 3, no trajectory.
  const fs::path a = dir_.path() / "a";
  fs::create_directories(a / "summary.json.partial");
  const CliResult r = Run({"run", yaml, "--out", a.string()});
  EXPECT_EQ(r.rc, 3) << r.err;
  ExpectOneLine(r.err);
  EXPECT_FALSE(fs::exists(a / "trajectory.csv"));
  EXPECT_FALSE(fs::exists(a / "trajectory.csv.partial"));
  // summary.json cannot be put in place (a folder is there): the new trajectory goes too.
  const fs::path b = dir_.path() / "b";
  dir_.Write("b/summary.json/keep", "x");
  const CliResult q = Run({"run", yaml, "--out", b.string()});
  EXPECT_EQ(q.rc, 3) << q.err;
  ExpectOneLine(q.err);
  EXPECT_FALSE(fs::exists(b / "trajectory.csv"));
  EXPECT_FALSE(fs::exists(b / "trajectory.csv.partial"));
  EXPECT_FALSE(fs::exists(b / "summary.json.partial"));
}

TEST_F(Cli, ASignalLeavesNoPartialFiles) {
  // A long run, terminated while it writes its trajectory.
  for (int sig : {SIGTERM, SIGINT}) {
    SCOPED_TRACE(sig);
    const fs::path out = dir_.path() / ("sig" + std::to_string(sig));
    const std::string out_s = out.string();
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      execl(tl::testing::kBinary.c_str(), "tetherland", "run", "paper", "--out", out_s.c_str(), "--set",
            "sim.duration_s=100000", static_cast<char*>(nullptr));
      _exit(127);
    }
    // Until the trajectory's temporary exists, then the signal.
    for (int i = 0; i < 500 && !fs::exists(out / "trajectory.csv.partial"); ++i) usleep(10000);
    ASSERT_TRUE(fs::exists(out / "trajectory.csv.partial"));
    usleep(100000);
    kill(pid, sig);
    int status = 0;
    ASSERT_EQ(waitpid(pid, &status, 0), pid);
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == sig) << status;
    EXPECT_TRUE(Snapshot(out).empty()) << Snapshot(out).size() << " files left";
  }
}

TEST_F(Cli, AScenarioPathThatIsNotUtf8StillWritesValidJson) {
  const fs::path out = dir_.path() / "res";
  const std::string yaml = dir_.Write("bad\xff.yaml", kShortYaml);
  const CliResult r = Run({"run", yaml, "--out", out.string()});
  ASSERT_EQ(r.rc, 0) << r.err;
  const json j = json::parse(ReadFile(out / "summary.json"));
  EXPECT_TRUE(Contains(j["scenario"].get<std::string>() + j["source"].get<std::string>(), "\\xFF")) << j.dump();
}

TEST_F(Cli, LinearizeRefusesAMeasuredScenarioWithItsReason) {
  const CliResult r = Run({"linearize", "paper-measured"});
  EXPECT_EQ(r.rc, 2);
  ExpectOneLine(r.err);
  EXPECT_TRUE(Contains(r.err, "sensing.mode") && Contains(r.err, "--set sensing.mode=truth")) << r.err;
  EXPECT_EQ(Run({"linearize", "paper-measured", "--set", "sensing.mode=truth"}).rc, 0);
}

// The robust formulation's own states are not states of linearize's map: on paper-real its
// hover drifts by 0.09 a period, and the CLI says the modes are not the loop's. On the
// paper's stateless HLC the hover is a fixed point (drift 1e-14), and nothing is said.
TEST_F(Cli, LinearizeWarnsWhereTheHoverIsNotAFixedPoint) {
  const CliResult robust = Run({"linearize", "paper-real", "--set", "sensing.mode=truth"});
  EXPECT_EQ(robust.rc, 0) << robust.err;
  EXPECT_TRUE(Contains(robust.err, "not a fixed point") && Contains(robust.err, "controller.hlc robust")) << robust.err;
  const CliResult paper = Run({"linearize", "paper"});
  EXPECT_EQ(paper.rc, 0) << paper.err;
  EXPECT_FALSE(Contains(paper.err, "fixed point")) << paper.err;
}

TEST_F(Cli, KeysListsEveryKeyWithItsUnit) {
  const CliResult r = Run({"keys", "sensing.ahrs_euler"});
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_TRUE(Contains(r.out, "sensing.ahrs_euler.sigma_deg")) << r.out;
  EXPECT_TRUE(Contains(r.out, "in deg")) << r.out;
  EXPECT_FALSE(Contains(r.out, "sensing.gnss_position")) << r.out;
  const CliResult all = Run({"keys"});
  EXPECT_GT(CountLines(all.out), 200);
  const CliResult bad = Run({"keys", "sensing.gnss"});
  EXPECT_EQ(bad.rc, 2);
  ExpectOneLine(bad.err);
}
