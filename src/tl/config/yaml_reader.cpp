#include "tl/config/yaml_reader.h"

#include <charconv>
#include <cmath>
#include <sstream>

namespace tl {

namespace {
std::string Describe(const YAML::Node& n) {
  if (n.IsScalar()) return (n.Tag() == "!" ? "the quoted string '" : "'") + n.Scalar() + "'";
  if (n.IsSequence()) return "a list of " + std::to_string(n.size());
  if (n.IsMap()) return "a mapping";
  return "nothing";
}

std::string RangeText(const Range& r) {
  std::ostringstream s;
  if (r.hi >= 1e300) {
    s << (r.lo_open ? "> " : ">= ") << r.lo;
  } else {
    s << "in " << (r.lo_open ? "(" : "[") << r.lo << ", " << r.hi << "]";
  }
  return s.str();
}
}  // namespace

YamlSection::YamlSection(const YAML::Node& node, std::string path, const std::string* file)
    : node_(node), path_(std::move(path)), file_(file) {
  if (node_ && !node_.IsNull() && !node_.IsMap()) {
    Fail(node_, path_, "expected a mapping of keys, got " + Describe(node_));
  }
  // yaml-cpp keeps repeated keys; a strict reader refuses them.
  if (node_.IsMap()) {
    std::set<std::string> seen;
    for (const auto& kv : node_) {
      const std::string k = kv.first.Scalar();
      if (!seen.insert(k).second) {
        const int first = KeyNode(k.c_str()).Mark().line + 1;
        Fail(kv.first, KeyPath(k), "duplicate key (first given at line " + std::to_string(first) + ")");
      }
    }
  }
}

YAML::Node YamlSection::KeyNode(const char* key) const {
  if (node_.IsMap()) {
    for (const auto& kv : node_) {
      if (kv.first.Scalar() == key) return kv.first;
    }
  }
  return YAML::Node();
}

void YamlSection::FailAtKey(const char* key, const std::string& what) const {
  Fail(KeyNode(key), KeyPath(key), what);
}

void YamlSection::Fail(const YAML::Node& at, const std::string& key, const std::string& what) const {
  std::string where = *file_;
  if (at && at.Mark().line >= 0) where += ":" + std::to_string(at.Mark().line + 1);
  throw ConfigError(where + ": " + (key.empty() ? "" : key + ": ") + what);
}

bool YamlSection::Has(const char* key) const { return node_.IsMap() && node_[key]; }

double YamlSection::ToNumber(const YAML::Node& n, const YAML::Node& at, const std::string& key,
                             Range r) const {
  // A quoted scalar is a string in YAML, even when it spells a number.
  if (!n.IsScalar() || n.Tag() == "!") Fail(at, key, "expected a number, got " + Describe(n));
  const std::string& s = n.Scalar();
  double v = 0.0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size() || !std::isfinite(v)) {
    Fail(at, key, "expected a number, got " + Describe(n));
  }
  const bool low = r.lo_open ? v <= r.lo : v < r.lo;
  if (low || v > r.hi) Fail(at, key, "value " + s + " out of range: must be " + RangeText(r));
  return v;
}

void YamlSection::Number(const char* key, double* out, Range range) {
  known_.insert(key);
  if (Has(key)) *out = ToNumber(node_[key], KeyNode(key), KeyPath(key), range);
}

void YamlSection::Integer(const char* key, int* out, int lo, int hi) {
  known_.insert(key);
  if (!Has(key)) return;
  const double v = ToNumber(node_[key], KeyNode(key), KeyPath(key), Range::Closed(lo, hi));
  if (v != std::floor(v)) FailAtKey(key, "expected a whole number, got " + Describe(node_[key]));
  *out = static_cast<int>(v);
}

void YamlSection::Boolean(const char* key, bool* out) {
  known_.insert(key);
  if (!Has(key)) return;
  const YAML::Node n = node_[key];
  if (n.IsScalar() && (n.Scalar() == "true" || n.Scalar() == "false")) {
    *out = n.Scalar() == "true";
  } else {
    FailAtKey(key, "expected true or false, got " + Describe(n));
  }
}

void YamlSection::String(const char* key, std::string* out) {
  known_.insert(key);
  if (!Has(key)) return;
  const YAML::Node n = node_[key];
  if (!n.IsScalar()) FailAtKey(key, "expected a string, got " + Describe(n));
  *out = n.Scalar();
}

void YamlSection::Choice(const char* key, std::string* out, std::initializer_list<const char*> options) {
  std::string v = *out;
  String(key, &v);
  std::string list;
  for (const char* o : options) {
    if (v == o) {
      *out = v;
      return;
    }
    list += (list.empty() ? "" : ", ") + std::string(o);
  }
  FailAtKey(key, "'" + v + "' is not one of: " + list);
}

void YamlSection::Vector3(const char* key, Vec3* out, Range range) {
  known_.insert(key);
  if (!Has(key)) return;
  const YAML::Node n = node_[key];
  if (!n.IsSequence() || n.size() != 3) FailAtKey(key, "expected a list of 3 numbers, got " + Describe(n));
  for (int i = 0; i < 3; ++i) (*out)[i] = ToNumber(n[i], n[i], KeyPath(key), range);
}

void YamlSection::Numbers(const char* key, double* out, int n, Range range) {
  known_.insert(key);
  if (!Has(key)) return;
  const YAML::Node v = node_[key];
  if (v.IsScalar()) {
    const double x = ToNumber(v, KeyNode(key), KeyPath(key), range);
    for (int i = 0; i < n; ++i) out[i] = x;
    return;
  }
  if (!v.IsSequence() || static_cast<int>(v.size()) != n) {
    FailAtKey(key, "expected a number or a list of " + std::to_string(n) + " numbers, got " + Describe(v));
  }
  for (int i = 0; i < n; ++i) out[i] = ToNumber(v[i], v[i], KeyPath(key), range);
}

YamlSection YamlSection::Child(const char* key) {
  known_.insert(key);
  return YamlSection(Has(key) ? node_[key] : YAML::Node(), KeyPath(key), file_);
}

YAML::Node YamlSection::List(const char* key) {
  known_.insert(key);
  if (!Has(key)) return YAML::Node();
  const YAML::Node n = node_[key];
  if (!n.IsSequence()) FailAtKey(key, "expected a list, got " + Describe(n));
  return n;
}

void YamlSection::Finish() const {
  if (!node_.IsMap()) return;
  for (const auto& kv : node_) {
    const std::string k = kv.first.as<std::string>();
    if (!known_.count(k)) Fail(kv.first, KeyPath(k), "unknown key");
  }
}

}  // namespace tl
