#include "tl/campaign/stats.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <set>

#include <nlohmann/json.hpp>

#include "tl/campaign/sqlite_db.h"

namespace tl {

const std::vector<std::string> kDefaultStatsMetrics = {
    "max_abs_x_rel_m", "max_abs_y_rel_m", "max_abs_z_err_m", "max_abs_att_err_deg_phi",
    "max_abs_att_err_deg_theta"};

namespace {

namespace fs = std::filesystem;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The shortest text that reads back as v (std::to_chars without a precision).
std::string Shortest(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string Format(const char* fmt, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

// "a, b, c" of names.
std::string Joined(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out.empty() ? "(none)" : out;
}

// One value of a --by column in one run, as read: NULL, TEXT, or a number (with SQLite's
// text of it).
struct KeyValue {
  bool null = true;
  bool text = false;
  double number = 0.0;
  std::string str;
};

// The campaign row's JSON fields: a JSON array of strings.
std::vector<std::string> StringArray(const std::string& path, const char* field, const std::string& text) {
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_array()) {
    throw StatsError(path + ": campaign." + field + " is not a JSON array");
  }
  std::vector<std::string> out;
  for (const auto& e : j) {
    if (!e.is_string()) throw StatsError(path + ": campaign." + field + " holds a non-string");
    out.push_back(e.get<std::string>());
  }
  return out;
}

// campaign.pass_bounds: a JSON object metric -> number, in the spec's order.
std::vector<std::pair<std::string, double>> Bounds(const std::string& path, const std::string& text) {
  const nlohmann::ordered_json j = nlohmann::ordered_json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) {
    throw StatsError(path + ": campaign.pass_bounds is not a JSON object");
  }
  std::vector<std::pair<std::string, double>> out;
  for (const auto& [k, v] : j.items()) {
    if (!v.is_number()) throw StatsError(path + ": campaign.pass_bounds." + k + " is not a number");
    out.emplace_back(k, v.get<double>());
  }
  return out;
}

bool Contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

// Bins the values of one --by column (see StatsBin); index[i] is run i's bin.
StatsKey BinKey(const std::string& name, const std::vector<KeyValue>& values, int bins,
                std::vector<std::size_t>* index) {
  StatsKey key;
  key.name = name;
  const bool any_text = std::any_of(values.begin(), values.end(), [](const KeyValue& v) { return v.text; });
  const bool any_null = std::any_of(values.begin(), values.end(), [](const KeyValue& v) { return v.null; });
  index->assign(values.size(), 0);

  if (any_text) {
    // Categorical on text (a number among strings is taken as its text).
    std::set<std::string> distinct;
    for (const KeyValue& v : values) {
      if (!v.null) distinct.insert(v.str);
    }
    std::map<std::string, std::size_t> at;
    for (const std::string& s : distinct) {
      at[s] = key.bins.size();
      key.bins.push_back({StatsBin::Kind::kText, s, 0.0, 0.0, 0.0, s, s});
    }
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (!values[i].null) (*index)[i] = at[values[i].str];
    }
  } else {
    std::set<double> distinct;
    for (const KeyValue& v : values) {
      if (!v.null) distinct.insert(v.number);
    }
    if (distinct.size() <= static_cast<std::size_t>(bins)) {
      // Categorical on numbers: one bin per value.
      std::map<double, std::size_t> at;
      for (double d : distinct) {
        at[d] = key.bins.size();
        key.bins.push_back({StatsBin::Kind::kNumber, "", d, 0.0, 0.0, Shortest(d), Format("%.6g", d)});
      }
      for (std::size_t i = 0; i < values.size(); ++i) {
        if (!values[i].null) (*index)[i] = at[values[i].number];
      }
    } else {
      // Continuous: N equal-width bins over [min, max], the last one closed.
      key.continuous = true;
      const double lo = *distinct.begin(), hi = *distinct.rbegin();
      const double width = (hi - lo) / bins;
      for (int b = 0; b < bins; ++b) {
        const double b_lo = lo + b * width, b_hi = b == bins - 1 ? hi : lo + (b + 1) * width;
        const double centre = 0.5 * (b_lo + b_hi);
        std::string range = std::string("[").append(Format("%.4g", b_lo)).append(", ");
        range.append(Format("%.4g", b_hi)).append(b == bins - 1 ? "]" : ")");
        key.bins.push_back({StatsBin::Kind::kRange, "", centre, b_lo, b_hi,
                            Format("%.4g", centre) + " " + range, Format("%.4g", centre)});
      }
      for (std::size_t i = 0; i < values.size(); ++i) {
        if (values[i].null) continue;
        const double f = (values[i].number - lo) * bins / (hi - lo);
        (*index)[i] = static_cast<std::size_t>(std::clamp(std::floor(f), 0.0, bins - 1.0));
      }
    }
  }
  if (any_null) {
    const std::size_t none = key.bins.size();
    key.bins.push_back({StatsBin::Kind::kNull, "", 0.0, 0.0, 0.0, "(none)", "(none)"});
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (values[i].null) (*index)[i] = none;
    }
  }
  return key;
}

