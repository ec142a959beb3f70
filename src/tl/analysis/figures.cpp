#include "tl/analysis/figures.h"

#include <plplot/plstream.h>

#include <algorithm>
#include <cmath>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <numbers>

namespace tl {
namespace {

namespace fs = std::filesystem;

constexpr double kDeg = 180.0 / std::numbers::pi;
constexpr double kNoMarker = std::numeric_limits<double>::quiet_NaN();

// Colour-map-0 slots (set in OpenFigure): a small palette that survives greyscale print.
enum Colour { kWhite = 0, kBlack = 1, kBlue = 2, kRed = 3, kGreen = 4, kGrey = 5, kOrange = 6 };

// How a curve is drawn: the paper draws references solid and actual values dotted.
enum class Stroke { kSolid, kDotted, kDashed };

// One curve of a panel: values y[i] * scale against t.
struct Curve {
  std::vector<double> y;
  Colour colour;
  Stroke stroke;
  const char* label;
};

// One panel: curves, optional horizontal limit lines and a vertical marker (settle time).
struct Panel {
  const char* y_label;  // with units
  std::vector<Curve> curves;
  std::vector<double> limits;                                 // horizontal lines, dashed
  double marker_t = std::numeric_limits<double>::quiet_NaN();  // vertical line, if finite
  const char* marker_label = "";
  bool legend = true;  // a legend of its curves, top right inside
};

std::vector<double> Scaled(const std::vector<double>& v, double scale) {
  std::vector<double> out(v.size());
  std::transform(v.begin(), v.end(), out.begin(), [scale](double x) { return x * scale; });
  return out;
}

std::vector<double> Difference(const std::vector<double>& a, const std::vector<double>& b,
                               double scale) {
  std::vector<double> out(a.size());
  for (size_t i = 0; i < a.size(); ++i) out[i] = (a[i] - b[i]) * scale;
  return out;
}

void SetStroke(plstream& pls, Stroke s) {
  // Line style lengths are in micrometres on the page.
  static const PLINT kDotMark[] = {500}, kDotSpace[] = {700};
  static const PLINT kDashMark[] = {2500}, kDashSpace[] = {1500};
  if (s == Stroke::kSolid) pls.styl(0, nullptr, nullptr);
  if (s == Stroke::kDotted) pls.styl(1, kDotMark, kDotSpace);
  if (s == Stroke::kDashed) pls.styl(1, kDashMark, kDashSpace);
}

// A legend of curves at position (PL_POSITION_*) of the current viewport, in ncol columns.
void DrawLegend(plstream& pls, const std::vector<Curve>& curves, PLINT position, PLINT ncol) {
  const PLINT n = static_cast<PLINT>(curves.size());
  std::vector<PLINT> opts(n, PL_LEGEND_LINE), colours(n), styles(n);
  std::vector<PLFLT> widths(n);
  std::vector<const char*> texts(n);
  for (PLINT k = 0; k < n; ++k) {
    colours[k] = curves[k].colour;
    widths[k] = curves[k].stroke == Stroke::kDotted ? 2.2 : 1.4;
    // Legend samples take a line style number: 1 solid, 2 short dashes (dotted, dashed).
    styles[k] = curves[k].stroke == Stroke::kSolid ? 1 : 2;
    texts[k] = curves[k].label;
  }
  const PLINT nrow = (n + ncol - 1) / ncol;
  PLFLT lw = 0.0, lh = 0.0;
  pls.legend(&lw, &lh, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX | PL_LEGEND_ROW_MAJOR,
             position, 0.01, 0.02, 0.05, kWhite, kGrey, 1, nrow, ncol, n, opts.data(), 0.5,
             0.7, 1.6, 0.0, colours.data(), texts.data(), nullptr, nullptr, nullptr, nullptr,
             colours.data(), styles.data(), widths.data(), nullptr, nullptr, nullptr, nullptr);
}

// Draws one panel in the viewport [x0, x1] x [y0, y1] (normalised page coordinates).
void DrawPanel(plstream& pls, const std::vector<double>& t, const Panel& p, double x0,
               double x1, double y0, double y1, bool x_label) {
  // y range over finite values and limits, padded by 8%.
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const Curve& c : p.curves) {
    for (double v : c.y) {
      if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
    }
  }
  for (double v : p.limits) lo = std::min(lo, v), hi = std::max(hi, v);
  if (!std::isfinite(lo)) lo = -1.0, hi = 1.0;
  if (hi - lo < 1e-9 * std::max(1.0, std::abs(hi))) lo -= 0.5, hi += 0.5;
  const double pad = 0.08 * (hi - lo);
  const double t0 = t.front(), t1 = t.back();
  pls.vpor(x0, x1, y0, y1);
  pls.wind(t0, t1, lo - pad, hi + pad);
  pls.col0(kGrey);
  pls.width(0.5);
  pls.box("g", 0, 0, "g", 0, 0);
  pls.col0(kBlack);
  pls.width(1.0);
  pls.box(x_label ? "bcnst" : "bcst", 0, 0, "bcfnstv", 0, 0);
  pls.mtex("l", 4.6, 0.5, 0.5, p.y_label);
  if (x_label) pls.mtex("b", 2.6, 0.5, 0.5, "time t (s)");

