// The discrepancy workflow on kick outcomes (engine/discrepancy.h): the expensive path (kicks
// simulated inside the fits, the linear screen, Hotelling's test), kept small here: one
// condition of 8 measured kicks with a hidden rolling deceleration. The joint-log and ball-track
// paths are in tests/battery and tests/apps/discrepancy_cli_test.cc.
#include "engine/discrepancy.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <unistd.h>

#include "engine/files.h"
#include "engine/synth.h"
#include "tests/robot_model/test_util.h"

namespace kickbench::engine {
namespace {

namespace fs = std::filesystem;

TEST(Discrepancy, AHiddenRollingDecelerationInKickOutcomesIsFoundAndFitted) {
  const robot_model::RobotModel& model = robot_model::testing::DefaultModel();
  const fs::path dir = fs::temp_directory_path() / ("kickbench_discrepancy_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string suite_text = "[suite]\nname = \"k\"\ntrials = 6\nseed = 1\n"
                                 "[[conditions]]\nname = \"dmp_left\"\nkick = \"dmp\"\nleg = \"left\"\n";
  WriteFileAtomically((dir / "suite.toml").string(), suite_text);
  const Suite suite = LoadSuite((dir / "suite.toml").string());
  const ThreadExecutor executor(0);
  // A carpet that brakes the ball 0.8 m/s^2 instead of the model's 0.3: kicks fall far short.
  const std::vector<MeasuredKick> kicks =
      SynthKicks(model, suite, {{"rolling_deceleration", {0.8}, {}}}, "truth", 91, executor);
  WriteFileAtomically((dir / "kicks.csv").string(), MeasuredKicksCsv(kicks));
  const std::string plan_text = R"([workflow]
candidates = ["rolling_deceleration", "foot_ball_restitution"]
fit_kicks = 3
check_kicks = 6
refine = 2
[[datasets]]
kind = "kicks"
file = "kicks.csv"
suite = "suite.toml"
)";
  const DiscrepancyPlan plan = ParseDiscrepancyPlan(plan_text, "MEASURED.toml", dir.string(), model);
  const DiscrepancyResult r = RunDiscrepancy(model, plan, executor);
  ASSERT_FALSE(r.find.empty());
  EXPECT_EQ(r.find[0].test, "Hotelling two-sample T^2");
  EXPECT_TRUE(r.find[0].rejected) << r.find[0].p_holm;
  EXPECT_GT(r.find[0].gap, 0.5);  // m: the rest locations are far apart
  ASSERT_EQ(r.candidates.size(), 2u);
  // Both candidates can shorten the kick; the deceleration's fit is near the truth.
  for (const CandidateFit& f : r.candidates) {
    EXPECT_FALSE(f.screened_out) << f.effect;
    if (f.effect == "rolling_deceleration") {
      EXPECT_NEAR(f.values[0], 0.8, 0.25);
      EXPECT_LE(f.ci[0][0], f.values[0]);
      EXPECT_GE(f.ci[0][1], f.values[0]);
    }
  }
  EXPECT_NE(r.verdict, Verdict::kNoMissingEffect);
  EXPECT_FALSE(r.overlay.empty());
  EXPECT_GT(r.simulated_kicks, 6);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace kickbench::engine
