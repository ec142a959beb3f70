#include "tl/campaign/campaign.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "tl/config/builtin_scenarios.h"
#include "tl/sim/simulator.h"

#ifndef TL_VERSION
#define TL_VERSION "unknown"
#endif

namespace tl {
namespace {

constexpr const char* kTopKeys[] = {"name", "description", "base", "set", "vary", "seeds", "seed", "pass", "grid_mode", "common_seeds"};
constexpr long long kMaxRuns = 100000000;  // 1e8 runs: far beyond any campaign, bounds the products
constexpr size_t kMaxCheckedValues = 10000;  // distinct grid and choice values (each loads the base)

std::uint64_t Fnv1a64(const std::string& bytes) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : bytes) h = (h ^ c) * 1099511628211ull;
  return h;
}

// SplitMix64 (Steele, Lea, Flood 2014): a small generator whose streams are seeded from
// (campaign seed, run index, entry) by hashing, so each entry's draws stand alone.
class Stream {
 public:
  Stream(std::uint64_t campaign_seed, long long run_index, const std::string& entry)
      : s_(Mix(Mix(campaign_seed) ^ Mix(static_cast<std::uint64_t>(run_index) + 0x632BE59BD9B4E019ull) ^
               Fnv1a64(entry))) {}
  std::uint64_t Next() {
    s_ += 0x9E3779B97F4A7C15ull;
    return Mix(s_);
  }
  // Uniform on [0, 1), 53 bits.
  double Uniform() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }
  // Standard normal (Box-Muller), from two uniforms; 1 - u keeps the log finite.
  double Normal() {
    const double u1 = 1.0 - Uniform(), u2 = Uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }

 private:
  static std::uint64_t Mix(std::uint64_t z) {
    z += 0x9E3779B97F4A7C15ull;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  std::uint64_t s_;
};

// A number as override text that reads back to the same double.
std::string ExactNumber(double v) {
  char buf[32];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);  // shortest round trip
  return std::string(buf, ec == std::errc() ? end : buf);
}

std::string ListText(const std::vector<double>& v) {
  if (v.size() == 1) return ExactNumber(v[0]);
  std::string s = "[";
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + ExactNumber(v[i]);
  return s + "]";
}

// A YAML node as one line of flow YAML that the loader reads back the same: quoted
// scalars stay strings, tags are kept.
std::string FlowText(const YAML::Node& n) {
  if (n.IsSequence()) {
    std::string s = "[";
    for (size_t i = 0; i < n.size(); ++i) s += (i ? ", " : "") + FlowText(n[i]);
    return s + "]";
  }
  if (n.IsMap()) {
    std::string s = "{";
    bool first = true;
    for (const auto& kv : n) {
      s += (first ? "" : ", ") + FlowText(kv.first) + ": " + FlowText(kv.second);
      first = false;
    }
    return s + "}";
  }
  if (!n.IsScalar()) return "~";
  const std::string& v = n.Scalar();
  std::string tag;
  if (n.Tag().starts_with("tag:yaml.org,2002:")) tag = "!!" + n.Tag().substr(18) + " ";
  const bool plain_safe = !v.empty() && v.find_first_of(",[]{}#&*!|>'\"%@`\n\r\t") == std::string::npos &&
                          v.find(": ") == std::string::npos && v.front() != ' ' && v.back() != ' ' &&
                          v.back() != ':' && v.front() != '-' && v.front() != '?';
  const bool negative_number = v.size() > 1 && v.front() == '-' && std::isdigit(static_cast<unsigned char>(v[1]));
  if (n.Tag() != "!" && (plain_safe || negative_number)) {
    return tag + v;
  }
  std::string q = "'";
  for (char c : v) q += c == '\'' ? std::string("''") : std::string(1, c);
  return tag + q + "'";
}

// The number a plain scalar spells, if it is one.
bool PlainNumber(const YAML::Node& n, double* out) {
  if (!n.IsScalar() || n.Tag() == "!") return false;
  std::string_view s = n.Scalar();
  if (s.starts_with('+')) s.remove_prefix(1);
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), *out);
  return ec == std::errc() && end == s.data() + s.size() && !s.empty() && std::isfinite(*out);
}