  // Limits dashed, the marker dashed in grey with its label.
  for (double v : p.limits) {
    pls.col0(kOrange);
    SetStroke(pls, Stroke::kDashed);
    pls.join(t0, v, t1, v);
  }
  if (std::isfinite(p.marker_t)) {
    pls.col0(kGrey);
    SetStroke(pls, Stroke::kDashed);
    pls.join(p.marker_t, lo - pad, p.marker_t, hi + pad);
    pls.ptex(p.marker_t, lo - 0.5 * pad, 1.0, 0.0, -0.05, p.marker_label);
  }
  // Curves: NaN (not applicable) splits a curve into segments.
  for (const Curve& c : p.curves) {
    pls.col0(c.colour);
    SetStroke(pls, c.stroke);
    pls.width(c.stroke == Stroke::kDotted ? 2.2 : 1.4);
    size_t i = 0;
    while (i < c.y.size()) {
      while (i < c.y.size() && !std::isfinite(c.y[i])) ++i;
      size_t j = i;
      while (j < c.y.size() && std::isfinite(c.y[j])) ++j;
      if (j - i >= 2) pls.line(static_cast<PLINT>(j - i), &t[i], &c.y[i]);
      i = j;
    }
  }
  SetStroke(pls, Stroke::kSolid);
  pls.width(1.0);

