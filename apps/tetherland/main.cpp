// tetherland: command line.
//   tetherland run [SCENARIO] [--out DIR] [--set KEY=VALUE ...]
//                                           run a built-in scenario or a YAML file
//   tetherland scenarios [--show NAME]      list the built-ins, or print one's YAML
//   tetherland linearize [SCENARIO] [--set KEY=VALUE ...]
//                                           closed-loop eigenvalues about hover
//   tetherland plot DIR [--format png|svg|pdf]  the paper's figures from a run's output
//   tetherland report DIR                   one self-contained HTML page: 3D replay, plots
// Exit status: 0 when the run was carried out (its status, ok or diverged, is in
// summary.json), 2 on bad input (one line on stderr naming the file, key or line).
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <numbers>
#include <optional>

#include <CLI/CLI.hpp>

#include "tl/analysis/figures.h"
#include "tl/analysis/report.h"
#include "tl/analysis/run_data.h"
#include "tl/config/builtin_scenarios.h"
#include "tl/config/scenario.h"
#include "tl/sim/linearize.h"
#include "tl/sim/simulator.h"

namespace fs = std::filesystem;

namespace {

constexpr int kExitBadInput = 2;

// Default output folder of a scenario argument: out/<built-in name or file stem>.
std::string DefaultOutDir(const std::string& scenario_arg) {
  return (fs::path("out") / fs::path(scenario_arg).stem()).string();
}

// Removes results of an earlier run, so a failed run leaves nothing that looks complete.
void RemoveStaleResults(const std::string& dir) {
  std::error_code ec;
  fs::remove(fs::path(dir) / "summary.json", ec);
  fs::remove(fs::path(dir) / "trajectory.csv", ec);
}

void PrintHuman(const tl::Scenario& s, const tl::RunResult& r, const std::string& dir) {
  constexpr double kDeg = 180.0 / std::numbers::pi;
  const tl::WindowMetrics& m = r.settled.samples > 0 ? r.settled : r.whole;
  char window[64];
  std::snprintf(window, sizeof window, r.settled.samples > 0 ? "after %.3g s" : "whole run (stopped before %.3g s)", s.settle_s);
  std::printf("scenario %s: %s (%s), %.3g s simulated in %.3g s (%.0fx real time)\n",
              s.name.c_str(), r.ok ? "ok" : "diverged", r.reason.c_str(), r.sim_time_s,
              r.wall_time_s, r.wall_time_s > 0 ? r.sim_time_s / r.wall_time_s : 0.0);
  std::printf("  %s: |x-x_s| <= %.3f m, |y-y_s| <= %.3f m, |z-z_d| <= %.4f m\n",
              window, m.max_abs_x_rel_m, m.max_abs_y_rel_m, m.max_abs_z_err_m);
  std::printf("  attitude error <= phi %.3f, theta %.3f, psi %.3f deg\n",
              m.max_abs_att_err_rad[0] * kDeg, m.max_abs_att_err_rad[1] * kDeg,
              m.max_abs_att_err_rad[2] * kDeg);
  if (m.samples > 0) {
    std::printf("  tension %.1f..%.1f N; HLC solves %lld, unmet %lld, max residual %.3g N m\n",
                m.input_min[4], m.input_max[4], m.hlc_solves, m.hlc_failures, m.hlc_max_residual_Nm);
  }
  if (s.sensing.mode == tl::SensingMode::kMeasured && m.est.deck_att_rad[0].n > 0) {
    std::printf("  deck estimate: roll/pitch RMS %.3f/%.3f deg, position RMS %.4f m; dropouts %lld, "
                "degenerate %lld\n",
                m.est.deck_att_rad[0].rms() * kDeg, m.est.deck_att_rad[1].rms() * kDeg,
                m.est.deck_pos_m.rms(), m.est.dropouts, m.est.degenerate);
  }
  std::printf("  wrote %s/trajectory.csv and %s/summary.json\n", dir.c_str(), dir.c_str());
}

int Run(const std::string& scenario_arg, std::string out_dir, const std::vector<std::string>& sets) {
  // The same folder on the error path and the success path: out/<name or file stem>.
  if (out_dir.empty()) out_dir = DefaultOutDir(scenario_arg);
  tl::Scenario s;
  try {
    s = tl::LoadScenario(scenario_arg, sets);
  } catch (const tl::ConfigError& e) {
    RemoveStaleResults(out_dir);
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitBadInput;
  }
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  RemoveStaleResults(out_dir);
  if (ec) {
    std::fprintf(stderr, "error: %s: cannot create output folder: %s\n", out_dir.c_str(), ec.message().c_str());
    return kExitBadInput;
  }
  try {
    tl::CsvTrajectoryWriter csv(out_dir);
    tl::RunResult r = tl::Simulate(s, &csv);
    const auto t0 = std::chrono::steady_clock::now();
    if (!csv.Commit()) throw std::runtime_error(out_dir + "/trajectory.csv: write failed");
    r.wall_time_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!tl::WriteFileAtomically(out_dir + "/summary.json", tl::SummaryJson(s, r))) {
      throw std::runtime_error(out_dir + "/summary.json: write failed");
    }
    PrintHuman(s, r, out_dir);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitBadInput;
  }
  return 0;
}