// A catalog path for a key as written: list indices "[3]" (1 to 9 digits) become "[]";
// anything else in brackets is left, so that the key is not one of the catalog.
std::string CatalogPath(const std::string& key) {
  std::string out;
  for (size_t i = 0; i < key.size(); ++i) {
    const size_t close = key[i] == '[' ? key.find(']', i) : std::string::npos;
    const std::string digits = close == std::string::npos ? "" : key.substr(i + 1, close - i - 1);
    if (!digits.empty() && digits.size() <= 9 && digits.find_first_not_of("0123456789") == std::string::npos) {
      out += "[]";
      i = close;
    } else {
      out += key[i];
    }
  }
  return out;
}

// "did you mean X?" among names, when one is close.
std::string Suggest(const std::string& k, const std::vector<std::string>& names) {
  std::string best;
  size_t d = static_cast<size_t>(-1);
  for (const std::string& n : names) {
    const size_t e = EditDistance(k, n);
    if (e < d) d = e, best = n;
  }
  return !best.empty() && d <= std::max<size_t>(2, best.size() / 3) ? "; did you mean " + best + "?" : ".";
}

std::string Join(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

std::string ReadFile(const std::string& path, const std::string& what) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw SpecError(PrintableName(path) + ": is a folder, not " + what);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SpecError(PrintableName(path) + ": cannot read " + what + ": " + std::strerror(errno));
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

std::string Fnv1a64Hex(const std::string& bytes) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(Fnv1a64(bytes)));
  return buf;
}

Campaign Campaign::FromFile(const std::string& path) {
  return Campaign(ReadFile(path, "the sweep spec"), path, std::filesystem::path(path).parent_path().string());
}

