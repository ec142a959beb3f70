#include "tl/analysis/report.h"

#include <algorithm>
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

std::vector<size_t> ReportFrameRows(size_t rows, size_t cols) {
  const size_t cap = std::min(kReportMaxFrames,
                              std::max<size_t>(2, kReportMaxFrameValues / std::max<size_t>(1, cols)));
  std::vector<size_t> out;
  if (rows <= cap) {
    out.resize(rows);
    for (size_t i = 0; i < rows; ++i) out[i] = i;
    return out;
  }
  // Every stride-th row from the first, then the last: at most cap rows.
  const size_t stride = (rows - 1 + cap - 2) / (cap - 1);
  for (size_t i = 0; i < rows; i += stride) out.push_back(i);
  if (out.back() != rows - 1) out.push_back(rows - 1);
  return out;
}

std::string ReportDataJson(const std::vector<RunData>& runs) {
  std::string out = R"({"kind":)";
  out += runs.size() == 1 ? R"("run")" : R"("campaign")";
  out += R"(,"runs":[)";
  for (size_t r = 0; r < runs.size(); ++r) {
    const RunData& run = runs[r];
    const size_t rows = run.rows();
    const std::vector<size_t> frames = ReportFrameRows(rows, run.names.size());
    const bool decimated = frames.size() < rows;
    if (r > 0) out += ',';
    out += R"({"name":)" + nlohmann::json(run.scenario).dump();
    out += R"(,"dir":)" + nlohmann::json(run.dir).dump();
    out += R"(,"rows_total":)" + std::to_string(rows);
    out += R"(,"frame_rows":[)";
    for (size_t k = 0; k < frames.size(); ++k) {
      if (k > 0) out += ',';
      out += std::to_string(frames[k]);
    }
    // Frames column-wise: compact, and what the plots and the replay index by time.
    out += R"(],"columns":{)";
    for (size_t c = 0; c < run.names.size(); ++c) {
      if (c > 0) out += ',';
      out += nlohmann::json(run.names[c]).dump() + ":[";
      const std::vector<double>& col = run.columns[c];
      for (size_t k = 0; k < frames.size(); ++k) {
        if (k > 0) out += ',';
        AppendNumber(col[frames[k]], &out);
      }
      out += ']';
    }
    // Peaks: each bucket's extreme rows that are not frames, per column.
    out += R"(},"peaks":{)";
    if (decimated) {
      std::vector<bool> is_frame(rows, false);
      for (size_t i : frames) is_frame[i] = true;
      const std::vector<double>& t = run.Column("t");
      const size_t buckets = std::max<size_t>(1, kReportMaxFrames / 4);
      bool first_col = true;
      std::string ts, vs;
      for (size_t c = 0; c < run.names.size(); ++c) {
        if (run.names[c] == "t") continue;
        const std::vector<double>& col = run.columns[c];
        ts.clear();
        vs.clear();
        for (size_t b = 0; b < buckets; ++b) {
          const size_t lo = b * rows / buckets, hi = (b + 1) * rows / buckets;
          size_t i_min = rows, i_max = rows;
          for (size_t i = lo; i < hi; ++i) {
            if (!std::isfinite(col[i])) continue;
            if (i_min == rows || col[i] < col[i_min]) i_min = i;
            if (i_max == rows || col[i] > col[i_max]) i_max = i;
          }
          // In row order, each once, frames left out (they are in the page already).
          size_t picks[2] = {std::min(i_min, i_max), std::max(i_min, i_max)};
          for (int k = 0; k < 2; ++k) {
            const size_t i = picks[k];
            if (i == rows || is_frame[i] || (k == 1 && i == picks[0])) continue;
            if (!ts.empty()) ts += ',', vs += ',';
            AppendNumber(t[i], &ts);
            AppendNumber(col[i], &vs);
          }
        }
        if (ts.empty()) continue;
        if (!first_col) out += ',';
        first_col = false;
        out += nlohmann::json(run.names[c]).dump() + R"(:{"t":[)" + ts + R"(],"v":[)" + vs + "]}";
      }
    }
    out += R"(},"stop":)";
    if (run.diverged()) {
      out += R"({"t_s":)";
      AppendNumber(run.stop_time_s(), &out);
      out += R"(,"reason":)" +
             nlohmann::json(run.reason).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) +
             "}";
    } else {
      out += "null";
    }
    out += R"(,"summary":)";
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
