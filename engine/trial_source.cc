#include "engine/trial_source.h"

#include <map>
#include <mutex>
#include <stdexcept>
#include <utility>

namespace kickbench::engine {
namespace {

class ResolvedTrials : public TrialSource {
 public:
  ResolvedTrials(robot_model::RobotModel model, std::string fingerprint,
                 std::function<NamedCondition(const std::string&)> resolve)
      : model_(std::move(model)), fingerprint_(std::move(fingerprint)), resolve_(std::move(resolve)) {}
  std::string Fingerprint() const override { return fingerprint_; }
  void Prepare() override { setup_ = std::make_unique<KickSetup>(model_); }
  TrialRecipe Trial(const std::string& condition, int index) const override {
    const std::lock_guard<std::mutex> lock(mutex_);
    auto it = known_.find(condition);
    if (it == known_.end()) {
      NamedCondition c = resolve_(condition);
      if (c.condition.name != condition) {
        throw std::logic_error("trial source: '" + condition + "' resolved to condition '" + c.condition.name + "'");
      }
      harness::ControllerFactory factory = setup_->Factory(c.condition);
      it = known_.emplace(condition, Known{std::move(c), std::move(factory)}).first;
    }
    const Known& k = it->second;
    return {&model_, setup_->Spec(k.named.condition, k.named.suite_seed, index), k.factory};
  }

 private:
  struct Known {
    NamedCondition named;
    harness::ControllerFactory factory;
  };
  const robot_model::RobotModel model_;
  const std::string fingerprint_;
  const std::function<NamedCondition(const std::string&)> resolve_;
  std::unique_ptr<KickSetup> setup_;
  mutable std::mutex mutex_;
  mutable std::map<std::string, Known> known_;
};

}  // namespace

std::unique_ptr<TrialSource> ConditionTrialSource(robot_model::RobotModel model, std::string fingerprint,
                                                  std::function<NamedCondition(const std::string&)> resolve) {
  return std::make_unique<ResolvedTrials>(std::move(model), std::move(fingerprint), std::move(resolve));
}

}  // namespace kickbench::engine
