// Experiment suites: a TOML file naming a set of kick conditions, run by `kickbench run`
// (format: docs/suites.md; the paper's suites: experiments/table3.toml, table4.toml).
//
//   [suite]      name, title, trials (per condition), seed, reference (where published
//                values come from, optional), mirror_symmetric_robot (optional, false)
//   [defaults]   any condition setting; conditions override it key by key
//   [[conditions]] name, label (optional), settings, [conditions.reference] (optional
//                published values to show beside ours)
//   [[comparisons]] Welch t-tests between two conditions (optional)
// Condition settings: kick ("keyframe" | "dmp"), leg ("left" | "right"), ball_offset_mm
// ([x, y]), speed_fraction, trace, and [perturbations] (distributions in the units their
// names carry); in a condition only: mirror_of (another condition of the other leg, whose
// seeds this one uses with mirrored perturbations). kick and leg are required (in the condition or the defaults); the others
// default as documented. Unknown keys, wrong types and out-of-range values are errors
// naming the file, line, key, expected and received value (std::invalid_argument).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/condition.h"

namespace kickbench::engine {

// Published values of one condition (e.g. the paper's table column).
struct ReferenceValues {
  std::optional<double> avg_distance_m;
  std::optional<double> avg_angular_deviation_deg;
  std::optional<Eigen::Vector2d> avg_ball_location_cm;  // (lateral, forward)
  std::optional<double> royston_h;
  std::optional<double> royston_p;
  std::optional<bool> normal;
};

struct SuiteCondition {
  KickCondition condition;  // condition.name: the condition's name
  std::string label;        // column label (default: the name)
  bool trace = false;       // also write the trace of trial 0
  std::optional<ReferenceValues> reference;
};

// "Mean `metric` of `less` is smaller than that of `greater`", one-sided Welch test at `alpha`.
struct SuiteComparison {
  std::string less;
  std::string greater;
  std::string metric = "distance_m";  // distance_m | angle_deg (unsigned)
  double alpha = 0.01;
};

struct Suite {
  std::string path;    // as given
  std::string hash;    // ContentHash of the file's bytes (16 hex digits, FNV-1a)
  std::string name;    // [A-Za-z0-9_-]+, the default output directory results/<name>
  std::string title;
  std::string reference;  // where the reference values come from ("" if none)
  int trials = 0;
  uint64_t seed = 0;
  // Run on robot_model::MirrorSymmetricModel of the robot (its left side mirrored to the
  // right): the plant of left/right symmetry studies.
  bool mirror_symmetric_robot = false;
  std::vector<SuiteCondition> conditions;
  std::vector<SuiteComparison> comparisons;
};

// Reads and validates a suite file (every error before anything runs).
Suite LoadSuite(const std::string& path);
// The same from text (`source` names it in messages).
Suite ParseSuite(const std::string& text, const std::string& source);

}  // namespace kickbench::engine
