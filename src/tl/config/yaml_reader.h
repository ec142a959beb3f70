// Strict reading of one YAML mapping: every key must be asked for, every value must have
// the expected type and range. Errors throw ConfigError with "file:line: key: what".
#pragma once

#include <initializer_list>
#include <set>
#include <stdexcept>
#include <string>

#include <yaml-cpp/yaml.h>

#include "tl/common/rotation.h"

namespace tl {

// Bad scenario input; the message is one line naming the file, the line, the key.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Accepted interval of a number.
struct Range {
  double lo, hi;
  bool lo_open = false;
  static Range Any() { return {-1e300, 1e300}; }
  static Range Positive() { return {0.0, 1e300, true}; }
  static Range NonNegative() { return {0.0, 1e300}; }
  static Range Closed(double a, double b) { return {a, b}; }
};

class YamlSection {
 public:
  // node must be a map or null (an absent section); path is the dotted prefix ("sim").
  YamlSection(const YAML::Node& node, std::string path, const std::string* file);

  bool Has(const char* key) const;
  // Each reader marks the key as known and leaves *out as it was when the key is absent.
  void Number(const char* key, double* out, Range range = Range::Any());
  void Integer(const char* key, int* out, int lo, int hi);
  void Boolean(const char* key, bool* out);
  void String(const char* key, std::string* out);
  void Choice(const char* key, std::string* out, std::initializer_list<const char*> options);
  void Vector3(const char* key, Vec3* out, Range range = Range::Any());
  // n numbers into out[0..n): a list of n, or one number for all n.
  void Numbers(const char* key, double* out, int n, Range range = Range::Any());
  YamlSection Child(const char* key);
  // A list under key (empty node when absent); the caller reads its items.
  YAML::Node List(const char* key);
  // Throws on the first key that no reader asked for.
  void Finish() const;

  // Throws ConfigError "file:line: key: what", the line from `at` when it has one.
  [[noreturn]] void Fail(const YAML::Node& at, const std::string& key, const std::string& what) const;
  // Fails at the line of `key` in this section (no line when the key came from --set).
  [[noreturn]] void FailAtKey(const char* key, const std::string& what) const;
  std::string KeyPath(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  const std::string& file() const { return *file_; }
  // The key's own node (for its line), or an empty node when absent.
  YAML::Node KeyNode(const char* key) const;
  // value as a number in range; errors are reported at `at`.
  double ToNumber(const YAML::Node& value, const YAML::Node& at, const std::string& key, Range range) const;

 private:
  YAML::Node node_;
  std::string path_;
  const std::string* file_;
  std::set<std::string> known_;
};

}  // namespace tl
