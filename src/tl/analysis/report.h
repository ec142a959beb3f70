// `tetherland report`: one self-contained HTML page (3D replay, plots, metrics). The
// page is two parts kept apart: the data, a JSON object built here from runs read by
// LoadRun, and the drawing code, a JavaScript bundle built from report/ by esbuild at
// build time and compiled into the program.
#pragma once

#include <string>
#include <vector>

#include "tl/analysis/run_data.h"

namespace tl {

// The page's data: {"kind": "run" (one run) or "campaign", "runs": [{"name", "dir",
// "columns": {name: [values]}, "summary": {...} or null}]}. Values keep the CSV's 10
// significant digits; NaN and infinities become null.
std::string ReportDataJson(const std::vector<RunData>& runs);

// The page: the embedded template with data_json placed in its data element.
std::string ReportHtml(const std::string& data_json);

}  // namespace tl
