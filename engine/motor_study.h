// The PT2 motor-model studies behind `kickbench motor fit | record | delay | evaluate`
// (docs/motor_model.md): the identification from a step-response file, and the experiments of
// harness/motor_experiments.h on the suspended simulated robot with their result files.
//
// Each study comes in two steps, like LoadSuite / RunSuite: Plan... checks the options and
// reads the inputs (every input error, std::invalid_argument naming the option or file, before
// anything runs); Run... runs it, writes its files and returns the JSON document and the
// readable text the command prints. Option values cross the command line, so they carry their
// units (`_deg`, `_s`) and keep lists as the strings given ("2,5,10,20"). Results are
// deterministic given the options (no global random generator); wall times and the context
// block's date are the only parts that change between runs. Distinct studies may run in
// parallel as long as they write to different files.
#pragma once

#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "harness/motor_experiments.h"
#include "robot_model/motor_identification.h"
#include "robot_model/step_response_io.h"

namespace kickbench::engine {

// What a study gives the command: `document` (printed with --json; the studies with an
// output directory also write it there) and `text`, the tables for people.
struct MotorStudyReport {
  nlohmann::ordered_json document;
  std::string text;
};

// "a,b,c" -> numbers, for option `option` (e.g. "--heights-deg"); throws
// std::invalid_argument naming the option and the value unless there is at least one number
// and every item is a finite number.
std::vector<double> ParseNumbers(const std::string& option, const std::string& value);

// --- motor fit: T, D, Vmax (and K) per joint from STEPS.csv (robot_model/step_response_io.h).

struct MotorFitOptions {
  std::string steps_file;
  std::string out_file;  // the [pt2.<joint>] tables (robot sidecar format); empty: none
  int skip = 3;          // samples before the model starts (the response delay)
  double decay = 0.85;   // weight decay^i of sample i
  int substeps = 1;      // explicit Euler sub-steps per 10 ms period
  std::string velocity_limit = "symmetric";  // or "positive_only"
  bool free_gain = false;
  bool fixed_rest = false;
};

struct MotorFitPlan {
  MotorFitOptions options;
  robot_model::MotorIdentificationOptions identification;
  std::string steps_text;  // the file's bytes (hashed into the context block)
  std::vector<robot_model::StepResponse> responses;
};

MotorFitPlan PlanMotorFit(const MotorFitOptions& o);
// Fits every joint, writes `out_file` when set. The text is the table of parameters with
// their standard errors.
MotorStudyReport RunMotorFit(const MotorFitPlan& plan);

// --- The studies on the simulated robot.

// The robot and rig options the three simulation studies share.
struct SimulatedRobotOptions {
  std::string robot_sidecar;  // path of the robot sidecar TOML (the command resolves --robot)
  uint64_t family_seed = harness::RobotFamilyOptions{}.seed;
  int solver_iterations = 0;  // Bullet constraint-solver iterations; 0: the world's default
  bool no_noise = false;      // encoders quantise only
  std::string effects_file;   // plant-effect overlay of the simulated robots (empty: none)
};

// motor record: step responses of the leg motors of one robot of the family, written to `out`
// in the step-response CSV format.
struct MotorRecordOptions {
  std::string out;
  uint64_t seed = 1;
  int robot_variant = 0;
  std::string heights_deg = "2,5,10,20";
  int samples = 40;
  std::string motors;  // comma-separated leg motors; empty: all 11
  SimulatedRobotOptions sim;
};

struct MotorRecordPlan {
  MotorRecordOptions options;
  harness::StepRecordingOptions recording;
};

MotorRecordPlan PlanMotorRecord(const MotorRecordOptions& o);
// `write` false (an MPI rank but rank 0, engine/mpi/mpi_executor.h: RunEverywhere): the
// experiment runs (its tasks on the plan's harness options' `tasks`), nothing is written and
// the report is empty. The same for the other simulation studies.
MotorStudyReport RunMotorRecord(const MotorRecordPlan& plan, bool write = true);

// motor delay: the response delay experiment of the paper's Fig. 1. Writes into `out`:
// delay_histogram.csv, delay_trials.csv, delay_40ms_responders.csv, delay.md, the two Fig. 1
// figures and delay_summary.json (the document).
struct MotorDelayOptions {
  std::string out;
  int robots = 4;
  int trials = 100;
  uint64_t seed = 1;
  bool simultaneous = false;
  double encoder_noise_deg = -1.0;  // < 0: the robot description's
  SimulatedRobotOptions sim;
};

struct MotorDelayPlan {
  MotorDelayOptions options;
  harness::DelayExperimentOptions experiment;
};

MotorDelayPlan PlanMotorDelay(const MotorDelayOptions& o);
// `log` (nullptr: quiet) gets one line per figure as it is written.
MotorStudyReport RunMotorDelay(const MotorDelayPlan& plan, std::ostream* log, bool write = true);

// motor evaluate: the paper's Tables 1 and 2 and Fig. 2. Writes into `out`: steps.csv,
// pt2_fitted.toml, table1.md, table2.md, fit.md, schemes.md, the Fig. 2a / 2b figures,
// walk_runs.csv, evaluation.json (the document) and evaluation.md.
struct MotorEvaluateOptions {
  std::string out;
  uint64_t seed = 1;
  std::string heights_deg = "2,5,10,20";
  int samples = 40;
  int fit_robot = 0;
  std::string robots = "1,2,3,4,5";
  std::string schemes;  // "substeps:skip,..."; empty: the default candidates
  std::string figure_joint = "LHipPitch";
  std::string walk_figure_joint = "LHipRoll";
  SimulatedRobotOptions sim;
};

struct MotorEvaluatePlan {
  MotorEvaluateOptions options;
  harness::MotorEvaluationOptions evaluation;
  int figure_joint = 0;  // leg joint indices (robot_model::kLegJointNames)
  int walk_figure_joint = 0;
};

MotorEvaluatePlan PlanMotorEvaluate(const MotorEvaluateOptions& o);
// `log` (nullptr: quiet) gets one line per figure as it is written.
MotorStudyReport RunMotorEvaluate(const MotorEvaluatePlan& plan, std::ostream* log, bool write = true);

}  // namespace kickbench::engine
