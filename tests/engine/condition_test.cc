// Kick conditions as data (engine/condition.h): kick-engine parameters by name reach the
// engine, and the factory builds the same trial specs as the conditions' names promise.
#include "engine/condition.h"

#include <gtest/gtest.h>
#include <gmock/gmock.h>

#include <cstdio>
#include <fstream>
#include <set>
#include <stdexcept>
#include <string>

#include "robot_model/pt2_parameters_io.h"
#include "tests/robot_model/test_util.h"

namespace kickbench::engine {
namespace {

using ::testing::HasSubstr;

TEST(EngineParams, EveryFieldHasItsOwnNameAndChangesTheParameters) {
  std::set<std::string> names;
  for (const kickstack::KickEngineParamField& f : kickstack::KickEngineParamFields()) {
    EXPECT_TRUE(names.insert(f.name).second) << f.name;
    kickstack::KickEngineParams p;
    std::visit([&](auto member) {
      using T = std::remove_reference_t<decltype(p.*member)>;
      if constexpr (std::is_same_v<T, bool>) {
        SetEngineParam("--engine", std::string(f.name) + "=" + (p.*member ? "false" : "true"), &p);
      } else {
        SetEngineParam("--engine", std::string(f.name) + "=" + std::to_string(p.*member + 1), &p);
      }
    }, f.field);
    EXPECT_FALSE(p == kickstack::KickEngineParams{}) << f.name << " did not change the parameters";
  }
  EXPECT_GE(names.size(), 20u);
}

TEST(EngineParams, BadAssignmentsAreOneLineErrorsNamingTheOption) {
  kickstack::KickEngineParams p;
  const auto message = [&](const std::string& a) {
    try {
      SetEngineParam("--engine", a, &p);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(message("swing_pace=1"), HasSubstr("option --engine: expected NAME=VALUE with NAME one of"));
  EXPECT_THAT(message("swing_pace=1"), HasSubstr("swing_speed_fraction"));
  EXPECT_THAT(message("swing_speed_fraction=fast"), HasSubstr("swing_speed_fraction: expected a number, got 'fast'"));
  EXPECT_THAT(message("extra_kick_cycles=2.5"), HasSubstr("expected a whole number, got '2.5'"));
  EXPECT_THAT(message("zmp_feedback=1"), HasSubstr("expected true or false, got '1'"));
  EXPECT_TRUE(p == kickstack::KickEngineParams{});
}

TEST(KickSetup, AConditionsEngineParametersReachItsKickEngine) {
  const KickSetup setup(robot_model::testing::DefaultModel());
  KickCondition base;
  base.name = "base";
  KickCondition variant = base;
  SetEngineParam("--engine", "swing_speed_fraction=1.25", &variant.engine);
  EXPECT_EQ(setup.Resources(base)->params.swing_speed_fraction, kickstack::KickEngineParams{}.swing_speed_fraction);
  EXPECT_EQ(setup.Resources(variant)->params.swing_speed_fraction, 1.25);
  // The default condition shares the setup's resources; a variant gets its own.
  EXPECT_EQ(setup.Resources(base), setup.Resources(base));
  EXPECT_NE(setup.Resources(variant), setup.Resources(base));
  // A toe offset moves the nominal ball with it (the spec is built from the condition's engine).
  KickCondition toe = base;
  SetEngineParam("--engine", "toe_centre_y_m=0.0125", &toe.engine);
  EXPECT_NEAR(setup.Spec(toe, 1, 0).p_WBall.y() - setup.Spec(base, 1, 0).p_WBall.y(), 0.01, 1e-12);
}

// A condition's motor-model file replaces the ZMP estimator's PT2 model (issue 14 item 6: the
// identified model reaches the kick).
TEST(KickSetup, AMotorModelFileReachesTheZmpEstimator) {
  const robot_model::RobotModel& model = robot_model::testing::DefaultModel();
  const KickSetup setup(model);
  // The released PT2 parameters (the paper's real-robot fit), written as `motor fit` writes.
  robot_model::Pt2Discretisation scheme;
  scheme.substeps = 2;
  const robot_model::LegPt2Parameters released = robot_model::ReleasedLegPt2Parameters();
  const std::string path = ::testing::TempDir() + "/pt2_released.toml";
  {
    std::ofstream out(path);
    robot_model::WritePt2Toml(out, robot_model::FromLegPt2Parameters(released, scheme));
  }
  KickCondition base;
  base.name = "base";
  KickCondition identified = base;
  identified.motor_model_file = path;
  const auto plant = setup.Resources(base)->estimator;
  const auto file = setup.Resources(identified)->estimator;
  const robot_model::LegJoint j = robot_model::LegJoint::kLKneePitch;
  EXPECT_EQ(file.motor[j].time_constant_s, released[j].time_constant_s);
  EXPECT_EQ(file.discretisation.substeps, 2);
  EXPECT_NE(plant.motor[j].time_constant_s, file.motor[j].time_constant_s);
  std::remove(path.c_str());
}

TEST(KickSetup, AMirrorConditionUsesTheOtherConditionsSeeds) {
  const KickSetup setup(robot_model::testing::DefaultModel());
  KickCondition left;
  left.name = "left";
  KickCondition right = left;
  right.name = "right";
  right.leg = robot_model::Side::kRight;
  right.mirror_of = "left";
  const std::vector<harness::TrialSpec> l = setup.Specs(left, 9, 3), r = setup.Specs(right, 9, 3);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(l[i].seed, harness::TrialSeed(9, "left", i));
    EXPECT_EQ(r[i].seed, l[i].seed);
    EXPECT_FALSE(l[i].mirrored);
    EXPECT_TRUE(r[i].mirrored);
    EXPECT_EQ(r[i].condition, "right");
  }
}

}  // namespace
}  // namespace kickbench::engine
