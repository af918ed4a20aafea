// The executor: runs a list of trial specs and returns their outcomes in index order. Every
// executor gives the same outcomes for the same specs (a trial depends only on its spec, the
// controller factory and the code), so results do not depend on what ran them. Today: TBB
// threads on one machine (ThreadExecutor); MPI ranks later, behind the same interface.
#pragma once

#include <functional>
#include <vector>

#include "harness/trial.h"
#include "robot_model/robot_model.h"

namespace kickbench::engine {

// Called after each finished trial with the number done so far (serialised, from any thread).
using Progress = std::function<void(int done)>;

class Executor {
 public:
  virtual ~Executor() = default;
  virtual std::vector<harness::TrialOutcome> Run(const robot_model::RobotModel& model,
                                                 const std::vector<harness::TrialSpec>& specs,
                                                 const harness::ControllerFactory& factory,
                                                 const Progress& progress = {}) const = 0;
};

// TBB worker threads (harness::RunTrials): one trial per task.
class ThreadExecutor : public Executor {
 public:
  explicit ThreadExecutor(int threads = 0) : threads_(threads) {}  // 0: all cores
  std::vector<harness::TrialOutcome> Run(const robot_model::RobotModel& model,
                                         const std::vector<harness::TrialSpec>& specs,
                                         const harness::ControllerFactory& factory,
                                         const Progress& progress = {}) const override;
  int threads() const { return threads_; }

 private:
  int threads_;
};

}  // namespace kickbench::engine
