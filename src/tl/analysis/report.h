// `tetherland report`: one self-contained HTML page (3D replay, plots, metrics). The
// page is two parts kept apart: the data, a JSON object built here from runs read by
// LoadRun, and the drawing code, a JavaScript bundle built from report/ by esbuild at
// build time and compiled into the program.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "tl/analysis/run_data.h"

namespace tl {

// What the page draws of a long run is decimated (trajectory.csv never is), so a page of
// any length stays small: at most kReportMaxFrames frames, and at most
// kReportMaxFrameValues values in them (fewer frames for a CSV with many columns).
inline constexpr size_t kReportMaxFrames = 2000;
inline constexpr size_t kReportMaxFrameValues = 100000;

// The rows of a run of `rows` rows and `cols` columns the page keeps as frames: all of
// them when they fit, else uniformly spaced rows from the first to the last (at most
// kReportMaxFrames, and at most kReportMaxFrameValues / cols but never fewer than 2).
std::vector<size_t> ReportFrameRows(size_t rows, size_t cols);

// The page's data: {"kind": "run" (one run) or "campaign", "runs": [{
//   "name", "dir",
//   "rows_total": the CSV's data rows,
//   "frame_rows": the CSV row (0 = first data row) of each frame,
//   "columns": {name: [value at each frame]},
//   "peaks": {name: {"t": [s], "v": [values]}}: per column, the minimum and maximum of
//       each bucket of rows (kReportMaxFrames / 4 buckets over the run) that are not frames,
//       so the plots keep every peak ({} when nothing is decimated),
//   "stop": {"t_s", "reason"} of a diverged run (summary's sim_time_s, reason), else null,
//   "summary": {...} or null}]}.
// Values keep the CSV's 10 significant digits; NaN and infinities become null.
std::string ReportDataJson(const std::vector<RunData>& runs);

// The page: the embedded template with data_json placed in its data element.
std::string ReportHtml(const std::string& data_json);

}  // namespace tl
