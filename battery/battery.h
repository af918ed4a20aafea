// The discrepancy workflow's test battery (docs/discrepancy.md): measured-like data with an
// effect hidden in them, made with the synth library (engine/synth.h), handed to the workflow
// as files only (a MEASURED.toml and CSVs; the truth goes to a file it never reads), and the
// verdict scored against the truth.
//
// Cases:
//   in-library     one effect of the library, its value drawn from the battery range below
//                  (the prior range without the part nearest "off", where the effect is below
//                  the data's noise), fresh seeds;
//   null           no effect;
//   out-of-library an effect made only here: a periodic disturbance of the joint encoders
//                  (0.3 deg at 3 Hz) or a lateral wobble of a ball track (8 cm at 0.7 Hz).
// Data per case, by what the effect acts on: joints - a step-response log on the suspended
// robot (fit) and another with other steps and seed (held out); ball - two tracks (fit) and a
// third (held out); kicks - two conditions of kicks (fit) and two others (held out).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "engine/discrepancy.h"
#include "engine/executor.h"
#include "robot_model/robot_model.h"

namespace kickbench::battery {

enum class CaseKind { kInLibrary, kNull, kOutOfLibrary };
enum class DataSet { kJoints, kBall, kKicks };

struct BatteryCase {
  std::string name;       // directory name
  CaseKind kind = CaseKind::kInLibrary;
  DataSet data = DataSet::kJoints;
  std::string effect;     // in-library: the hidden effect
  std::vector<double> values;  // its parameters (EffectInfo::params order)
  std::string disturbance;     // out-of-library: "encoder_wobble" or "ball_wobble"
  uint64_t seed = 1;
};

// The battery range of an effect's first parameter (see the header comment).
std::array<double, 2> BatteryRange(const harness::EffectInfo& e);

// `per_effect` cases of every effect of the library whose data kind is in `kinds`, `nulls` null
// cases per kind, `outside` out-of-library cases per kind of joints and ball, seeds from `seed`.
std::vector<BatteryCase> MakeBattery(int per_effect, int nulls, int outside, uint64_t seed,
                                     const std::vector<DataSet>& kinds);

struct BatterySize {
  int null_samples = 20;
  int hold_cycles = 30;        // step responses
  int kicks = 30;              // measured per condition
  std::vector<std::string> joints = {"LHipPitch", "LKneePitch", "LAnklePitch"};
  std::vector<double> fit_heights_deg = {5, 10}, holdout_heights_deg = {7};
  std::vector<std::string> candidates;  // the plan's candidates (empty: the whole library)
};

// Writes the case's data, DIR/MEASURED.toml and DIR/truth.json.
void WriteCase(const robot_model::RobotModel& model, const BatteryCase& c, const BatterySize& size,
               const std::string& dir, const engine::Executor& executor);

struct CaseScore {
  BatteryCase truth;
  engine::Verdict verdict = engine::Verdict::kNoMissingEffect;
  std::string named, rival, separating;
  bool correct = false;        // the verdict the truth calls for (named right; null: none; out: unexplained)
  bool ambiguous_ok = false;   // in-library, ambiguous with the truth one of the two
  bool has_param = false;
  double fitted = 0.0;         // the truth's first parameter as fitted
  std::array<double, 2> ci = {0.0, 0.0};
  bool param_ok = false;       // within 10 % of the truth or inside its own 95 % interval
  double shrink = 0.0;         // the held-out excess shrink (mean over held-out datasets)
  int simulated_kicks = 0;
  double seconds = 0.0;
};

// Runs the workflow on DIR/MEASURED.toml (files only) and scores it against `truth`.
CaseScore RunCase(const robot_model::RobotModel& model, const BatteryCase& truth, const std::string& dir,
                  const engine::Executor& executor);

// The battery's Markdown: confusion matrix (truth x verdict), parameter errors, shrinks, misses.
std::string BatteryMarkdown(const std::vector<CaseScore>& scores);

}  // namespace kickbench::battery
