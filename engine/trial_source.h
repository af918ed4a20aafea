// Trials that a process rebuilds on its own from the inputs of a command: what a remote MPI
// rank (engine/mpi/mpi_executor.h) runs when rank 0 names a trial by its condition and index.
// Every rank reads the same suite, robot and data files, so the rebuilt trial is rank 0's
// (the executor checks the fingerprint of the inputs once and each trial's seed).
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "engine/condition.h"
#include "harness/trial.h"
#include "robot_model/robot_model.h"

namespace kickbench::engine {

// One trial ready to run: harness::RunTrial(*model, spec, factory).
struct TrialRecipe {
  const robot_model::RobotModel* model = nullptr;  // owned by the source
  harness::TrialSpec spec;
  harness::ControllerFactory factory;
};

class TrialSource {
 public:
  virtual ~TrialSource() = default;
  // What the trials depend on besides the code (suite, gate and data hashes, the binary's
  // hash, options): equal on two ranks if and only if they rebuild the same trials. Cheap.
  virtual std::string Fingerprint() const = 0;
  // Loads what the trials need (robots, kick-engine resources); std::invalid_argument for an
  // input that does not load. Called once before Trial.
  virtual void Prepare() = 0;
  // Trial `index` of `condition`; std::invalid_argument for a condition it does not know.
  // Thread-safe after Prepare.
  virtual TrialRecipe Trial(const std::string& condition, int index) const = 0;
};

// A condition as a command builds it, found again by the name rank 0 sends
// (harness::TrialSpec::condition, which is condition.name).
struct NamedCondition {
  KickCondition condition;
  uint64_t suite_seed = 0;  // what its trial seeds derive from
};

// The trials of conditions a command builds itself rather than reads from a suite (`kick`,
// `replay kicks`, `synth kicks`, the discrepancy workflow's simulations): `resolve` rebuilds
// the condition a name stands for from the command's inputs (called once per name, under a
// lock; std::invalid_argument for a name it does not know). Trials run on `model`;
// `fingerprint` is what TrialSource::Fingerprint returns.
std::unique_ptr<TrialSource> ConditionTrialSource(robot_model::RobotModel model, std::string fingerprint,
                                                  std::function<NamedCondition(const std::string&)> resolve);

}  // namespace kickbench::engine
