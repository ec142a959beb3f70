#include "tl/config/inputs_csv.h"

#include <charconv>
#include <cmath>
#include <fstream>

#include "tl/config/yaml_reader.h"

namespace tl {

std::vector<InputSample> LoadInputsCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open input CSV file");
  std::string line;
  if (!std::getline(in, line)) throw ConfigError(path + ":1: empty file, expected header t,a,b,dcol,dped,F");
  if (!line.empty() && line.back() == '\r') line.pop_back();
  if (line != "t,a,b,dcol,dped,F") {
    throw ConfigError(path + ":1: header must be exactly t,a,b,dcol,dped,F, got '" + line + "'");
  }
  std::vector<InputSample> rows;
  for (int lineno = 2; std::getline(in, line); ++lineno) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    // Six comma-separated finite numbers.
    double v[6];
    const char* p = line.data();
    const char* end = p + line.size();
    for (int i = 0; i < 6; ++i) {
      const auto [q, ec] = std::from_chars(p, end, v[i]);
      const bool sep_ok = i < 5 ? (q < end && *q == ',') : q == end;
      if (ec != std::errc() || !sep_ok || !std::isfinite(v[i])) {
        throw ConfigError(path + ":" + std::to_string(lineno) + ": expected 6 comma-separated numbers, got '" + line + "'");
      }
      if (i < 5) p = q + 1;
    }
    if (!rows.empty() && v[0] <= rows.back().t_s) {
      throw ConfigError(path + ":" + std::to_string(lineno) + ": t must increase from row to row");
    }
    rows.push_back({v[0], {v[1], v[2], v[3], v[4], v[5]}});
  }
  if (rows.empty()) throw ConfigError(path + ": no data rows after the header");
  return rows;
}

const Inputs& HoldInput(const std::vector<InputSample>& s, double t, size_t* cursor) {
  while (*cursor + 1 < s.size() && s[*cursor + 1].t_s <= t + 1e-12) ++*cursor;
  return s[*cursor].u;
}

}  // namespace tl
