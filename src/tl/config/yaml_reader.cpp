#include "tl/config/yaml_reader.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>

namespace tl {

namespace {

// Appends byte c as \xNN (upper-case hex).
void AppendHex(unsigned char c, std::string* out) {
  char hex[5];
  std::snprintf(hex, sizeof hex, "\\x%02X", c);
  *out += hex;
}

// Escapes s for an error line (see Quoted), without the quotes: at most max_chars
// characters of output (an escape counts its four), then "...".
std::string Escaped(std::string_view s, size_t max_chars) {
  std::string out;
  for (unsigned char c : s) {
    if (out.size() >= max_chars) {
      out += "...";
      break;
    }
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c < 0x20 || c >= 0x7f) {
      AppendHex(c, &out);
    } else {
      out += static_cast<char>(c);
    }
  }
  return out;
}

// True for a scalar that YAML types as a number: plain (untagged) or tagged !!int/!!float.
bool NumericTag(const YAML::Node& n) {
  const std::string& t = n.Tag();
  return t == "?" || t == "tag:yaml.org,2002:int" || t == "tag:yaml.org,2002:float";
}

bool BoolTag(const YAML::Node& n) { return n.Tag() == "?" || n.Tag() == "tag:yaml.org,2002:bool"; }

std::string Describe(const YAML::Node& n) {
  if (n.IsScalar()) {
    if (n.Tag() == "!") return "the quoted string " + Quoted(n.Scalar());
    if (n.Tag() != "?") return Quoted(n.Scalar()) + " tagged " + Quoted(n.Tag(), 30);
    return Quoted(n.Scalar());
  }
  if (n.IsSequence()) return "a list of " + std::to_string(n.size());
  if (n.IsMap()) return "a mapping";
  return "nothing";
}

std::string RangeText(const Range& r) {
  if (r.lo <= -Range::kBig && r.hi >= Range::kBig) return "at most 1e12 in magnitude";
  if (r.hi >= Range::kBig) return (r.lo_open ? "> " : ">= ") + NumberText(r.lo) + " (at most 1e12)";
  return std::string("in ") + (r.lo_open ? "(" : "[") + NumberText(r.lo) + ", " + NumberText(r.hi) + "]";
}

// A default value for the catalog: 6 significant digits.
std::string ShortNumber(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string ListText(const double* v, int n) {
  bool same = true;
  for (int i = 1; i < n; ++i) same = same && v[i] == v[0];
  if (same) return ShortNumber(v[0]);
  std::string s = "[";
  for (int i = 0; i < n; ++i) s += (i ? ", " : "") + ShortNumber(v[i]);
  return s + "]";
}

}  // namespace

std::string Quoted(std::string_view s, size_t max_chars) { return "'" + Escaped(s, max_chars) + "'"; }

std::string PrintableName(std::string_view s) {
  if (!IsValidUtf8(s)) return Escaped(s, 4096);
  std::string out;
  for (unsigned char c : s) {
    if (c < 0x20 || c == 0x7f) {
      AppendHex(c, &out);
    } else {
      out += static_cast<char>(c);
    }
  }
  return out;
}

std::string OneLine(std::string_view s) {
  std::string out;
  for (char c : s) out += c == '\n' ? std::string("\\n") : c == '\r' ? std::string("\\r") : std::string(1, c);
  return out;
}

bool IsValidUtf8(std::string_view s) {
  size_t i = 0;
  while (i < s.size()) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    if (c < 0x80) {
      ++i;
      continue;
    }
    // Lead byte: the number of continuation bytes and the code point's first bits.
    size_t n = 0;
    unsigned cp = 0;
    if ((c >> 5) == 0x6) {
      n = 1, cp = c & 0x1Fu;
    } else if ((c >> 4) == 0xE) {
      n = 2, cp = c & 0x0Fu;
    } else if ((c >> 3) == 0x1E) {
      n = 3, cp = c & 0x07u;
    } else {
      return false;
    }
    if (i + n >= s.size()) return false;
    for (size_t k = 1; k <= n; ++k) {
      const unsigned char d = static_cast<unsigned char>(s[i + k]);
      if ((d >> 6) != 0x2) return false;
      cp = (cp << 6) | (d & 0x3Fu);
    }
    // Overlong forms, surrogates and values past U+10FFFF.
    if ((n == 1 && cp < 0x80) || (n == 2 && cp < 0x800) || (n == 3 && (cp < 0x10000 || cp > 0x10FFFF)) ||
        (cp >= 0xD800 && cp <= 0xDFFF)) {
      return false;
    }
    i += n + 1;
  }
  return true;
}

