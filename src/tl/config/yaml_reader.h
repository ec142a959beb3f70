// Strict reading of one YAML mapping, and the one declaration of every scenario key.
//
// Each reader call (Number, Integer, Vector3, ...) is the key's whole declaration: its
// name, accepted range, unit and one line of meaning, beside the field it fills. The same
// call reads and validates the key from a document, and, in a describing context, records
// the key (with the field's current value as its default) in a KeyCatalog: `tetherland
// keys` and docs/keys.md are made from it, so the documentation cannot drift from what the
// reader accepts.
//
// Errors throw ConfigError with one line "file:line: key: what"; a key that came from a
// --set override is named as "--set KEY=VALUE: key: what". Everything echoed from the user
// (values, keys) is quoted, escaped and truncated, so the message stays one line.
#pragma once

#include <initializer_list>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "tl/common/rotation.h"

namespace tl {

// Bad scenario input; the message is one line naming the file, the line, the key.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Accepted interval of a number. Every range is finite (|v| <= 1e12 for "any"), so no
// product or quotient of accepted values overflows.
struct Range {
  double lo, hi;
  bool lo_open = false;
  static constexpr double kBig = 1e12;
  static Range Any() { return {-kBig, kBig}; }
  static Range Positive() { return {0.0, kBig, true}; }
  static Range NonNegative() { return {0.0, kBig}; }
  static Range Closed(double a, double b) { return {a, b}; }
  static Range PositiveUpTo(double b) { return {0.0, b, true}; }
};

// One declared key, as `tetherland keys` prints it.
struct KeyInfo {
  std::string path;      // dotted key, e.g. "sim.duration_s"
  std::string kind;      // "number", "integer", "true|false", "string", "3 numbers", ...
  std::string unit;      // "s", "m", "deg", "1" (dimensionless) ...
  std::string range;     // accepted values, e.g. "> 0", "in [0, 1]"
  std::string fallback;  // the default, as text
  std::string meaning;   // one line
};

// Every key of the scenario format, in declaration order.
using KeyCatalog = std::vector<KeyInfo>;

// What one load shares across its sections: the file's name for errors, the --set
// overrides by dotted key, the catalog being described (if any) and the warnings.
struct YamlContext {
  std::string file;  // printable: control bytes (and invalid UTF-8) escaped
  std::map<std::string, std::string> overrides;  // dotted key -> "KEY=VALUE" as given
  KeyCatalog* catalog = nullptr;   // non-null: describing (every branch is declared)
  std::vector<std::string>* warnings = nullptr;
  // The dotted keys the user wrote (file or --set), for errors of derived checks.
  std::set<std::string> given;
  // Non-null: every numeric key's value as read (or its default), in the key's unit.
  std::map<std::string, std::vector<double>>* values = nullptr;
  bool describing() const { return catalog != nullptr; }
};

// s quoted for an error line: printable ASCII as is, other bytes as \xNN, \n as \n,
// at most max_chars characters of output (then "...").
std::string Quoted(std::string_view s, size_t max_chars = 60);
// A file's name as text safe in messages and JSON: control bytes as \xNN, and every byte
// past ASCII too when s is not valid UTF-8 (valid UTF-8 is kept).
std::string PrintableName(std::string_view s);
// s with newlines and carriage returns escaped (\n, \r): one line.
std::string OneLine(std::string_view s);
// True when s is well-formed UTF-8.
bool IsValidUtf8(std::string_view s);
// A number for an error line: integers exactly, else 6 significant digits.
std::string NumberText(double v);
// "" when the document n is of bounded size, else what is wrong: YAML aliases can make a
// node its own descendant (`&a [*a]`) or expand a short text into millions of nodes, which
// a recursive reader would follow forever. Bounds: depth 200, 200000 nodes visited.
std::string YamlSizeProblem(const YAML::Node& n);
// Levenshtein distance (for "did you mean").
size_t EditDistance(std::string_view a, std::string_view b);

class YamlSection {
 public:
  // node must be a map or null (an absent section); path is the dotted prefix ("sim").
  YamlSection(const YAML::Node& node, std::string path, YamlContext* ctx);

  // True when the user wrote the key (in the file or with --set).
  bool Has(const char* key) const;
  // Each reader declares the key (range, unit, meaning), and reads it into *out when
  // present; *out is left as it was (the default) when absent.
  void Number(const char* key, double* out, Range range, std::string_view unit,
              std::string_view meaning);
  void Integer(const char* key, int* out, int lo, int hi, std::string_view meaning);
  void Boolean(const char* key, bool* out, std::string_view meaning);
  void String(const char* key, std::string* out, std::string_view meaning);
  void Choice(const char* key, std::string* out, std::initializer_list<const char*> options,
              std::string_view meaning);
  void Vector3(const char* key, Vec3* out, Range range, std::string_view unit,
               std::string_view meaning);
  // n numbers into out[0..n), each value * to_si: a list of n, or one number for all n.
  void Numbers(const char* key, double* out, int n, Range range, std::string_view unit,
               std::string_view meaning, double to_si = 1.0);
  // A key read by the caller (lists of items): declared here with its own description;
  // returns the list (an empty node when absent), which must be a sequence (or, with
  // scalar_is_list, one value: a list of one).
  YAML::Node List(const char* key, std::string_view kind, std::string_view unit,
                  std::string_view fallback, std::string_view meaning, bool scalar_is_list = false);
  YamlSection Child(const char* key);
  // Records the value of a numeric key (n numbers, each divided by to_si) when asked (the
  // readers above do it; a caller that reads a List of numbers itself does it too).
  void Record(const char* key, const double* v, int n, double to_si = 1.0) const;
  // Throws on the first key that no reader asked for, listing the valid ones.
  void Finish() const;

  // Throws ConfigError "file:line: key: what", the line from `at` when it has one.
  [[noreturn]] void Fail(const YAML::Node& at, const std::string& key, const std::string& what) const;
  // Fails at the line of `key` in this section.
  [[noreturn]] void FailAtKey(const char* key, const std::string& what) const;
  // A warning line "file:line: key: what" (the run goes on).
  void Warn(const char* key, const std::string& what) const;
  std::string KeyPath(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  YamlContext& context() const { return *ctx_; }
  bool describing() const { return ctx_->describing(); }
  // The key's own node (for its line), or an empty node when absent.
  YAML::Node KeyNode(const char* key) const;
  // value as a number in range; errors are reported at `at` under `key`.
  double ToNumber(const YAML::Node& value, const YAML::Node& at, const std::string& key, Range range) const;
  // Where an error about key is reported: "file:line" or "--set KEY=VALUE".
  std::string Where(const YAML::Node& at, const std::string& key) const;

 private:
  // Declares a key; kind, range and fallback are callables giving the catalog's texts,
  // called only when describing.
  template <class Kind, class RangeFn, class FallbackFn>
  void Declare(const char* key, Kind kind, std::string_view unit, RangeFn range, FallbackFn fallback,
               std::string_view meaning);
  // One key of the mapping: its name, its key node (for the line) and its value.
  struct Entry {
    std::string name;
    YAML::Node key, value;
  };
  const Entry* Find(const char* key) const;
  YAML::Node Value(const char* key) const;  // the key's value (an empty node when absent)
  YAML::Node node_;
  std::vector<Entry> entries_;
  std::string path_;
  YamlContext* ctx_;
  std::vector<std::string> known_;  // declared keys, in order
};

}  // namespace tl
