// Figures for people: line and scatter plots of several series, written as data (CSV) plus a
// gnuplot script next to it, and rendered to PNG by gnuplot (pngcairo terminal) when gnuplot
// is on PATH. Used for the DMP figures (docs/dmp.md) and meant for every other plot of the
// project: ball rest positions (scatter, equal aspect), ZMP and CoM traces (lines over time),
// stick figures of the robot (line series with NaN breaks between the segments).
//
// Files written for a figure with stem DIR/NAME (the directory is created):
//   DIR/NAME.csv  header `series,label,<x_column>,<y_column>`, one row per point, series by
//                 series (series = 0-based index in Figure::series, label = its legend text,
//                 quoted as CSV). NaN values are written as `nan`.
//   DIR/NAME.gp   a gnuplot script that reads NAME.csv and writes NAME.png, both relative to
//                 DIR: re-render with `cd DIR && gnuplot NAME.gp` after editing it.
//   DIR/NAME.png  only when gnuplot ran successfully (an older NAME.png is removed first).
// Rendering never throws: a missing or failing gnuplot is reported in the result. No project
// dependencies; thread-safe (each call works on its own files; gnuplot runs as a child
// process started with fork/exec).
#pragma once

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace kickbench::plotting {

enum class SeriesStyle {
  kLines,       // a polyline through the points in order; NaN breaks it
  kPoints,      // markers only (scatter)
  kLinesPoints  // both
};

// One data series. x and y must have the same length (checked by WriteFigure).
struct Series {
  std::string label;             // legend entry; empty: not in the legend
  std::vector<double> x, y;
  SeriesStyle style = SeriesStyle::kLines;
  std::string color;             // gnuplot colour: "#rrggbb" or a name ("red"); empty: cycle
  double line_width = 1.5;       // gnuplot line width units
  double point_size = 0.8;       // gnuplot point size units
  int point_type = 7;            // gnuplot point type (7 filled circle, 5 filled square, 1 +)
  bool dashed = false;
};

struct Figure {
  std::string title, x_label, y_label;  // plain text (no gnuplot markup is interpreted)
  std::vector<Series> series;
  bool equal_aspect = false;   // one unit of x as long as one unit of y (floor plans, paths)
  bool grid = true;
  // gnuplot key position, e.g. "top left", "bottom right", "outside right top"; "off": none.
  std::string legend = "top left";
  std::optional<std::array<double, 2>> x_range, y_range;  // [min, max]; unset: automatic
  int width_px = 900, height_px = 600;
  std::string x_column = "x", y_column = "y";  // CSV column names (put the unit in them)

  // Appends a series and returns it for further styling.
  Series& AddLine(std::string label, std::vector<double> x, std::vector<double> y);
  Series& AddScatter(std::string label, std::vector<double> x, std::vector<double> y);
};

struct RenderOptions {
  bool render = true;  // false: write CSV and script only
  // The gnuplot executable: a name looked up on PATH, or a path. Empty: "gnuplot", unless the
  // environment variable KICKBENCH_GNUPLOT names another.
  std::string gnuplot;
};

struct FigureFiles {
  std::filesystem::path csv_path, script_path, png_path;
  bool png_written = false;
  std::string message;  // why no PNG was written (empty when one was)
};

// Writes the figure's files for `stem` (a path without extension, see above). Throws
// std::invalid_argument for a series whose x and y lengths differ and when the CSV or script
// cannot be written or its directory made (a full disk, a path through a file: errors the user
// mends, with the system's reason), and when gnuplot leaves a truncated PNG (its cairo terminal
// exits 0 on a full disk); never throws because gnuplot is missing or fails.
FigureFiles WriteFigure(const Figure& figure, const std::filesystem::path& stem,
                        const RenderOptions& options = {});

// The gnuplot executable that WriteFigure would run (absolute path), if there is one.
std::optional<std::filesystem::path> FindGnuplot(const RenderOptions& options = {});

// A colour of a perceptually ordered gradient (viridis-like) for t in [0, 1], as "#rrggbb":
// for families of curves over a parameter (goal velocities, goal shifts).
std::string GradientColor(double t);

}  // namespace kickbench::plotting