std::string NumberText(double v) {
  char buf[40];
  if (std::isfinite(v) && v == std::floor(v) && std::abs(v) < 1e15) {
    std::snprintf(buf, sizeof buf, "%.0f", v);
  } else {
    std::snprintf(buf, sizeof buf, "%.6g", v);
  }
  return buf;
}

namespace {
bool WithinBounds(const YAML::Node& n, int depth, long long* budget) {
  if (depth > 200 || --*budget < 0) return false;
  if (n.IsSequence()) {
    for (const YAML::Node& item : n) {
      if (!WithinBounds(item, depth + 1, budget)) return false;
    }
  } else if (n.IsMap()) {
    for (const auto& kv : n) {
      if (!WithinBounds(kv.first, depth + 1, budget) || !WithinBounds(kv.second, depth + 1, budget)) return false;
    }
  }
  return true;
}
}  // namespace

std::string YamlSizeProblem(const YAML::Node& n) {
  long long budget = 200000;
  if (WithinBounds(n, 0, &budget)) return "";
  return budget < 0 ? "the document expands to more than 200000 values (YAML aliases repeated?)"
                    : "nested more than 200 levels deep (an alias that contains itself?)";
}

size_t EditDistance(std::string_view a, std::string_view b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

YamlSection::YamlSection(const YAML::Node& node, std::string path, YamlContext* ctx)
    : node_(node), path_(std::move(path)), ctx_(ctx) {
  if (node_ && !node_.IsNull() && !node_.IsMap()) {
    Fail(node_, path_, "expected a mapping of keys, got " + Describe(node_));
  }
  if (!node_.IsMap()) return;
  // Keys are plain names; yaml-cpp keeps repeated keys, a strict reader refuses them.
  // The entries are kept in a vector: yaml-cpp's lookups scan the map and allocate.
  for (const auto& kv : node_) {
    if (!kv.first.IsScalar()) {
      Fail(kv.first, path_, "a key must be a plain name, got " + Describe(kv.first) + " as a key");
    }
    const std::string& k = kv.first.Scalar();
    if (const Entry* e = Find(k.c_str())) {
      Fail(kv.first, KeyPath(k), "duplicate key (first given at line " + std::to_string(e->key.Mark().line + 1) + ")");
    }
    entries_.push_back({k, kv.first, kv.second});
  }
}

const YamlSection::Entry* YamlSection::Find(const char* key) const {
  for (const Entry& e : entries_) {
    if (e.name == key) return &e;
  }
  return nullptr;
}

YAML::Node YamlSection::KeyNode(const char* key) const {
  const Entry* e = Find(key);
  return e ? e->key : YAML::Node();
}

YAML::Node YamlSection::Value(const char* key) const {
  const Entry* e = Find(key);
  return e ? e->value : YAML::Node();
}

bool YamlSection::Has(const char* key) const { return Find(key) != nullptr; }

std::string YamlSection::Where(const YAML::Node& at, const std::string& key) const {
  // A key set by --set (or inside a section set by --set) is named by that argument.
  for (const auto& [k, arg] : ctx_->overrides) {
    if (key == k || key.starts_with(k + ".") || key.starts_with(k + "[")) return "--set " + Quoted(arg, 80);
  }
  // The file's name is made printable once, by the loader.
  std::string where = ctx_->file.empty() ? "<scenario>" : ctx_->file;
  if (at && at.Mark().line >= 0) where += ":" + std::to_string(at.Mark().line + 1);
  return where;
}

void YamlSection::Fail(const YAML::Node& at, const std::string& key, const std::string& what) const {
  std::string msg = Where(at, key) + ": " + (key.empty() ? "" : Escaped(key, 120) + ": ") + what;
  throw ConfigError(OneLine(msg));  // one line whatever was echoed
}

void YamlSection::FailAtKey(const char* key, const std::string& what) const {
  Fail(KeyNode(key), KeyPath(key), what);
}

void YamlSection::Warn(const char* key, const std::string& what) const {
  if (ctx_->warnings == nullptr) return;
  const std::string k = key[0] == '\0' ? path_ : KeyPath(key);
  ctx_->warnings->push_back(Where(key[0] == '\0' ? node_ : KeyNode(key), k) + ": " + k + ": " + what);
}

template <class Kind, class RangeFn, class FallbackFn>
void YamlSection::Declare(const char* key, Kind kind, std::string_view unit, RangeFn range, FallbackFn fallback,
                          std::string_view meaning) {
  known_.emplace_back(key);
  if (Has(key)) ctx_->given.insert(KeyPath(key));
  // The texts of the catalog are made only when describing (a load reads ~250 keys).
  if (ctx_->catalog != nullptr) {
    ctx_->catalog->push_back({KeyPath(key), std::string(kind()), std::string(unit), std::string(range()),
                              std::string(fallback()), std::string(meaning)});
  }
}

void YamlSection::Record(const char* key, const double* v, int n, double to_si) const {
  if (ctx_->values == nullptr) return;
  std::vector<double>& out = (*ctx_->values)[KeyPath(key)];
  out.assign(v, v + n);
  for (double& x : out) x /= to_si;
}

double YamlSection::ToNumber(const YAML::Node& n, const YAML::Node& at, const std::string& key,
                             Range r) const {
  // Only a plain scalar (or one tagged !!int / !!float) is a number: a quoted or
  // !!str-tagged scalar is a string, in a file and in --set alike.
  if (!n.IsScalar() || !NumericTag(n)) Fail(at, key, "expected a number, got " + Describe(n));
  std::string_view s = n.Scalar();
  if (s.starts_with('+')) s.remove_prefix(1);
  double v = 0.0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size() || !std::isfinite(v) || s.empty()) {
    Fail(at, key, "expected a number, got " + Describe(n));
  }
  const bool low = r.lo_open ? v <= r.lo : v < r.lo;
  if (low || v > r.hi) Fail(at, key, "value " + Quoted(n.Scalar()) + " out of range: must be " + RangeText(r));
  return v;
}

