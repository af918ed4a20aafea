// `kickbench synth joints | ball | kicks`: measured-like data from the simulation with an
// effects overlay and a seed (engine/synth.h), in the formats a team records. The output holds
// only what a real log holds; --truth FILE writes what made it (overlay, seed, noise model).
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "apps/command.h"
#include "apps/output.h"
#include "engine/condition.h"
#include "engine/effects_file.h"
#include "engine/runner.h"
#include "engine/suite.h"
#include "engine/synth.h"
#include "robot_model/pt2_motor_model.h"
#include "stats/csv_table.h"
#include "text/echo.h"

namespace kickbench::apps {
namespace {

struct SynthOptions {
  std::string out, truth, effects_file, robot, suite;
  uint64_t seed = 1;
  std::string protocol = "steps";
  std::string joints;
  std::string heights_deg = "5,10";
  std::string kick = "dmp", leg = "left";
  double speed_m_s = 2.0, direction_deg = 0.0;
  std::string start_m = "0.2,0";
  int threads = 0;
  bool mpi = false;
};

harness::EffectList Effects(const SynthOptions& o) {
  return o.effects_file.empty() ? harness::EffectList{} : engine::LoadEffectsFile(o.effects_file);
}

// Writes the data, then the truth file (if asked for): what a validation needs to know.
void Write(const SynthOptions& o, const std::string& data, nlohmann::json truth, const harness::EffectList& effects) {
  WriteFileAtomically(o.out, data);
  if (o.truth.empty()) return;
  truth["data"] = o.out;
  truth["seed"] = o.seed;
  truth["effects_file"] = o.effects_file;
  truth["effects"] = engine::EffectsJson(effects);
  truth["context"] = ContextBlock(o.threads, o.seed);
  WriteFileAtomically(o.truth, truth.dump(2) + "\n");
}

int RunSynthJoints(const SynthOptions& o) {
  const robot_model::RobotModel model = LoadRobotOption(o.robot);
  const harness::EffectList effects = Effects(o);
  engine::JointLog log;
  nlohmann::json truth = {{"kind", "joints"}, {"protocol", o.protocol},
                          {"noise", "the robot's encoders: 12-bit quantisation and the model's Gaussian noise"}};
  if (o.protocol == "steps") {
    std::vector<std::string> joints;
    if (o.joints.empty()) {
      for (size_t i = 0; i < 6; ++i) joints.emplace_back(robot_model::kLegJointNames[i]);  // the left leg
    } else {
      joints = stats::SplitNameList(o.joints);
      for (const std::string& j : joints) {
        if (!model.FindJoint(j)) throw std::invalid_argument("option --joints: expected joint names of the model, got " + text::Quote(j));
      }
    }
    std::vector<double> heights;
    for (const std::string& h : stats::SplitNameList(o.heights_deg)) {
      char* end = nullptr;
      const double v = std::strtod(h.c_str(), &end);
      if (end == h.c_str() || *end != '\0' || !(v > 0) || v > 60) {
        throw std::invalid_argument("option --heights-deg: expected step heights in (0, 60] deg, got " + text::Quote(h));
      }
      heights.push_back(v * M_PI / 180.0);
    }
    harness::WorldConfig world;
    harness::ApplyEffects(effects, o.effects_file, model, &world);
    WarnIfNotRelease();
    log = engine::SynthStepLog(model, world, o.seed, joints, heights);
    truth["heights_deg"] = o.heights_deg;
  } else if (o.protocol == "kick") {
    engine::KickCondition c;
    c.name = std::string(o.kick) + "_" + o.leg;
    c.kick = engine::ParseKickType("--kick", o.kick);
    engine::CheckKickFile(c, "option --kick");  // kmc: synth has no --kick-file
    c.leg = engine::ParseLeg("--leg", o.leg);
    c.effects = effects;
    c.effects_file = o.effects_file;
    engine::ConditionWorld(c, model);
    WarnIfNotRelease();
    log = engine::SynthKickLog(model, c, o.seed);
    truth["kick"] = c.name;
  } else {
    throw std::invalid_argument("option --protocol: expected steps or kick, got " + text::Quote(o.protocol));
  }
  Write(o, engine::JointLogCsv(log), truth, effects);
  std::printf("synth: wrote %s (%d cycles, %zu joints, %s rig)%s\n", o.out.c_str(), static_cast<int>(log.t.size()),
              log.joints.size(), engine::RigName(log.rig), o.truth.empty() ? "" : (" and " + o.truth).c_str());
  return 0;
}

int RunSynthBall(const SynthOptions& o) {
  const robot_model::RobotModel model = LoadRobotOption(o.robot);
  const harness::EffectList effects = Effects(o);
  engine::BallTrackOptions b;
  if (!(o.speed_m_s > 0) || o.speed_m_s > 10) {
    throw std::invalid_argument("option --speed-m-s: expected a speed in (0, 10] m/s, got " + Format("%g", o.speed_m_s));
  }
  if (!std::isfinite(o.direction_deg)) throw std::invalid_argument("option --direction-deg: expected a finite angle, got " + Format("%g", o.direction_deg));
  b.speed_m_s = o.speed_m_s;
  b.heading_rad = o.direction_deg * M_PI / 180.0;
  b.p_Start = ParsePair("--start-m", o.start_m);
  harness::WorldConfig world;
  harness::ApplyEffects(effects, o.effects_file, model, &world);
  WarnIfNotRelease();
  const engine::BallTrack track = engine::SynthBallTrack(model, world, o.seed, b);
  const nlohmann::json truth = {{"kind", "ball"}, {"speed_m_s", o.speed_m_s}, {"direction_deg", o.direction_deg},
                                {"start_m", o.start_m}, {"launch", "sliding (no spin), as a kick"},
                                {"noise", "vision at 30 Hz: Gaussian per axis, sd 10 mm + 2 % of the distance from the origin"}};
  Write(o, engine::BallTrackCsv(track), truth, effects);
  std::printf("synth: wrote %s (%d samples over %.2f s)\n", o.out.c_str(), static_cast<int>(track.t.size()),
              track.t[track.t.size() - 1]);
  return 0;
}

int RunSynthKicks(const SynthOptions& o, const engine::Executor& executor) {
  const engine::Suite suite = engine::LoadSuite(o.suite);
  const robot_model::RobotModel model = LoadRobotOption(o.robot);
  const harness::EffectList effects = Effects(o);
  harness::WorldConfig check;
  harness::ApplyEffects(effects, o.effects_file, model, &check);
  WarnIfNotRelease();
  const std::vector<engine::MeasuredKick> kicks =
      engine::SynthKicks(model, suite, effects, o.effects_file, o.seed, executor);
  const nlohmann::json truth = {{"kind", "kicks"}, {"suite", suite.path}, {"suite_hash", suite.hash},
                                {"noise", "tape measure: Gaussian per axis, sd 5 mm, on rest and start positions"},
                                {"trial_seeds", "from --seed, not the suite's seed"}};
  Write(o, engine::MeasuredKicksCsv(kicks), truth, effects);
  std::printf("synth: wrote %s (%zu kicks in %zu conditions)\n", o.out.c_str(), kicks.size(), suite.conditions.size());
  return 0;
}

// --mpi: rank 0 writes the data, the other ranks run its kicks (engine/mpi/mpi_executor.h).
int RunSynthKicks(const SynthOptions& o) {
  CheckThreadsOption(o.threads);
  return RunOnExecutor(
      o.mpi, o.threads, [&](const engine::Executor& executor) { return RunSynthKicks(o, executor); },
      [&] {
        return engine::SuiteTrialSource(engine::LoadSuite(o.suite), LoadRobotOption(o.robot), RobotSidecarPath(o.robot),
                                        Effects(o), o.effects_file, o.seed);
      });
}

}  // namespace

void RegisterSynthCommand(CLI::App& app, CommandRegistry& registry) {
  auto o = std::make_shared<SynthOptions>();
  CLI::App* synth = app.add_subcommand("synth", "Measured-like data from the simulation with an effects overlay (docs/measured_data.md)");
  synth->require_subcommand(1);
  const auto common = [&](CLI::App* c) {
    c->add_option("--out", o->out, "The data file to write")->required();
    c->add_option("--effects", o->effects_file, "Plant-effect overlay of the simulated robot (docs/effects.md)");
    c->add_option("--seed", o->seed, "Seed of the simulation's and the measurement's noise")->capture_default_str()->check(SeedValidator());
    c->add_option("--truth", o->truth, "Also write what made the data (overlay, seed, noise model) to this JSON file");
    AddRobotOption(c, &o->robot);
  };
  CLI::App* joints = synth->add_subcommand("joints", "A joint log: step responses on the suspended robot, or a whole kick");
  common(joints);
  joints->add_option("--protocol", o->protocol, "steps (suspended, one joint at a time) or kick (standing)")->capture_default_str();
  joints->add_option("--joints", o->joints, "steps: joints to step, comma-separated (default: the left leg's)");
  joints->add_option("--heights-deg", o->heights_deg, "steps: step heights, each away and back with both signs")->capture_default_str();
  joints->add_option("--kick", o->kick, "kick: keyframe or dmp")->capture_default_str();
  joints->add_option("--leg", o->leg, "kick: left or right")->capture_default_str();
  registry.Add(joints, [o] { return RunSynthJoints(*o); });
  CLI::App* ball = synth->add_subcommand("ball", "A ball track: a ball launched sliding, seen by vision at 30 Hz");
  common(ball);
  ball->add_option("--speed-m-s", o->speed_m_s, "Launch speed")->capture_default_str();
  ball->add_option("--direction-deg", o->direction_deg, "Launch direction from +x")->capture_default_str();
  ball->add_option("--start-m", o->start_m, "Launch point 'x,y'")->capture_default_str();
  registry.Add(ball, [o] { return RunSynthBall(*o); });
  CLI::App* kicks = synth->add_subcommand("kicks", "Kick outcomes of every condition of a suite, as a tape measure reports them");
  common(kicks);
  kicks->add_option("--suite", o->suite, "The suite whose conditions are kicked (its trial count each)")->required();
  kicks->add_option("--threads", o->threads, "Worker threads (0: all cores)")->capture_default_str();
  AddMpiFlag(kicks, &o->mpi);
  registry.Add(kicks, [o] { return RunSynthKicks(*o); });
}

}  // namespace kickbench::apps
