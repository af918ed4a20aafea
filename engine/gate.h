// The release gate (`kickbench gate`): does the candidate kick fall short of the released one?
//
// A gate file (TOML) names the suite whose conditions guard the release, the stages and the
// margins:
//   [gate]
//   suite = "gate_suite.toml"   # relative to the gate file
//   stages = [30, 60, 120]      # kicks per condition at each look
//   alpha = 0.05
//   [margins]                   # defaults for every condition
//   distance_fraction = 0.05    # of the baseline's mean distance
//   angle_deg = 1.0             # of the mean unsigned angle
//   fall_rate = 0.02            # of the fall rate
//   [margins.dmp_left]          # one condition's own (any of the three keys)
// The baseline (a directory, e.g. results/baseline) holds each condition's kicks at the last
// stage and manifest.json (code version, binary hash, the gate and suite hashes); it is
// written only by WriteBaseline (`--update-baseline`), atomically. A gate run pairs the
// candidate's kicks with the baseline's by trial seed and decides per condition at each look
// (stats/non_inferiority.h: distance higher is better, the unsigned angle lower is better;
// falls are a FAIL-only guard, because with at most a few hundred kicks a 2-point
// non-inferiority bound on a fall rate is out of reach even at zero falls); the undecided
// conditions run the next stage's kicks. Overall: FAIL if a condition fails, PASS if all pass,
// INCONCLUSIVE otherwise.
#pragma once

#include <map>
#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/compare.h"
#include "engine/executor.h"
#include "engine/suite.h"
#include "engine/trial_source.h"
#include "robot_model/robot_model.h"
#include "stats/non_inferiority.h"

namespace kickbench::engine {

struct GateMargins {
  double distance_fraction = 0.05;
  double angle_deg = 1.0;
  double fall_rate = 0.02;
};

struct GateSpec {
  std::string path, hash;  // the gate file and its ContentHash
  Suite suite;
  std::vector<int> stages = {30, 60, 120};
  double alpha = 0.05;
  GateMargins defaults;
  std::map<std::string, GateMargins> margins;  // per condition (all conditions present)
};

// Reads and checks a gate file and its suite; std::invalid_argument (file, key, expected, got).
GateSpec LoadGate(const std::string& path);

// Runs every condition's kicks of the last stage and writes the baseline directory `dir`
// atomically (a staging directory renamed into place). Returns the manifest.
nlohmann::json WriteBaseline(const GateSpec& gate, const robot_model::RobotModel& model, const std::string& dir,
                             const Executor& executor, std::ostream* log);

struct GateOptions {
  int max_trials = 0;                     // 0: the last stage
  std::vector<std::string> engine;        // the candidate variant: NAME=VALUE kick-engine parameters
};

// The gate run against the baseline in `baseline_dir`: refuses (std::invalid_argument) a
// baseline of another gate or suite, one without a condition, or with too few kicks. Returns
// gate.json's document; "verdict" is the overall one.
nlohmann::json RunGate(const GateSpec& gate, const std::string& baseline_dir, const robot_model::RobotModel& model,
                       const GateOptions& options, const Executor& executor, std::ostream* log);

// The trials RunGate (with the candidate's `engine` assignments) or WriteBaseline (`engine`
// empty) runs, for a remote MPI rank: conditions by name, trial seeds from the gate suite's
// seed. The fingerprint covers the gate file, its suite, the data files, the binary and
// `engine`.
std::unique_ptr<TrialSource> GateTrialSource(const GateSpec& gate, const robot_model::RobotModel& model,
                                             const std::string& robot_sidecar, const std::vector<std::string>& engine);

// Real-robot mode: measured kicks of the released and the new kick (unpaired, Welch), one look.
nlohmann::json GateMeasured(const KickSample& released, const KickSample& candidate, const GateMargins& margins,
                            double alpha);

// The verdict of a gate document and its exit status (0 PASS, 1 FAIL, 3 INCONCLUSIVE).
stats::Verdict GateVerdict(const nlohmann::json& gate);
int GateExitStatus(stats::Verdict verdict);

// gate.md (the table) and the figure of the paired differences (DIR/gate_differences.*).
std::string GateMarkdown(const nlohmann::json& gate);
void WriteGateFigure(const nlohmann::json& gate, const std::string& dir);

}  // namespace kickbench::engine
