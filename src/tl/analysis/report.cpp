#include "tl/analysis/report.h"

#include <charconv>
#include <cmath>
#include <stdexcept>

#include <nlohmann/json.hpp>

namespace tl {

// The page template, generated from report/ by cmake/embed_report.cmake.
const std::string& ReportTemplate();

namespace {

// Appends v as a JSON number with 10 significant digits (the CSV's), or null.
void AppendNumber(double v, std::string* out) {
  if (!std::isfinite(v)) {
    *out += "null";
    return;
  }
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 10);
  out->append(buf, res.ptr);
}

}  // namespace

std::string ReportDataJson(const std::vector<RunData>& runs) {
  std::string out = R"({"kind":)";
  out += runs.size() == 1 ? R"("run")" : R"("campaign")";
  out += R"(,"runs":[)";
  for (size_t r = 0; r < runs.size(); ++r) {
    const RunData& run = runs[r];
    if (r > 0) out += ',';
    out += R"({"name":)" + nlohmann::json(run.scenario).dump();
    out += R"(,"dir":)" + nlohmann::json(run.dir).dump();
    out += R"(,"columns":{)";
    // Column-wise: compact, and what the plots and the replay index by time.
    for (size_t c = 0; c < run.names.size(); ++c) {
      if (c > 0) out += ',';
      out += nlohmann::json(run.names[c]).dump() + ":[";
      const std::vector<double>& col = run.columns[c];
      for (size_t i = 0; i < col.size(); ++i) {
        if (i > 0) out += ',';
        AppendNumber(col[i], &out);
      }
      out += ']';
    }
    out += R"(},"summary":)";
    out += run.summary_json.empty() ? "null" : nlohmann::json::parse(run.summary_json).dump();
    out += '}';
  }
  out += "]}";
  return out;
}

std::string ReportHtml(const std::string& data_json) {
  static constexpr std::string_view kSlot = "<!--TL_DATA-->";
  const std::string& page = ReportTemplate();
  const size_t at = page.find(kSlot);
  if (at == std::string::npos) throw std::logic_error("report template has no data slot");
  // Inside <script type="application/json"> the text must not close the element: "</"
  // only occurs in JSON strings, where "<\/" means the same.
  std::string safe;
  safe.reserve(data_json.size());
  for (size_t i = 0; i < data_json.size(); ++i) {
    safe += data_json[i];
    if (data_json[i] == '<' && i + 1 < data_json.size() && data_json[i + 1] == '/') safe += '\\';
  }
  return page.substr(0, at) + safe + page.substr(at + kSlot.size());
}

}  // namespace tl
