// Trial sources (engine/trial_source.h): what an MPI worker rank rebuilds by condition name and
// trial index is the trial rank 0 runs: the suite's specs (mirrored conditions, seeds of
// another condition, the mirror-symmetric robot) and the gate's candidate with its --engine
// assignments, run to the same outcome; the fingerprint tells other inputs apart; an unknown
// condition is refused.
#include "engine/trial_source.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <unistd.h>

#include "engine/condition.h"
#include "engine/executor.h"
#include "engine/gate.h"
#include "engine/runner.h"
#include "engine/suite.h"
#include "engine/synth.h"
#include "engine/trial_replay.h"
#include "robot_model/mirror.h"
#include "robot_model/robot_model.h"
#include "tests/robot_model/test_util.h"

namespace kickbench::engine {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

void ExpectSameSpec(const harness::TrialSpec& a, const harness::TrialSpec& b) {
  EXPECT_EQ(a.condition, b.condition);
  EXPECT_EQ(a.index, b.index);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.p_WBall, b.p_WBall);
  EXPECT_EQ(a.kick_direction, b.kick_direction);
  EXPECT_EQ(a.mirrored, b.mirrored);
  EXPECT_EQ(a.perturbations.sensor_noise, b.perturbations.sensor_noise);
  EXPECT_EQ(a.perturbations.ball_placement.Describe(), b.perturbations.ball_placement.Describe());
}

TEST(SuiteTrialSource, RebuildsTheSpecsOfEveryCondition) {
  const std::string sidecar = robot_model::DefaultSidecarPath();
  const robot_model::RobotModel model = robot_model::LoadRobotModel(sidecar);
  for (const char* name : {"symmetry", "variants"}) {
    const Suite suite = LoadSuite(std::string(KICKBENCH_SOURCE_DIR "/experiments/") + name + ".toml");
    const SuiteSetups setups(suite, model);
    const std::unique_ptr<TrialSource> source = SuiteTrialSource(suite, model, sidecar);
    source->Prepare();
    for (const SuiteCondition& sc : suite.conditions) {
      const KickCondition& c = sc.condition;
      const std::vector<harness::TrialSpec> specs = setups.setup(c).Specs(c, suite.seed, 3);
      for (int i = 0; i < 3; ++i) {
        SCOPED_TRACE(std::string(name) + ": " + c.name + " trial " + std::to_string(i));
        const TrialRecipe r = source->Trial(c.name, i);
        ExpectSameSpec(r.spec, specs[i]);
        EXPECT_EQ(r.model->name(), setups.model(c).name());
      }
    }
    EXPECT_EQ(source->Fingerprint(), SuiteManifest(suite, sidecar).dump());
    EXPECT_THROW(source->Trial("no_such_condition", 0), std::invalid_argument);
  }
}

// `replay kicks` and `synth kicks` (extra effects, another seed) run a suite's conditions on
// the robot the suite asks for: the mirror-symmetric copy of symmetry.toml, remotely (the
// trial source) and locally (SynthKicks), where they once ran on the robot as loaded.
TEST(SuiteTrialSource, WithExtraEffectsRunsOnTheSuitesMirrorSymmetricRobot) {
  const std::string sidecar = robot_model::DefaultSidecarPath();
  const robot_model::RobotModel model = robot_model::LoadRobotModel(sidecar);
  const Suite suite = LoadSuite(KICKBENCH_SOURCE_DIR "/experiments/symmetry.toml");
  ASSERT_TRUE(suite.mirror_symmetric_robot);
  const SuiteSetups setups(suite, model);
  const harness::EffectList extra = {{"rolling_deceleration", {0.5}, {}}};
  const std::unique_ptr<TrialSource> source = SuiteTrialSource(suite, model, sidecar, extra, "test", 77);
  source->Prepare();
  for (const SuiteCondition& sc : suite.conditions) {
    const KickCondition c = WithExtraEffects(sc.condition, extra, "test");
    SCOPED_TRACE(c.name);
    const TrialRecipe r = source->Trial(c.name, 1);
    EXPECT_THAT(robot_model::MirrorAsymmetries(*r.model), ::testing::IsEmpty());
    EXPECT_THAT(robot_model::MirrorAsymmetries(model), ::testing::Not(::testing::IsEmpty()));  // the NAO's sides differ
    ExpectSameSpec(r.spec, setups.setup(c).Specs(c, 77, 2)[1]);
  }
}

