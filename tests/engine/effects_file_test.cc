// Model overlays (engine/effects_file.h): the TOML format, its one-line errors, the suite key
// `effects`, and the overlay in the manifest (so that a changed overlay restarts a resumed run).
#include "engine/effects_file.h"

#include <gtest/gtest.h>
#include <gmock/gmock.h>

#include <filesystem>
#include <algorithm>
#include <fstream>
#include <string>
#include <unistd.h>

#include "engine/condition.h"
#include "engine/runner.h"
#include "engine/suite.h"
#include "harness/world.h"
#include "tests/robot_model/test_util.h"

namespace kickbench::engine {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

std::string Error(const std::string& text) {
  try {
    ParseEffectsToml(text, "fx.toml");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no error";
}

TEST(EffectsFile, ReadsTablesArraysLegsAndDefaults) {
  const harness::EffectList l = ParseEffectsToml(R"(
[effects.backlash]
width_rad = 0.01
joints = ["LKneePitch", "LAnklePitch"]

[[effects.encoder_offset]]
offset_rad = 0.004
legs = ["right"]

[[effects.encoder_offset]]
offset_rad = -0.002
joints = ["LHipPitch"]

[effects.command_delay]

[effects.field_slope]
slope_deg = 0.5
)", "fx.toml");
  // In the order of the effects' names (TOML tables are unordered), an array's in file order.
  ASSERT_EQ(l.size(), 5u);
  EXPECT_EQ(l[0].name, "backlash");
  EXPECT_EQ(l[0].values, std::vector<double>{0.01});
  EXPECT_EQ(l[0].joints, (std::vector<std::string>{"LKneePitch", "LAnklePitch"}));
  EXPECT_EQ(l[1].name, "command_delay");
  EXPECT_EQ(l[1].values, std::vector<double>{0});  // left out: the off value
  EXPECT_TRUE(l[1].joints.empty());                // every joint
  ASSERT_EQ(l[2].joints.size(), 6u);
  EXPECT_EQ(l[2].joints[0], "RHipYawPitch");
  EXPECT_EQ(l[3].values, std::vector<double>{-0.002});
  EXPECT_EQ(l[4].name, "field_slope");
  EXPECT_EQ(l[4].values, (std::vector<double>{0.5, 0.0}));

  harness::WorldConfig world;
  harness::ApplyEffects(l, "fx.toml", robot_model::testing::DefaultModel(), &world);
  const robot_model::RobotModel& model = robot_model::testing::DefaultModel();
  EXPECT_EQ(world.effects.joints[model.JointIndex("LKneePitch")].backlash_rad, 0.01);
  EXPECT_EQ(world.effects.joints[model.JointIndex("RAnkleRoll")].encoder_offset_rad, 0.004);
  EXPECT_EQ(world.effects.joints[model.JointIndex("LHipPitch")].encoder_offset_rad, -0.002);
  EXPECT_EQ(world.effects.joints[model.JointIndex("LHipRoll")].encoder_offset_rad, 0.0);
  EXPECT_NEAR(world.effects.field_slope_rad, 0.5 * M_PI / 180, 1e-15);
  EXPECT_TRUE(ParseEffectsToml("# nothing\n", "fx.toml").empty());
}

TEST(EffectsFile, BadOverlaysAreOneLineErrors) {
  EXPECT_THAT(Error("[effects.gremlin]\nx = 1\n"),
              HasSubstr("fx.toml:1: key 'effects.gremlin': expected an effect of the library (command_delay, "));
  EXPECT_EQ(Error("[effects.backlash]\nwidth = 0.01\n"),
            "fx.toml:2: unknown key 'effects.backlash.width' (expected one of joints, legs, width_rad)");
  EXPECT_THAT(Error("[effects.backlash]\nwidth_rad = -0.01\n"),
              HasSubstr("fx.toml:2: key 'effects.backlash.width_rad': expected a number in [0, 0.2"));
  EXPECT_THAT(Error("[effects.command_delay]\nextra_cycles = 1.5\n"),
              HasSubstr("key 'effects.command_delay.extra_cycles': expected an integer in [0, 10], got floating-point 1.5"));
  EXPECT_THAT(Error("[effects.backlash]\nwidth_rad = 0.01\njoints = [\"LKneePitch\"]\nlegs = [\"left\"]\n"),
              HasSubstr("key 'effects.backlash.legs': expected either 'joints' or 'legs', not both"));
  EXPECT_THAT(Error("[effects.backlash]\nlegs = [\"middle\"]\n"),
              HasSubstr("key 'effects.backlash.legs': expected \"left\", \"right\" or both, got 'middle'"));
  EXPECT_THAT(Error("[effects.backlash]\njoints = [1]\n"), HasSubstr("key 'effects.backlash.joints': expected an array of joint names"));
  EXPECT_THAT(Error("[[effects.ball_mass]]\nmass_kg = 0.05\n[[effects.ball_mass]]\nmass_kg = 0.06\n"),
              HasSubstr("key 'effects.ball_mass': expected one table (the effect acts on the whole ball)"));
  EXPECT_THAT(Error("effects = 3\n"), HasSubstr("fx.toml:1: key 'effects': expected a table"));
  EXPECT_THAT(Error("[effect.backlash]\n"), HasSubstr("unknown key"));
  EXPECT_THAT(Error("[effects.backlash\n"), HasSubstr("fx.toml:1: invalid TOML"));
  for (const std::string& text : {std::string("[effects.gremlin]\n"), std::string("[effects.backlash]\nwidth_rad = 9\n")}) {
    const std::string e = Error(text);
    EXPECT_EQ(std::count(e.begin(), e.end(), '\n'), 0) << text;
  }
}

TEST(EffectsFile, JsonNamesEveryValueAndTheJoints) {
  const harness::EffectList l = ParseEffectsToml("[effects.torque_limit]\nscale = 0.9\nlegs = [\"left\"]\n"
                                                 "[effects.air_drag]\ndrag_coefficient = 0.47\n", "fx.toml");
  const nlohmann::json j = EffectsJson(l);
  ASSERT_EQ(j.size(), 2u);
  EXPECT_EQ(j[1]["effect"], "torque_limit");
  EXPECT_EQ(j[1]["scale"], 0.9);
  EXPECT_EQ(j[1]["joints"].size(), 6u);
  EXPECT_EQ(j[0]["drag_coefficient"], 0.47);
  EXPECT_FALSE(j[0].contains("joints"));
  EXPECT_EQ(EffectLibraryJson().size(), harness::EffectLibrary().size());
  EXPECT_THAT(EffectLibraryText(), HasSubstr("backlash"));
}

class EffectsSuiteTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("kb_effects_suite_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  void Write(const std::string& name, const std::string& text) { std::ofstream(dir_ / name) << text; }
  fs::path dir_;
};

TEST_F(EffectsSuiteTest, ASuiteConditionCarriesItsOverlayIntoTheManifestAndItsTrials) {
  Write("fx.toml", "[effects.ball_mass]\nmass_kg = 0.06\n");
  Write("suite.toml", R"(
[suite]
name = "fx"
trials = 2
seed = 1
[defaults]
kick = "dmp"
leg = "left"
[[conditions]]
name = "plain"
[[conditions]]
name = "heavy_ball"
effects = "fx.toml"
)");
  const std::string sidecar = (fs::path(KICKBENCH_SOURCE_DIR) / "robot_model/data/nao_v5.toml").string();
  const Suite suite = LoadSuite((dir_ / "suite.toml").string());
  ASSERT_EQ(suite.conditions.size(), 2u);
  EXPECT_TRUE(suite.conditions[0].condition.effects.empty());
  ASSERT_EQ(suite.conditions[1].condition.effects.size(), 1u);
  const KickSetup setup(robot_model::testing::DefaultModel());
  EXPECT_EQ(setup.Spec(suite.conditions[0].condition, 1, 0).world.ball.mass, 0.055);
  EXPECT_EQ(setup.Spec(suite.conditions[1].condition, 1, 0).world.ball.mass, 0.06);

  const nlohmann::json m1 = SuiteManifest(suite, sidecar);
  ASSERT_TRUE(m1.contains("effects"));
  EXPECT_EQ(m1["effects"]["heavy_ball"]["effects"][0]["mass_kg"], 0.06);
  // A changed overlay changes the manifest: a resumed run starts afresh (engine/runner.h).
  Write("fx.toml", "[effects.ball_mass]\nmass_kg = 0.07\n");
  const nlohmann::json m2 = SuiteManifest(LoadSuite((dir_ / "suite.toml").string()), sidecar);
  EXPECT_NE(m1, m2);
  EXPECT_NE(m1["data_hash"], m2["data_hash"]);

  // An overlay naming a joint the robot lacks is refused before a kick runs.
  Write("bad.toml", "[effects.backlash]\nwidth_rad = 0.01\njoints = [\"LKnee\"]\n");
  KickCondition bad = suite.conditions[1].condition;
  bad.effects = LoadEffectsFile((dir_ / "bad.toml").string());
  bad.effects_file = (dir_ / "bad.toml").string();
  try {
    ConditionWorld(bad, robot_model::testing::DefaultModel());
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("bad.toml: effect 'backlash': key 'joints': expected joint names of the model, got 'LKnee'"));
  }
  // A suite naming a missing overlay is a one-line error naming the key.
  Write("suite2.toml", "[suite]\nname = \"fx\"\ntrials = 2\nseed = 1\n[defaults]\nkick = \"dmp\"\nleg = \"left\"\n"
                       "effects = \"missing.toml\"\n[[conditions]]\nname = \"a\"\n");
  try {
    LoadSuite((dir_ / "suite2.toml").string());
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("defaults.effects"));
  }
}

}  // namespace
}  // namespace kickbench::engine
