// Runs every condition of a suite into one results directory: trials.csv (all conditions),
// summary.json, table.md, and per condition <name>/ with its trials, summary and rest-position
// figure (plus the trace when asked for).
//
// Robustness: everything is written into a staging directory next to the output
// (.<name>.partial) and renamed into place only when the whole suite is done, so a reader
// never finds partial results looking complete. Earlier results in the output directory stay
// untouched until then: they are moved aside (.<name>.previous) just before the rename and
// removed after it; a run killed in between leaves them there, and the next run puts them back
// before it resumes. A file that cannot be written (a full disk) is a one-line
// std::invalid_argument; the staging directory keeps every finished condition. A condition in the staging directory counts
// as done once its marker file exists (written last). An interrupted run, started again with
// the same suite, binary and data files (the manifest), resumes at the first unfinished
// condition; if any of them changed it starts afresh. Trials depend only on the suite, the
// condition, the trial index and the code, so a resumed run ends with byte-identical files.
#pragma once

#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/condition.h"
#include "engine/executor.h"
#include "engine/suite.h"
#include "engine/trial_source.h"
#include "robot_model/robot_model.h"

namespace kickbench::engine {

struct SuiteRunOptions {
  std::string out;            // results directory; empty: results/<suite name>
  std::string robot_sidecar;  // the sidecar `model` was loaded from (for the manifest)
  bool restart = false;       // discard an unfinished earlier run instead of resuming it
  int threads = 0;            // recorded in the context block
};

// What the runner reports while it works (for progress lines).
struct SuiteRunEvent {
  enum class Kind { kDiscarded, kKept, kProgress, kConditionDone };
  Kind kind = Kind::kProgress;
  int condition = 0;   // index into suite.conditions
  int done = 0;        // kicks of this condition done (kProgress)
  double elapsed_s = 0;
  double condition_s = 0;  // wall time of this condition so far
  std::string note;    // kDiscarded: why; kConditionDone: the throughput note
};

struct SuiteRunResult {
  std::string out;                          // where the results are
  nlohmann::json doc;                       // summary.json: {context, conditions, comparisons}
  int run = 0, resumed = 0;                 // conditions run now / kept from an earlier run
  double elapsed_s = 0;
};

// Where the results in `out` wait while a finished run moves its own into place:
// <parent>/.<name>.previous.
std::filesystem::path DisplacedResultsPath(const std::filesystem::path& out);
// Puts results a killed run left aside back into `out` if `out` does not exist; true if it did.
bool RestoreDisplacedResults(const std::filesystem::path& out);

// The manifest of a run: what the results depend on besides the suite (this binary and the
// data files read at run time: the robot description, the key-frame kick).
nlohmann::json SuiteManifest(const Suite& suite, const std::string& robot_sidecar);
// The same for conditions a command builds itself (no suite): the binary, the data files the
// conditions read, their effects (an MPI job's fingerprint, engine/trial_source.h).
nlohmann::json ConditionsManifest(const std::vector<const KickCondition*>& conditions, const std::string& robot_sidecar);

// The robots and kick setups of a suite's conditions, loaded once: the run's model (its
// mirror-symmetric copy when the suite asks for one) and the robots of conditions with their
// own, each with its KickSetup, and every condition's kick-engine resources built. Throws
// std::invalid_argument for a file that does not load. Keeps references to `model`.
class SuiteSetups {
 public:
  SuiteSetups(const Suite& suite, const robot_model::RobotModel& model);
  SuiteSetups(const SuiteSetups&) = delete;
  SuiteSetups& operator=(const SuiteSetups&) = delete;
  const robot_model::RobotModel& base() const { return *base_; }  // the robot of conditions without their own
  const robot_model::RobotModel& model(const KickCondition& c) const;
  const KickSetup& setup(const KickCondition& c) const;

 private:
  std::optional<robot_model::RobotModel> symmetric_;  // suite.mirror_symmetric_robot
  const robot_model::RobotModel* base_ = nullptr;
  std::map<std::string, std::unique_ptr<robot_model::RobotModel>> robots_;  // by sidecar
  std::map<const robot_model::RobotModel*, std::unique_ptr<KickSetup>> setups_;
};

// The trials of `suite` as RunSuite builds them (conditions by name, trial seeds from the
// suite's seed), for a remote MPI rank; the fingerprint is SuiteManifest's.
std::unique_ptr<TrialSource> SuiteTrialSource(const Suite& suite, const robot_model::RobotModel& model,
                                              const std::string& robot_sidecar);
// The trials of `suite`'s conditions on `model` itself with `extra` effects after their own
// (WithExtraEffects), trial seeds from `seed`: what `replay kicks` (the suite's seed) and
// `synth kicks` (its --seed) run.
std::unique_ptr<TrialSource> SuiteTrialSource(const Suite& suite, const robot_model::RobotModel& model,
                                              const std::string& robot_sidecar, const harness::EffectList& extra,
                                              const std::string& extra_source, uint64_t seed);

// Runs (or resumes) `suite` on `model` (its mirror-symmetric copy when the suite asks for
// one; conditions with their own robot load it) with `executor`. Throws std::invalid_argument for
// files it cannot write.
SuiteRunResult RunSuite(const Suite& suite, const robot_model::RobotModel& model, const SuiteRunOptions& options,
                        const Executor& executor, const std::function<void(const SuiteRunEvent&)>& events = {});

}  // namespace kickbench::engine
