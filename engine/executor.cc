#include "engine/executor.h"

namespace kickbench::engine {

std::vector<harness::TrialOutcome> ThreadExecutor::Run(const robot_model::RobotModel& model,
                                                       const std::vector<harness::TrialSpec>& specs,
                                                       const harness::ControllerFactory& factory,
                                                       const Progress& progress) const {
  return harness::RunTrials(model, specs, factory, threads_, progress);
}

}  // namespace kickbench::engine