// The summary of one metric over the values of a row (unsorted, no NaN).
MetricSummary Summarise(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  MetricSummary m;
  m.n = static_cast<std::int64_t>(v.size());
  m.p5 = Percentile(v, 5.0);
  m.p50 = Percentile(v, 50.0);
  m.p95 = Percentile(v, 95.0);
  m.max = v.empty() ? kNaN : v.back();
  return m;
}

// Reads the campaign and its runs; SqliteError escapes (ComputeStats words it).
StatsTable Compute(SqliteDb& db, const StatsOptions& options) {
  const std::string& path = db.path();
  StatsTable table;
  table.path = path;

  // 1. The campaign row: what was varied, what was measured, what passes.
  if (!db.TableExists("campaign")) {
    throw StatsError(path + ": not a campaign database (no campaign table)");
  }
  SqliteStmt c = db.Prepare("SELECT total_runs, vary_columns, metric_columns, pass_bounds FROM campaign");
  if (!c.Step()) throw StatsError(path + ": not a campaign database (the campaign table is empty)");
  table.total_runs = c.ColumnInt(0);
  const std::vector<std::string> vary = StringArray(path, "vary_columns", c.ColumnText(1));
  const std::vector<std::string> metric_cols = StringArray(path, "metric_columns", c.ColumnText(2));
  table.pass_bounds = Bounds(path, c.ColumnText(3));

  // 2. The keys and metrics asked for, checked against the campaign.
  for (const std::string& k : options.by) {
    if (!Contains(vary, k)) {
      throw StatsError(path + ": --by " + k + ": not a varied column; the varied columns are: " + Joined(vary));
    }
  }
  if (options.metrics.empty()) {
    for (const auto& [m, bound] : table.pass_bounds) {
      if (!Contains(metric_cols, m)) throw StatsError(path + ": pass bound " + m + " is not a metric column");
      table.metrics.push_back(m);
    }
    if (table.metrics.empty()) {
      for (const std::string& m : kDefaultStatsMetrics) {
        if (Contains(metric_cols, m)) table.metrics.push_back(m);
      }
    }
  } else {
    for (const std::string& m : options.metrics) {
      if (!Contains(metric_cols, m)) {
        throw StatsError(path + ": --metric " + m + ": not a metric column; the metric columns are: " +
                         Joined(metric_cols));
      }
      if (!Contains(table.metrics, m)) table.metrics.push_back(m);
    }
  }
  if (!db.TableExists("runs") || !db.TableExists("runs_pass")) {
    throw StatsError(path + ": not a campaign database (no runs table or runs_pass view)");
  }

  // 3. The runs: the keys' values, pass, the metrics.
  std::string sql = "SELECT pass";
  for (const std::string& k : options.by) sql += ", " + SqlIdent(k);
  for (const std::string& m : table.metrics) sql += ", " + SqlIdent(m);
  sql += " FROM runs_pass ORDER BY run_index";
  SqliteStmt q = db.Prepare(sql);
  const std::size_t nk = options.by.size(), nm = table.metrics.size();
  std::vector<bool> pass;
  std::vector<std::vector<KeyValue>> keys(nk);
  std::vector<std::vector<double>> metrics(nm);
  while (q.Step()) {
    pass.push_back(!q.IsNull(0) && q.ColumnInt(0) != 0);
    for (std::size_t k = 0; k < nk; ++k) {
      const int col = static_cast<int>(1 + k);
      KeyValue v;
      v.null = q.IsNull(col);
      if (!v.null) {
        v.text = q.IsText(col);
        v.str = q.ColumnText(col);
        v.number = q.ColumnDouble(col);
      }
      keys[k].push_back(std::move(v));
    }
    for (std::size_t m = 0; m < nm; ++m) {
      const int col = static_cast<int>(1 + nk + m);
      metrics[m].push_back(q.IsNull(col) ? kNaN : q.ColumnDouble(col));
    }
  }
  table.runs_in_db = static_cast<std::int64_t>(pass.size());
  if (pass.empty()) throw StatsError(path + ": no runs yet (the runs table is empty)");

  // 4. Bins of each key; the rows are every bin (pair of bins), first key outer.
  std::vector<std::vector<std::size_t>> bin_of(nk);
  for (std::size_t k = 0; k < nk; ++k) {
    table.keys.push_back(BinKey(options.by[k], keys[k], options.bins, &bin_of[k]));
  }
  std::size_t n_rows = 1;
  for (const StatsKey& k : table.keys) n_rows *= k.bins.size();
  table.rows.resize(n_rows);
  for (std::size_t r = 0; r < n_rows; ++r) {
    std::size_t rest = r;
    table.rows[r].bin.resize(nk);
    for (std::size_t k = nk; k-- > 0;) {
      table.rows[r].bin[k] = rest % table.keys[k].bins.size();
      rest /= table.keys[k].bins.size();
    }
  }
  std::vector<std::vector<std::vector<double>>> values(n_rows, std::vector<std::vector<double>>(nm));
  for (std::size_t i = 0; i < pass.size(); ++i) {
    std::size_t r = 0;
    for (std::size_t k = 0; k < nk; ++k) r = r * table.keys[k].bins.size() + bin_of[k][i];
    StatsRow& row = table.rows[r];
    ++row.runs;
    row.passes += pass[i] ? 1 : 0;
    for (std::size_t m = 0; m < nm; ++m) {
      if (!std::isnan(metrics[m][i])) values[r][m].push_back(metrics[m][i]);
    }
  }

  // 5. Each row's pass rate, interval and percentiles.
  for (std::size_t r = 0; r < n_rows; ++r) {
    StatsRow& row = table.rows[r];
    row.pass_rate = row.runs > 0 ? static_cast<double>(row.passes) / static_cast<double>(row.runs) : kNaN;
    row.pass_ci = WilsonInterval(row.passes, row.runs);
    for (std::size_t m = 0; m < nm; ++m) row.metrics.push_back(Summarise(std::move(values[r][m])));
  }
  return table;
}

