// `kickbench kick`: one condition of 30 (or N) kicks, run in parallel; DIR/trials.csv and
// DIR/summary.json (the paper's columns, Royston H and p), optionally a trace of trial 0.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "apps/command.h"
#include "apps/output.h"
#include "engine/condition.h"
#include "engine/demonstration_file.h"
#include "engine/results.h"
#include "engine/trace.h"
#include "engine/effects_file.h"
#include "engine/runner.h"
#include "engine/trial_source.h"
#include "engine/world_settings.h"
#include "harness/trial.h"
#include "robot_model/robot_model.h"
#include "plotting/figure.h"
#include "stats/kick_statistics.h"

#include "text/echo.h"

namespace kickbench::apps {
namespace {

struct KickOptions {
  std::string kick = "dmp";
  std::string leg = "left";
  int trials = 30;
  uint64_t seed = 1;
  int threads = 0;
  std::string ball_offset_mm = "0,0";
  double speed_fraction = 1.0;
  std::string out;
  bool trace = false;
  int trace_trial = -1;  // -1: not given (trial 0 with --trace)
  bool json = false;
  std::string robot;
  std::string name;  // condition name (seeds); default <kick>_<leg>
  std::vector<std::string> engine;  // NAME=VALUE kick-engine parameters
  std::string keyframe_file;
  std::string kick_file;     // --kick kmc: the .kmc file
  std::string kmc_balance = "file_pid";
  std::string kmc_clock = "bhuman";
  std::string kmc_kick_point = "file";
  std::string demonstration_file;
  std::string motor_model_file;
  std::string effects_file;
  std::string actuation = "dc_motor";
  std::string solver = "pgs";
  double ball_contact_stiffness = 0.0;
  std::string ball_contact = "impulse";
  std::string rotor_inertia = "link";
  int solver_iterations = harness::WorldConfig{}.solver_iterations;
  bool no_fast_forward = false;
  double physics_step_ms = harness::WorldConfig{}.physics_step * 1e3;
  bool mpi = false;
};

// The condition the options describe (every option checked; the effects' joint names are
// checked against the robot by RunKick).
engine::KickCondition KickConditionOf(const KickOptions& o) {
  engine::KickCondition condition;
  condition.kick = engine::ParseKickType("--kick", o.kick);
  condition.leg = engine::ParseLeg("--leg", o.leg);
  condition.ball_offset = ParsePair("--ball-offset-mm", o.ball_offset_mm) * 1e-3;
  if (condition.ball_offset.cwiseAbs().maxCoeff() > 0.5) {  // as a suite's ball_offset_mm
    throw std::invalid_argument("option --ball-offset-mm: expected x,y within +-500 mm, got " + text::Quote(o.ball_offset_mm));
  }
  condition.speed_fraction = o.speed_fraction;
  condition.name = o.name.empty() ? std::string(kickstack::KickTypeName(condition.kick)) + "_" + o.leg : o.name;
  if (!engine::IsValidConditionName(condition.name)) {
    throw std::invalid_argument("option --name: expected 1-64 letters, digits, '_' or '-', got " + text::Quote(condition.name));
  }
  if (o.trials < 1 || o.trials > 100000) {
    throw std::invalid_argument("option --trials: expected a count in [1, 100000], got " + std::to_string(o.trials));
  }
  if (!(o.speed_fraction > 0) || o.speed_fraction > 2) {
    throw std::invalid_argument("option --speed-fraction: expected a value in (0, 2], got " +
                                text::Number(o.speed_fraction));
  }
  if (o.trace_trial >= o.trials) {
    throw std::invalid_argument("option --trace-trial: expected a trial index below --trials " +
                                std::to_string(o.trials) + ", got " + std::to_string(o.trace_trial));
  }
  for (const std::string& a : o.engine) engine::SetEngineParam("--engine", a, &condition.engine);
  condition.kick_file = o.kick_file;
  condition.kmc.balance = engine::ParseKmcBalance("option --kmc-balance", o.kmc_balance);
  condition.kmc.clock = engine::ParseKmcClock("option --kmc-clock", o.kmc_clock);
  if (o.kmc_kick_point != "file" && o.kmc_kick_point != "ball") {
    throw std::invalid_argument("option --kmc-kick-point: expected file or ball, got " + text::Quote(o.kmc_kick_point));
  }
  condition.kmc.ball_kick_point = o.kmc_kick_point == "ball";
  engine::CheckKickFile(condition, "option --kick-file");  // the .kmc file read before anything runs
  if (!o.keyframe_file.empty()) {
    ReadFileOrThrow(o.keyframe_file, "option --keyframe-file:");
    condition.keyframe_file = o.keyframe_file;
  }
  if (!o.demonstration_file.empty()) {
    engine::ReadDemonstrationCsv(o.demonstration_file);  // checked before the kicks run
    condition.demonstration_file = o.demonstration_file;
  }
  if (!o.motor_model_file.empty()) {
    ReadFileOrThrow(o.motor_model_file, "option --motor-model:");
    condition.motor_model_file = o.motor_model_file;
  }
  engine::WorldSettings world;
  world.actuation = o.actuation;
  world.solver = o.solver;
  world.ball_contact = o.ball_contact;
  world.rotor_inertia = o.rotor_inertia;
  world.ball_contact_stiffness_N_m = o.ball_contact_stiffness;
  world.solver_iterations = o.solver_iterations;
  world.physics_step_ms = o.physics_step_ms;
  world.fast_forward = !o.no_fast_forward;
  condition.world = engine::ResolveWorld(world, [](const std::string& key) {
    std::string option = "option --" + key;
    for (char& ch : option) ch = ch == '_' ? '-' : ch;
    return option;
  });
  CheckThreadsOption(o.threads);
  if (!o.effects_file.empty()) {
    condition.effects = engine::LoadEffectsFile(o.effects_file);
    condition.effects_file = o.effects_file;
  }
  return condition;
}

int RunKick(const KickOptions& o, const engine::Executor& executor) {
  const engine::KickCondition condition = KickConditionOf(o);
  WarnIfNotRelease();
  const robot_model::RobotModel model = LoadRobotOption(o.robot);
  const std::string out = o.out.empty() ? "results/kick_" + condition.name : o.out;
  engine::ConditionWorld(condition, model);  // the effects' joint names checked before the kicks run
  const engine::KickSetup setup(model);

  const bool tty = ::isatty(2);
  const auto progress = [&](int done) {
    if (tty) std::fprintf(stderr, "\r%s: %d/%d kicks", condition.name.c_str(), done, o.trials);
  };
  const auto start = std::chrono::steady_clock::now();
  const auto outcomes = engine::RunCondition(model, setup, condition, o.trials, o.seed, executor, progress);
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (tty) std::fprintf(stderr, "\n");
  nlohmann::json context = ContextBlock(o.threads, o.seed);
  context["world"] = engine::WorldContext(condition.world);
  if (!condition.effects_file.empty()) {
    context["effects"] = {{"file", condition.effects_file}, {"effects", engine::EffectsJson(condition.effects)}};
  }
  const nlohmann::json summary = engine::WriteConditionResults(out, condition, outcomes, context);
  const nlohmann::json doc = {{"context", context}, {"conditions", {summary}}};
  const bool trace = o.trace || o.trace_trial >= 0;
  const int traced = std::max(0, o.trace_trial);
  if (trace) engine::WriteKickTrace(model, setup, condition, setup.Spec(condition, o.seed, traced), out);
  if (o.json) {
    std::cout << doc.dump(2) << "\n";
  } else {
    std::printf("%s", engine::ConditionTable({summary}).c_str());
    std::printf("%s\n", engine::ThroughputNote(outcomes, wall_s).c_str());
    std::printf("wrote %s/trials.csv and %s/summary.json%s\n", out.c_str(), out.c_str(),
                trace ? (" and the trace of trial " + std::to_string(traced)).c_str() : "");
  }
  return 0;
}

// --mpi: rank 0 runs the command, the other ranks its kicks (engine/mpi/mpi_executor.h).
int RunKick(const KickOptions& o) {
  return RunOnExecutor(
      o.mpi, o.threads, [&](const engine::Executor& executor) { return RunKick(o, executor); },
      [&] {
        const engine::KickCondition c = KickConditionOf(o);
        const std::string fingerprint = engine::ConditionsManifest({&c}, RobotSidecarPath(o.robot)).dump();
        return engine::ConditionTrialSource(LoadRobotOption(o.robot), fingerprint, [c, &o](const std::string& name) {
          if (name != c.name) throw std::invalid_argument("kick: expected condition '" + c.name + "', got " + text::Quote(name));
          return engine::NamedCondition{c, o.seed};
        });
      });
}

}  // namespace

void RegisterKickCommand(CLI::App& app, CommandRegistry& registry) {
  auto o = std::make_shared<KickOptions>();
  CLI::App* kick = app.add_subcommand("kick", "Run one condition of kicks on the simulated NAO (trials in parallel)");
  kick->add_option("--kick", o->kick,
                   "keyframe (the reference kick), dmp (its DMP imitation) or kmc (a B-Human KickEngine file, --kick-file)")
      ->capture_default_str();
  kick->add_option("--kick-file", o->kick_file, "The B-Human KickEngine motion file (.kmc) of --kick kmc (docs/kmc.md)");
  kick->add_option("--kmc-balance", o->kmc_balance,
                   "Balance of a .kmc kick: file_pid (the file's own CoM PID gains, as B-Human runs them) or preview "
                   "(the project's LQR preview controller and whole-body balance)")
      ->capture_default_str();
  kick->add_option("--kmc-kick-point", o->kmc_kick_point,
                   "Kick point of a .kmc kick: file (where the file says) or ball (the kick phase's end point set from "
                   "the ball, as a B-Human behaviour's dynamic point)")
      ->capture_default_str();
  kick->add_option("--kmc-clock", o->kmc_clock,
                   "Phase clock of a .kmc kick: bhuman (B-Human's: a phase ends at the first cycle past its duration) "
                   "or continuous (phase k spans its stated time)")
      ->capture_default_str();
  kick->add_option("--leg", o->leg, "Kicking leg: left or right")->capture_default_str();
  kick->add_option("--trials", o->trials, "Number of kicks")->capture_default_str();
  kick->add_option("--seed", o->seed, "Suite seed (trial seeds are derived from it)")
      ->capture_default_str()
      ->check(SeedValidator());
  kick->add_option("--threads", o->threads, "Worker threads (0: all cores)")->capture_default_str();
  kick->add_option("--ball-offset-mm", o->ball_offset_mm,
                   "Ball offset 'x,y' from its nominal position (x forward, y left)")->capture_default_str();
  kick->add_option("--speed-fraction", o->speed_fraction, "Fraction of the default kick speed")->capture_default_str();
  kick->add_option("--out", o->out, "Output directory (default results/kick_<kick>_<leg>)");
  kick->add_flag("--trace", o->trace, "Also write the per-cycle trace and figures of trial 0");
  kick->add_option("--trace-trial", o->trace_trial, "Trace this trial instead of trial 0 (implies --trace)")
      ->check(SeedValidator());
  kick->add_flag("--json", o->json, "Print summary.json on stdout");
  AddMpiFlag(kick, &o->mpi);
  AddRobotOption(kick, &o->robot);
  kick->add_option("--actuation", o->actuation,
                   "Servo model: dc_motor (DC-motor torques on the torque-speed line, the default) or "
                   "motor_constraint (the first wave's Bullet velocity constraints)")
      ->capture_default_str();
  kick->add_option("--solver", o->solver,
                   "Constraint solver: pgs (sequential impulse, the default) or dantzig (direct MLCP solve)")
      ->capture_default_str();
  kick->add_option("--ball-contact-stiffness-N-m", o->ball_contact_stiffness,
                   "Ball contact stiffness (N/m; 0: rigid contact with the ball's restitution)")
      ->capture_default_str();
  kick->add_option("--rotor-inertia", o->rotor_inertia,
                   "Reflected rotor inertia: link (in the child link's inertia, the default) or joint (on its own "
                   "joint only; dc_motor; docs/harness.md)")
      ->capture_default_str();
  kick->add_option("--ball-contact", o->ball_contact,
                   "Ball-robot contact: impulse (Newton restitution and Coulomb friction computed by the project, "
                   "the default) or bullet (Bullet's contact rows)")
      ->capture_default_str();
  kick->add_option("--solver-iterations", o->solver_iterations, "Constraint solver iterations per physics step")
      ->capture_default_str();
  kick->add_flag("--no-fast-forward", o->no_fast_forward,
                 "Simulate the robot to the end (default: the ball finishes alone once the motion has ended, the "
                 "robot stands still and the ball is out of reach; identical outcomes, docs/performance.md)");
  kick->add_option("--physics-step-ms", o->physics_step_ms, "Physics step (ms; must divide the 10 ms control period)")
      ->capture_default_str();
  kick->add_option("--engine", o->engine,
                   "A kick-engine parameter NAME=VALUE (repeatable; names: docs/suites.md, e.g. swing_speed_fraction=1.25)");
  kick->add_option("--keyframe-file", o->keyframe_file,
                   "Another key-frame kick file (TOML, kickstack/data/keyframe_kick.toml's format; the DMP imitates it too)");
  kick->add_option("--demonstration", o->demonstration_file,
                   "The kick-foot trajectory the DMP kick imitates (CSV t_s,x_m,y_m,z_m; engine/demonstration_file.h)");
  kick->add_option("--effects", o->effects_file,
                   "Plant-effect overlay (TOML, docs/effects.md; `kickbench effects list`)");
  kick->add_option("--motor-model", o->motor_model_file,
                   "The ZMP estimator's PT2 motor model from this file ([pt2.<joint>] tables, e.g. from `kickbench motor fit --out`)");
  kick->add_option("--name", o->name,
                   "Condition name, which the trial seeds derive from (default <kick>_<leg>; a suite "
                   "condition's name replays its trials)");
  registry.Add(kick, [o] { return RunKick(*o); });
}

}  // namespace kickbench::apps
