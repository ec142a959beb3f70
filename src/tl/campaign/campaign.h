// A campaign: a sweep spec (docs/campaigns.md) turned into numbered runs. Run i is the
// base scenario with the spec's `set` keys, the model pins, and the values drawn for i,
// applied as --set overrides; its values and its scenario seed come from
// (campaign seed, i) alone -- with common_seeds, from (campaign seed, i mod seeds) -- so no
// result depends on scheduling.
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "tl/config/scenario.h"
#include "tl/sim/output.h"

namespace tl {

// A malformed sweep spec; one line "SPEC:line: key: what".
class SpecError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One value of a runs column: a number, a text, or none (SQL NULL).
struct ColumnValue {
  enum class Kind { kNull, kNumber, kText } kind = Kind::kNull;
  double number = 0.0;
  std::string text;
  static ColumnValue Number(double v) { return {Kind::kNumber, v, {}}; }
  static ColumnValue Text(std::string t) { return {Kind::kText, 0.0, std::move(t)}; }
};

// A distribution of one `vary` entry.
enum class DistKind { kGrid, kUniform, kNormal, kLogUniform, kChoice, kSameAs };

// One grid or choice item: its YAML text as an override value, and its number if it is one.
struct SpecItem {
  std::string yaml;
  bool is_number = false;
  double number = 0.0;
};

// One `vary` entry: key: {DIST: ...}, or key: {scale: {DIST: ...}}, or key: {same_as: KEY}.
struct VaryEntry {
  std::string key;        // dotted scenario key as written (list items as name[i])
  int line = 0;           // in the spec file, 1-based
  bool scale = false;     // the drawn number multiplies the base value (element-wise)
  DistKind dist = DistKind::kGrid;
  std::vector<SpecItem> items;  // grid, choice
  double a = 0.0, b = 0.0;      // uniform/log_uniform [lo, hi], normal [mean, sd]
  std::string same_as;          // kSameAs: the vary key whose value this one takes
  std::vector<double> base;     // the base scenario's value (scale, same_as shapes)
  bool numeric = false;         // the key holds numbers in the scenario
  std::vector<std::string> columns;  // its runs columns
};

// What one run is: its scenario (base + overrides) and the values of its columns.
struct RunPlan {
  long long run_index = 0;
  std::uint64_t seed = 0;              // the scenario's seed
  std::vector<std::string> overrides;  // "key=value", applied in order after the base
  std::vector<ColumnValue> values;     // one per Campaign::vary_columns()
};

// What one run gave: status "ok", "diverged", "invalid" (its scenario did not load: a
// drawn value out of a key's range), or "error" (an internal error); the summary.json
// numbers (SummaryMetrics) and, when asked, its summary.json text.
struct RunRecord {
  long long run_index = 0;
  std::uint64_t seed = 0;
  std::vector<ColumnValue> values;
  std::string status, reason;
  std::vector<std::pair<std::string, double>> metrics;
  std::string summary_json;  // empty unless asked for and the scenario loaded
  double sim_wall_s = 0.0;   // wall time inside the simulation loop (not stored)
};

// 64-bit FNV-1a of bytes, as 16 hex digits (change detection, not security).
std::string Fnv1a64Hex(const std::string& bytes);

class Campaign {
 public:
  // Parses and validates the spec text (file names it in errors, base_dir resolves a
  // relative base scenario), loads the base scenario and checks every key, value and
  // bound before any run. Throws SpecError (or ConfigError from the base) with one line.
  Campaign(const std::string& spec_text, const std::string& file, const std::string& base_dir);
  // Loads a spec file; throws SpecError naming it when it cannot be read.
  static Campaign FromFile(const std::string& path);

  long long total_runs() const { return total_runs_; }
  const std::string& spec_text() const { return spec_text_; }
  // Hashes: of the spec's content (comments and layout aside), of the base scenario's
  // text, and of both with the project version: the campaign's identity.
  const std::string& spec_hash() const { return spec_hash_; }
  const std::string& base_hash() const { return base_hash_; }
  const std::string& version() const { return version_; }
  const std::string& base() const { return base_; }          // as written in the spec
  const std::string& base_path() const { return base_path_; } // built-in name or resolved path
  const std::vector<VaryEntry>& vary() const { return vary_; }
  std::vector<std::string> vary_columns() const;
  // The metric columns of every run (from a run-0 probe); a run may add others.
  const std::vector<std::string>& metric_columns() const { return metric_columns_; }
  const std::vector<std::pair<std::string, double>>& pass_bounds() const { return pass_; }

  // Run i's scenario and values (0 <= i < total_runs).
  RunPlan Plan(long long run_index) const;
  // Loads and simulates a plan; never throws (an error is a record with status "error").
  // sink (may be null) receives the trajectory; want_summary keeps the summary.json text.
  RunRecord Execute(const RunPlan& plan, TrajectorySink* sink = nullptr, bool want_summary = false) const;
  // Loads a plan's scenario from the base as read at construction (throws ConfigError):
  // what LoadScenario(base_path(), plan.overrides) gives, without parsing the base again.
  Scenario LoadPlan(const RunPlan& plan) const;
  // `tetherland run` arguments that run the plan directly (for replay's message).
  std::string RunCommand(const RunPlan& plan) const;

 private:
  std::string spec_text_, file_, base_, base_path_, spec_hash_, base_hash_, version_;
  std::optional<ScenarioDocument> base_doc_;  // the base as read at construction
  std::vector<std::string> set_overrides_;  // set, then the model pins
  std::vector<VaryEntry> vary_;
  std::vector<size_t> grid_;   // indices into vary_ of the grid entries, in spec order
  bool one_at_a_time_ = false;
  // common_seeds: run i draws as the first grid point's run i mod seeds does, so every grid
  // point sees the same seeds and draws (common random numbers).
  bool common_seeds_ = false;
  long long StreamIndex(long long run_index) const { return common_seeds_ ? run_index % seeds_ : run_index; }
  long long grid_points_ = 1, seeds_ = 1, total_runs_ = 0;
  std::uint64_t seed_ = 1;
  std::vector<std::string> metric_columns_;
  std::vector<std::pair<std::string, double>> pass_;
};

}  // namespace tl