// A CSV field: quoted (inner quotes doubled) when it holds a comma, quote or line break.
std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char ch : s) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return q + "\"";
}

std::string CsvNumber(double v) { return std::isfinite(v) ? Shortest(v) : ""; }

// A value for the text table: "-" when there is none.
std::string TextNumber(const char* fmt, double v) { return std::isfinite(v) ? Format(fmt, v) : "-"; }

}  // namespace

ProportionInterval WilsonInterval(std::int64_t successes, std::int64_t trials, double z) {
  if (trials <= 0) return {kNaN, kNaN};
  const double n = static_cast<double>(trials);
  const double p = static_cast<double>(successes) / n;
  const double z2 = z * z;
  const double denom = 1.0 + z2 / n;
  const double centre = (p + z2 / (2.0 * n)) / denom;
  const double half = z * std::sqrt(p * (1.0 - p) / n + z2 / (4.0 * n * n)) / denom;
  // At 0 and at n successes a bound is exactly 0 or 1 (the formula gives it up to rounding).
  const double lo = successes <= 0 ? 0.0 : std::max(0.0, centre - half);
  const double hi = successes >= trials ? 1.0 : std::min(1.0, centre + half);
  return {lo, hi};
}

double Percentile(const std::vector<double>& x, double p) {
  if (x.empty()) return kNaN;
  const double h = static_cast<double>(x.size() - 1) * std::clamp(p, 0.0, 100.0) / 100.0;
  const std::size_t i = static_cast<std::size_t>(std::floor(h));
  const double frac = h - static_cast<double>(i);
  // On an order statistic, or between equal ones (infinities included), no arithmetic.
  if (i + 1 >= x.size() || frac == 0.0 || x[i] == x[i + 1]) return x[std::min(i, x.size() - 1)];
  return x[i] + frac * (x[i + 1] - x[i]);
}

