// `tetherland stats --plot`: the pass rate drawn with PLplot's C++ API and cairo drivers,
// set up like the paper's figures (src/tl/analysis/figures.cpp): the same page, font
// size and colour-map-0 palette; colour map 1 is viridis (ordered in lightness, readable
// in grey and by the colour-blind) for the heat map's pass rate.
#include <plplot/plstream.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cctype>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "tl/analysis/plot_palette.h"
#include "tl/campaign/stats.h"

namespace tl {
namespace {

namespace fs = std::filesystem;

// Colour-map-0 slots of the figures' palette (tl/analysis/plot_palette.h).
constexpr PLINT kWhite = 0, kBlack = 1, kBlue = 2, kGrey = 5;

// Viridis at five stops, for colour map 1 (pass rate 0 .. 1).
constexpr PLFLT kStops[] = {0.0, 0.25, 0.5, 0.75, 1.0};
constexpr PLFLT kViridisR[] = {68 / 255.0, 59 / 255.0, 33 / 255.0, 94 / 255.0, 253 / 255.0};
constexpr PLFLT kViridisG[] = {1 / 255.0, 82 / 255.0, 145 / 255.0, 201 / 255.0, 231 / 255.0};
constexpr PLFLT kViridisB[] = {84 / 255.0, 139 / 255.0, 140 / 255.0, 98 / 255.0, 37 / 255.0};
// Above this rate a cell is light enough for black annotations; below, white.
constexpr double kDarkBelow = 0.45;

// Number of characters (UTF-8 code points) of s, for estimating a text's width.
std::size_t Glyphs(const std::string& s) {
  return static_cast<std::size_t>(std::count_if(s.begin(), s.end(), [](char c) { return (c & 0xC0) != 0x80; }));
}

std::string Format(const char* fmt, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

// The width of a bin label (drawn at 0.85 of the character size) in character heights of
// the default size, as measured on the rendered figures: digits ~0.72, '.' ~0.35, other
// glyphs ~0.62.
double LabelWidthCh(const std::string& s) {
  double w = 0.0;
  for (char c : s) {
    if ((c & 0xC0) == 0x80) continue;  // a UTF-8 continuation byte
    w += std::isdigit(static_cast<unsigned char>(c)) ? 0.72 : c == '.' ? 0.35 : 0.62;
  }
  return w;
}

// Page geometry: the character height as a fraction of the page's width and height.
struct Page {
  double ch_x, ch_y;
  double TextWidth(std::size_t n, double k) const { return 0.52 * k * ch_x * static_cast<double>(n); }
};

// A rectangle [x0, x1] x [y0, y1] in world coordinates, filled with the current colour.
void FillRect(plstream& pls, double x0, double x1, double y0, double y1) {
  const PLFLT x[] = {x0, x1, x1, x0};
  const PLFLT y[] = {y0, y0, y1, y1};
  pls.fill(4, x, y);
}

// How a key's bin labels go under a frame of width frame_w (page fraction): horizontal
// when the longest fits its slot, else vertical; and the room they take below the frame,
// in character heights (a vertical label is about 0.6 character heights per glyph).
struct BinLabelLayout {
  bool vertical;
  double room_ch;
};
BinLabelLayout LayOutBinLabels(const Page& page, const StatsKey& key, double frame_w) {
  std::size_t longest = 0;
  double widest_ch = 0.0;
  for (const StatsBin& b : key.bins) {
    longest = std::max(longest, Glyphs(b.short_label));
    widest_ch = std::max(widest_ch, LabelWidthCh(b.short_label));
  }
  const bool vertical = page.TextWidth(longest, 0.85) > 0.9 * frame_w / static_cast<double>(key.bins.size());
  return {vertical, vertical ? 1.2 + widest_ch : 2.5};
}

// Labels of bins at world positions 0 .. n-1 under the frame [x0, x1] (page fractions).
void DrawBinLabels(plstream& pls, const StatsKey& key, const BinLabelLayout& layout) {
  const std::size_t n = key.bins.size();
  pls.schr(0.0, 0.85);
  for (std::size_t i = 0; i < n; ++i) {
    const double frac = (static_cast<double>(i) + 0.5) / static_cast<double>(n);
    if (layout.vertical) {
      pls.mtex("bv", 0.7, frac, 1.0, key.bins[i].short_label.c_str());
    } else {
      pls.mtex("b", 1.5, frac, 0.5, key.bins[i].short_label.c_str());
    }
  }
  pls.schr(0.0, 0.95);
}

// The axis title of a key: its name, and what a continuous key's positions are.
std::string AxisTitle(const StatsKey& key) {
  return key.continuous ? key.name + " (bin centre)" : key.name;
}

// The title and the run-count line; returns the top of the room left (page fraction).
double Heading(plstream& pls, const Page& page, const std::string& title, const std::string& sub) {
  pls.vpor(0.0, 1.0, 0.0, 1.0);
  pls.wind(0.0, 1.0, 0.0, 1.0);
  pls.col0(kBlack);
  pls.mtex("t", -1.7, 0.5, 0.5, title.c_str());
  pls.schr(0.0, 0.8);
  pls.mtex("t", -3.6, 0.5, 0.5, sub.c_str());
  pls.schr(0.0, 0.95);
  return 1.0 - 5.0 * page.ch_y;
}

// Two keys: the pass rate of each pair of bins as a coloured cell, annotated with the
// rate and passes/runs, and a colour bar on the right.
void DrawHeatMap(plstream& pls, const Page& page, const StatsTable& t, const StatsPlotSize& size) {
  const StatsKey &kx = t.keys[0], &ky = t.keys[1];
  const std::size_t nx = kx.bins.size(), ny = ky.bins.size();
  const double top = Heading(pls, page, "Pass rate by " + kx.name + " and " + ky.name,
                             StatsRunCountLine(t) + "; cells: pass rate, passes/runs");
  double y_label_ch = 0.0;
  for (const StatsBin& b : ky.bins) y_label_ch = std::max(y_label_ch, LabelWidthCh(b.short_label));
  // The y labels end 0.7 character heights left of the frame; the axis title stands clear
  // of the widest.
  const double y_title_ch = 0.7 + y_label_ch + 1.3;
  const double left = (y_title_ch + 1.0) * page.ch_x;
  const double right = 1.0 - 9.0 * page.ch_x;  // the colour bar and its labels
  const double bar_w = 1.6 * page.ch_x;
  const double x0 = left, x1 = right - bar_w - 2.0 * page.ch_x;
  // The bottom margin fits the x labels (vertical ones are longer) and the axis title.
  const BinLabelLayout x_labels = LayOutBinLabels(page, kx, x1 - x0);
  const double y0 = (x_labels.room_ch + 3.2) * page.ch_y, y1 = top;

  pls.vpor(x0, x1, y0, y1);
  pls.wind(-0.5, static_cast<double>(nx) - 0.5, -0.5, static_cast<double>(ny) - 0.5);
  // Annotation size: two short lines must fit a cell.
  const double cell_w_px = (x1 - x0) * size.width_px / static_cast<double>(nx);
  const double cell_h_px = (y1 - y0) * size.height_px / static_cast<double>(ny);
  const double k = std::clamp(std::min(cell_w_px / 70.0, cell_h_px / 60.0), 0.35, 0.9);
  for (const StatsRow& r : t.rows) {
    const double x = static_cast<double>(r.bin[0]), y = static_cast<double>(r.bin[1]);
    if (r.runs > 0) {
      pls.col1(r.pass_rate);
    } else {
      pls.col0(kWhite);
    }
    FillRect(pls, x - 0.5, x + 0.5, y - 0.5, y + 0.5);
    pls.col0(r.runs > 0 && r.pass_rate < kDarkBelow ? kWhite : kBlack);
    pls.schr(0.0, 0.95 * k);
    const std::string rate = r.runs > 0 ? Format("%.2f", r.pass_rate) : "-";
    const std::string count = std::to_string(r.passes) + "/" + std::to_string(r.runs);
    pls.ptex(x, y + 0.14, 1.0, 0.0, 0.5, rate.c_str());
    pls.ptex(x, y - 0.30, 1.0, 0.0, 0.5, count.c_str());
  }
  pls.schr(0.0, 0.95);
  // Cell borders in grey, the frame in black, bin labels, axis titles.
  pls.col0(kGrey);
  pls.width(0.5);
  for (std::size_t i = 1; i < nx; ++i) pls.join(i - 0.5, -0.5, i - 0.5, ny - 0.5);
  for (std::size_t j = 1; j < ny; ++j) pls.join(-0.5, j - 0.5, nx - 0.5, j - 0.5);
  pls.col0(kBlack);
  pls.width(1.0);
  pls.box("bc", 0, 0, "bc", 0, 0);
  DrawBinLabels(pls, kx, x_labels);
  pls.schr(0.0, 0.85);
  for (std::size_t j = 0; j < ny; ++j) {
    pls.mtex("lv", 0.7, (static_cast<double>(j) + 0.5) / static_cast<double>(ny), 1.0, ky.bins[j].short_label.c_str());
  }
  pls.schr(0.0, 0.95);
  pls.mtex("b", x_labels.room_ch + 2.0, 0.5, 0.5, AxisTitle(kx).c_str());
  pls.mtex("l", y_title_ch, 0.5, 0.5, AxisTitle(ky).c_str());

  // The colour bar: pass rate 0 .. 1 in 100 bands, labelled on its right.
  pls.vpor(right - bar_w, right, y0, y1);
  pls.wind(0.0, 1.0, 0.0, 1.0);
  constexpr int kBands = 100;
  for (int b = 0; b < kBands; ++b) {
    pls.col1((b + 0.5) / kBands);
    FillRect(pls, 0.0, 1.0, static_cast<double>(b) / kBands, static_cast<double>(b + 1) / kBands);
  }
  pls.col0(kBlack);
  pls.box("bc", 0, 0, "bcmstv", 0.2, 2);
  pls.mtex("r", 4.2, 0.5, 0.5, "pass rate");
}

// One key: the pass rate of each bin with its Wilson 95% interval as an error bar; numeric
// bins at their values, joined by a line across bins that have runs; text bins at equal
// steps, not joined.
void DrawCurve(plstream& pls, const Page& page, const StatsTable& t) {
  const StatsKey& key = t.keys[0];
  const bool numeric = std::all_of(key.bins.begin(), key.bins.end(), [](const StatsBin& b) {
    return b.kind == StatsBin::Kind::kNumber || b.kind == StatsBin::Kind::kRange || b.kind == StatsBin::Kind::kNull;
  });
  // Bins drawn (a numeric axis has no place for "(none)": its count is in the subtitle).
  std::vector<std::size_t> drawn;
  std::int64_t none_runs = 0;
  for (std::size_t i = 0; i < key.bins.size(); ++i) {
    if (numeric && key.bins[i].kind == StatsBin::Kind::kNull) {
      none_runs = t.rows[i].runs;
    } else {
      drawn.push_back(i);
    }
  }
  std::string sub = StatsRunCountLine(t) + "; bars: Wilson 95% interval";
  if (none_runs > 0) sub += "; " + std::to_string(none_runs) + " runs without a value not drawn";
  const double top = Heading(pls, page, "Pass rate by " + key.name, sub);
  const auto x_of = [&](std::size_t i) { return numeric ? key.bins[i].value : static_cast<double>(i); };
  double xlo = 0.0, xhi = 1.0;
  if (!drawn.empty()) {
    xlo = x_of(drawn.front());
    xhi = x_of(drawn.back());
  }
  if (!(xhi > xlo)) xlo -= 0.5, xhi += 0.5;
  const double pad = numeric ? 0.05 * (xhi - xlo) : 0.5;
  if (key.continuous) xlo = key.bins.front().lo, xhi = key.bins[drawn.back()].hi;

  const double x0 = 7.0 * page.ch_x, x1 = 1.0 - 2.0 * page.ch_x;
  // Numeric bins have a numeric axis; others their labels (vertical when long).
  const BinLabelLayout x_labels =
      numeric ? BinLabelLayout{false, 2.5} : LayOutBinLabels(page, key, x1 - x0);
  const double y0 = (x_labels.room_ch + 3.2) * page.ch_y, y1 = top;
  pls.vpor(x0, x1, y0, y1);
  pls.wind(key.continuous ? xlo : xlo - pad, key.continuous ? xhi : xhi + pad, -0.04, 1.08);

  // Grid, frame, axes.
  pls.col0(kGrey);
  pls.width(0.5);
  pls.box(numeric ? "g" : "", 0, 0, "g", 0.1, 0);
  pls.col0(kBlack);
  pls.width(1.0);
  pls.box(numeric ? "bcnst" : "bc", 0, 0, "bcnstv", 0.2, 2);
  if (!numeric) DrawBinLabels(pls, key, x_labels);
  pls.mtex("b", x_labels.room_ch + 2.0, 0.5, 0.5, AxisTitle(key).c_str());
  pls.mtex("l", 4.0, 0.5, 0.5, "pass rate");

  // A continuous key's bin edges, faint, so a point reads as its bin.
  if (key.continuous) {
    pls.col0(kGrey);
    pls.lsty(2);
    for (std::size_t i : drawn) pls.join(key.bins[i].lo, -0.04, key.bins[i].lo, 1.08);
    pls.lsty(1);
  }
  // Error bars, points, the line joining bins with runs, and each bin's run count.
  pls.col0(kBlue);
  pls.width(1.6);
  std::vector<PLFLT> xs, ys;
  const auto flush = [&] {
    if (xs.size() >= 2) pls.line(static_cast<PLINT>(xs.size()), xs.data(), ys.data());
    xs.clear();
    ys.clear();
  };
  for (std::size_t i : drawn) {
    const StatsRow& r = t.rows[i];
    if (r.runs == 0) {
      flush();
      continue;
    }
    const PLFLT x = x_of(i), y = r.pass_rate, lo = r.pass_ci.lo, hi = r.pass_ci.hi;
    pls.erry(1, &x, &lo, &hi);
    pls.ssym(0.0, 2.5);
    pls.poin(1, &x, &y, 17);
    pls.ssym(0.0, 1.0);
    // Bins of a text key have no order between them: points, not a line.
    if (numeric) {
      xs.push_back(x);
      ys.push_back(y);
    }
  }
  flush();
  pls.width(1.0);
  pls.col0(kBlack);
  if (drawn.size() <= 30) {
    pls.schr(0.0, 0.7);
    for (std::size_t i : drawn) {
      const StatsRow& r = t.rows[i];
      const std::string n = "n=" + std::to_string(r.runs);
      // Above the bar, or below it when the bar reaches the top.
      const double y = r.runs == 0 ? 0.5 : r.pass_ci.hi < 0.95 ? r.pass_ci.hi + 0.03 : r.pass_ci.lo - 0.06;
      pls.ptex(x_of(i), y, 1.0, 0.0, 0.5, n.c_str());
    }
    pls.schr(0.0, 0.95);
  }
}

}  // namespace

std::optional<StatsPlotFormat> StatsPlotFormatOf(const std::string& path) {
  const std::string ext = fs::path(path).extension().string();
  if (ext == ".png") return StatsPlotFormat::kPng;
  if (ext == ".svg") return StatsPlotFormat::kSvg;
  return std::nullopt;
}

StatsPlotSize StatsPlotSizeOf(const StatsTable& t) {
  return t.keys.size() == 2 ? StatsPlotSize{1000, 800} : StatsPlotSize{900, 600};
}

void CheckStatsPlotRequest(const std::string& path, std::size_t keys) {
  if (!StatsPlotFormatOf(path)) throw StatsError(path + ": --plot: the file must end in .png or .svg");
  if (keys == 0 || keys > 2) {
    throw StatsError(path + ": --plot: needs one --by key (a pass-rate curve) or two (a heat map)");
  }
}

void WriteStatsPlot(const StatsTable& t, const std::string& path) {
  CheckStatsPlotRequest(path, t.keys.size());
  const std::optional<StatsPlotFormat> format = StatsPlotFormatOf(path);
  const std::string tmp = path + ".partial";
  // PLplot ends the process on a file it cannot open: find that out first, as an error.
  if (std::FILE* probe = std::fopen(tmp.c_str(), "wb")) {
    std::fclose(probe);
  } else {
    throw StatsOutputError(path + ": cannot write: " + std::strerror(errno));
  }
  const StatsPlotSize size = StatsPlotSizeOf(t);
  {
    plstream pls;
    pls.sdev(*format == StatsPlotFormat::kPng ? "pngcairo" : "svgcairo");
    pls.sfnam(tmp.c_str());
    pls.spage(90.0, 90.0, size.width_px, size.height_px, 0, 0);
    pls.scmap0(kPaletteRed, kPaletteGreen, kPaletteBlue, 8);
    pls.scmap1n(256);
    pls.scmap1l(true, 5, kStops, kViridisR, kViridisG, kViridisB, nullptr);
    pls.init();
    pls.adv(0);
    pls.schr(0.0, 0.95);
    PLFLT def_mm = 0.0, ch_mm = 0.0;
    pls.gchr(def_mm, ch_mm);
    const double mm_per_px = 25.4 / 90.0;
    const Page page{ch_mm / (size.width_px * mm_per_px), ch_mm / (size.height_px * mm_per_px)};
    if (t.keys.size() == 2) {
      DrawHeatMap(pls, page, t, size);
    } else {
      DrawCurve(pls, page, t);
    }
  }  // the stream's destructor finishes the file
  std::error_code ec;
  if (!fs::is_regular_file(tmp, ec) || fs::file_size(tmp, ec) == 0) {
    fs::remove(tmp, ec);
    throw StatsOutputError(path + ": PLplot wrote no file");
  }
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw StatsOutputError(path + ": cannot write: " + ec.message());
  }
}

}  // namespace tl