Campaign::Campaign(const std::string& spec_text, const std::string& file, const std::string& base_dir)
    : spec_text_(spec_text), file_(PrintableName(file)), version_(TL_VERSION) {
  const auto at = [&](const YAML::Node& n) {
    return n && n.Mark().line >= 0 ? file_ + ":" + std::to_string(n.Mark().line + 1) : file_;
  };
  const auto fail = [&](const YAML::Node& n, const std::string& key, const std::string& what) -> void {
    throw SpecError(OneLine(at(n) + ": " + (key.empty() ? "" : key + ": ") + what));
  };
  if (!IsValidUtf8(spec_text)) fail(YAML::Node(), "", "not valid UTF-8 text");

  // 1. The document: one mapping of the known keys.
  YAML::Node root;
  try {
    root = YAML::Load(spec_text);
  } catch (const YAML::Exception& e) {
    throw SpecError(file_ + ":" + std::to_string(e.mark.line + 1) + ": malformed YAML: " + Quoted(e.msg, 120));
  }
  if (const std::string problem = YamlSizeProblem(root); !problem.empty()) fail(root, "", "malformed YAML: " + problem);
  if (!root.IsMap()) fail(root, "", "expected a mapping with base, set, vary, seeds, seed and pass");
  const std::vector<std::string> top(std::begin(kTopKeys), std::end(kTopKeys));
  std::set<std::string> seen;
  for (const auto& kv : root) {
    const std::string k = kv.first.IsScalar() ? kv.first.Scalar() : "";
    if (std::find(top.begin(), top.end(), k) == top.end()) {
      fail(kv.first, Quoted(k), "unknown key" + Suggest(k, top) + " Valid keys: " + Join(top));
    }
    if (!seen.insert(k).second) fail(kv.first, k, "given twice");
  }
  const auto integer = [&](const char* key, long long lo, long long hi, long long fallback) {
    const YAML::Node n = root[key];
    if (!n) return fallback;
    double v = 0.0;
    if (!PlainNumber(n, &v) || v != std::floor(v) || v < static_cast<double>(lo) || v > static_cast<double>(hi)) {
      fail(n, key, "expected a whole number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                       Quoted(n.IsScalar() ? n.Scalar() : FlowText(n)));
    }
    return static_cast<long long>(v);
  };
  seeds_ = integer("seeds", 1, kMaxRuns, 1);
  seed_ = static_cast<std::uint64_t>(integer("seed", 0, 2147483647, 1));
  if (const YAML::Node g = root["grid_mode"]) {
    if (!g.IsScalar() || (g.Scalar() != "product" && g.Scalar() != "one_at_a_time")) {
      fail(g, "grid_mode", "expected product or one_at_a_time");
    }
    one_at_a_time_ = g.Scalar() == "one_at_a_time";
  }
  if (const YAML::Node cs = root["common_seeds"]) {
    if (!cs.IsScalar() || (cs.Scalar() != "true" && cs.Scalar() != "false")) {
      fail(cs, "common_seeds", "expected true or false, got " + Quoted(cs.IsScalar() ? cs.Scalar() : FlowText(cs)));
    }
    common_seeds_ = cs.Scalar() == "true";
  }

  // 2. The base scenario: a built-in name or a file (relative to the spec).
  base_ = "paper";
  if (const YAML::Node b = root["base"]) {
    if (!b.IsScalar() || b.Scalar().empty()) fail(b, "base", "expected a built-in name or a scenario file");
    base_ = b.Scalar();
  }
  for (const BuiltinScenario& bi : BuiltinScenarios()) {
    if (bi.name == base_) base_path_ = base_;
  }
  if (base_path_.empty()) {
    std::filesystem::path p(base_);
    if (p.is_relative() && !base_dir.empty()) p = std::filesystem::path(base_dir) / p;
    std::error_code ec;
    if (!std::filesystem::is_regular_file(p, ec)) {
      fail(root["base"], "base", Quoted(base_) + " is neither a built-in scenario nor a scenario file");
    }
    base_path_ = p.string();
  }
  try {
    base_doc_.emplace(base_path_);
  } catch (const ConfigError& e) {
    fail(root["base"], "base", e.what());
  }
  base_hash_ = Fnv1a64Hex(base_doc_->text());

  // 3. Every key a spec may name is a scenario key the loader declares.
  std::vector<std::string> catalog, examples;  // examples: "[]" as "[0]", for "did you mean"
  for (const KeyInfo& k : DescribeScenarioKeys()) {
    catalog.push_back(k.path);
    std::string e = k.path;
    for (size_t at; (at = e.find("[]")) != std::string::npos;) e.replace(at, 2, "[0]");
    examples.push_back(e);
  }
  const auto check_key = [&](const YAML::Node& n, const std::string& section) {
    if (!n.IsScalar() || n.Scalar().empty()) fail(n, section, "a key must be a dotted scenario key");
    const std::string& k = n.Scalar();
    if (std::find(catalog.begin(), catalog.end(), CatalogPath(k)) == catalog.end()) {
      fail(n, section + ": " + Quoted(k, 80), "not a scenario key" + Suggest(k, examples) + " (tetherland keys lists them)");
    }
    if (k == "seed") fail(n, section + ": seed", "each run's scenario seed is drawn from the campaign's `seed`");
  };

  // 4. set: keys applied to every run, in order.
  std::set<std::string> set_keys;
  if (const YAML::Node set = root["set"]) {
    if (!set.IsMap()) fail(set, "set", "expected a mapping of scenario keys to values");
    for (const auto& kv : set) {
      check_key(kv.first, "set");
      if (set_keys.count(kv.first.Scalar())) fail(kv.first, "set: " + kv.first.Scalar(), "given twice");
      set_keys.insert(kv.first.Scalar());
      set_overrides_.push_back(kv.first.Scalar() + "=" + FlowText(kv.second));
    }
  }
  const auto load = [&](const std::vector<std::string>& overrides, KeyValues* values) {
    return base_doc_->Load(overrides, values);
  };
  try {
    load(set_overrides_, nullptr);
  } catch (const ConfigError& e) {
    fail(root["set"] ? root["set"] : root["base"], root["set"] ? "set" : "base", e.what());
  }

  // 5. vary: each entry's distribution.
  const YAML::Node vary = root["vary"];
  if (vary && !vary.IsMap() && !vary.IsNull()) fail(vary, "vary", "expected a mapping of scenario keys to distributions");
  std::set<std::string> vary_keys;
  for (const auto& kv : vary ? vary : YAML::Node(YAML::NodeType::Map)) {
    check_key(kv.first, "vary");
    VaryEntry e;
    e.key = kv.first.Scalar();
    e.line = kv.first.Mark().line + 1;
    const std::string where = "vary: " + e.key;
    if (!vary_keys.insert(e.key).second) fail(kv.first, where, "given twice");
    if (set_keys.count(e.key)) fail(kv.first, where, "also in set: a key is either set or varied");
    YAML::Node d = kv.second;
    const auto one_key = [&](const YAML::Node& m, const std::string& w) {
      if (!m.IsMap() || m.size() != 1) {
        fail(m ? m : kv.first, w,
             "expected one of {grid: [...]}, {uniform: [lo, hi]}, {normal: [mean, sd]}, {log_uniform: [lo, hi]}, "
             "{choice: [...]}, {scale: {...}}, {same_as: KEY}");
      }
      return m.begin()->first.Scalar();
    };
    std::string kind = one_key(d, where);
    YAML::Node arg = d.begin()->second;
    if (kind == "same_as") {
      e.dist = DistKind::kSameAs;
      if (!arg.IsScalar()) fail(arg, where + ": same_as", "expected the vary key whose value to take");
      e.same_as = arg.Scalar();
      vary_.push_back(e);
      continue;
    }
    if (kind == "scale") {
      e.scale = true;
      kind = one_key(arg, where + ": scale");
      if (kind == "scale" || kind == "same_as") fail(arg, where + ": scale", "a scale takes grid, uniform, normal, log_uniform or choice");
      arg = arg.begin()->second;
    }
    const std::string w = where + ": " + kind;
    const auto pair = [&]() {
      double a = 0, b = 0;
      if (!arg.IsSequence() || arg.size() != 2 || !PlainNumber(arg[0], &a) || !PlainNumber(arg[1], &b)) {
        fail(arg, w, "expected a list of two numbers");
      }
      e.a = a, e.b = b;
    };
    if (kind == "grid" || kind == "choice") {
      e.dist = kind == "grid" ? DistKind::kGrid : DistKind::kChoice;
      if (!arg.IsSequence() || arg.size() == 0) fail(arg, w, "expected a non-empty list of values");
      for (const YAML::Node& item : arg) {
        SpecItem it;
        it.yaml = FlowText(item);
        it.is_number = PlainNumber(item, &it.number);
        if (e.scale && !it.is_number) fail(item, w, "a scale factor must be a number, got " + Quoted(it.yaml));
        e.items.push_back(it);
      }
    } else if (kind == "uniform" || kind == "log_uniform") {
      e.dist = kind == "uniform" ? DistKind::kUniform : DistKind::kLogUniform;
      pair();
      if (!(e.a < e.b)) fail(arg, w, "empty range: lo (" + NumberText(e.a) + ") must be less than hi (" + NumberText(e.b) + ")");
      if (e.dist == DistKind::kLogUniform && e.a <= 0.0) fail(arg, w, "lo must be positive (a log-uniform range)");
    } else if (kind == "normal") {
      e.dist = DistKind::kNormal;
      pair();
      if (!(e.b > 0.0)) fail(arg, w, "the standard deviation must be positive, got " + NumberText(e.b));
    } else {
      const std::vector<std::string> kinds = {"grid", "uniform", "normal", "log_uniform", "choice", "scale", "same_as"};
      fail(d.begin()->first, where + ": " + Quoted(kind), "unknown distribution" + Suggest(kind, kinds) + " Valid: " + Join(kinds));
    }
    vary_.push_back(e);
  }

  // 6. Model mismatch: a varied helicopter.X moves the plant alone; the autopilot's model
  // keeps the base value unless the spec sets or varies controller.model.X.
  KeyValues base_values;
  load(set_overrides_, &base_values);
  for (const VaryEntry& e : vary_) {
    if (!e.key.starts_with("helicopter.")) continue;
    const std::string model_key = "controller.model." + e.key.substr(11);
    bool own = vary_keys.count(model_key) > 0;
    for (const std::string& k : set_keys) {
      own = own || model_key == k || model_key.starts_with(k + ".");
    }
    if (!own && base_values.count(model_key)) set_overrides_.push_back(model_key + "=" + ListText(base_values[model_key]));
  }

  // 7. Shapes, same_as targets, columns.
  std::vector<std::string> columns;
  for (VaryEntry& e : vary_) {
    const auto it = base_values.find(e.key);
    e.numeric = it != base_values.end();
    if (e.numeric) e.base = it->second;
    const std::string where = file_ + ":" + std::to_string(e.line) + ": vary: " + e.key;
    if (e.dist == DistKind::kSameAs) {
      const auto t = std::find_if(vary_.begin(), vary_.end(), [&](const VaryEntry& o) { return o.key == e.same_as; });
      if (t == vary_.end() || t->dist == DistKind::kSameAs) {
        throw SpecError(where + ": same_as: " + Quoted(e.same_as, 80) + " is not a varied key (with its own distribution)");
      }
      if (t->numeric != e.numeric || t->base.size() != e.base.size()) {
        throw SpecError(where + ": same_as: " + e.same_as + " holds values of another shape");
      }
    }
    const bool numbers = e.dist == DistKind::kUniform || e.dist == DistKind::kNormal || e.dist == DistKind::kLogUniform;
    if ((e.scale || numbers) && !e.numeric) {
      throw SpecError(where + ": " + (e.scale ? std::string("scale") : std::string("a drawn number")) +
                      " needs a key that holds numbers");
    }
    if (e.scale) e.columns.push_back(e.key + "@scale");
    if (e.numeric && e.base.size() > 1) {
      for (size_t i = 0; i < e.base.size(); ++i) e.columns.push_back(e.key + "[" + std::to_string(i) + "]");
    } else {
      e.columns.push_back(e.key);
    }
    for (const std::string& c : e.columns) {
      if (std::find(columns.begin(), columns.end(), c) != columns.end()) throw SpecError(where + ": column " + c + " twice");
      columns.push_back(c);
    }
    if (e.dist == DistKind::kGrid) grid_.push_back(static_cast<size_t>(&e - vary_.data()));
  }

  // 8. The number of runs.
  grid_points_ = grid_.empty() ? 1 : (one_at_a_time_ ? 0 : 1);
  for (size_t g : grid_) {
    const long long n = static_cast<long long>(vary_[g].items.size());
    grid_points_ = one_at_a_time_ ? grid_points_ + n : grid_points_ * n;
    if (grid_points_ > kMaxRuns) fail(vary, "vary", "the grid has more than 1e8 points");
  }
  if (grid_points_ * seeds_ > kMaxRuns || grid_points_ * seeds_ / seeds_ != grid_points_) {
    fail(root["seeds"], "seeds", "the campaign has more than 1e8 runs");
  }
  total_runs_ = grid_points_ * seeds_;

  // 8b. Every value a run can take (a grid's and a choice's items, a range's ends), each
  // distinct one loaded once against its key's range.
  std::set<std::string> checked;
  for (const VaryEntry& e : vary_) {
    const std::string where = file_ + ":" + std::to_string(e.line) + ": vary: " + e.key;
    std::vector<double> ends;
    if (e.dist == DistKind::kUniform || e.dist == DistKind::kLogUniform) ends = {e.a, e.b};
    if (e.dist == DistKind::kNormal) ends = {e.a};
    std::vector<std::string> texts;
    for (const SpecItem& item : e.items) {
      if (e.scale) {
        ends.push_back(item.number);
      } else {
        texts.push_back(item.yaml);
      }
    }
    for (double f : ends) {
      std::vector<double> v = e.scale ? e.base : std::vector<double>{f};
      if (e.scale) {
        for (double& x : v) x *= f;
      }
      texts.push_back(ListText(v));
    }
    for (const std::string& t : texts) {
      if (!checked.insert(e.key + "=" + t).second) continue;
      if (checked.size() > kMaxCheckedValues) {
        throw SpecError(where + ": more than " + std::to_string(kMaxCheckedValues) +
                        " distinct grid and choice values in the spec (each is checked before the runs)");
      }
      std::vector<std::string> o = set_overrides_;
      o.push_back(e.key + "=" + t);
      try {
        load(o, nullptr);
      } catch (const ConfigError& err) {
        throw SpecError(where + ": the value " + Quoted(t, 60) + " does not load: " + err.what());
      }
    }
  }

  // 9. The metric columns: run 0's summary keys (and a measured run's, when the sensing
  // mode is varied), then the pass bounds, each a metric.
  const auto probe = [&](const RunPlan& p) {
    try {
      const Scenario s = LoadPlan(p);
      for (const auto& [name, v] : SummaryMetrics(s, RunResult())) {
        if (std::find(metric_columns_.begin(), metric_columns_.end(), name) == metric_columns_.end()) {
          metric_columns_.push_back(name);
        }
      }
    } catch (const ConfigError&) {
    }
  };
  RunPlan p0 = Plan(0);
  probe(p0);
  if (vary_keys.count("sensing.mode")) {
    p0.overrides.push_back("sensing.mode=measured");
    probe(p0);
  }
  for (const std::string& c : metric_columns_) {
    if (std::find(columns.begin(), columns.end(), c) != columns.end() || c == "run_index" || c == "seed" ||
        c == "status" || c == "reason" || c == "pass") {
      throw SpecError(file_ + ": vary: a column named " + c + " is also a metric");
    }
  }
  if (const YAML::Node pass = root["pass"]) {
    if (!pass.IsMap()) fail(pass, "pass", "expected a mapping of metric to upper bound");
    for (const auto& kv : pass) {
      const std::string m = kv.first.IsScalar() ? kv.first.Scalar() : "";
      if (std::find(metric_columns_.begin(), metric_columns_.end(), m) == metric_columns_.end()) {
        fail(kv.first, "pass: " + Quoted(m, 80), "not a metric of these runs" + Suggest(m, metric_columns_) +
                                                     " (a metric is a summary.json number, nested keys joined by _)");
      }
      double bound = 0.0;
      if (!PlainNumber(kv.second, &bound)) fail(kv.second, "pass: " + m, "expected a number (the metric's upper bound)");
      for (const auto& [name, b] : pass_) {
        if (name == m) fail(kv.first, "pass: " + m, "given twice");
      }
      pass_.emplace_back(m, bound);
    }
  }
  spec_hash_ = Fnv1a64Hex(FlowText(root));
}

std::vector<std::string> Campaign::vary_columns() const {
  std::vector<std::string> c;
  if (one_at_a_time_ && !grid_.empty()) c = {"grid_key", "grid_value"};
  for (const VaryEntry& e : vary_) c.insert(c.end(), e.columns.begin(), e.columns.end());
  return c;
}

RunPlan Campaign::Plan(long long run_index) const {
  RunPlan p;
  p.run_index = run_index;
  p.overrides = set_overrides_;
  const long long point = run_index / seeds_;

  // Which item of each grid entry: mixed radix (the last entry fastest), or in a
  // one-at-a-time grid one entry's item with the others at their base value.
  std::vector<long long> item(vary_.size(), -1);
  long long rest = point;
  size_t active = grid_.size();
  if (one_at_a_time_) {
    for (size_t k = 0; k < grid_.size(); ++k) {
      const long long n = static_cast<long long>(vary_[grid_[k]].items.size());
      if (rest < n) {
        item[grid_[k]] = rest, active = k;
        break;
      }
      rest -= n;
    }
  } else {
    for (size_t k = grid_.size(); k-- > 0;) {
      const long long n = static_cast<long long>(vary_[grid_[k]].items.size());
      item[grid_[k]] = rest % n;
      rest /= n;
    }
  }
  if (one_at_a_time_ && !grid_.empty()) {
    const VaryEntry& g = vary_[grid_[active]];
    const SpecItem& it = g.items[static_cast<size_t>(item[grid_[active]])];
    p.values.push_back(ColumnValue::Text(g.key));
    p.values.push_back(it.is_number ? ColumnValue::Number(it.number) : ColumnValue::Text(it.yaml));
  }

  // Each entry's value: its columns and its override.
  std::vector<std::string> text(vary_.size());
  std::vector<std::vector<ColumnValue>> cols(vary_.size());
  for (size_t k = 0; k < vary_.size(); ++k) {
    const VaryEntry& e = vary_[k];
    if (e.dist == DistKind::kSameAs) continue;
    Stream rng(seed_, StreamIndex(run_index), e.key);
    const SpecItem* picked = nullptr;
    double x = 0.0;
    bool base_value = false;
    switch (e.dist) {
      case DistKind::kGrid:
        if (item[k] < 0) {
          base_value = true;
        } else {
          picked = &e.items[static_cast<size_t>(item[k])];
        }
        break;
      case DistKind::kChoice: {
        const size_t n = e.items.size();
        picked = &e.items[std::min(n - 1, static_cast<size_t>(rng.Uniform() * static_cast<double>(n)))];
        break;
      }
      case DistKind::kUniform: x = e.a + (e.b - e.a) * rng.Uniform(); break;
      case DistKind::kNormal: x = e.a + e.b * rng.Normal(); break;
      case DistKind::kLogUniform: x = std::exp(std::log(e.a) + (std::log(e.b) - std::log(e.a)) * rng.Uniform()); break;
      case DistKind::kSameAs: break;
    }
    if (picked && picked->is_number) x = picked->number;
    if (base_value) {
      // Off the active grid entry: the base value, not overridden.
      if (e.scale) cols[k].push_back(ColumnValue::Number(1.0));
      for (double v : e.base) cols[k].push_back(ColumnValue::Number(v));
      if (!e.numeric) cols[k].push_back(ColumnValue());
      continue;
    }
    if (e.scale) {
      std::vector<double> v = e.base;
      for (double& b : v) b *= x;
      cols[k].push_back(ColumnValue::Number(x));
      for (double b : v) cols[k].push_back(ColumnValue::Number(b));
      text[k] = ListText(v);
    } else if (picked && !picked->is_number) {
      text[k] = picked->yaml;
      cols[k].push_back(ColumnValue::Text(picked->yaml));
      // A list value of a numeric key fills its element columns.
      if (e.numeric && e.base.size() > 1) {
        cols[k].clear();
        const YAML::Node n = YAML::Load(picked->yaml);
        for (size_t i = 0; i < e.base.size(); ++i) {
          double v = 0.0;
          cols[k].push_back(n.IsSequence() && i < n.size() && PlainNumber(n[i], &v) ? ColumnValue::Number(v) : ColumnValue());
        }
      }
    } else {
      // A number (one for every element of a list key that takes one for all).
      text[k] = picked ? picked->yaml : ExactNumber(x);
      const size_t n = e.numeric && e.base.size() > 1 ? e.base.size() : 1;
      for (size_t i = 0; i < n; ++i) cols[k].push_back(ColumnValue::Number(x));
    }
    p.overrides.push_back(e.key + "=" + text[k]);
  }
  // same_as entries take their target's value.
  for (size_t k = 0; k < vary_.size(); ++k) {
    const VaryEntry& e = vary_[k];
    if (e.dist != DistKind::kSameAs) continue;
    const size_t t = static_cast<size_t>(
        std::find_if(vary_.begin(), vary_.end(), [&](const VaryEntry& o) { return o.key == e.same_as; }) - vary_.begin());
    if (text[t].empty()) {
      // The target is at its base value (off a one-at-a-time grid's active entry), so this
      // key keeps its own.
      for (double v : e.base) cols[k].push_back(ColumnValue::Number(v));
      if (!e.numeric) cols[k].push_back(ColumnValue());
      continue;
    }
    cols[k] = cols[t];
    if (vary_[t].scale) cols[k].erase(cols[k].begin());  // the factor is the target's column
    p.overrides.push_back(e.key + "=" + text[t]);
  }
  for (const auto& c : cols) p.values.insert(p.values.end(), c.begin(), c.end());

  // The scenario's seed, drawn like the rest.
  Stream seed_rng(seed_, StreamIndex(run_index), "seed");
  p.seed = seed_rng.Next() >> 33;  // [0, 2^31)
  p.overrides.push_back("seed=" + std::to_string(p.seed));
  return p;
}

Scenario Campaign::LoadPlan(const RunPlan& plan) const { return base_doc_->Load(plan.overrides); }

RunRecord Campaign::Execute(const RunPlan& plan, TrajectorySink* sink, bool want_summary) const {
  RunRecord rec;
  rec.run_index = plan.run_index;
  rec.seed = plan.seed;
  rec.values = plan.values;
  Scenario s;
  try {
    s = LoadPlan(plan);
  } catch (const ConfigError& e) {
    rec.status = "invalid";
    rec.reason = e.what();
    return rec;
  }
  try {
    const RunResult r = Simulate(s, sink);
    rec.status = r.ok ? "ok" : "diverged";
    rec.reason = r.reason;
    rec.sim_wall_s = r.wall_time_s;
    rec.metrics = SummaryMetrics(s, r);
    if (want_summary) rec.summary_json = SummaryJson(s, r);
  } catch (const std::exception& e) {
    rec.status = "error";
    rec.reason = std::string("internal error: ") + e.what();
    rec.metrics.clear();
  }
  return rec;
}

std::string Campaign::RunCommand(const RunPlan& plan) const {
  const auto quote = [](const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
  };
  std::string cmd = "tetherland run " + quote(base_path_);
  for (const std::string& o : plan.overrides) cmd += " --set " + quote(o);
  return cmd;
}

}  // namespace tl
