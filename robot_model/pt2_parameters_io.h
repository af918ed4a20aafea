// PT2 motor-model parameters in TOML: the `pt2` tables of the robot sidecar
// (robot_model/data/nao_v5.toml) and of the files `kickbench motor fit --out` writes.
// docs/motor_model.md.
//
//   [pt2]                        # optional keys: the scheme the parameters belong to
//   period_s = 0.01              #   control period [s]            (default 0.01)
//   substeps = 1                 #   Euler sub-steps per period    (default 1)
//   velocity_limit = "symmetric" #   "symmetric" | "positive_only" (default "symmetric")
//
//   [pt2.LHipPitch]              # one table per joint, all four keys required
//   time_constant_s = 0.03125    # T [s]
//   damping = 0.637515           # D [-]
//   max_velocity_rad_s = 6.601306  # Vmax [rad/s]
//   gain = 1.0                   # K [-]
//
// Everything outside the `pt2` table is ignored (it belongs to the rest of the sidecar).
// Inside it, unknown keys, missing keys, wrong types and values <= 0 are errors, read with
// TomlTableReader (toml_reader.h): std::invalid_argument "FILE:LINE: key 'pt2.X.y': expected
// ..., got ...". Thread-safe.
#pragma once

#include <iosfwd>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "robot_model/pt2_motor_model.h"

namespace kickbench::robot_model {

struct Pt2ParameterSet {
  Pt2Discretisation discretisation;              // the scheme the parameters were fitted with
  std::map<std::string, Pt2Parameters> joints;   // by joint name
};

// Parses TOML `text` (named `source` in messages). Requires a `pt2` table with at least one
// joint table.
Pt2ParameterSet ParsePt2Toml(const std::string& text, const std::string& source);
// Reads the TOML file at `path`.
Pt2ParameterSet ReadPt2Toml(const std::string& path);

// The 12 leg joints of `set`; throws std::invalid_argument naming `source` and the first
// missing leg joint. Other joints in `set` are ignored.
LegPt2Parameters ToLegPt2Parameters(const Pt2ParameterSet& set, const std::string& source);
// The inverse: a set holding the 12 leg joints.
Pt2ParameterSet FromLegPt2Parameters(const LegPt2Parameters& legs,
                                     const Pt2Discretisation& discretisation);

// Writes `set` as TOML: `comment_lines` as '#' lines, the [pt2] scheme keys, then one
// [pt2.<joint>] table per joint (leg joints in LegJoint order first, others by name), each
// preceded by its `joint_comments` (if any) as '#' lines. Numbers are written in shortest
// round-trip form.
void WritePt2Toml(std::ostream& out, const Pt2ParameterSet& set,
                  std::span<const std::string> comment_lines = {},
                  const std::map<std::string, std::vector<std::string>>& joint_comments = {});

}  // namespace kickbench::robot_model
