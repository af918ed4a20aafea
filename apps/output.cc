#include "apps/output.h"

#include <cmath>

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "engine/files.h"
#include "engine/mpi/mpi_executor.h"
#include "text/echo.h"

namespace kickbench::apps {

void CheckThreadsOption(int threads) {
  constexpr int kMaxThreads = 1024;
  if (threads < 0 || threads > kMaxThreads) {
    throw std::invalid_argument("option --threads: expected a count in [0, " + std::to_string(kMaxThreads) +
                                "] (0: all cores), got " + std::to_string(threads));
  }
}

namespace {
bool build_warning_due = false;  // the command line runs one command per process
}  // namespace

void WarnIfNotRelease() { build_warning_due = engine::BuildType() != "Release"; }

std::string TakeBuildWarning() {
  if (!build_warning_due) return "";
  build_warning_due = false;
  return "kickbench: WARNING: this is a " + engine::BuildType() +
         " build; timings and speed figures are not representative\n";
}

int RunOnExecutor(bool mpi, int threads, const std::function<int(const engine::Executor&)>& lead,
                  const std::function<std::unique_ptr<engine::TrialSource>()>& source) {
  if (!mpi) return lead(engine::ThreadExecutor(threads));
  return engine::RunDistributed({.threads = threads}, lead, source);
}

std::string RobotSidecarPath(const std::string& option) {
  return option.empty() ? robot_model::DefaultSidecarPath() : option;
}

robot_model::RobotModel LoadRobotOption(const std::string& sidecar_path) {
  return robot_model::LoadRobotModel(RobotSidecarPath(sidecar_path));
}

Eigen::Vector2d ParsePair(const std::string& option, const std::string& value) {
  std::istringstream in(value);
  double x, y;
  char comma;
  if (!(in >> x >> comma >> y) || comma != ',' || !(in >> std::ws).eof()) {
    throw std::invalid_argument("option " + option + ": expected two numbers 'x,y', got " + text::Quote(value));
  }
  if (!std::isfinite(x) || !std::isfinite(y)) {
    throw std::invalid_argument("option " + option + ": expected two finite numbers 'x,y', got " + text::Quote(value));
  }
  return Eigen::Vector2d(x, y);
}

}  // namespace kickbench::apps
