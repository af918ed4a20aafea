// `kickbench stats royston|shapiro|kicks FILE.csv ...`: normality tests and the paper's kick
// statistics on numeric CSV files (docs/statistics.md).
//
//   royston FILE [--columns a,b] [--variant mvn|sw-only] [--alpha A] [--json]
//       Royston's H test of the chosen columns (default: all): n, p, per column test (SW/SF),
//       kurtosis, W, z, R; e, H, p_value and the verdict at alpha.
//   shapiro FILE [--columns a,b] [--test sw|sf] [--json]
//       Shapiro-Wilk (AS R94, default) or Shapiro-Francia W and p-value per column.
//   kicks FILE [--start-columns x,y] [--rest-columns x,y] [--direction-deg D]
//         [--origin start|field] [--variant mvn|sw-only] [--alpha A] [--json]
//       The paper's columns (Tables 3 and 4) from ball start and rest positions in metres:
//       average distance, average angular deviation, average ball location (lateral,
//       forward) in cm, Royston H and p; with standard deviations and 95 % intervals.
//   welch FILE_X FILE_Y [--column distance_m] [--json]
//       Welch's two-sample t test of one column's means (e.g. the distances of two kick
//       conditions' trials.csv): means, t, Welch-Satterthwaite df, two-sided p and the
//       one-sided p for mean(Y) > mean(X).
// Human-readable tables on stdout by default, one JSON document with --json. Input errors
// are thrown as std::invalid_argument naming the file, line/column and problem (exit 2).
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "apps/command.h"
#include "apps/output.h"
#include "engine/files.h"
#include "stats/csv_table.h"
#include "stats/descriptive.h"
#include "stats/kick_statistics.h"
#include "stats/royston.h"
#include "stats/shapiro_francia.h"
#include "stats/welch.h"
#include "stats/shapiro_wilk.h"

