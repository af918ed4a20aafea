// `kickbench motor ...`: the PT2 motor model (docs/motor_model.md).
//
//   motor fit STEPS.csv [--out FILE.toml] [--json] [--skip N] [--decay X] [--substeps N]
//                       [--velocity-limit symmetric|positive_only] [--free-gain]
//                       [--fixed-rest]
//       Fits T, D, Vmax (and K with --free-gain) per joint to the step responses of STEPS.csv
//       (format: robot_model/step_response_io.h), prints a table with standard errors (or one
//       JSON document with --json) and writes the parameters as [pt2.<joint>] tables, the
//       robot sidecar's format, to FILE.toml.
//   motor record --out STEPS.csv [--seed S] [--robot-variant K] [--heights-deg 2,5,10,20]
//                [--samples N] [--motors A,B] [--no-noise] [--family-seed F]
//                [--solver-iterations N] [--json]
//       Records step responses of the leg motors on the suspended simulated robot K
//       (harness/motor_experiments.h) in the step-response CSV format.
//   motor delay --out DIR [--robots 4] [--trials 100] [--seed S] [--family-seed F]
//               [--simultaneous] [--encoder-noise-deg X] [--no-noise] [--json]
//       The motor response delay experiment of the paper's Fig. 1: histogram (CSV, Markdown,
//       PNG), all trials, the 40 ms responders per robot and motor, a JSON summary.
//   motor evaluate --out DIR [--seed S] [--family-seed F] [--heights-deg ...] [--samples N]
//                  [--fit-robot 0] [--robots 1,2,3,4,5] [--schemes 1:1,2:2,...]
//                  [--figure-joint LHipPitch] [--walk-figure-joint LHipRoll]
//                  [--solver-iterations N] [--json]
//       The paper's Tables 1 and 2 and Fig. 2: steps of the fit robot, the PT2 fit, the
//       walking-like motion on every robot, the tables in Markdown and JSON.
// The studies themselves are engine/motor_study.h; this file parses, calls and prints.
// Input errors: std::invalid_argument naming file, line and problem (exit 2).
#include <iostream>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "apps/command.h"
#include "apps/output.h"
#include "engine/motor_study.h"
#include "engine/mpi/mpi_executor.h"
#include "engine/runner.h"

