#include "engine/trial_replay.h"

#include <algorithm>
#include <sstream>
#include <stdexcept>

#include "engine/files.h"
#include "engine/runner.h"
#include "engine/trace.h"
#include "stats/csv_table.h"
#include "text/echo.h"

namespace kickbench::engine {
namespace {

const SuiteCondition& FindCondition(const Suite& suite, const std::string& condition) {
  std::string names;
  for (const SuiteCondition& c : suite.conditions) {
    if (c.condition.name == condition) return c;
    names += (names.empty() ? "" : ", ") + c.condition.name;
  }
  throw std::invalid_argument("option --condition: expected a condition of suite " + suite.path + " (" + names +
                              "), got " + text::Quote(condition));
}

}  // namespace

int TrialIndexOfSeed(const Suite& suite, const robot_model::RobotModel& model, const std::string& condition,
                     uint64_t seed) {
  const SuiteCondition& c = FindCondition(suite, condition);
  const SuiteSetups setups(suite, model);
  for (int i = 0; i < suite.trials; ++i) {
    if (setups.setup(c.condition).Spec(c.condition, suite.seed, i).seed == seed) return i;
  }
  throw std::invalid_argument("option --seed: expected the seed of one of the " + std::to_string(suite.trials) +
                              " trials of condition '" + condition + "' in suite " + suite.path + ", got " +
                              std::to_string(seed));
}

std::string TrialsCsvRowOf(const std::string& trials_csv, const std::string& condition, int index) {
  const std::string prefix = condition + "," + std::to_string(index) + ",";
  std::istringstream in(trials_csv);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(prefix, 0) == 0) return line + "\n";
  }
  return "";
}

std::vector<NotableTrial> NotableTrials(const std::string& trials_csv, const std::string& source,
                                        const std::string& condition) {
  const stats::CsvTable table = stats::CsvTable::Parse(trials_csv, source);
  const int cond = table.ColumnIndex("condition"), trial = table.ColumnIndex("trial");
  const int distance = table.ColumnIndex("distance_m"), fell = table.ColumnIndex("fell");
  std::vector<std::pair<double, int>> kicks;  // distance, index
  int first_fall = -1;
  double fall_distance = 0;
  for (int r = 0; r < table.num_rows(); ++r) {
    if (table.Cell(r, cond) != condition) continue;
    const int index = static_cast<int>(table.Number(r, trial));
    const double d = table.Number(r, distance);
    kicks.emplace_back(d, index);
    if (table.Number(r, fell) != 0 && (first_fall < 0 || index < first_fall)) {
      first_fall = index;
      fall_distance = d;
    }
  }
  std::vector<NotableTrial> notable;
  if (kicks.empty()) return notable;
  std::sort(kicks.begin(), kicks.end());
  const auto& median = kicks[(kicks.size() - 1) / 2];
  notable.push_back({"shortest", kicks.front().second, kicks.front().first});
  notable.push_back({"median", median.second, median.first});
  // The longest: the highest distance, the lowest index among equals.
  size_t longest = kicks.size() - 1;
  while (longest > 0 && kicks[longest - 1].first == kicks.back().first) --longest;
  notable.push_back({"longest", kicks[longest].second, kicks[longest].first});
  if (first_fall >= 0) notable.push_back({"fell", first_fall, fall_distance});
  return notable;
}

TrialReplayResult ReplaySuiteTrial(const Suite& suite, const robot_model::RobotModel& model,
                                   const std::string& condition, int index, const std::string& out_dir,
                                   const std::string& trials_csv_path) {
  const SuiteCondition& c = FindCondition(suite, condition);
  if (index < 0 || index >= suite.trials) {
    throw std::invalid_argument("option --trial: expected a trial index in [0, " + std::to_string(suite.trials - 1) +
                                "] (suite " + suite.path + " runs " + std::to_string(suite.trials) +
                                " trials per condition), got " + std::to_string(index));
  }
  TrialReplayResult r;
  r.index = index;
  std::string recorded;
  if (!trials_csv_path.empty()) {
    recorded = ReadFileOrThrow(trials_csv_path, "option --trials-csv:");
    if (recorded.rfind(harness::TrialsCsvHeader(), 0) != 0) {
      throw std::invalid_argument("option --trials-csv: " + trials_csv_path +
                                  ": expected a trials.csv with this build's header, got " +
                                  text::Quote(recorded.substr(0, recorded.find('\n'))));
    }
  }
  const SuiteSetups setups(suite, model);
  const robot_model::RobotModel& m = setups.model(c.condition);
  const KickSetup& setup = setups.setup(c.condition);
  const harness::TrialSpec spec = setup.Spec(c.condition, suite.seed, index);
  const std::string title = suite.name + " / " + condition + ", trial " + std::to_string(index);
  r.outcome = WriteKickTrace(m, setup, c.condition, spec, out_dir, title);
  r.row = harness::TrialCsvRow(r.outcome);
  WriteFileAtomically(out_dir + "/trial.csv", harness::TrialsCsvHeader() + r.row);
  if (!recorded.empty()) {
    r.recorded_row = TrialsCsvRowOf(recorded, condition, index);
    r.compared = !r.recorded_row.empty();
    r.identical = r.compared && r.recorded_row == r.row;
  }
  return r;
}

}  // namespace kickbench::engine