// Prints the closed-loop eigenvalues about hover (see tl::LinearizeClosedLoop).
int Linearize(const std::string& scenario_arg, const std::vector<std::string>& sets) {
  try {
    const tl::Linearization lin = tl::LinearizeClosedLoop(tl::LoadScenario(scenario_arg, sets));
    std::printf("closed loop about hover, static level deck, period %.3g s (fixed-point drift %.2g)\n",
                lin.period_s, lin.drift);
    std::printf("%12s %12s %10s %10s  %s\n", "Re(s) 1/s", "Im(s) rad/s", "|s| rad/s", "damping", "dominant states");
    for (const tl::ClosedLoopMode& m : lin.modes) {
      const double mag = std::abs(m.s);
      std::printf("%12.4f %12.4f %10.4f %10.3f  %s\n", m.s.real(), m.s.imag(), mag,
                  mag > 0 ? -m.s.real() / mag : 0.0, m.dominant.c_str());
    }
  } catch (const tl::ConfigError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}

// Writes the figures of the run in dir into dir (see tl::WriteFigures).
int Plot(const std::string& dir, const std::string& format_name) {
  const std::optional<tl::FigureFormat> format = tl::ParseFigureFormat(format_name);
  if (!format) {
    std::fprintf(stderr, "error: --format: '%s' is not png, svg or pdf\n", format_name.c_str());
    return kExitBadInput;
  }
  try {
    for (const std::string& path : tl::WriteFigures(tl::LoadRun(dir), dir, *format)) {
      std::printf("wrote %s\n", path.c_str());
    }
  } catch (const tl::AnalysisError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitBadInput;
  }
  return 0;
}

// Writes dir/report.html for the run in dir (see tl::ReportHtml).
int Report(const std::string& dir) {
  try {
    const std::string html = tl::ReportHtml(tl::ReportDataJson({tl::LoadRun(dir)}));
    const std::string path = (fs::path(dir) / "report.html").string();
    if (!tl::WriteFileAtomically(path, html)) {
      std::fprintf(stderr, "error: %s: cannot write\n", path.c_str());
      return kExitBadInput;
    }
    std::printf("wrote %s (%.2f MB)\n", path.c_str(), static_cast<double>(html.size()) / 1e6);
  } catch (const tl::AnalysisError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitBadInput;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"tetherland: tethered helicopter landing on a moving deck (simulator and autopilot)"};
  app.require_subcommand(1);

  std::string scenario = "paper", out_dir;
  CLI::App* run = app.add_subcommand("run", "Run a scenario: a built-in name or a YAML file");
  run->add_option("scenario", scenario, "built-in name or YAML file (default: paper)");
  run->add_option("--out", out_dir, "output folder (default: out/<scenario>)");
  std::vector<std::string> sets;
  run->add_option("--set", sets, "override a scenario key, KEY=VALUE (repeatable), e.g. controller.h_d_m=2.5")
      ->take_all();

  std::string lin_scenario = "paper";
  std::vector<std::string> lin_sets;
  CLI::App* lin = app.add_subcommand("linearize", "Eigenvalues of the closed loop about hover (static level deck)");
  lin->add_option("scenario", lin_scenario, "built-in name or YAML file (default: paper)");
  lin->add_option("--set", lin_sets, "override a scenario key, KEY=VALUE (repeatable)")->take_all();

  std::string show;
  CLI::App* list = app.add_subcommand("scenarios", "List the built-in scenarios");
  list->add_option("--show", show, "print the YAML of one built-in scenario");

  std::string plot_dir, plot_format = "png";
  CLI::App* plot = app.add_subcommand("plot", "Draw the paper's figures from a run's output folder");
  plot->add_option("dir", plot_dir, "a run's output folder (trajectory.csv, summary.json)")->required();
  plot->add_option("--format", plot_format, "png (default), svg or pdf");

  std::string report_dir;
  CLI::App* report = app.add_subcommand("report", "Write DIR/report.html: 3D replay, plots, metrics");
  report->add_option("dir", report_dir, "a run's output folder (trajectory.csv, summary.json)")->required();

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // One line, like every other bad input.
    std::fprintf(stderr, "error: %s (see tetherland --help)\n", e.what());
    return kExitBadInput;
  }

  if (*list) {
    for (const tl::BuiltinScenario& b : tl::BuiltinScenarios()) {
      if (show.empty()) {
        std::printf("%-16s%s\n", b.name.c_str(), tl::LoadScenario(b.name).description.c_str());
      } else if (b.name == show) {
        std::fputs(b.yaml.c_str(), stdout);
        return 0;
      }
    }
    if (!show.empty()) {
      std::fprintf(stderr, "error: --show: '%s' is not a built-in scenario\n", show.c_str());
      return kExitBadInput;
    }
    return 0;
  }
  if (*lin) return Linearize(lin_scenario, lin_sets);
  if (*plot) return Plot(plot_dir, plot_format);
  if (*report) return Report(report_dir);
  return Run(scenario, out_dir, sets);
}