namespace kickbench::apps {
namespace {

using json = nlohmann::ordered_json;
using stats::CsvTable;

struct StatsOptions {
  std::string file;
  std::string columns;
  std::string variant = "mvn";
  std::string test = "sw";
  double alpha = 0.05;
  bool json = false;
  // kicks
  std::string start_columns = "ball_start_x_m,ball_start_y_m";
  std::string rest_columns = "ball_rest_x_m,ball_rest_y_m";
  double direction_deg = 0.0;
  std::string origin = "start";
  // welch
  std::string file_y;
  std::string column = "distance_m";
};

json Context(const std::string& command, const std::string& file) {
  return {{"program", "kickbench stats " + command},
          {"code_version", engine::CodeVersion()},
          {"build_type", KICKBENCH_BUILD_TYPE},
          {"input", file}};
}

std::vector<std::string> SelectedColumns(const CsvTable& table, const std::string& list) {
  if (list.empty()) return table.column_names();
  std::vector<std::string> names = stats::SplitNameList(list);
  for (const auto& name : names) table.ColumnIndex(name);  // "missing column" errors
  return names;
}

stats::RoystonVariant ParseVariant(const std::string& text) {
  try {
    return stats::ParseRoystonVariant(text);
  } catch (const std::invalid_argument&) {
    throw std::invalid_argument("--variant: expected 'mvn' or 'sw-only', got '" + text + "'");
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

int RunRoyston(const StatsOptions& o) {
  CheckAlpha(o.alpha);
  const stats::RoystonVariant variant = ParseVariant(o.variant);
  const CsvTable table = CsvTable::ReadFile(o.file);
  const std::vector<std::string> names = SelectedColumns(table, o.columns);
  const Eigen::MatrixXd data = table.NumericColumns(names);
  stats::RoystonOptions options;
  options.variant = variant;
  options.column_names = names;
  const stats::RoystonResult r = WithFile(o.file, [&] { return stats::RoystonTest(data, options); });

  if (o.json) {
    json out;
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
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  std::cout << "Royston's H test (" << stats::ToString(variant) << ") of " << o.file
            << ": n = " << r.n << ", p = " << r.p << "\n";
  std::printf("  %-24s %-4s %10s %14s %10s %10s\n", "column", "test", "kurtosis", "W", "z", "R");
  for (int j = 0; j < r.p; ++j) {
    const stats::RoystonColumn& c = r.columns[j];
    std::printf("  %-24s %-4s %10.4f %14.10f %10.4f %10.4f\n", names[j].c_str(),
                stats::ToString(c.test), c.kurtosis, c.w, c.z, c.chi_square);
  }
  std::printf("  e = %.10g   H = %.10g   p_value = %.10g\n", r.e, r.h, r.p_value);
  std::printf("  %s at alpha = %g\n",
              r.IsNormal(o.alpha) ? "normally distributed (p >= alpha)"
                                  : "not normally distributed (p < alpha)",
              o.alpha);
  std::fflush(stdout);
  return 0;
}

int RunShapiro(const StatsOptions& o) {
  if (o.test != "sw" && o.test != "sf") {
    throw std::invalid_argument("--test: expected 'sw' or 'sf', got '" + o.test + "'");
  }
  const bool francia = o.test == "sf";
  const CsvTable table = CsvTable::ReadFile(o.file);
  const std::vector<std::string> names = SelectedColumns(table, o.columns);
  json columns = json::array();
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
  if (o.json) {
    json out;
    out["context"] = Context("shapiro", o.file);
    out["test"] = francia ? "shapiro-francia" : "shapiro-wilk";
    for (const Row& r : rows) {
      columns.push_back({{"name", r.name}, {"n", r.n}, {"W", r.w}, {"p_value", r.p}});
    }
    out["columns"] = columns;
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  std::cout << (francia ? "Shapiro-Francia test (Royston 1993)" : "Shapiro-Wilk test (AS R94)")
            << " of " << o.file << "\n";
  std::printf("  %-24s %6s %16s %16s\n", "column", "n", "W", "p_value");
  for (const Row& r : rows) {
    std::printf("  %-24s %6d %16.12f %16.10g\n", r.name.c_str(), r.n, r.w, r.p);
  }
  std::fflush(stdout);
  return 0;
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

int RunKicks(const StatsOptions& o) {
  CheckAlpha(o.alpha);
  if (o.origin != "start" && o.origin != "field") {
    throw std::invalid_argument("--origin: expected 'start' or 'field', got '" + o.origin + "'");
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

  if (o.json) {
    json out;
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
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  std::cout << "Kick statistics of " << o.file << ": n = " << k.n << " kicks, direction "
            << o.direction_deg << " deg in the field frame, location relative to the "
            << (o.origin == "start" ? "ball start" : "field origin") << "\n";
  const auto line = [](const char* label, const stats::SampleSummary& s, double scale,
                       const char* format) {
    const std::string f = std::string("  %-30s ") + format + "   sd " + format + "   95%% CI [" +
                          format + ", " + format + "]\n";
    std::printf(f.c_str(), label, s.mean * scale, s.sd * scale, s.ci_low * scale,
                s.ci_high * scale);
  };
  line("Avg. distance (m)", k.distance_m, 1.0, "%8.3f");
  line("Avg. angular deviation (deg)", k.angular_deviation_deg, 1.0, "%8.2f");
  line("Avg. signed angle (deg)", k.signed_angle_deg, 1.0, "%8.2f");
  line("Avg. location lateral (cm)", k.lateral_m, 100.0, "%8.2f");
  line("Avg. location forward (cm)", k.forward_m, 100.0, "%8.2f");
  std::printf("  %-30s (%.2f, %.2f)\n", "Avg. ball location (cm)", k.lateral_m.mean * 100.0,
              k.forward_m.mean * 100.0);
  if (k.royston) {
    const stats::RoystonResult& r = *k.royston;
    std::printf("  %-30s %s\n", "Royston H-value",
                (Format("%.4g", r.h) + "   (e = " + Format("%.4g", r.e) + ", " +
                 stats::ToString(r.variant) + ": lateral " + stats::ToString(r.columns[0].test) +
                 " W = " + Format("%.4f", r.columns[0].w) + ", forward " +
                 stats::ToString(r.columns[1].test) + " W = " + Format("%.4f", r.columns[1].w) +
                 ")")
                    .c_str());
    std::printf("  %-30s %.4g   -> %s at alpha = %g\n", "Royston p-value", r.p_value,
                k.normally_distributed ? "normally distributed" : "not normally distributed",
                o.alpha);
  } else {
    std::printf("  %-30s unavailable: %s\n", "Royston H-value", k.royston_unavailable.c_str());
  }
  std::fflush(stdout);
  return 0;
}

int RunWelch(const StatsOptions& o) {
  const Eigen::VectorXd x = CsvTable::ReadFile(o.file).NumericColumn(o.column);
  const Eigen::VectorXd y = CsvTable::ReadFile(o.file_y).NumericColumn(o.column);
  // Y against X: t = (mean Y - mean X) / standard error.
  const stats::WelchResult two_sided =
      WithFile(o.file + ", " + o.file_y, [&] { return stats::WelchTTest(y, x, stats::Alternative::kTwoSided); });
  const stats::WelchResult greater = stats::WelchTTest(y, x, stats::Alternative::kGreater);
  const double mean_x = stats::Mean(x), mean_y = stats::Mean(y);
  if (o.json) {
    json out;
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
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  std::printf("Welch t test of %s: X = %s (n %d, mean %.4g), Y = %s (n %d, mean %.4g)\n",
              o.column.c_str(), o.file.c_str(), static_cast<int>(x.size()), mean_x,
              o.file_y.c_str(), static_cast<int>(y.size()), mean_y);
  std::printf("  t = %.4g, df = %.4g, p (two-sided) = %.4g, p (mean Y > mean X) = %.4g\n", two_sided.t,
              two_sided.df, two_sided.p_value, greater.p_value);
  std::fflush(stdout);
  return 0;
}

void AddFileAndJson(CLI::App* sub, StatsOptions& o) {
  sub->add_option("file", o.file, "numeric CSV file with a header row")->required();
  sub->add_flag("--json", o.json, "print one JSON document instead of a table");
}

}  // namespace

void RegisterStatsCommand(CLI::App& app, CommandRegistry& registry) {
  auto options = std::make_shared<StatsOptions>();
  CLI::App* stats = app.add_subcommand("stats", "normality tests and kick statistics on CSV files");
  stats->require_subcommand(1);

  CLI::App* royston = stats->add_subcommand(
      "royston", "Royston's H test of multivariate normality (R's MVN >= 6 form)");
  AddFileAndJson(royston, *options);
  royston->add_option("--columns", options->columns, "comma-separated columns (default: all)");
  royston->add_option("--variant", options->variant,
                      "mvn: Shapiro-Francia for kurtosis > 3 (default); sw-only: Shapiro-Wilk")
      ->capture_default_str();
  royston->add_option("--alpha", options->alpha, "significance level")->capture_default_str();
  registry.Add(royston, [options] { return RunRoyston(*options); });

  CLI::App* shapiro =
      stats->add_subcommand("shapiro", "Shapiro-Wilk (AS R94) or Shapiro-Francia test per column");
  AddFileAndJson(shapiro, *options);
  shapiro->add_option("--columns", options->columns, "comma-separated columns (default: all)");
  shapiro->add_option("--test", options->test, "sw: Shapiro-Wilk (default); sf: Shapiro-Francia")
      ->capture_default_str();
  registry.Add(shapiro, [options] { return RunShapiro(*options); });

  CLI::App* kicks = stats->add_subcommand(
      "kicks", "the paper's kick statistics from ball start and rest positions (metres)");
  AddFileAndJson(kicks, *options);
  kicks->add_option("--start-columns", options->start_columns, "ball start x,y columns [m]")
      ->capture_default_str();
  kicks->add_option("--rest-columns", options->rest_columns, "ball rest x,y columns [m]")
      ->capture_default_str();
  kicks->add_option("--direction-deg", options->direction_deg,
                    "intended kick direction in the field frame, degrees from +x")
      ->capture_default_str();
  kicks->add_option("--origin", options->origin,
                    "location relative to each kick's ball start (start) or the field origin")
      ->capture_default_str();
  kicks->add_option("--variant", options->variant, "Royston variant: mvn or sw-only")
      ->capture_default_str();
  kicks->add_option("--alpha", options->alpha, "significance level")->capture_default_str();
  registry.Add(kicks, [options] { return RunKicks(*options); });

  CLI::App* welch = stats->add_subcommand(
      "welch", "Welch's two-sample t test of one column's means in two CSV files");
  AddFileAndJson(welch, *options);
  welch->add_option("file_y", options->file_y, "second CSV file (sample Y)")->required();
  welch->add_option("--column", options->column, "numeric column to compare")
      ->capture_default_str();
  registry.Add(welch, [options] { return RunWelch(*options); });
}

}  // namespace kickbench::apps