namespace kickbench::apps {
namespace {

// The options of each subcommand: the study's, and how the command prints.
struct MotorFitOptions {
  engine::MotorFitOptions study;
  bool json = false;
};

struct MotorRecordOptions {
  engine::MotorRecordOptions study;
  bool json = false, mpi = false;
};

struct MotorDelayOptions {
  engine::MotorDelayOptions study;
  bool json = false, mpi = false;
};

struct MotorEvaluateOptions {
  engine::MotorEvaluateOptions study;
  bool json = false, mpi = false;
};

// Options shared by the three simulation commands.
void AddSimulatedRobotOptions(CLI::App* app, engine::SimulatedRobotOptions* o) {
  AddRobotOption(app, &o->robot_sidecar);
  app->add_option("--family-seed", o->family_seed,
                  "seed of the simulated robot family (robot-to-robot variation, worn motors)")
      ->capture_default_str();
  app->add_option("--solver-iterations", o->solver_iterations,
                  "Bullet constraint-solver iterations (0: the world's default)")
      ->capture_default_str();
  app->add_flag("--no-noise", o->no_noise, "encoders quantise only (no Gaussian noise)");
  app->add_option("--effects", o->effects_file, "plant-effect overlay of the simulated robots (docs/effects.md)");
}

// The study's options with --robot resolved to a sidecar path.
template <typename Options>
Options WithRobotSidecar(Options o) {
  o.sim.robot_sidecar = RobotSidecarPath(o.sim.robot_sidecar);
  return o;
}

int Print(const engine::MotorStudyReport& report, bool json) {
  std::cout << (json ? report.document.dump(2) + "\n" : report.text) << std::flush;
  return 0;
}

// Each command: every input error first (Plan...), then the Debug-build warning, then the run.
int RunMotorFit(const MotorFitOptions& o) {
  const engine::MotorFitPlan plan = engine::PlanMotorFit(o.study);
  WarnIfNotRelease();
  return Print(engine::RunMotorFit(plan), o.json);
}

// A study on the simulated robot: `run(tasks, lead)` plans it (every input error first), warns
// of a Debug build and runs it with its simulations on `tasks` (null: this process), writing
// only when `lead`. With --mpi every rank runs it, the simulations shared among the ranks
// (engine/mpi/mpi_executor.h: RunEverywhere); rank 0 writes and prints.
int RunSimulationStudy(bool mpi, bool json, const engine::SimulatedRobotOptions& sim,
                       const std::function<engine::MotorStudyReport(const harness::TaskMap* tasks, bool lead)>& run) {
  if (!mpi) return Print(run(nullptr, true), json);
  const auto fingerprint = [&] {
    const std::string effects = sim.effects_file.empty() ? "" : ReadFileOrThrow(sim.effects_file, "option --effects:");
    return engine::ConditionsManifest({}, RobotSidecarPath(sim.robot_sidecar)).dump() + ContentHash(effects);
  };
  return engine::RunEverywhere({}, fingerprint, [&](const harness::TaskMap& tasks, bool lead) {
    const engine::MotorStudyReport report = run(&tasks, lead);
    return lead ? Print(report, json) : 0;
  });
}

int RunMotorRecord(const MotorRecordOptions& o) {
  return RunSimulationStudy(o.mpi, o.json, o.study.sim, [&](const harness::TaskMap* tasks, bool lead) {
    engine::MotorRecordPlan plan = engine::PlanMotorRecord(WithRobotSidecar(o.study));
    plan.recording.tasks = tasks;
    if (lead) WarnIfNotRelease();
    return engine::RunMotorRecord(plan, lead);
  });
}

int RunMotorDelay(const MotorDelayOptions& o) {
  return RunSimulationStudy(o.mpi, o.json, o.study.sim, [&](const harness::TaskMap* tasks, bool lead) {
    engine::MotorDelayPlan plan = engine::PlanMotorDelay(WithRobotSidecar(o.study));
    plan.experiment.tasks = tasks;
    if (lead) WarnIfNotRelease();
    return engine::RunMotorDelay(plan, lead && !o.json ? &std::cout : nullptr, lead);
  });
}

int RunMotorEvaluate(const MotorEvaluateOptions& o) {
  return RunSimulationStudy(o.mpi, o.json, o.study.sim, [&](const harness::TaskMap* tasks, bool lead) {
    engine::MotorEvaluatePlan plan = engine::PlanMotorEvaluate(WithRobotSidecar(o.study));
    plan.evaluation.tasks = tasks;
    if (lead) WarnIfNotRelease();
    return engine::RunMotorEvaluate(plan, lead && !o.json ? &std::cout : nullptr, lead);
  });
}

}  // namespace

void RegisterMotorCommand(CLI::App& app, CommandRegistry& registry) {
  CLI::App* motor = app.add_subcommand(
      "motor", "The PT2 motor model: experiments on the simulated robot (record, delay, "
               "evaluate) and identification from step responses (fit); docs/motor_model.md");
  motor->require_subcommand(1);

  auto fit_options = std::make_shared<MotorFitOptions>();
  CLI::App* fit = motor->add_subcommand(
      "fit", "Fit the PT2 model (T, D, Vmax) per joint to step responses in a CSV file");
  fit->add_option("STEPS.csv", fit_options->study.steps_file,
                  "step responses: joint,step_id,t_s,command_rad,measured_rad at 100 Hz")
      ->required();
  fit->add_option("--out", fit_options->study.out_file,
                  "write the fitted [pt2.<joint>] tables (robot sidecar format) to this TOML file");
  fit->add_flag("--json", fit_options->json, "print one JSON document instead of the table");
  fit->add_option("--skip", fit_options->study.skip,
                  "response delay: samples before the model starts (paper: 3)")
      ->capture_default_str();
  fit->add_option("--decay", fit_options->study.decay, "weight decay^i of sample i (paper: 0.85)")
      ->capture_default_str();
  fit->add_option("--substeps", fit_options->study.substeps,
                  "explicit Euler sub-steps per 10 ms period (1: the released scheme)")
      ->capture_default_str();
  fit->add_option("--velocity-limit", fit_options->study.velocity_limit,
                  "symmetric (|y'| <= Vmax) or positive_only (as released)")
      ->capture_default_str();
  fit->add_flag("--free-gain", fit_options->study.free_gain, "fit the gain K too (default: K = 1)");
  fit->add_flag("--fixed-rest", fit_options->study.fixed_rest,
                "use the mean of the skipped samples as the rest angle instead of fitting it");
  registry.Add(fit, [fit_options] { return RunMotorFit(*fit_options); });

  auto record_options = std::make_shared<MotorRecordOptions>();
  CLI::App* record = motor->add_subcommand(
      "record", "Record step responses of the leg motors on the suspended simulated robot");
  record->add_option("--out", record_options->study.out, "the step-response CSV to write")->required();
  record->add_option("--seed", record_options->study.seed, "seed of the encoder noise")->capture_default_str()->check(SeedValidator());
  record->add_option("--robot-variant", record_options->study.robot_variant,
                     "simulated robot of the family (0: the original, >= 1: others, some worn)")
      ->capture_default_str();
  record->add_option("--heights-deg", record_options->study.heights_deg,
                     "step heights, each recorded with both signs, away from the rest and back")
      ->capture_default_str();
  record->add_option("--samples", record_options->study.samples, "samples (10 ms) per step response")
      ->capture_default_str();
  record->add_option("--motors", record_options->study.motors,
                     "comma-separated leg motors (default: all 11)");
  record->add_flag("--json", record_options->json, "print a JSON summary instead of the text");
  record->add_flag("--mpi", record_options->mpi, "share the simulations among the ranks of an MPI job (mpirun/srun; every "
                                       "rank with the same options); rank 0 writes (docs/mpi.md)");
  AddSimulatedRobotOptions(record, &record_options->study.sim);
  registry.Add(record, [record_options] { return RunMotorRecord(*record_options); });

  auto delay_options = std::make_shared<MotorDelayOptions>();
  CLI::App* delay = motor->add_subcommand(
      "delay", "The motor response delay experiment (paper Fig. 1) on simulated robots");
  delay->add_option("--out", delay_options->study.out, "output directory")->required();
  delay->add_option("--robots", delay_options->study.robots, "simulated robots 0 .. N-1")->capture_default_str();
  delay->add_option("--trials", delay_options->study.trials, "trials per leg motor and robot")->capture_default_str();
  delay->add_option("--seed", delay_options->study.seed, "seed of the moves and the noise")->capture_default_str()->check(SeedValidator());
  delay->add_flag("--simultaneous", delay_options->study.simultaneous,
                  "move all 11 motors in each trial (11x faster; default: one at a time)");
  delay->add_option("--encoder-noise-deg", delay_options->study.encoder_noise_deg,
                    "encoder noise sd in deg instead of the robot description's (sensitivity runs)");
  delay->add_flag("--json", delay_options->json, "print the JSON summary instead of the tables");
  delay->add_flag("--mpi", delay_options->mpi, "share the simulations among the ranks of an MPI job (mpirun/srun; every "
                                       "rank with the same options); rank 0 writes (docs/mpi.md)");
  AddSimulatedRobotOptions(delay, &delay_options->study.sim);
  registry.Add(delay, [delay_options] { return RunMotorDelay(*delay_options); });

  auto evaluate_options = std::make_shared<MotorEvaluateOptions>();
  CLI::App* evaluate = motor->add_subcommand(
      "evaluate", "Fit on one simulated robot, evaluate on a walking-like motion (paper Tables 1, 2)");
  evaluate->add_option("--out", evaluate_options->study.out, "output directory")->required();
  evaluate->add_option("--seed", evaluate_options->study.seed, "seed of the encoder noise")->capture_default_str()->check(SeedValidator());
  evaluate->add_option("--heights-deg", evaluate_options->study.heights_deg, "step heights of the fit data")
      ->capture_default_str();
  evaluate->add_option("--samples", evaluate_options->study.samples, "samples (10 ms) per step response")
      ->capture_default_str();
  evaluate->add_option("--fit-robot", evaluate_options->study.fit_robot, "the robot the model is fitted on")
      ->capture_default_str();
  evaluate->add_option("--robots", evaluate_options->study.robots, "the other robots (Table 2)")
      ->capture_default_str();
  evaluate->add_option("--schemes", evaluate_options->study.schemes,
                       "candidate schemes 'substeps:skip,...' (default: n 1, 2, 4 x d 1, 2, 3)");
  evaluate->add_option("--figure-joint", evaluate_options->study.figure_joint, "joint of Fig. 2a")
      ->capture_default_str();
  evaluate->add_option("--walk-figure-joint", evaluate_options->study.walk_figure_joint, "joint of Fig. 2b")
      ->capture_default_str();
  evaluate->add_flag("--json", evaluate_options->json, "print the JSON document instead of the tables");
  evaluate->add_flag("--mpi", evaluate_options->mpi, "share the simulations among the ranks of an MPI job (mpirun/srun; every "
                                       "rank with the same options); rank 0 writes (docs/mpi.md)");
  AddSimulatedRobotOptions(evaluate, &evaluate_options->study.sim);
  registry.Add(evaluate, [evaluate_options] { return RunMotorEvaluate(*evaluate_options); });
}

}  // namespace kickbench::apps
