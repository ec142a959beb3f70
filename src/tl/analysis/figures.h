// The paper's figures from a run's output, drawn in-process with PLplot's C++ API
// (cairo drivers): fig4_states (Fig. 4), fig5_inputs (Fig. 5) and tracking_errors.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "tl/analysis/run_data.h"

namespace tl {

// Image formats of `tetherland plot`.
enum class FigureFormat { kPng, kSvg, kPdf };

// "png", "svg" or "pdf"; nullopt otherwise.
std::optional<FigureFormat> ParseFigureFormat(std::string_view name);

// Pixel size of each figure for PNG (SVG and PDF use the same size in points at 90 dpi).
struct FigureSize {
  int width_px;
  int height_px;
};
FigureSize Fig4Size();
FigureSize Fig5Size();
FigureSize TrackingErrorsSize();

// Writes out_dir/{fig4_states,fig5_inputs,tracking_errors}.<ext>, each under a temporary
// name then renamed; returns the paths. Throws AnalysisError when a column it needs is
// missing or a file cannot be written.
std::vector<std::string> WriteFigures(const RunData& run, const std::string& out_dir,
                                      FigureFormat format);

}  // namespace tl