  if (p.legend) DrawLegend(pls, p.curves, PL_POSITION_TOP | PL_POSITION_RIGHT | PL_POSITION_INSIDE, 1);
}

// A figure: a title and panels in a grid of cols columns, filled row by row.
struct Figure {
  std::string stem;
  FigureSize size;
  const char* title;
  int cols;
  std::vector<Panel> panels;
  std::vector<Curve> legend = {};  // a figure-wide legend under the title, one row
};

const char* Extension(FigureFormat f) {
  return f == FigureFormat::kPng ? "png" : f == FigureFormat::kSvg ? "svg" : "pdf";
}

// Draws fig into out_dir/<stem>.<ext> via a temporary file; returns the final path.
std::string Render(const Figure& fig, const std::vector<double>& t, const std::string& out_dir,
                   FigureFormat format) {
  const std::string path = (fs::path(out_dir) / (fig.stem + "." + Extension(format))).string();
  const std::string tmp = path + ".partial";
  // PLplot ends the process on a file it cannot open: find that out first, as an error.
  if (std::FILE* probe = std::fopen(tmp.c_str(), "wb")) {
    std::fclose(probe);
  } else {
    throw AnalysisError(path + ": cannot write: " + std::strerror(errno));
  }
  {
    plstream pls;
    pls.sdev(format == FigureFormat::kPng ? "pngcairo"
             : format == FigureFormat::kSvg ? "svgcairo"
                                            : "pdfcairo");
    pls.sfnam(tmp.c_str());
    pls.spage(90.0, 90.0, fig.size.width_px, fig.size.height_px, 0, 0);
    static const PLINT r[] = {255, 0, 31, 214, 44, 150, 230};
    static const PLINT g[] = {255, 0, 119, 39, 160, 150, 120};
    static const PLINT b[] = {255, 0, 180, 40, 44, 150, 0};
    pls.scmap0(r, g, b, 7);
    pls.init();
    pls.adv(0);
    pls.schr(0.0, 0.95);
    pls.vpor(0.0, 1.0, 0.0, 1.0);
    pls.wind(0.0, 1.0, 0.0, 1.0);
    pls.col0(kBlack);
    pls.mtex("t", -1.6, 0.5, 0.5, fig.title);
    if (!fig.legend.empty()) {
      pls.vpor(0.1, 0.9, 0.0, 0.955);
      DrawLegend(pls, fig.legend, PL_POSITION_TOP | PL_POSITION_INSIDE,
                 static_cast<PLINT>(fig.legend.size()));
    }

    // Grid of panels: margins leave room for tick labels and axis labels.
    const int rows = static_cast<int>((fig.panels.size() + fig.cols - 1) / fig.cols);
    const double left = 0.14, right = 0.97, bottom = 0.07, top = fig.legend.empty() ? 0.94 : 0.9;
    const double col_gap = fig.cols > 1 ? 0.14 : 0.0, row_gap = 0.035;
    const double w = (right - left - col_gap * (fig.cols - 1)) / fig.cols;
    const double h = (top - bottom - row_gap * (rows - 1)) / rows;
    for (size_t k = 0; k < fig.panels.size(); ++k) {
      const int row = static_cast<int>(k) / fig.cols, col = static_cast<int>(k) % fig.cols;
      const double x0 = left + col * (w + col_gap), y1 = top - row * (h + row_gap);
      DrawPanel(pls, t, fig.panels[k], x0, x0 + w, y1 - h, y1, row == rows - 1);
    }
  }  // the stream's destructor finishes the file
  std::error_code ec;
  if (!fs::is_regular_file(tmp, ec) || fs::file_size(tmp, ec) == 0) {
    fs::remove(tmp, ec);
    throw AnalysisError(path + ": PLplot wrote no file");
  }
  fs::rename(tmp, path, ec);
  if (ec) throw AnalysisError(path + ": cannot write: " + ec.message());
  return path;
}

}  // namespace

std::optional<FigureFormat> ParseFigureFormat(std::string_view name) {
  if (name == "png") return FigureFormat::kPng;
  if (name == "svg") return FigureFormat::kSvg;
  if (name == "pdf") return FigureFormat::kPdf;
  return std::nullopt;
}

FigureSize Fig4Size() { return {900, 1000}; }
FigureSize Fig5Size() { return {900, 1000}; }
FigureSize TrackingErrorsSize() { return {900, 720}; }