StatsTable ComputeStats(const std::string& path, const StatsOptions& options) {
  if (options.by.size() > 2) throw StatsError(path + ": --by: at most two keys");
  if (options.by.size() == 2 && options.by[0] == options.by[1]) {
    throw StatsError(path + ": --by " + options.by[0] + ": given twice");
  }
  if (options.bins < 1) throw StatsError(path + ": --bins: must be at least 1");
  std::error_code ec;
  if (!fs::exists(path, ec)) throw StatsError(path + ": no such file");
  if (fs::is_directory(path, ec)) throw StatsError(path + ": is a folder, not a campaign database");
  try {
    SqliteDb db(path, /*read_only=*/true);
    // A file that is not SQLite opens; its first read fails ("file is not a database").
    try {
      db.TableExists("campaign");
    } catch (const SqliteError&) {
      throw StatsError(path + ": not a campaign database (not a SQLite file)");
    }
    return Compute(db, options);
  } catch (const SqliteError& e) {
    throw StatsError(e.what());
  }
}

std::string StatsRunCountLine(const StatsTable& t) {
  return t.path + ": " + std::to_string(t.runs_in_db) + " of " + std::to_string(t.total_runs) + " runs" +
         (t.runs_in_db < t.total_runs ? " (incomplete)" : "");
}

std::string StatsText(const StatsTable& t) {
  // Columns: a group heading (over its columns), a heading, cells; keys left-aligned.
  struct Column {
    std::string group, head;
    bool left = false;
    std::vector<std::string> cells;
  };
  std::vector<Column> cols;
  for (std::size_t k = 0; k < t.keys.size(); ++k) {
    Column c{"", t.keys[k].name, true, {}};
    for (const StatsRow& r : t.rows) c.cells.push_back(t.keys[k].bins[r.bin[k]].label);
    cols.push_back(std::move(c));
  }
  const auto add = [&](std::string group, std::string head, auto cell) {
    Column c{std::move(group), std::move(head), false, {}};
    for (const StatsRow& r : t.rows) c.cells.push_back(cell(r));
    cols.push_back(std::move(c));
  };
  add("", "runs", [](const StatsRow& r) { return std::to_string(r.runs); });
  add("", "pass", [](const StatsRow& r) { return std::to_string(r.passes); });
  const std::string rate_group = "pass rate, Wilson 95%";
  add(rate_group, "rate", [](const StatsRow& r) { return TextNumber("%.3f", r.pass_rate); });
  add(rate_group, "lo", [](const StatsRow& r) { return TextNumber("%.3f", r.pass_ci.lo); });
  add(rate_group, "hi", [](const StatsRow& r) { return TextNumber("%.3f", r.pass_ci.hi); });
  for (std::size_t m = 0; m < t.metrics.size(); ++m) {
    const std::string& g = t.metrics[m];
    add(g, "n", [m](const StatsRow& r) { return std::to_string(r.metrics[m].n); });
    add(g, "p5", [m](const StatsRow& r) { return TextNumber("%.4g", r.metrics[m].p5); });
    add(g, "p50", [m](const StatsRow& r) { return TextNumber("%.4g", r.metrics[m].p50); });
    add(g, "p95", [m](const StatsRow& r) { return TextNumber("%.4g", r.metrics[m].p95); });
    add(g, "max", [m](const StatsRow& r) { return TextNumber("%.4g", r.metrics[m].max); });
  }

  // Widths: each column fits its heading and cells; a group's last column widens so the
  // group's heading fits over the group.
  constexpr std::size_t kGap = 2;
  std::vector<std::size_t> width(cols.size());
  for (std::size_t i = 0; i < cols.size(); ++i) {
    width[i] = cols[i].head.size();
    for (const std::string& s : cols[i].cells) width[i] = std::max(width[i], s.size());
  }
  for (std::size_t i = 0; i < cols.size();) {
    std::size_t j = i;
    while (j < cols.size() && cols[j].group == cols[i].group) ++j;
    if (!cols[i].group.empty()) {
      std::size_t span = kGap * (j - i - 1);
      for (std::size_t k = i; k < j; ++k) span += width[k];
      if (span < cols[i].group.size()) width[j - 1] += cols[i].group.size() - span;
    }
    i = j;
  }
  const auto pad = [](const std::string& s, std::size_t w, bool left) {
    const std::string fill(w > s.size() ? w - s.size() : 0, ' ');
    return left ? s + fill : fill + s;
  };
  const auto line = [&](auto cell_of) {
    std::string out;
    for (std::size_t i = 0; i < cols.size(); ++i) {
      out += (i ? std::string(kGap, ' ') : "") + pad(cell_of(i), width[i], cols[i].left);
    }
    while (!out.empty() && out.back() == ' ') out.pop_back();
    return out + "\n";
  };

  std::string out = "pass: status ok";
  for (const auto& [m, bound] : t.pass_bounds) out += " and " + m + " <= " + Shortest(bound);
  out += t.pass_bounds.empty() ? " (the spec has no pass bounds)\n" : "\n";
  out += "percentiles: over the runs with a value, linear interpolation (numpy's default)\n";
  // The group headings line: each group's name left-aligned over its first column.
  std::string groups;
  for (std::size_t i = 0, x = 0; i < cols.size(); x += width[i] + kGap, ++i) {
    if (cols[i].group.empty() || (i > 0 && cols[i - 1].group == cols[i].group)) continue;
    groups += std::string(x > groups.size() ? x - groups.size() : 1, ' ') + cols[i].group;
  }
  out += groups + "\n";
  out += line([&](std::size_t i) { return cols[i].head; });
  for (std::size_t r = 0; r < t.rows.size(); ++r) out += line([&](std::size_t i) { return cols[i].cells[r]; });
  return out;
}

