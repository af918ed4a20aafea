// Small helpers shared by the command modules: option checks, the robot option, number
// formatting and parsing of "x,y" options (result files: engine/files.h).
#pragma once

#include <string>
#include <string_view>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "engine/files.h"
#include "robot_model/robot_model.h"

namespace kickbench::apps {

// The result-file helpers of the engine library, used by every command.
using engine::ContentHash;
using engine::ContextBlock;
using engine::Format;
using engine::ReadFileOrThrow;
using engine::WriteFileAtomically;

// Checks a --threads option: 0 (all cores) up to 1024 worker threads (TBB's arena crashed at
// 65537); throws std::invalid_argument naming the option otherwise.
void CheckThreadsOption(int threads);

// Asks for a loud warning on stderr when the binary is not a Release build (measurements
// from Debug builds are meaningless). RunCommandLine prints it once the command has run
// (status 0 or 1): beside the measurements, and never as a second line of an input error.
void WarnIfNotRelease();
// The warning asked for (and forgets it), or "" if none is due.
std::string TakeBuildWarning();

// The sidecar of a `--robot SIDECAR.toml` option: the given path, or the default NAO V5
// (robot_model::DefaultSidecarPath()) when the option is empty; and the robot it describes.
std::string RobotSidecarPath(const std::string& option);
robot_model::RobotModel LoadRobotOption(const std::string& sidecar_path);

// Parses "x,y" (two numbers separated by a comma) for option `option`; throws
// std::invalid_argument naming the option and the value.
Eigen::Vector2d ParsePair(const std::string& option, const std::string& value);

}  // namespace kickbench::apps
