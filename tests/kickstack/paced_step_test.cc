// The servo-paced step of the DMP kick's swing (kickstack/kick_engine.h, PacedStep): a
// command change that asks a joint for more than its allowed speed is scaled down as a whole.
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "kickstack/kick_engine.h"
#include "robot_model/leg_ik.h"
#include "tests/robot_model/test_util.h"

namespace kickbench::kickstack {
namespace {

using robot_model::testing::DefaultModel;

std::vector<int> LeftLegWithoutHipYawPitch() {
  const robot_model::LegGeometry leg = robot_model::GetLegGeometry(DefaultModel(), robot_model::Side::kLeft);
  return std::vector<int>(leg.joint_index.begin() + 1, leg.joint_index.end());
}

TEST(PacedStep, ScalesAFastStepDownAsAWholeKeepingItsDirection) {
  const robot_model::RobotModel& model = DefaultModel();
  const std::vector<int> joints = LeftLegWithoutHipYawPitch();
  const double dt = 0.01, fraction = 1.5;
  const Eigen::VectorXd previous = model.Pose("stand");
  Eigen::VectorXd target = previous;
  // HipPitch asked for 0.17 rad in a cycle (17 rad/s, servo 6.4 rad/s), the knee for -0.04.
  const int hip = model.JointIndex("LHipPitch"), knee = model.JointIndex("LKneePitch");
  const int other = model.JointIndex("RKneePitch");  // not paced
  target[hip] += 0.17;
  target[knee] -= 0.04;
  target[other] += 0.3;
  const Eigen::VectorXd q = PacedStep(model, previous, target, joints, fraction, dt);

  const double allowed_hip = fraction * model.joints()[hip].actuator.velocity_limit * dt;
  EXPECT_NEAR(q[hip] - previous[hip], allowed_hip, 1e-12);  // the fastest joint at its limit
  const double scale = allowed_hip / 0.17;
  EXPECT_NEAR(q[knee] - previous[knee], -0.04 * scale, 1e-12);  // the same fraction of its step
  EXPECT_EQ(q[other], target[other]);
  for (int i : joints) {
    EXPECT_LE(std::abs(q[i] - previous[i]), fraction * model.joints()[i].actuator.velocity_limit * dt + 1e-12);
  }
}

TEST(PacedStep, LeavesAStepWithinTheLimitsAlone) {
  const robot_model::RobotModel& model = DefaultModel();
  const Eigen::VectorXd previous = model.Pose("stand");
  Eigen::VectorXd target = previous;
  target[model.JointIndex("LHipPitch")] += 0.05;  // 5 rad/s < 1.5 x 6.4
  target[model.JointIndex("LAnkleRoll")] -= 0.02;
  EXPECT_EQ(PacedStep(model, previous, target, LeftLegWithoutHipYawPitch(), 1.5, 0.01), target);
}

}  // namespace
}  // namespace kickbench::kickstack
