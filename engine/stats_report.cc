#include "engine/stats_report.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <Eigen/Core>

#include "engine/files.h"
#include "stats/csv_table.h"
#include "stats/descriptive.h"
#include "stats/kick_statistics.h"
#include "stats/royston.h"
#include "stats/shapiro_francia.h"
#include "stats/shapiro_wilk.h"
#include "stats/welch.h"
#include "text/echo.h"

namespace kickbench::engine {
namespace {

using json = nlohmann::ordered_json;
using stats::CsvTable;

json Context(const std::string& command, const std::string& file) {
  return {{"program", "kickbench stats " + command},
          {"code_version", CodeVersion()},
          {"build_type", BuildType()},
          {"input", file}};
}

std::vector<std::string> SelectedColumns(const CsvTable& table, const std::string& list) {
  if (list.empty()) return table.column_names();
  std::vector<std::string> names = stats::SplitNameList(list);
  for (size_t i = 0; i < names.size(); ++i) {
    table.ColumnIndex(names[i]);  // "missing column" errors
    if (std::find(names.begin(), names.begin() + static_cast<long>(i), names[i]) != names.begin() + static_cast<long>(i)) {
      throw std::invalid_argument(table.source() + ": option --columns: expected distinct columns, got '" +
                                  names[i] + "' twice");
    }
  }
  return names;
}

stats::RoystonVariant ParseVariant(const std::string& text) {
  try {
    return stats::ParseRoystonVariant(text);
  } catch (const std::invalid_argument&) {
    throw std::invalid_argument("--variant: expected 'mvn' or 'sw-only', got " + text::Quote(text));
  }
}

void CheckAlpha(double alpha) {
  if (!(alpha > 0.0 && alpha < 1.0)) {
    throw std::invalid_argument("--alpha: expected a significance level in (0, 1), got " +
                                std::to_string(alpha));
  }
}

// Runs `f`, prefixing the message of an input error from the statistics library with the file.
template <typename F>
auto WithFile(const std::string& file, F&& f) {
  try {
    return f();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(file + ": " + e.what());
  }
}

json SummaryJson(const stats::SampleSummary& s) {
  return {{"mean", s.mean},     {"sd", s.sd},           {"standard_error", s.standard_error},
          {"ci_low", s.ci_low}, {"ci_high", s.ci_high}, {"confidence", s.confidence}};
}

std::vector<std::string> TwoColumns(const std::string& list, const char* option) {
  std::vector<std::string> names = stats::SplitNameList(list);
  if (names.size() != 2) {
    throw std::invalid_argument(std::string(option) + ": expected two column names x,y, got '" +
                                list + "'");
  }
  return names;
}

}  // namespace

StatsReport RoystonReport(const StatsOptions& o) {
  CheckAlpha(o.alpha);
  const stats::RoystonVariant variant = ParseVariant(o.variant);
  const CsvTable table = CsvTable::ReadFile(o.file);
  const std::vector<std::string> names = SelectedColumns(table, o.columns);
  const Eigen::MatrixXd data = table.NumericColumns(names);
  stats::RoystonOptions options;
  options.variant = variant;
  options.column_names = names;
  const stats::RoystonResult r = WithFile(o.file, [&] { return stats::RoystonTest(data, options); });

  StatsReport report;
  json& out = report.document;
  out["context"] = Context("royston", o.file);
  out["test"] = "royston";
  out["variant"] = stats::ToString(variant);
  out["n"] = r.n;
  out["p"] = r.p;
  out["column_names"] = names;
  json tests = json::array(), w = json::array(), columns = json::array();
  for (int j = 0; j < r.p; ++j) {
    const stats::RoystonColumn& c = r.columns[j];
    tests.push_back(stats::ToString(c.test));
    w.push_back(c.w);
    columns.push_back({{"name", names[j]},
                       {"test", stats::ToString(c.test)},
                       {"kurtosis", c.kurtosis},
                       {"W", c.w},
                       {"z", c.z},
                       {"R", c.chi_square}});
  }
  out["tests"] = tests;
  out["W"] = w;
  out["columns"] = columns;
  out["e"] = r.e;
  out["H"] = r.h;
  out["p_value"] = r.p_value;
  out["alpha"] = o.alpha;
  out["normal"] = r.IsNormal(o.alpha);

  std::ostringstream text;
  text << "Royston's H test (" << stats::ToString(variant) << ") of " << o.file
       << ": n = " << r.n << ", p = " << r.p << "\n";
  text << StringPrintf("  %-24s %-4s %10s %14s %10s %10s\n", "column", "test", "kurtosis", "W", "z", "R");
  for (int j = 0; j < r.p; ++j) {
    const stats::RoystonColumn& c = r.columns[j];
    text << StringPrintf("  %-24s %-4s %10.4f %14.10f %10.4f %10.4f\n", names[j].c_str(),
                         stats::ToString(c.test), c.kurtosis, c.w, c.z, c.chi_square);
  }
  text << StringPrintf("  e = %.10g   H = %.10g   p_value = %.10g\n", r.e, r.h, r.p_value);
  text << StringPrintf("  %s at alpha = %g\n",
                       r.IsNormal(o.alpha) ? "normally distributed (p >= alpha)"
                                           : "not normally distributed (p < alpha)",
                       o.alpha);
  report.text = text.str();
  return report;
}

StatsReport ShapiroReport(const StatsOptions& o) {
  if (o.test != "sw" && o.test != "sf") {
    throw std::invalid_argument("--test: expected 'sw' or 'sf', got " + text::Quote(o.test));
  }
  const bool francia = o.test == "sf";
  const CsvTable table = CsvTable::ReadFile(o.file);
  const std::vector<std::string> names = SelectedColumns(table, o.columns);
  struct Row {
    std::string name;
    int n;
    double w, p;
  };
  std::vector<Row> rows;
  for (const auto& name : names) {
    const Eigen::VectorXd x = table.NumericColumn(name);
    WithFile(o.file, [&] {
      try {
        if (francia) {
          const stats::ShapiroFranciaResult r = stats::ShapiroFrancia(x);
          rows.push_back({name, r.n, r.w, r.p_value});
        } else {
          const stats::ShapiroWilkResult r = stats::ShapiroWilk(x);
          rows.push_back({name, r.n, r.w, r.p_value});
        }
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument("column '" + name + "': " + e.what());
      }
      return 0;
    });
  }
  StatsReport report;
  report.document["context"] = Context("shapiro", o.file);
  report.document["test"] = francia ? "shapiro-francia" : "shapiro-wilk";
  json columns = json::array();
  for (const Row& r : rows) {
    columns.push_back({{"name", r.name}, {"n", r.n}, {"W", r.w}, {"p_value", r.p}});
  }
  report.document["columns"] = columns;

  report.text = std::string(francia ? "Shapiro-Francia test (Royston 1993)" : "Shapiro-Wilk test (AS R94)") +
                " of " + o.file + "\n";
  report.text += StringPrintf("  %-24s %6s %16s %16s\n", "column", "n", "W", "p_value");
  for (const Row& r : rows) {
    report.text += StringPrintf("  %-24s %6d %16.12f %16.10g\n", r.name.c_str(), r.n, r.w, r.p);
  }
  return report;
}

StatsReport KickStatisticsReport(const StatsOptions& o) {
  CheckAlpha(o.alpha);
  if (o.origin != "start" && o.origin != "field") {
    throw std::invalid_argument("--origin: expected 'start' or 'field', got " + text::Quote(o.origin));
  }
  if (!std::isfinite(o.direction_deg)) {
    throw std::invalid_argument("--direction-deg: expected a finite angle in degrees");
  }
  stats::KickStatisticsOptions options;
  options.royston_variant = ParseVariant(o.variant);
  options.alpha = o.alpha;
  const double direction_rad = o.direction_deg * std::numbers::pi / 180.0;
  options.kick_direction_W = {std::cos(direction_rad), std::sin(direction_rad)};
  options.origin =
      o.origin == "start" ? stats::LocationOrigin::kBallStart : stats::LocationOrigin::kField;
  const std::vector<std::string> start_names = TwoColumns(o.start_columns, "--start-columns");
  const std::vector<std::string> rest_names = TwoColumns(o.rest_columns, "--rest-columns");
  const CsvTable table = CsvTable::ReadFile(o.file);
  const Eigen::MatrixXd p_WStart = table.NumericColumns(start_names);
  const Eigen::MatrixXd p_WRest = table.NumericColumns(rest_names);
  const stats::KickStatistics k =
      WithFile(o.file, [&] { return stats::ComputeKickStatistics(p_WStart, p_WRest, options); });

  StatsReport report;
  json& out = report.document;
  out["context"] = Context("kicks", o.file);
  out["n"] = k.n;
  out["kick_direction_deg"] = o.direction_deg;
  out["location_origin"] = o.origin == "start" ? "ball_start" : "field";
  out["distance_m"] = SummaryJson(k.distance_m);
  out["angular_deviation_deg"] = SummaryJson(k.angular_deviation_deg);
  out["signed_angle_deg"] = SummaryJson(k.signed_angle_deg);
  out["location_lateral_m"] = SummaryJson(k.lateral_m);
  out["location_forward_m"] = SummaryJson(k.forward_m);
  if (k.royston) {
    const stats::RoystonResult& r = *k.royston;
    json tests = json::array(), w = json::array();
    for (const auto& c : r.columns) {
      tests.push_back(stats::ToString(c.test));
      w.push_back(c.w);
    }
    out["royston"] = {{"variant", stats::ToString(r.variant)},
                      {"columns", {"lateral", "forward"}},
                      {"tests", tests},
                      {"W", w},
                      {"e", r.e},
                      {"H", r.h},
                      {"p_value", r.p_value}};
  } else {
    out["royston"] = nullptr;
    out["royston_unavailable"] = k.royston_unavailable;
  }
  out["alpha"] = o.alpha;
  out["normally_distributed"] = k.normally_distributed;

  std::ostringstream text;
  text << "Kick statistics of " << o.file << ": n = " << k.n << " kicks, direction "
       << o.direction_deg << " deg in the field frame, location relative to the "
       << (o.origin == "start" ? "ball start" : "field origin") << "\n";
  const auto line = [&text](const char* label, const stats::SampleSummary& s, double scale,
                            const char* format) {
    const std::string f = std::string("  %-30s ") + format + "   sd " + format + "   95%% CI [" +
                          format + ", " + format + "]\n";
    text << StringPrintf(f.c_str(), label, s.mean * scale, s.sd * scale, s.ci_low * scale,
                         s.ci_high * scale);
  };
  line("Avg. distance (m)", k.distance_m, 1.0, "%8.3f");
  line("Avg. angular deviation (deg)", k.angular_deviation_deg, 1.0, "%8.2f");
  line("Avg. signed angle (deg)", k.signed_angle_deg, 1.0, "%8.2f");
  line("Avg. location lateral (cm)", k.lateral_m, 100.0, "%8.2f");
  line("Avg. location forward (cm)", k.forward_m, 100.0, "%8.2f");
  text << StringPrintf("  %-30s (%.2f, %.2f)\n", "Avg. ball location (cm)", k.lateral_m.mean * 100.0,
                       k.forward_m.mean * 100.0);
  if (k.royston) {
    const stats::RoystonResult& r = *k.royston;
    text << StringPrintf("  %-30s %s\n", "Royston H-value",
                         (Format("%.4g", r.h) + "   (e = " + Format("%.4g", r.e) + ", " +
                          stats::ToString(r.variant) + ": lateral " + stats::ToString(r.columns[0].test) +
                          " W = " + Format("%.4f", r.columns[0].w) + ", forward " +
                          stats::ToString(r.columns[1].test) + " W = " + Format("%.4f", r.columns[1].w) +
                          ")")
                             .c_str());
    text << StringPrintf("  %-30s %.4g   -> %s at alpha = %g\n", "Royston p-value", r.p_value,
                         k.normally_distributed ? "normally distributed" : "not normally distributed",
                         o.alpha);
  } else {
    text << StringPrintf("  %-30s unavailable: %s\n", "Royston H-value", k.royston_unavailable.c_str());
  }
  report.text = text.str();
  return report;
}

StatsReport WelchReport(const StatsOptions& o) {
  const Eigen::VectorXd x = CsvTable::ReadFile(o.file).NumericColumn(o.column);
  const Eigen::VectorXd y = CsvTable::ReadFile(o.file_y).NumericColumn(o.column);
  // Y against X: t = (mean Y - mean X) / standard error.
  const stats::WelchResult two_sided =
      WithFile(o.file + ", " + o.file_y, [&] { return stats::WelchTTest(y, x, stats::Alternative::kTwoSided); });
  const stats::WelchResult greater = stats::WelchTTest(y, x, stats::Alternative::kGreater);
  const double mean_x = stats::Mean(x), mean_y = stats::Mean(y);
  StatsReport report;
  json& out = report.document;
  out["context"] = Context("welch", o.file);
  out["context"]["input_y"] = o.file_y;
  out["column"] = o.column;
  out["n_x"] = x.size();
  out["n_y"] = y.size();
  out["mean_x"] = mean_x;
  out["mean_y"] = mean_y;
  out["t"] = two_sided.t;
  out["df"] = two_sided.df;
  out["p_two_sided"] = two_sided.p_value;
  out["p_greater"] = greater.p_value;
  report.text =
      StringPrintf("Welch t test of %s: X = %s (n %d, mean %.4g), Y = %s (n %d, mean %.4g)\n",
                   o.column.c_str(), o.file.c_str(), static_cast<int>(x.size()), mean_x,
                   o.file_y.c_str(), static_cast<int>(y.size()), mean_y) +
      StringPrintf("  t = %.4g, df = %.4g, p (two-sided) = %.4g, p (mean Y > mean X) = %.4g\n", two_sided.t,
                   two_sided.df, two_sided.p_value, greater.p_value);
  return report;
}

}  // namespace kickbench::engine
