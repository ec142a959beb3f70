// Fuzz harness bodies (issue 9, "Fuzzing in CI"; the sweep spec, issue 10): plain functions that run one input through
// a reader and check its contract, shared by the libFuzzer targets (fuzz_*.cpp, clang,
// scripts/fuzz.sh) and the replay of the corpus and of found inputs in the normal test run
// (tests/test_fuzz_regressions.cpp). Each Check* returns "" when the input met the
// contract, else one printable line saying how it broke it.
//
// The contract: the reader returns a valid result, or throws tl::ConfigError whose what()
// is one non-empty line of at most kMaxMessageBytes bytes, with no control byte (below
// 0x20, or DEL), starting with the input's file name (or "--set" for an override). Any
// other exception, or a sanitizer report in the fuzz build, breaks it. A sweep spec
// (tl::Campaign) may throw tl::SpecError or tl::ConfigError, by the same rules.
#pragma once

#include <cxxabi.h>

#include <cmath>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <string_view>
#include <typeinfo>
#include <vector>

#include "tl/campaign/campaign.h"
#include "tl/config/inputs_csv.h"
#include "tl/config/scenario.h"
#include "tl/config/yaml_reader.h"

namespace tl::fuzz {

inline constexpr const char* kScenarioFile = "fuzz.yaml";  // the scenario's name in errors
inline constexpr const char* kCsvFile = "fuzz.csv";        // the CSV's name in errors
inline constexpr const char* kSpecFile = "fuzz_spec.yaml"; // the sweep spec's name in errors
inline constexpr size_t kMaxMessageBytes = 600;
inline constexpr std::string_view kSetPrefix = "--set ";   // a line that is an override

// A scenario input: the lines starting with "--set " are overrides (the rest of the line,
// "KEY=VALUE", as the CLI's --set gets it), every other line is the YAML text.
struct ScenarioCase {
  std::string yaml;
  std::vector<std::string> overrides;
};

inline ScenarioCase SplitScenarioInput(std::string_view data) {
  ScenarioCase c;
  for (size_t pos = 0; pos < data.size();) {
    // One line with its '\n' (the last may have none).
    const size_t nl = data.find('\n', pos);
    const size_t end = nl == std::string_view::npos ? data.size() : nl + 1;
    const std::string_view line = data.substr(pos, end - pos);
    pos = end;
    if (line.starts_with(kSetPrefix)) {
      std::string_view kv = line.substr(kSetPrefix.size());
      if (kv.ends_with('\n')) kv.remove_suffix(1);
      c.overrides.emplace_back(kv);
    } else {
      c.yaml += line;
    }
  }
  return c;
}

// s for a diagnostic line: printable ASCII, bytes as \xNN, at most 200 characters.
inline std::string Printable(std::string_view s) { return QuoteForError(s, 200); }

// "" when msg is one clean line starting with one of the prefixes, else what is wrong.
inline std::string CheckErrorLine(const std::string& msg, const std::vector<std::string>& prefixes) {
  if (msg.empty()) return "empty error message";
  if (msg.size() > kMaxMessageBytes) {
    return "error message of " + std::to_string(msg.size()) + " bytes (> " +
           std::to_string(kMaxMessageBytes) + "): " + Printable(msg);
  }
  for (const char ch : msg) {
    const auto u = static_cast<unsigned char>(ch);
    if (u < 0x20 || u == 0x7f) {
      return std::string(u == '\n' || u == '\r' ? "multi-line" : "control byte in") +
             " error message: " + Printable(msg);
    }
  }
  for (const std::string& p : prefixes) {
    if (msg.starts_with(p)) return "";
  }
  return "error message does not start with the input's name: " + Printable(msg);
}

// The dynamic type of the exception being handled, demangled.
inline std::string CurrentExceptionType() {
  const std::type_info* t = abi::__cxa_current_exception_type();
  if (t == nullptr) return "unknown";
  int status = 0;
  const std::unique_ptr<char, void (*)(void*)> name(abi::__cxa_demangle(t->name(), nullptr, nullptr, &status),
                                                    std::free);
  return status == 0 && name ? name.get() : t->name();
}

// True when the input names a path under /dev, /proc or /sys: an endless or huge file
// (/dev/zero, /proc/kcore) as open_loop.inputs_csv would measure the machine, not the
// reader, so the fuzzer skips such inputs.
inline bool NamesSystemFile(std::string_view data) {
  for (const std::string_view p : {"/dev", "/proc", "/sys"}) {
    if (data.find(p) != std::string_view::npos) return true;
  }
  return false;
}

// Files a scenario input may name relative to base_dir: a valid inputs CSV u.csv and a
// directory d; and the base scenarios a sweep spec may name (`base: s.yaml`): s.yaml, a
// short run on multisine deck motion with lists (ship.multisine.roll[1].amp), and
// o.yaml, an open-loop run reading u.csv.
inline void WriteBaseDirFiles(const std::filesystem::path& base_dir) {
  std::filesystem::create_directories(base_dir / "d");
  std::ofstream(base_dir / "u.csv", std::ios::binary) << "t,a,b,dcol,dped,F\n0,0,0,-1,0,50\n1,0,0,-1,0,50\n";
  std::ofstream(base_dir / "s.yaml", std::ios::binary)
      << "sim:\n  duration_s: 1\nship:\n  kind: multisine\n  multisine:\n"
         "    roll: [{amp: 0.01, freq_hz: 0.1}, {amp: 0.02, freq_hz: 0.2, phase_rad: 1}]\n"
         "    heave: [{amp: 0.1, freq_hz: 0.3}]\n";
  std::ofstream(base_dir / "o.yaml", std::ios::binary) << "sim:\n  duration_s: 1\nopen_loop:\n  inputs_csv: u.csv\n";
}

// "" when every sensor channel of a loaded scenario has the ticks its fields promise
// (sensor_channel.h): a period >= 1 tick, a latency of 0..kSensorMaxLatencyTicks, dropout
// windows with 0 <= start <= end.
inline std::string CheckSensorTicks(const SensorSuiteParams& p) {
  std::string why;
  const auto check = [&](const char* name, const auto& ch) {
    if (!why.empty()) return;
    bool windows_ok = ch.num_dropout_windows >= 0 && ch.num_dropout_windows <= kSensorMaxDropoutWindows;
    for (int i = 0; windows_ok && i < ch.num_dropout_windows; ++i) {
      const TickWindow& w = ch.dropout_windows[static_cast<size_t>(i)];
      windows_ok = w.start_tick >= 0 && w.end_tick >= w.start_tick;
    }
    if (ch.every_ticks < 1 || ch.latency_ticks < 0 || ch.latency_ticks > kSensorMaxLatencyTicks || !windows_ok) {
      why = std::string("loaded sensing.") + name + " with impossible ticks (every " +
            std::to_string(ch.every_ticks) + ", latency " + std::to_string(ch.latency_ticks) +
            ", or a dropout window that ends before it starts)";
    }
  };
  check("gnss_position", p.gnss_position), check("gnss_velocity", p.gnss_velocity);
  check("ahrs_euler", p.ahrs_euler), check("body_rates", p.body_rates);
  check("cable_length", p.cable_length), check("cable_angles_heli", p.cable_angles_heli);
  check("cable_angles_deck", p.cable_angles_deck), check("ship_heading", p.ship_heading);
  return why;
}

// The scenario loader with --set overrides: tl::LoadScenarioText(yaml, kScenarioFile,
// base_dir, "fuzz", overrides). A loaded scenario must have whole, positive tick counts.
inline std::string CheckScenario(std::string_view data, const std::string& base_dir) {
  if (NamesSystemFile(data)) return "";
  const ScenarioCase c = SplitScenarioInput(data);
  try {
    const Scenario s = LoadScenarioText(c.yaml, kScenarioFile, base_dir, "fuzz", c.overrides);
    if (s.steps < 1 || s.llc_every < 1 || s.hlc_every < 1 || s.output_every < 1) {
      return "loaded a scenario with a tick count below 1 (steps " + std::to_string(s.steps) + ", llc " +
             std::to_string(s.llc_every) + ", hlc " + std::to_string(s.hlc_every) + ", output " +
             std::to_string(s.output_every) + ")";
    }
    if (std::string why = CheckSensorTicks(s.sensing.sensors); !why.empty()) return why;
  } catch (const ConfigError& e) {
    return CheckErrorLine(e.what(), {kScenarioFile, "--set"});
  } catch (const std::exception& e) {
    return "exception " + CurrentExceptionType() + " instead of tl::ConfigError: " + Printable(e.what());
  } catch (...) {
    return "exception " + CurrentExceptionType() + " instead of tl::ConfigError";
  }
  return "";
}

// The inputs CSV reader: tl::ParseInputsCsv(data, kCsvFile). Loaded rows must be finite
// with t increasing.
inline std::string CheckInputsCsv(std::string_view data) {
  try {
    const std::vector<InputSample> rows = ParseInputsCsv(data, kCsvFile);
    if (rows.empty()) return "loaded no rows";
    for (size_t i = 0; i < rows.size(); ++i) {
      const InputSample& r = rows[i];
      const bool finite = std::isfinite(r.t_s) && std::isfinite(r.u.a) && std::isfinite(r.u.b) &&
                          std::isfinite(r.u.dcol) && std::isfinite(r.u.dped) && std::isfinite(r.u.tension_N);
      if (!finite) return "loaded a non-finite value in row " + std::to_string(i);
      if (i > 0 && !(r.t_s > rows[i - 1].t_s)) return "loaded a t that does not increase at row " + std::to_string(i);
    }
  } catch (const ConfigError& e) {
    return CheckErrorLine(e.what(), {kCsvFile});
  } catch (const std::exception& e) {
    return "exception " + CurrentExceptionType() + " instead of tl::ConfigError: " + Printable(e.what());
  } catch (...) {
    return "exception " + CurrentExceptionType() + " instead of tl::ConfigError";
  }
  return "";
}

// The sweep spec: tl::Campaign(data, kSpecFile, base_dir), which parses the spec, loads its
// base scenario (a built-in or a file of base_dir) once per checked value and plans the
// runs. An accepted spec must have 1..1e8 runs whose first and last plans are made without
// an exception, each ending with the run's seed override.
inline std::string CheckSweepSpec(std::string_view data, const std::string& base_dir) {
  if (NamesSystemFile(data)) return "";
  try {
    const Campaign c(std::string(data), kSpecFile, base_dir);
    const long long n = c.total_runs();
    if (n < 1 || n > 100000000) return "accepted a campaign of " + std::to_string(n) + " runs";
    for (const long long i : {0LL, n - 1}) {
      try {
        const RunPlan p = c.Plan(i);
        if (p.run_index != i || p.overrides.empty() || !p.overrides.back().starts_with("seed=")) {
          return "Plan(" + std::to_string(i) + ") of an accepted spec is not run " + std::to_string(i) +
                 " with its seed override";
        }
        if (p.values.size() != c.vary_columns().size()) {
          return "Plan(" + std::to_string(i) + ") has " + std::to_string(p.values.size()) + " values for " +
                 std::to_string(c.vary_columns().size()) + " columns";
        }
      } catch (const std::exception& e) {
        return "Plan(" + std::to_string(i) + ") of an accepted spec threw " + CurrentExceptionType() + ": " +
               Printable(e.what());
      } catch (...) {
        return "Plan(" + std::to_string(i) + ") of an accepted spec threw " + CurrentExceptionType();
      }
    }
  } catch (const SpecError& e) {
    return CheckErrorLine(e.what(), {kSpecFile});
  } catch (const ConfigError& e) {
    return CheckErrorLine(e.what(), {kSpecFile});
  } catch (const std::exception& e) {
    return "exception " + CurrentExceptionType() + " instead of tl::SpecError: " + Printable(e.what());
  } catch (...) {
    return "exception " + CurrentExceptionType() + " instead of tl::SpecError";
  }
  return "";
}

}  // namespace tl::fuzz
