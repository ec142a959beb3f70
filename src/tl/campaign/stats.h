// `tetherland stats`: the pass rate and metric percentiles of a campaign database (the
// SQLite file `tetherland sweep` fills; schema in docs/campaigns.md), for the whole
// campaign or binned by one or two varied columns. ComputeStats reads the database into a
// StatsTable (plain data a test can check); StatsText, StatsCsv and WriteStatsPlot show it.
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace tl {

// Bad input (a missing file, not a campaign database, an unknown --by or --metric key, a
// plot that cannot be drawn as asked): one line "FILE: what"; the CLI exits 2.
class StatsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The output could not be written (the plot's file): one line; the CLI exits 3.
class StatsOutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// z of a two-sided 95% interval (the 0.975 quantile of the standard normal).
inline constexpr double kWilsonZ95 = 1.959963984540054;

// A proportion's confidence interval [lo, hi], within [0, 1].
struct ProportionInterval {
  double lo;
  double hi;
};

// Wilson's score interval for `successes` out of `trials` (Wilson 1927; Agresti and Coull
// 1998); NaN bounds when trials is 0 (nothing is known).
ProportionInterval WilsonInterval(std::int64_t successes, std::int64_t trials, double z = kWilsonZ95);

// The p-th percentile (p in [0, 100]) of sorted_values (ascending, no NaN) by linear
// interpolation between order statistics: h = (n - 1) p / 100, x[floor h] + frac(h) ·
// (x[floor h + 1] - x[floor h]) (Hyndman and Fan's type 7, numpy's default). NaN when empty.
double Percentile(const std::vector<double>& sorted_values, double p);

// What to compute: the varied columns to bin by (at most two), the metric columns to
// summarise (empty: the spec's pass-bound metrics, else kDefaultStatsMetrics) and the
// number of bins of a continuous column (also the most distinct values a numeric column
// may have and still be binned by value).
struct StatsOptions {
  std::vector<std::string> by;
  std::vector<std::string> metrics;
  int bins = 10;
};

// The metrics shown when neither --metric nor the spec's pass bounds name any (those of
// them that are metric columns of the database).
extern const std::vector<std::string> kDefaultStatsMetrics;

// One bin of a --by column: a value (categorical: a TEXT value, or one of at most `bins`
// distinct numbers), a range [lo, hi) of an equal-width binning (the last bin closed), or
// the runs where the column is NULL.
struct StatsBin {
  enum class Kind { kText, kNumber, kRange, kNull };
  Kind kind;
  std::string text;            // kText: the value
  double value = 0.0;          // kNumber: the value; kRange: the centre
  double lo = 0.0, hi = 0.0;   // kRange: the bin's edges
  std::string label;           // for people: "abc", "0.5", "0.55 [0.5, 0.6)", "(none)"
  std::string short_label;     // for a plot's axis: the value or the centre, "(none)"
};

// How one --by column was binned: its bins in order (values sorted, ranges ascending,
// "(none)" last).
struct StatsKey {
  std::string name;
  bool continuous = false;  // equal-width ranges (else one bin per value)
  std::vector<StatsBin> bins;
};

// Percentiles of one metric over the runs of a row that have a value (see Percentile);
// NaN when n is 0. The median is p50.
struct MetricSummary {
  std::int64_t n = 0;
  double p5, p50, p95, max;
};

// One row: a bin (per --by key; none for the whole campaign), its runs and passes, the
// pass rate with its Wilson 95% interval (NaN when there are no runs), and one summary per
// StatsTable::metrics.
struct StatsRow {
  std::vector<std::size_t> bin;  // index into StatsTable::keys[k].bins
  std::int64_t runs = 0;
  std::int64_t passes = 0;
  double pass_rate = 0.0;
  ProportionInterval pass_ci{0.0, 0.0};
  std::vector<MetricSummary> metrics;
};

// The result of ComputeStats. Rows: one without keys; one per bin with one key; with two,
// one per pair of bins (every pair, empty ones with 0 runs), first key outer.
struct StatsTable {
  std::string path;
  std::int64_t runs_in_db = 0;    // rows of `runs`
  std::int64_t total_runs = 0;    // campaign.total_runs: what the campaign will hold
  std::vector<std::pair<std::string, double>> pass_bounds;  // metric, upper bound (spec order)
  std::vector<StatsKey> keys;
  std::vector<std::string> metrics;
  std::vector<StatsRow> rows;
};

// Reads the campaign database at path (read-only). Throws StatsError for a missing file, a
// file that is not a campaign database (no `campaign` table, no `runs_pass` view, a
// malformed `campaign` row), no runs, a --by key that is not a varied column, a --metric
// that is not a metric column, more than two keys, a key given twice or bins < 1.
StatsTable ComputeStats(const std::string& path, const StatsOptions& options);

// "FILE: N of M runs" (and "(incomplete)" when N < M): the first line of the output.
std::string StatsRunCountLine(const StatsTable& table);

// An aligned text table: a line of the pass bounds, two header lines (metric names over
// their columns), one line per row; values with 4 significant digits, "-" where none.
std::string StatsText(const StatsTable& table);

// CSV: a header row, then one row per StatsRow; numbers in full precision (%.17g), an
// empty field where there is no value (a NULL bin's value, a rate without runs).
// Columns: per key <key>, <key>.lo, <key>.hi (the range, empty for a value); runs,
// passes, pass_rate, pass_lo, pass_hi; per metric <m>.n, <m>.p5, <m>.p50, <m>.p95, <m>.max.
std::string StatsCsv(const StatsTable& table);

// Image formats of --plot, from the file's extension (.png or .svg); nullopt otherwise.
enum class StatsPlotFormat { kPng, kSvg };
std::optional<StatsPlotFormat> StatsPlotFormatOf(const std::string& path);

// Pixel size of the plot (PNG; SVG in points at 90 dpi).
struct StatsPlotSize {
  int width_px;
  int height_px;
};
StatsPlotSize StatsPlotSizeOf(const StatsTable& table);

// Throws StatsError unless a plot can be drawn into path for a table of `keys` --by keys
// (the extension is .png or .svg, and there are one or two keys): checked before reading.
void CheckStatsPlotRequest(const std::string& path, std::size_t keys);

// Draws the pass rate (two keys: a heat map over the pairs of bins with a colour bar, each
// cell annotated with its rate and run count; one key: a curve with the Wilson intervals as
// error bars) into path, as path.partial then renamed. Throws StatsError when the table has
// no key or the extension is not .png or .svg, StatsOutputError when the file cannot be
// written.
void WriteStatsPlot(const StatsTable& table, const std::string& path);

}  // namespace tl