void YamlSection::Number(const char* key, double* out, Range range, std::string_view unit,
                         std::string_view meaning) {
  Declare(key, [] { return "number"; }, unit, [&] { return RangeText(range); }, [&] { return ShortNumber(*out); }, meaning);
  if (Has(key)) *out = ToNumber(Value(key), KeyNode(key), KeyPath(key), range);
  Record(key, out, 1);
}

void YamlSection::Integer(const char* key, int* out, int lo, int hi, std::string_view meaning) {
  const Range r = Range::Closed(lo, hi);
  Declare(key, [] { return "integer"; }, "1", [&] { return RangeText(r); }, [&] { return std::to_string(*out); }, meaning);
  if (Has(key)) {
    const double v = ToNumber(Value(key), KeyNode(key), KeyPath(key), r);
    if (v != std::floor(v)) FailAtKey(key, "expected a whole number, got " + Describe(Value(key)));
    *out = static_cast<int>(v);
  }
  const double as_double = *out;
  Record(key, &as_double, 1);
}

void YamlSection::Boolean(const char* key, bool* out, std::string_view meaning) {
  Declare(key, [] { return "true|false"; }, "", [] { return "true, false"; }, [&] { return *out ? "true" : "false"; },
          meaning);
  if (!Has(key)) return;
  const YAML::Node n = Value(key);
  if (n.IsScalar() && BoolTag(n) && (n.Scalar() == "true" || n.Scalar() == "false")) {
    *out = n.Scalar() == "true";
  } else {
    FailAtKey(key, "expected true or false, got " + Describe(n));
  }
}

void YamlSection::String(const char* key, std::string* out, std::string_view meaning) {
  Declare(key, [] { return "string"; }, "", [] { return "text (UTF-8)"; },
          [&] { return out->empty() ? std::string("(none)") : *out; }, meaning);
  if (!Has(key)) return;
  const YAML::Node n = Value(key);
  if (!n.IsScalar()) FailAtKey(key, "expected a string, got " + Describe(n));
  if (!IsValidUtf8(n.Scalar())) FailAtKey(key, "not valid UTF-8: " + Quoted(n.Scalar()));
  *out = n.Scalar();
}