TEST(SynthKicks, RunsOnTheSuitesMirrorSymmetricRobot) {
  const robot_model::RobotModel model = robot_model::LoadRobotModel(robot_model::DefaultSidecarPath());
  const Suite suite = ParseSuite(R"([suite]
name = "mirror_one"
trials = 1
seed = 5
mirror_symmetric_robot = true
[[conditions]]
name = "dmp_left"
kick = "dmp"
leg = "left"
)", "mirror_one.toml");
  const ThreadExecutor executor(1);
  const std::vector<MeasuredKick> kicks = SynthKicks(model, suite, {}, "", 9, executor, 0.0);
  ASSERT_EQ(kicks.size(), 1u);
  const SuiteSetups setups(suite, model);
  const KickCondition& c = suite.conditions[0].condition;
  const harness::TrialOutcome on_mirror = RunCondition(setups.model(c), setups.setup(c), c, 1, 9, executor)[0];
  const harness::TrialOutcome on_loaded = RunCondition(model, KickSetup(model), c, 1, 9, executor)[0];
  EXPECT_EQ(kicks[0].p_Rest, on_mirror.p_WBallRest);  // no tape noise: the outcome itself
  EXPECT_NE(on_mirror.p_WBallRest, on_loaded.p_WBallRest);  // the two robots kick differently
}

// `replay trial --seed`: the seed of each trial (as the run's specs derive it) finds that
// trial, in mirrored conditions and those with another condition's seeds too; a seed no
// trial has is an input error naming the option and the condition.
TEST(TrialIndexOfSeed, FindsEveryTrialOfTheSuiteBySeed) {
  const robot_model::RobotModel& model = robot_model::testing::DefaultModel();
  const Suite suite = LoadSuite(KICKBENCH_SOURCE_DIR "/experiments/symmetry.toml");
  const SuiteSetups setups(suite, model);
  for (const SuiteCondition& sc : suite.conditions) {
    for (int i = 0; i < suite.trials; i += 7) {
      const uint64_t seed = setups.setup(sc.condition).Spec(sc.condition, suite.seed, i).seed;
      EXPECT_EQ(TrialIndexOfSeed(suite, model, sc.condition.name, seed), i) << sc.condition.name;
    }
  }
  try {
    TrialIndexOfSeed(suite, model, suite.conditions[0].condition.name, 12345);
    FAIL() << "expected an input error";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("option --seed: expected the seed of one of the"));
    EXPECT_THAT(e.what(), HasSubstr("got 12345"));
  }
  EXPECT_THROW(TrialIndexOfSeed(suite, model, "no_such_condition", 1), std::invalid_argument);
}

TEST(GateTrialSource, RebuildsTheCandidatesKicks) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("kb_trial_source_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "suite.toml") << "[suite]\nname = \"g\"\ntrials = 4\nseed = 3\n[[conditions]]\nname = \"kf\"\n"
                                       "kick = \"keyframe\"\nleg = \"left\"\n";
  std::ofstream(dir / "gate.toml") << "[gate]\nsuite = \"suite.toml\"\nstages = [4]\n";
  const GateSpec gate = LoadGate((dir / "gate.toml").string());
  fs::remove_all(dir);
  const std::string sidecar = robot_model::DefaultSidecarPath();
  const robot_model::RobotModel& model = robot_model::testing::DefaultModel();
  const std::vector<std::string> longer = {"settle_duration_s=0.8"};
  const std::unique_ptr<TrialSource> released = GateTrialSource(gate, model, sidecar, {});
  const std::unique_ptr<TrialSource> candidate = GateTrialSource(gate, model, sidecar, longer);
  EXPECT_NE(released->Fingerprint(), candidate->Fingerprint());
  EXPECT_EQ(candidate->Fingerprint(), GateTrialSource(gate, model, sidecar, longer)->Fingerprint());
  candidate->Prepare();
  released->Prepare();

  // Trial 1 of the candidate: the spec and the outcome of the kick RunGate runs.
  KickCondition c = gate.suite.conditions[0].condition;
  SetEngineParam("--engine", longer[0], &c.engine);
  const KickSetup setup(model);
  const harness::TrialSpec spec = setup.Spec(c, gate.suite.seed, 1);
  const TrialRecipe r = candidate->Trial("kf", 1);
  ExpectSameSpec(r.spec, spec);
  const harness::TrialOutcome a = harness::RunTrial(model, spec, setup.Factory(c));
  const harness::TrialOutcome b = harness::RunTrial(*r.model, r.spec, r.factory);
  EXPECT_EQ(harness::TrialCsvRow(a), harness::TrialCsvRow(b));
  // The released kick is another kick.
  const TrialRecipe q = released->Trial("kf", 1);
  EXPECT_NE(harness::TrialCsvRow(harness::RunTrial(*q.model, q.spec, q.factory)), harness::TrialCsvRow(b));
  try {
    candidate->Trial("other", 0);
    FAIL() << "an unknown condition was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("'other'"));
  }
}

}  // namespace
}  // namespace kickbench::engine
