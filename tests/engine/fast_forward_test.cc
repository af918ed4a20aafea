// The fast-forward (WorldConfig::fast_forward, issue 19): once the motion has ended, the robot
// stands still and the ball is out of reach, the ball finishes alone. Its tolerance: rest
// positions within 1 mm of the full simulation (in practice identical: the ball's floor
// contact is solved independently of the robot's), the same statuses and times.
#include <gtest/gtest.h>

#include "engine/condition.h"
#include "harness/trial.h"
#include "tests/robot_model/test_util.h"

namespace kickbench::harness {
namespace {

using robot_model::testing::DefaultModel;

TEST(FastForward, RestPositionsWithinAMillimetreOfTheFullSimulation) {
  const engine::KickSetup setup(DefaultModel());
  engine::KickCondition c;
  c.name = "dmp_left";
  std::vector<TrialSpec> full = setup.Specs(c, 1, 3);
  c.name = "keyframe_left";
  c.kick = kickstack::KickType::kKeyframe;
  for (const TrialSpec& s : setup.Specs(c, 1, 2)) full.push_back(s);
  for (int i = 0; i < static_cast<int>(full.size()); ++i) {
    full[i].world.fast_forward = false;
    TrialSpec fast = full[i];
    fast.world.fast_forward = true;
    const auto factory = setup.Factory(i < 3 ? engine::KickCondition{} : c);
    double last_observed = 0;
    const auto observer = [&](const SimWorld& w, const kickstack::Controller&, const SensorReading&, const Eigen::VectorXd&) {
      last_observed = w.time();
    };
    const TrialOutcome a = RunTrial(DefaultModel(), full[i], factory);
    const TrialOutcome b = RunTrial(DefaultModel(), fast, factory, observer);
    EXPECT_LT((a.p_WBallRest - b.p_WBallRest).norm(), 1e-3) << i;
    EXPECT_EQ(a.status, b.status) << i;
    EXPECT_EQ(a.fell, b.fell) << i;
    EXPECT_EQ(a.contact_time_s, b.contact_time_s) << i;
    EXPECT_EQ(a.motion_end_time_s, b.motion_end_time_s) << i;
    EXPECT_NEAR(a.sim_time_s, b.sim_time_s, 0.011) << i;
    // The DMP kick's ball rolls on for seconds after the motion: the robot left the simulation
    // well before the ball came to rest. (The key-frame kick ends later, its ball has stopped.)
    if (i < 3) {
      EXPECT_LT(last_observed, b.sim_time_s - 0.5) << i;
    }
  }
}

}  // namespace
}  // namespace kickbench::harness
