// The kick-sole reach limit of the kick engine (kickstack/kick_engine.h, WithinReach).
#include <cmath>

#include <gtest/gtest.h>

#include "kickstack/kick_engine.h"
#include "robot_model/leg_ik.h"
#include "tests/robot_model/test_util.h"

namespace kickbench::kickstack {
namespace {

using robot_model::Side;
using robot_model::testing::DefaultModel;

// A sole target within the reach is kept; one beyond it is pulled towards the hip onto the
// reach sphere, and the leg IK then reaches it with the knee bent by the chosen angle.
TEST(KickReach, PullsAnOutOfReachSoleOntoTheReachSphereWithTheKneeBent) {
  const robot_model::LegGeometry leg = robot_model::GetLegGeometry(DefaultModel(), Side::kLeft);
  const double knee = 0.35;
  const double reach = LegReach(leg, knee);
  EXPECT_NEAR(LegReach(leg, 0.0), leg.thigh_length + leg.tibia_length, 1e-12);
  EXPECT_LT(reach, leg.thigh_length + leg.tibia_length);

  // Torso upright in S: the hip in S is the torso position plus p_THip.
  const Eigen::Vector3d p_ST(0.03, -0.05, 0.24);
  const Eigen::Vector3d p_SHip = p_ST + leg.p_THip;
  const Eigen::Vector3d near_sole(p_SHip.x() + 0.05, p_SHip.y(), 0.03);
  EXPECT_EQ(WithinReach(leg, p_SHip, near_sole, reach), near_sole);

  const Eigen::Vector3d far_sole(p_SHip.x() + 0.2, p_SHip.y(), 0.024);  // beyond l1 + l2
  const Eigen::Vector3d pulled = WithinReach(leg, p_SHip, far_sole, reach);
  const Eigen::Vector3d up(0, 0, leg.foot_height);
  EXPECT_NEAR((pulled + up - p_SHip).norm(), reach, 1e-12);
  // Along the hip-ankle line: the same direction as the requested ankle.
  EXPECT_NEAR((pulled + up - p_SHip).normalized().dot((far_sole + up - p_SHip).normalized()), 1.0, 1e-12);

  Eigen::Isometry3d X_TSole = Eigen::Isometry3d::Identity();
  X_TSole.translation() = pulled - p_ST;
  const robot_model::LegIkResult ik = robot_model::SolveLegIk(leg, X_TSole);
  EXPECT_TRUE(ik.reachable);
  EXPECT_NEAR(ik.q[3], knee, 1e-9);
}

}  // namespace
}  // namespace kickbench::kickstack