std::string StatsCsv(const StatsTable& t) {
  std::string out;
  std::vector<std::string> head;
  for (const StatsKey& k : t.keys) {
    for (const char* suffix : {"", ".lo", ".hi"}) head.push_back(k.name + suffix);
  }
  for (const char* h : {"runs", "passes", "pass_rate", "pass_lo", "pass_hi"}) head.push_back(h);
  for (const std::string& m : t.metrics) {
    for (const char* suffix : {".n", ".p5", ".p50", ".p95", ".max"}) head.push_back(m + suffix);
  }
  const auto emit = [&out](const std::vector<std::string>& fields) {
    for (std::size_t i = 0; i < fields.size(); ++i) {
      if (i > 0) out += ',';
      out += CsvField(fields[i]);
    }
    out += "\n";
  };
  emit(head);
  for (const StatsRow& r : t.rows) {
    std::vector<std::string> f;
    for (std::size_t k = 0; k < t.keys.size(); ++k) {
      const StatsBin& b = t.keys[k].bins[r.bin[k]];
      switch (b.kind) {
        case StatsBin::Kind::kText: f.insert(f.end(), {b.text, "", ""}); break;
        case StatsBin::Kind::kNumber: f.insert(f.end(), {Shortest(b.value), "", ""}); break;
        case StatsBin::Kind::kRange: f.insert(f.end(), {Shortest(b.value), Shortest(b.lo), Shortest(b.hi)}); break;
        case StatsBin::Kind::kNull: f.insert(f.end(), {"", "", ""}); break;
      }
    }
    f.push_back(std::to_string(r.runs));
    f.push_back(std::to_string(r.passes));
    f.push_back(CsvNumber(r.pass_rate));
    f.push_back(CsvNumber(r.pass_ci.lo));
    f.push_back(CsvNumber(r.pass_ci.hi));
    for (const MetricSummary& m : r.metrics) {
      f.push_back(std::to_string(m.n));
      for (double v : {m.p5, m.p50, m.p95, m.max}) f.push_back(CsvNumber(v));
    }
    emit(f);
  }
  return out;
}

}  // namespace tl
