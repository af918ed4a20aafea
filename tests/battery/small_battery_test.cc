// The small battery of the discrepancy workflow (issue 17; the full one is `make battery`):
// effects hidden in synthetic data that the workflow sees only as files. One case per verdict:
// a null log, a hidden command delay in a joint log, a hidden rolling deceleration in ball tracks, and
// an encoder disturbance that no effect of the library explains.
#include "battery/battery.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <unistd.h>

#include "engine/effects_file.h"
#include "harness/world.h"
#include "tests/robot_model/test_util.h"

namespace kickbench::battery {
namespace {

namespace fs = std::filesystem;

class SmallBattery : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("kickbench_battery_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Small data and three candidates per case (among them the likeliest confusions), so that
  // the four cases take a minute or two; the full battery fits the whole library.
  CaseScore Run(BatteryCase c, std::vector<std::string> candidates) {
    BatterySize size;
    size.null_samples = 12;
    size.hold_cycles = 25;
    size.joints = {"LKneePitch"};
    size.fit_heights_deg = {5, 10};
    size.holdout_heights_deg = {8};
    size.candidates = std::move(candidates);
    const engine::ThreadExecutor executor(0);
    WriteCase(robot_model::testing::DefaultModel(), c, size, dir_.string(), executor);
    return RunCase(robot_model::testing::DefaultModel(), c, dir_.string(), executor);
  }
  fs::path dir_;
};

TEST_F(SmallBattery, ANullJointLogFindsNoMissingEffect) {
  BatteryCase c;
  c.name = "null";
  c.kind = CaseKind::kNull;
  c.data = DataSet::kJoints;
  c.seed = 11;
  const CaseScore s = Run(c, {"command_delay", "command_lag", "backlash"});
  EXPECT_EQ(s.verdict, engine::Verdict::kNoMissingEffect) << s.named;
}

TEST_F(SmallBattery, AHiddenCommandDelayIsNamedWithItsValueAndShrinksTheHeldOutGap) {
  BatteryCase c;
  c.name = "delay";
  c.effect = "command_delay";
  c.values = {2};
  c.seed = 12;
  const CaseScore s = Run(c, {"command_delay", "command_lag", "velocity_limit"});
  EXPECT_EQ(s.verdict, engine::Verdict::kNamed);
  EXPECT_EQ(s.named, "command_delay");
  EXPECT_TRUE(s.param_ok) << s.fitted;
  EXPECT_GE(s.shrink, 0.5);
  // The overlay it wrote is one the tools accept.
  harness::WorldConfig world;
  harness::ApplyEffects(engine::LoadEffectsFile((dir_ / "out/overlay.toml").string()), "overlay.toml",
                        robot_model::testing::DefaultModel(), &world);
}

TEST_F(SmallBattery, AHiddenRollingDecelerationInBallTracksIsNamed) {
  BatteryCase c;
  c.name = "deceleration";
  c.data = DataSet::kBall;
  c.effect = "rolling_deceleration";
  c.values = {0.6};
  c.seed = 13;
  const CaseScore s = Run(c, {"rolling_deceleration", "ball_floor_friction", "field_slope"});
  EXPECT_EQ(s.verdict, engine::Verdict::kNamed) << s.named << " / " << s.rival;
  EXPECT_EQ(s.named, "rolling_deceleration");
  EXPECT_TRUE(s.param_ok) << s.fitted << " [" << s.ci[0] << ", " << s.ci[1] << "]";
  EXPECT_GE(s.shrink, 0.5);
}

TEST_F(SmallBattery, AnEncoderDisturbanceOutsideTheLibraryIsUnexplained) {
  BatteryCase c;
  c.name = "wobble";
  c.kind = CaseKind::kOutOfLibrary;
  c.data = DataSet::kJoints;
  c.disturbance = "encoder_wobble";
  c.seed = 14;
  const CaseScore s = Run(c, {"command_lag", "backlash", "encoder_offset"});
  EXPECT_EQ(s.verdict, engine::Verdict::kUnexplained) << s.named;
}

}  // namespace
}  // namespace kickbench::battery