std::vector<std::string> WriteFigures(const RunData& run, const std::string& out_dir,
                                      FigureFormat format) {
  const auto& c = [&run](std::string_view name) -> const std::vector<double>& {
    return run.Column(name);
  };
  const std::vector<double>& t = c("t");
  const double settle = run.settle_s;
  std::vector<std::string> written;

  // Fig. 4: position against the LLC set-point and the deck, attitude against the deck.
  Figure fig4{"fig4_states", Fig4Size(), "Helicopter states: reference solid, actual dotted", 2,
              {}};
  const char* pos_label[] = {"x (m)", "y (m)", "z (m, down)"};
  const char* pos[] = {"x", "y", "z"};
  const char* pos_d[] = {"x_d", "y_d", "z_d"};
  const char* pos_s[] = {"x_s", "y_s", "z_s"};
  const char* att_label[] = {"roll φ (deg)", "pitch θ (deg)", "yaw ψ (deg)"};
  const char* att[] = {"phi", "theta", "psi"};
  const char* att_s[] = {"phi_s", "theta_s", "psi_s"};
  for (int i = 0; i < 3; ++i) {
    fig4.panels.push_back({pos_label[i],
                           {{c(pos_s[i]), kBlue, Stroke::kSolid, "deck"},
                            {c(pos_d[i]), kRed, Stroke::kSolid, "set-point"},
                            {c(pos[i]), kBlack, Stroke::kDotted, "helicopter"}},
                           {},
                           kNoMarker,
                           "",
                           false});
    fig4.panels.push_back({att_label[i],
                           {{Scaled(c(att_s[i]), kDeg), kBlue, Stroke::kSolid, "deck"},
                            {Scaled(c(att[i]), kDeg), kBlack, Stroke::kDotted, "helicopter"}},
                           {},
                           kNoMarker,
                           "",
                           false});
  }
  fig4.legend = {{{}, kBlue, Stroke::kSolid, "deck"},
                 {{}, kRed, Stroke::kSolid, "LLC set-point"},
                 {{}, kBlack, Stroke::kDotted, "helicopter"}};
  written.push_back(Render(fig4, t, out_dir, format));

  // Fig. 5: the inputs with their limits.
  Figure fig5{"fig5_inputs", Fig5Size(), "Inputs: flapping a, b, collective δcol, pedal δped, tension F", 1, {}};
  const std::optional<RunLimits>& lim = run.limits;
  const auto lims = [&lim](double lo, double hi) {
    return lim ? std::vector<double>{lo, hi} : std::vector<double>{};
  };
  const RunLimits l = lim.value_or(RunLimits{});
  const auto input = [&](const char* label, const char* col, double lo, double hi) {
    return Panel{label, {{c(col), kBlack, Stroke::kSolid, col}}, lims(lo, hi), kNoMarker, "",
                 false};
  };
  fig5.panels = {input("a (rad)", "a", -l.flap_max_rad, l.flap_max_rad),
                 input("b (rad)", "b", -l.flap_max_rad, l.flap_max_rad),
                 input("δcol", "dcol", l.dcol_min, l.dcol_max),
                 input("δped", "dped", l.dped_min, l.dped_max),
                 input("tension F (N)", "F", l.tension_min_N, l.tension_max_N)};
  fig5.legend = {{{}, kBlack, Stroke::kSolid, "input"}};
  if (lim) fig5.legend.push_back({{}, kOrange, Stroke::kDashed, "limit"});
  written.push_back(Render(fig5, t, out_dir, format));

  // Tracking errors against the deck, the settle time marked.
  char settle_label[48];
  std::snprintf(settle_label, sizeof settle_label, "settle %.3g s", settle);
  Figure err{"tracking_errors", TrackingErrorsSize(),
             "Tracking errors against the deck", 1, {}};
  err.panels.push_back({"attitude error (deg)",
                        {{Difference(c("phi"), c("phi_s"), kDeg), kBlue, Stroke::kSolid, "φ − φs"},
                         {Difference(c("theta"), c("theta_s"), kDeg), kRed, Stroke::kSolid,
                          "θ − θs"},
                         {Difference(c("psi"), c("psi_s"), kDeg), kGreen, Stroke::kSolid,
                          "ψ − ψs"}},
                        {},
                        settle,
                        settle_label});
  // Height error against z_S − h_d (the commanded height above the deck anchor).
  std::vector<double> z_err(t.size());
  const std::vector<double>&z = c("z"), &z_s = c("z_s");
  for (size_t i = 0; i < t.size(); ++i) z_err[i] = (z[i] - (z_s[i] - run.h_d_m)) * 1e3;
  err.panels.push_back(
      {"height error (mm)", {{z_err, kBlack, Stroke::kSolid, "z − (zs − hd)"}}, {}, settle,
       settle_label});
  err.panels.push_back({"position over deck (m)",
                        {{Difference(c("x"), c("x_s"), 1.0), kBlue, Stroke::kSolid, "x − xs"},
                         {Difference(c("y"), c("y_s"), 1.0), kRed, Stroke::kSolid, "y − ys"}},
                        {},
                        settle,
                        settle_label});
  written.push_back(Render(err, t, out_dir, format));
  return written;
}

}  // namespace tl