void YamlSection::Choice(const char* key, std::string* out, std::initializer_list<const char*> options,
                         std::string_view meaning) {
  std::string list;
  for (const char* o : options) list += (list.empty() ? "" : ", ") + std::string(o);
  Declare(key, [] { return "choice"; }, "", [&] { return list; }, [&] { return *out; }, meaning);
  if (!Has(key)) return;
  const YAML::Node n = Value(key);
  if (!n.IsScalar()) FailAtKey(key, "expected one of " + list + ", got " + Describe(n));
  for (const char* o : options) {
    if (n.Scalar() == o) {
      *out = o;
      return;
    }
  }
  FailAtKey(key, Quoted(n.Scalar()) + " is not one of: " + list);
}

void YamlSection::Vector3(const char* key, Vec3* out, Range range, std::string_view unit,
                          std::string_view meaning) {
  Declare(key, [] { return "3 numbers"; }, unit, [&] { return RangeText(range); },
          [&] { return ListText(out->data(), 3); }, meaning);
  if (Has(key)) {
    const YAML::Node n = Value(key);
    if (!n.IsSequence() || n.size() != 3) FailAtKey(key, "expected a list of 3 numbers, got " + Describe(n));
    for (int i = 0; i < 3; ++i) (*out)[i] = ToNumber(n[i], n[i], KeyPath(key), range);
  }
  Record(key, out->data(), 3);
}

void YamlSection::Numbers(const char* key, double* out, int n, Range range, std::string_view unit,
                          std::string_view meaning, double to_si) {
  Declare(key, [&] { return n == 1 ? std::string("number") : "number or " + std::to_string(n) + " numbers"; }, unit,
          [&] { return RangeText(range); },
          [&] {
            std::vector<double> shown(out, out + n);
            for (double& v : shown) v /= to_si;
            return ListText(shown.data(), n);
          },
          meaning);
  if (Has(key)) {
    const YAML::Node v = Value(key);
    if (v.IsScalar()) {
      const double x = ToNumber(v, KeyNode(key), KeyPath(key), range);
      for (int i = 0; i < n; ++i) out[i] = x * to_si;
    } else if (!v.IsSequence() || static_cast<int>(v.size()) != n) {
      FailAtKey(key, "expected a number or a list of " + std::to_string(n) + " numbers, got " + Describe(v));
    } else {
      for (int i = 0; i < n; ++i) out[i] = ToNumber(v[i], v[i], KeyPath(key), range) * to_si;
    }
  }
  Record(key, out, n, to_si);
}

YAML::Node YamlSection::List(const char* key, std::string_view kind, std::string_view unit,
                             std::string_view fallback, std::string_view meaning, bool scalar_is_list) {
  Declare(key, [&] { return kind; }, unit, [] { return ""; }, [&] { return fallback; }, meaning);
  if (!Has(key)) return YAML::Node();
  const YAML::Node n = Value(key);
  if (scalar_is_list && n.IsScalar()) {
    YAML::Node one(YAML::NodeType::Sequence);
    one.push_back(n);
    return one;
  }
  if (!n.IsSequence()) FailAtKey(key, "expected a list, got " + Describe(n));
  return n;
}

YamlSection YamlSection::Child(const char* key) {
  known_.emplace_back(key);
  return YamlSection(Has(key) ? Value(key) : YAML::Node(), KeyPath(key), ctx_);
}

void YamlSection::Finish() const {
  for (const Entry& e : entries_) {
    const std::string& k = e.name;
    if (std::find(known_.begin(), known_.end(), k) != known_.end()) continue;
    // The valid keys here, the closest to what was written first.
    std::vector<std::string> valid = known_;
    std::stable_sort(valid.begin(), valid.end(), [&](const std::string& a, const std::string& b) {
      return EditDistance(k, a) < EditDistance(k, b);
    });
    std::string what = "unknown key";
    if (!valid.empty() && EditDistance(k, valid[0]) <= std::max<size_t>(2, valid[0].size() / 3)) {
      what += "; did you mean " + KeyPath(valid[0]) + "?";
    }
    std::string list;
    for (size_t i = 0; i < valid.size() && i < 12; ++i) list += (i ? ", " : "") + valid[i];
    if (valid.size() > 12) list += ", ... (" + std::to_string(valid.size() - 12) + " more)";
    what += " Valid keys" + (path_.empty() ? std::string(" at the top") : " in " + path_) + ": " + list;
    Fail(e.key, KeyPath(k), what);
  }
}

}  // namespace tl
