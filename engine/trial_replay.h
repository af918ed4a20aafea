// One trial of a suite run again on demand (`kickbench replay trial`): the same spec as the run
// (condition, index, the seed derived from the suite's), with the trace on (engine/trace.h:
// trace.csv, the figures, view.html), and its outcome row compared byte for byte with the row
// the run wrote into trials.csv. The observer of the trace only reads, so the row is the
// run's: a difference means that the code, the binary's build or the data files changed since.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "engine/suite.h"
#include "harness/trial.h"
#include "robot_model/robot_model.h"

namespace kickbench::engine {

struct TrialReplayResult {
  int index = 0;
  harness::TrialOutcome outcome;
  std::string row;           // the outcome's trials.csv row (with its newline)
  std::string recorded_row;  // the row of the same condition and index in the trials.csv; "": none read
  bool compared = false;     // a trials.csv was read and held the row
  bool identical = false;    // compared and row == recorded_row
};

// The index of the trial of `condition` whose seed is `seed` (trials 0 .. suite.trials-1).
// Throws std::invalid_argument naming the option, the condition and the seed when none has it.
int TrialIndexOfSeed(const Suite& suite, const robot_model::RobotModel& model, const std::string& condition,
                     uint64_t seed);

// The row of `condition`, trial `index` in the text of a trials.csv (with its newline), or ""
// when it holds none.
std::string TrialsCsvRowOf(const std::string& trials_csv, const std::string& condition, int index);

// A condition's notable trials in a trials.csv: the shortest, the median (the lower one of an
// even count) and the longest kick by distance_m, and the first that fell (if any); ties go to
// the lower index. Errors name `source` (a missing column); none for a condition with no rows.
struct NotableTrial {
  std::string what;  // "shortest", "median", "longest", "fell"
  int index = 0;
  double distance_m = 0;
};
std::vector<NotableTrial> NotableTrials(const std::string& trials_csv, const std::string& source,
                                        const std::string& condition);

// Runs trial `index` of `condition` of `suite` with the trace into `out_dir` (trace.csv, the
// figures, view.html, trial.csv: the header and the row) and compares its row with the one in
// `trials_csv_path` (skipped when empty). Every input error (an unknown condition, an index out
// of range, an unreadable trials.csv) is thrown as std::invalid_argument before anything runs.
TrialReplayResult ReplaySuiteTrial(const Suite& suite, const robot_model::RobotModel& model,
                                   const std::string& condition, int index, const std::string& out_dir,
                                   const std::string& trials_csv_path);

}  // namespace kickbench::engine
