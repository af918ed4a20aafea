// A kick condition (kick type, leg, ball offset, speed, perturbations, world) and the one
// factory that turns it into trials: condition -> trial specs -> kick controller (KickSetup),
// used by the commands, the tests and the benchmarks alike.
#pragma once

#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/executor.h"
#include "harness/trial.h"
#include "kickstack/kick_engine.h"
#include "kickstack/kmc_kick.h"
#include "robot_model/robot_model.h"

namespace kickbench::engine {

struct KickCondition {
  std::string name;
  kickstack::KickType kick = kickstack::KickType::kDmp;
  robot_model::Side leg = robot_model::Side::kLeft;
  Eigen::Vector2d ball_offset = Eigen::Vector2d::Zero();  // m, from the nominal position
  double speed_fraction = 1.0;
  harness::Perturbations perturbations;
  harness::WorldConfig world;  // physics settings (before the trial's perturbations)
  kickstack::KickEngineParams engine;  // the kick engine's parameters
  std::string keyframe_file;           // the key-frame kick, which the DMP imitates too
                                       // (empty: kickstack's default file)
  // The kick-foot trajectory the DMP kick imitates (engine/demonstration_file.h; empty: the
  // key-frame kick's, kickstack::DefaultDmpDemonstration).
  std::string demonstration_file;
  // kick = kmc: the B-Human KickEngine motion file (.kmc, kickstack/kmc_motion.h) and how it is
  // played (its own PID or the project's preview balance; B-Human's or a continuous clock).
  std::string kick_file;
  kickstack::KmcKickParams kmc;
  std::string robot_sidecar;           // another robot (empty: the run's robot)
  // The ZMP estimator's PT2 motor model from a file ([pt2.<joint>] tables, e.g. `kickbench
  // motor fit --out`; empty: the PT2 model equivalent to the plant's own servos).
  std::string motor_model_file;
  // The mirror image of another condition's trials (suite key `mirror_of`): the trial seeds
  // of condition `mirror_of`, its perturbations mirrored (harness::TrialSpec::mirrored).
  std::string mirror_of;
  // The trial seeds of another condition (suite key `seeds_of`): common random numbers, so
  // that two variants' kicks pair trial by trial (`kickbench compare`).
  std::string seeds_of;
  // Plant effects of the simulated robot (engine/effects_file.h: suite key `effects`, option
  // --effects), applied to `world` for every trial; effects_file names their file.
  harness::EffectList effects;
  std::string effects_file;
};

// `c` with `extra` effects (from the file `extra_source`) after its own: the replay's and the
// synth's --effects on top of a suite's conditions.
KickCondition WithExtraEffects(KickCondition c, const harness::EffectList& extra, const std::string& extra_source);

// The world of `c`'s trials: c.world with its effects applied (model joint names checked);
// std::invalid_argument naming the effects file otherwise.
harness::WorldConfig ConditionWorld(const KickCondition& c, const robot_model::RobotModel& model);

// A condition name names a directory and a CSV cell, and seeds the trials: 1-64 letters,
// digits, '_' or '-'.
bool IsValidConditionName(const std::string& name);

// Sets one kick-engine parameter from "NAME=VALUE" (kickstack::KickEngineParamFields; a bool
// is true/false, an int a whole number); throws std::invalid_argument naming `option`, the
// known names or the expected value.
void SetEngineParam(const std::string& option, const std::string& assignment, kickstack::KickEngineParams* params);

kickstack::KickType ParseKickType(const std::string& option, const std::string& value);
kickstack::KmcBalance ParseKmcBalance(const std::string& option, const std::string& value);
kickstack::KmcPhaseClock::Mode ParseKmcClock(const std::string& option, const std::string& value);
// The checks of a condition's kick settings: kick = kmc needs a kick_file (which must read),
// another kick none; std::invalid_argument naming `where` (an option or a suite key).
void CheckKickFile(const KickCondition& c, const std::string& where);
robot_model::Side ParseLeg(const std::string& option, const std::string& value);

// The shared, immutable part: the model and the kick engine's resources (those of the
// default parameters and key-frame file; a condition with other ones gets its own).
class KickSetup {
 public:
  explicit KickSetup(const robot_model::RobotModel& model);
  // Trial `index` of `c` in a suite seeded with `suite_seed`: its seed, the nominal ball plus
  // the condition's offset, the perturbations and world settings.
  harness::TrialSpec Spec(const KickCondition& c, uint64_t suite_seed, int index) const;
  // Trials 0 .. trials-1 of `c`.
  std::vector<harness::TrialSpec> Specs(const KickCondition& c, uint64_t suite_seed, int trials) const;
  // The nominal ball of `c` (frame W): the kick engine's (NominalBall) or the .kmc kick's
  // (kickstack::KmcNominalBall).
  Eigen::Vector2d NominalBall(const KickCondition& c) const;
  // The kick controller of `c` for each trial (the engine resources are built once here).
  harness::ControllerFactory Factory(const KickCondition& c) const;
  // The kick engine's resources for `c`: built once per distinct variant (engine parameters,
  // key-frame, demonstration and motor-model files) and kept; thread-safe.
  std::shared_ptr<const kickstack::KickEngineResources> Resources(const KickCondition& c) const;
  // The .kmc kick's resources for `c` (kick = kmc): built once per file and settings.
  std::shared_ptr<const kickstack::KmcKickResources> KmcResources(const KickCondition& c) const;
  const robot_model::RobotModel& model() const { return model_; }

 private:
  struct Variant {
    kickstack::KickEngineParams engine;
    std::string keyframe_file, demonstration_file, motor_model_file;
    std::shared_ptr<const kickstack::KickEngineResources> resources;
  };
  const robot_model::RobotModel& model_;
  std::shared_ptr<const kickstack::KickEngineResources> resources_;  // the defaults'
  mutable std::mutex mutex_;
  mutable std::vector<Variant> variants_;
  struct KmcVariant {
    std::string file;
    kickstack::KmcKickParams params;
    std::shared_ptr<const kickstack::KmcKickResources> resources;
  };
  mutable std::vector<KmcVariant> kmc_variants_;
};

// Runs `trials` kicks of `c` (trial seeds from `suite_seed`) with `executor`; `progress(done)`
// is called after each kick. Results in trial order, independent of the executor.
std::vector<harness::TrialOutcome> RunCondition(const robot_model::RobotModel& model, const KickSetup& setup,
                                                const KickCondition& c, int trials, uint64_t suite_seed,
                                                const Executor& executor, const Progress& progress = {});

}  // namespace kickbench::engine
