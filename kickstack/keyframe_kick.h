// The key-frame reference kick's kick-foot trajectory, in the style of B-Human's BIKE engine
// (Mueller, Laue, Roefer 2010): a sequence of phases, each with a duration and a cubic Bezier
// curve for the position of the kick sole (frame K) relative to the "kick zero" frame K0.
// The curve of each phase starts where the previous one ended and continues its velocity
// (kickstack/bezier.h gives the equations); the file gives for each phase only the second
// inner control point P2 and the end point P3 (the key frame).
//
// Frames: K0 is parallel to the support-sole frame S with its origin at kick_zero_mm in S
// (for a kick with the left foot, supported by the right; mirrored in y for the other leg).
// Units: the file uses mm, mm/s and s (the unit is in every key name); the structs below hold
// SI (m, m/s, s).
//
// File format (kickstack/data/keyframe_kick.toml, docs/dmp.md): unknown and missing keys are
// errors. The file is read with robot_model::TomlTableReader (robot_model/toml_reader.h), so
// messages are one line naming the file, the line, the dotted key, what was expected and what
// was found:
//   kick.toml:24: key 'phase[1].duration_s': expected a number > 0, got floating-point -0.1
// Later work adds more per-phase fields (CoM shift, torso), as further sub-tables of a phase
// next to [phase.kick_foot].
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "kickstack/bezier.h"
#include "kickstack/dmp.h"

namespace kickbench::kickstack {

struct KeyframeKickPhase {
  std::string name;
  double duration_s = 0.0;               // > 0
  Eigen::Vector3d kick_foot_control_m;   // P2 of this phase, K0 frame, m
  Eigen::Vector3d kick_foot_end_m;       // P3 (the key frame), K0 frame, m
};

struct KeyframeKick {
  std::string name;
  Eigen::Vector3d kick_zero_m = Eigen::Vector3d::Zero();  // origin of K0 in S (left-foot kick), m
  Eigen::Vector3d kick_foot_start_m = Eigen::Vector3d::Zero();     // K0 frame, m
  Eigen::Vector3d kick_foot_start_velocity_m_s = Eigen::Vector3d::Zero();
  std::vector<KeyframeKickPhase> phases;  // at least one

  double duration_s() const;
  // The C1 Bezier chain of the kick foot (K0 frame, m, s).
  BezierChain KickFootCurve() const;
};

// Parses a key-frame kick. `source` names the text in error messages (usually the file path).
// Throws std::invalid_argument with a one-line message on any syntax or schema error.
KeyframeKick ParseKeyframeKick(std::string_view toml_text, const std::string& source);
// Reads and parses a file (std::invalid_argument if it cannot be read).
KeyframeKick LoadKeyframeKick(const std::filesystem::path& path);
// The file shipped with the source tree: kickstack/data/keyframe_kick.toml (compiled-in path).
std::filesystem::path DefaultKeyframeKickPath();

// The kick-foot trajectory sampled every dt_s from t = 0 to the end of the kick inclusive:
// the DMP's demonstration (3 dimensions x, y, z in K0; m, m/s, m/s^2; velocities and
// accelerations exact, from the Bezier curves). The duration must be a whole number of dt_s
// (within 1e-9 s); std::invalid_argument otherwise.
Demonstration SampleKickFootTrajectory(const KeyframeKick& kick, double dt_s = 0.01);

}  // namespace kickbench::kickstack
