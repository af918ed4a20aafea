// `kickbench replay joints LOG.csv | ball TRACK.csv | kicks KICKS.csv --suite SUITE.toml`:
// measured data replayed in simulation (engine/replay.h), with residuals per channel and a
// figure, written to --out. Every input is read and checked before anything is simulated or
// written. `kickbench replay trial --suite SUITE.toml --condition NAME --trial I | --seed S`:
// one trial of a suite run again with the trace and its 3-D view (engine/trial_replay.h), its
// outcome row compared byte for byte with the run's trials.csv.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "apps/command.h"
#include "apps/output.h"
#include "engine/effects_file.h"
#include "engine/replay.h"
#include "engine/runner.h"
#include "engine/suite.h"
#include "engine/trial_replay.h"
#include "text/echo.h"

namespace kickbench::apps {
namespace {

struct ReplayOptions {
  std::string input;
  std::string condition;
  int trial = -1;
  uint64_t seed = 0;
  bool have_seed = false;
  bool notable = false;
  std::string trials_csv;
  std::string out;
  std::string effects_file;
  std::string robot;
  std::string suite;
  int fit_samples = 10;
  std::string launch = "sliding";
  int threads = 0;
  bool json = false;
  bool mpi = false;
};

// The overlay of --effects applied to a default world (and its JSON for the context).
harness::WorldConfig World(const ReplayOptions& o, const robot_model::RobotModel& model, nlohmann::json* context) {
  harness::WorldConfig world;
  if (o.effects_file.empty()) return world;
  const harness::EffectList effects = engine::LoadEffectsFile(o.effects_file);
  harness::ApplyEffects(effects, o.effects_file, model, &world);
  (*context)["effects"] = {{"file", o.effects_file}, {"effects", engine::EffectsJson(effects)}};
  return world;
}

int Report(const ReplayOptions& o, const std::vector<engine::ChannelResidual>& residuals, const std::string& what) {
  if (o.json) {
    std::cout << ReadFileOrThrow(o.out + "/replay.json", "replay") << std::flush;
  } else {
    std::printf("%s", engine::ResidualTable(residuals).c_str());
    std::printf("%s; wrote %s/replay.csv, residuals.csv, replay.json and the figures\n", what.c_str(), o.out.c_str());
  }
  return 0;
}

int RunReplayJoints(const ReplayOptions& o) {
  const robot_model::RobotModel model = LoadRobotOption(o.robot);
  const engine::JointLog log = engine::ReadJointLog(o.input, model);
  nlohmann::json context = ContextBlock(1, 0);
  context["program"] = "kickbench replay joints";
  context["log"] = {{"file", o.input}, {"hash", ContentHash(ReadFileOrThrow(o.input, "joint log"))}};
  const harness::WorldConfig world = World(o, model, &context);
  WarnIfNotRelease();
  const engine::JointReplay r = engine::ReplayJoints(model, log, world);
  engine::WriteJointReplay(o.out, r, context);
  return Report(o, r.residuals, std::to_string(log.t.size()) + " samples on the " +
                                    engine::RigName(log.rig) + " robot, rms " + Format("%.4f", r.rms_rad * 180 / M_PI) + " deg");
}

int RunReplayBall(const ReplayOptions& o) {
  if (o.fit_samples < 2 || o.fit_samples > 1000) {
    throw std::invalid_argument("option --fit-samples: expected a count in [2, 1000], got " + std::to_string(o.fit_samples));
  }
  const robot_model::RobotModel model = LoadRobotOption(o.robot);
  const engine::BallTrack track = engine::ReadBallTrack(o.input);
  if (o.fit_samples > track.t.size()) {
    throw std::invalid_argument("option --fit-samples: expected at most the track's " + std::to_string(track.t.size()) +
                                " samples, got " + std::to_string(o.fit_samples));
  }
  nlohmann::json context = ContextBlock(1, 0);
  context["program"] = "kickbench replay ball";
  context["track"] = {{"file", o.input}, {"hash", ContentHash(ReadFileOrThrow(o.input, "ball track"))}};
  context["fit_samples"] = o.fit_samples;
  const harness::WorldConfig world = World(o, model, &context);
  WarnIfNotRelease();
  if (o.launch != "sliding" && o.launch != "rolling") {
    throw std::invalid_argument("option --launch: expected sliding or rolling, got " + text::Quote(o.launch));
  }
  context["launch"] = o.launch;
  const engine::BallReplay r = engine::ReplayBall(model, track, world, o.fit_samples, o.launch == "sliding");
  engine::WriteBallReplay(o.out, r, context);
  return Report(o, r.residuals, "launch " + Format("%.3f", r.v_Launch.norm()) + " m/s, final error " +
                                    Format("%.3f", r.final_error_m) + " m");
}

int RunReplayKicks(const ReplayOptions& o, const engine::Executor& executor) {
  CheckThreadsOption(o.threads);
  const engine::Suite suite = engine::LoadSuite(o.suite);
  const std::vector<engine::MeasuredKick> kicks = engine::ReadMeasuredKicks(o.input);
  const robot_model::RobotModel model = LoadRobotOption(o.robot);
  nlohmann::json context = ContextBlock(o.threads, suite.seed);
  context["program"] = "kickbench replay kicks";
  context["kicks"] = {{"file", o.input}, {"hash", ContentHash(ReadFileOrThrow(o.input, "kick outcomes"))}};
  context["suite"] = {{"path", suite.path}, {"hash", suite.hash}};
  harness::EffectList extra;
  if (!o.effects_file.empty()) {
    extra = engine::LoadEffectsFile(o.effects_file);
    harness::WorldConfig check;
    harness::ApplyEffects(extra, o.effects_file, model, &check);
    context["effects"] = {{"file", o.effects_file}, {"effects", engine::EffectsJson(extra)}};
  }
  WarnIfNotRelease();
  const engine::KickReplay r =
      engine::ReplayKicks(model, suite, kicks, extra, o.effects_file, executor);
  engine::WriteKickReplay(o.out, r, context);
  return Report(o, r.residuals, std::to_string(kicks.size()) + " measured kicks in " +
                                    std::to_string(r.conditions.size()) + " conditions");
}

// --mpi: rank 0 replays, the other ranks run its kicks (engine/mpi/mpi_executor.h).
int RunReplayKicks(const ReplayOptions& o) {
  CheckThreadsOption(o.threads);
  return RunOnExecutor(
      o.mpi, o.threads, [&](const engine::Executor& executor) { return RunReplayKicks(o, executor); },
      [&] {
        const engine::Suite suite = engine::LoadSuite(o.suite);
        const harness::EffectList extra = o.effects_file.empty() ? harness::EffectList{} : engine::LoadEffectsFile(o.effects_file);
        return engine::SuiteTrialSource(suite, LoadRobotOption(o.robot), RobotSidecarPath(o.robot), extra,
                                        o.effects_file, suite.seed);
      });
}

// Prints what a replayed trial gave and how its row compares; returns the exit status.
int ReportReplayedTrial(const ReplayOptions& o, const engine::TrialReplayResult& r, const std::string& out,
                        const std::string& trials_csv, const std::string& what) {
  std::printf("%s, trial %d%s (seed %llu): %s, %.3f m, %.2f deg; wrote %s/view.html (the 3-D view), trace.csv, "
              "trial.csv and the figures\n",
              o.condition.c_str(), r.index, what.c_str(), static_cast<unsigned long long>(r.outcome.seed),
              harness::TrialStatusName(r.outcome.status), r.outcome.distance_m, r.outcome.angle_rad * 180 / M_PI,
              out.c_str());
  if (trials_csv.empty()) {
    std::printf("  no trials.csv to compare with (--trials-csv)\n");
    return 0;
  }
  if (!r.compared) {
    std::printf("  %s holds no row of this trial: not compared\n", trials_csv.c_str());
    return 0;
  }
  if (r.identical) {
    std::printf("  outcome row identical to %s, byte for byte\n", trials_csv.c_str());
    return 0;
  }
  std::printf("  outcome row DIFFERS from %s (the code, the build or the data changed since the run):\n"
              "  run:    %s  replay: %s",
              trials_csv.c_str(), r.recorded_row.c_str(), r.row.c_str());
  return 1;
}

int RunReplayTrial(const ReplayOptions& o) {
  const int given = (o.trial >= 0) + o.have_seed + o.notable;
  if (given != 1) {
    throw std::invalid_argument("replay trial: expected one of --trial, --seed or --notable, got " +
                                std::string(given == 0 ? "none" : "more than one"));
  }
  const engine::Suite suite = engine::LoadSuite(o.suite);
  const robot_model::RobotModel model = LoadRobotOption(o.robot);
  // The run's trials.csv: as given, else the suite's default results directory's if it is there.
  std::string trials_csv = o.trials_csv;
  const std::string default_csv = "results/" + suite.name + "/trials.csv";
  if (trials_csv.empty() && std::filesystem::exists(default_csv)) trials_csv = default_csv;
  std::vector<std::pair<int, std::string>> trials;  // index, what
  if (o.notable) {
    if (trials_csv.empty()) {
      throw std::invalid_argument("option --notable: expected a trials.csv (--trials-csv, or " + default_csv +
                                  "), got none");
    }
    for (const engine::NotableTrial& t :
         engine::NotableTrials(ReadFileOrThrow(trials_csv, "option --trials-csv:"), trials_csv, o.condition)) {
      bool seen = false;
      for (auto& [index, what] : trials) {
        if (index == t.index) {
          what += ", " + t.what;
          seen = true;
        }
      }
      if (!seen) trials.emplace_back(t.index, t.what);
    }
    if (trials.empty()) {
      throw std::invalid_argument("option --notable: expected rows of condition '" + o.condition + "' in " + trials_csv +
                                  ", got none");
    }
  } else {
    trials.emplace_back(o.have_seed ? engine::TrialIndexOfSeed(suite, model, o.condition, o.seed) : o.trial, "");
  }
  WarnIfNotRelease();
  int status = 0;
  for (const auto& [index, what] : trials) {
    const std::string dir = "trial_" + std::to_string(index);
    const std::string out = o.out.empty() ? "results/" + suite.name + "/" + o.condition + "/" + dir
                                          : (o.notable ? o.out + "/" + dir : o.out);
    const engine::TrialReplayResult r = engine::ReplaySuiteTrial(suite, model, o.condition, index, out, trials_csv);
    status = std::max(status, ReportReplayedTrial(o, r, out, trials_csv, what.empty() ? "" : " (" + what + ")"));
  }
  return status;
}

}  // namespace

void RegisterReplayCommand(CLI::App& app, CommandRegistry& registry) {
  auto o = std::make_shared<ReplayOptions>();
  CLI::App* replay = app.add_subcommand("replay", "Replay measured data in simulation: residuals and a figure (docs/measured_data.md)");
  replay->require_subcommand(1);
  const auto common = [&](CLI::App* c, const char* input_help) {
    c->add_option("input", o->input, input_help)->required();
    c->add_option("--out", o->out, "Output directory")->required();
    c->add_option("--effects", o->effects_file, "Plant-effect overlay of the simulation (docs/effects.md)");
    c->add_flag("--json", o->json, "Print replay.json instead of the residual table");
    AddRobotOption(c, &o->robot);
  };
  CLI::App* joints = replay->add_subcommand("joints", "Drive the robot with a joint log's commands; simulated encoders beside the logged");
  common(joints, "Joint log CSV (t_s, cmd_<Joint>_rad, meas_<Joint>_rad)");
  registry.Add(joints, [o] { return RunReplayJoints(*o); });
  CLI::App* ball = replay->add_subcommand("ball", "Launch the ball from a track's first samples; simulated track beside the logged");
  common(ball, "Ball track CSV (t_s, ball_x_m, ball_y_m)");
  ball->add_option("--fit-samples", o->fit_samples, "First samples the launch is fitted to")->capture_default_str();
  ball->add_option("--launch", o->launch, "sliding (no spin: a kicked ball) or rolling")->capture_default_str();
  registry.Add(ball, [o] { return RunReplayBall(*o); });
  CLI::App* kicks = replay->add_subcommand("kicks", "Simulate measured kick conditions through their suite; means beside the measured");
  common(kicks, "Kick outcomes CSV (condition, ball_rest_x_m, ball_rest_y_m, ...)");
  kicks->add_option("--suite", o->suite, "The suite that says what each condition was")->required();
  kicks->add_option("--threads", o->threads, "Worker threads (0: all cores)")->capture_default_str();
  AddMpiFlag(kicks, &o->mpi);
  registry.Add(kicks, [o] { return RunReplayKicks(*o); });
  CLI::App* trial = replay->add_subcommand(
      "trial", "Run one trial of a suite again with the trace and its 3-D view; its row checked against trials.csv");
  trial->add_option("--suite", o->suite, "The suite the trial belongs to")->required();
  trial->add_option("--condition", o->condition, "The trial's condition (trials.csv's condition column)")->required();
  trial->add_option("--trial", o->trial, "The trial index (trials.csv's trial column)")->check(CLI::NonNegativeNumber);
  trial->add_option_function<uint64_t>(
      "--seed", [o](const uint64_t& s) { o->seed = s; o->have_seed = true; },
      "The trial's seed (trials.csv's seed column), instead of --trial");
  trial->add_flag("--notable", o->notable,
                  "Instead of one trial: the condition's shortest, median and longest kick and its first fall in "
                  "trials.csv, each into <out>/trial_<index>");
  trial->add_option("--trials-csv", o->trials_csv,
                    "The run's trials.csv to compare with (default results/<suite>/trials.csv when it exists)");
  trial->add_option("--out", o->out, "Output directory (default results/<suite>/<condition>/trial_<index>)");
  AddRobotOption(trial, &o->robot);
  registry.Add(trial, [o] { return RunReplayTrial(*o); });
}

}  // namespace kickbench::apps
