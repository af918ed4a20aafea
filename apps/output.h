// Small helpers shared by the command modules: option checks, the robot option, number
// formatting and parsing of "x,y" options (result files: engine/files.h).
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <string_view>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "engine/executor.h"
#include "engine/files.h"
#include "engine/trial_source.h"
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

// Runs a command's `lead` with a TBB executor of `threads` threads or, with `mpi` (the --mpi
// flag, AddMpiFlag), under MPI: rank 0 runs `lead` with the MPI executor, the other ranks serve
// the trials of `source()` (engine/mpi/mpi_executor.h, docs/mpi.md). Returns the exit status.
int RunOnExecutor(bool mpi, int threads, const std::function<int(const engine::Executor&)>& lead,
                  const std::function<std::unique_ptr<engine::TrialSource>()>& source);

}  // namespace kickbench::apps
