// A kick condition (kick type, leg, ball offset, speed) and what the `kick` and (later) `run`
// commands do with it: trial specs, the controller factory, the per-condition summary, the
// trace of one trial.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "harness/trial.h"
#include "kickstack/kick_engine.h"
#include "robot_model/robot_model.h"

namespace kickbench::apps {

struct KickCondition {
  std::string name;
  kickstack::KickType kick = kickstack::KickType::kDmp;
  robot_model::Side leg = robot_model::Side::kLeft;
  Eigen::Vector2d ball_offset = Eigen::Vector2d::Zero();  // m, from the nominal position
  double speed_fraction = 1.0;
  harness::Perturbations perturbations;
  harness::WorldConfig world;  // physics settings (before the trial's perturbations)
  // The mirror image of another condition's trials (suite key `mirror_of`): the trial seeds
  // of condition `mirror_of`, its perturbations mirrored (harness::TrialSpec::mirrored).
  std::string mirror_of;
};

// A condition name names a directory and a CSV cell, and seeds the trials: 1-64 letters,
// digits, '_' or '-'.
bool IsValidConditionName(const std::string& name);

kickstack::KickType ParseKickType(const std::string& option, const std::string& value);
robot_model::Side ParseLeg(const std::string& option, const std::string& value);

// The shared, immutable part: the model and the kick engine's resources.
class KickSetup {
 public:
  explicit KickSetup(const robot_model::RobotModel& model);
  harness::TrialSpec Spec(const KickCondition& c, uint64_t suite_seed, int index) const;
  harness::ControllerFactory Factory(const KickCondition& c) const;
  const std::shared_ptr<const kickstack::KickEngineResources>& resources() const { return resources_; }

 private:
  const robot_model::RobotModel& model_;
  std::shared_ptr<const kickstack::KickEngineResources> resources_;
};

// Runs `trials` kicks of `c` (trial seeds from `suite_seed`) on `threads` threads (0: all
// cores); `progress(done)` is called after each kick. Results in trial order, independent of
// the thread count.
std::vector<harness::TrialOutcome> RunCondition(const robot_model::RobotModel& model, const KickSetup& setup,
                                                const KickCondition& c, int trials, uint64_t suite_seed,
                                                int threads, const std::function<void(int done)>& progress = {});

// "30 kicks in 21.4 s of wall time: 1.40 kicks/s, real-time factor 9.8" (the throughput
// line of `kick` and `run`; simulated seconds summed over the kicks).
std::string ThroughputNote(const std::vector<harness::TrialOutcome>& outcomes, double wall_s);

// Writes the results of one condition into `dir`: trials.csv, summary.json ({context,
// conditions: [summary]}) and rest_positions.png (the paper's Fig. 7), each atomically.
// Returns the summary.
nlohmann::json WriteConditionResults(const std::string& dir, const KickCondition& c,
                                     const std::vector<harness::TrialOutcome>& outcomes,
                                     const nlohmann::json& context);

// The paper's columns and dispersion for one condition's outcomes (all kicks; falls counted).
nlohmann::json SummarizeCondition(const KickCondition& c, const std::vector<harness::TrialOutcome>& outcomes);
// A readable table of condition summaries on stdout.
void PrintConditionTable(const std::vector<nlohmann::json>& summaries);
// Runs `spec` once more with an observer and writes DIR/trace.csv (+ figures).
void WriteKickTrace(const robot_model::RobotModel& model, const KickSetup& setup,
                    const KickCondition& c, const harness::TrialSpec& spec, const std::string& dir);

}  // namespace kickbench::apps
