// The paper's figures from a run's output, drawn in-process with PLplot's C++ API
// (cairo drivers): fig4_states (Fig. 4), fig5_inputs (Fig. 5) and tracking_errors.
// Two steps kept apart: PlanFigures turns a run into figure descriptions (curves, styles,
// markers, titles: plain data a test can read), RenderFigure draws one with PLplot.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "tl/analysis/run_data.h"

namespace tl {

// Image formats of `tetherland plot`.
enum class FigureFormat { kPng, kSvg, kPdf };

// Every file name WriteFigures can write into a folder: each figure in each format.
std::vector<std::string> FigureFileNames();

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

// Colours of a figure (PLplot colour-map-0 slots, set when a figure is drawn).
enum class FigureColour { kWhite, kBlack, kBlue, kRed, kGreen, kGrey, kOrange, kLightBlue };

// Line styles that tell curves apart in black and white print (PLplot's pllsty patterns).
enum class FigureStroke { kSolid, kShortDash, kLongDash, kDashDot };

// One curve: y[i] (already in the panel's unit) against the run's t[i]; NaN splits it.
struct FigureCurve {
  std::vector<double> y;
  FigureColour colour;
  FigureStroke stroke;
  double width;  // PLplot line width (1 = the default pen)
  std::string label;
};

// A vertical line at t_s with a label above the panel: the settle time, or where a diverged
// run stopped.
struct FigureMarker {
  enum class Kind { kSettle, kStop };
  Kind kind;
  double t_s;
  std::string label;
};

// One panel: curves (drawn in order, the last on top), horizontal limit lines, markers.
struct FigurePanel {
  std::string y_label;  // with units
  std::vector<FigureCurve> curves;
  std::vector<double> limits;  // horizontal lines in the panel's unit, dashed
  std::vector<FigureMarker> markers;
  bool legend = false;  // a legend of the curves, outside the panel on its right
};

// One figure: a title, an alert line under it (a diverged run's "diverged: <reason>", in
// red; empty otherwise), an optional figure-wide legend and panels in a grid of `cols`
// columns filled row by row, all against t over [t0_s, t1_s].
struct FigurePlan {
  std::string stem;  // file name without extension
  FigureSize size;
  std::string title;
  std::string alert;
  int cols = 1;
  std::vector<FigurePanel> panels;
  std::vector<FigureCurve> legend;  // curves with no data: the figure-wide legend's entries
  double t0_s = 0.0, t1_s = 1.0;
};

// The three figures of run: fig4_states, fig5_inputs, tracking_errors. A diverged run gets
// a stop marker on every panel and the alert; a run with an estimated deck
// (RunData::has_deck_estimate) gets it beside the true deck in fig4_states. Throws
// AnalysisError when a column it needs is missing.
std::vector<FigurePlan> PlanFigures(const RunData& run);

// Draws plan against t into out_dir/<stem>.<ext> under a temporary name then renamed;
// returns the path. Throws AnalysisError when the file cannot be written.
std::string RenderFigure(const FigurePlan& plan, const std::vector<double>& t,
                         const std::string& out_dir, FigureFormat format);

// PlanFigures then RenderFigure for each; returns the paths written.
std::vector<std::string> WriteFigures(const RunData& run, const std::string& out_dir,
                                      FigureFormat format);

}  // namespace tl
