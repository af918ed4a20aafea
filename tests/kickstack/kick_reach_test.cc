// The kick-sole reach limit of the kick engine (kickstack/kick_engine.h, WithinReach).
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "kickstack/kick_engine.h"
#include "robot_model/leg_ik.h"
#include "tests/robot_model/test_util.h"

namespace kickbench::kickstack {
namespace {

using robot_model::Side;
using robot_model::testing::DefaultModel;

// A sole target within the soft reach is kept; one beyond it is moved along the hip-ankle line
// to the saturated distance, which stays below the straight leg.
TEST(KickReach, BeyondTheSoftReachTheAnkleDistanceSaturatesBelowTheStraightLeg) {
  const robot_model::LegGeometry leg = robot_model::GetLegGeometry(DefaultModel(), Side::kLeft);
  const double r0 = LegReach(leg, 0.35), r1 = LegReach(leg, 0.0);
  EXPECT_NEAR(r1, leg.thigh_length + leg.tibia_length, 1e-12);
  EXPECT_LT(r0, r1);

  // Torso upright in S: the hip in S is the torso position plus p_THip.
  const Eigen::Vector3d p_ST(0.03, -0.05, 0.24);
  const Eigen::Vector3d p_SHip = p_ST + leg.p_THip;
  const Eigen::Vector3d up(0, 0, leg.foot_height);
  const Eigen::Vector3d near_sole(p_SHip.x() + 0.05, p_SHip.y(), 0.03);
  EXPECT_EQ(WithinReach(leg, p_SHip, near_sole, r0, r1), near_sole);

  const Eigen::Vector3d far_sole(p_SHip.x() + 0.2, p_SHip.y(), 0.024);  // beyond l1 + l2
  const Eigen::Vector3d pulled = WithinReach(leg, p_SHip, far_sole, r0, r1);
  const double n = (far_sole + up - p_SHip).norm();
  EXPECT_NEAR((pulled + up - p_SHip).norm(), r1 - (r1 - r0) * std::exp(-(n - r0) / (r1 - r0)), 1e-12);
  EXPECT_LT((pulled + up - p_SHip).norm(), r1);
  // Along the hip-ankle line: the same direction as the requested ankle.
  EXPECT_NEAR((pulled + up - p_SHip).normalized().dot((far_sole + up - p_SHip).normalized()), 1.0, 1e-12);
}

// Targets moved out from the hip through the soft reach to 60 mm beyond the straight leg: the
// leg IK reaches every saturated target; its knee angle falls monotonically from the soft
// limit towards the straight leg without reaching it, continuously (no step larger than the
// first-order bound k / (2 (r1 - r0)) per metre, plus the curvature of one 0.1 mm step), and
// ends within 0.5 deg of straight: the leg stretches up to the knee's real limit.
TEST(KickReach, TheKneeStraightensContinuouslyTowardsTheStraightLeg) {
  const robot_model::LegGeometry leg = robot_model::GetLegGeometry(DefaultModel(), Side::kLeft);
  const double k0 = 0.35, r0 = LegReach(leg, k0), r1 = LegReach(leg, 0.0);
  const Eigen::Vector3d p_ST(0.03, -0.05, 0.24);
  const Eigen::Vector3d p_SHip = p_ST + leg.p_THip;
  const Eigen::Vector3d up(0, 0, leg.foot_height);
  const Eigen::Vector3d dir = Eigen::Vector3d(0.6, 0.0, -0.8).normalized();  // forward and down
  const double step = 1e-4;
  double last_knee = 1e9, last_n = 0;
  int samples = 0;
  for (double n = r0 - 0.01; n < r1 + 0.06; n += step) {
    const Eigen::Vector3d sole = p_SHip + n * dir - up;
    Eigen::Isometry3d X_TSole = Eigen::Isometry3d::Identity();
    X_TSole.translation() = WithinReach(leg, p_SHip, sole, r0, r1) - p_ST;
    const robot_model::LegIkResult ik = robot_model::SolveLegIk(leg, X_TSole);
    ASSERT_TRUE(ik.reachable) << "n = " << n;
    const double knee = ik.q[3];
    ASSERT_GT(knee, 0.0) << "n = " << n;
    if (n <= r0) {
      ASSERT_GE(knee, k0 - 1e-9) << "n = " << n;
    } else {
      ASSERT_LE(knee, last_knee + 1e-12) << "n = " << n;
      ASSERT_LE(last_knee - knee, (last_knee / (2 * (r1 - r0))) * (n - last_n) * 1.05 + 1e-9) << "n = " << n;
    }
    last_knee = knee;
    last_n = n;
    ++samples;
  }
  EXPECT_GT(samples, 700);
  EXPECT_LT(last_knee, 0.5 * M_PI / 180);
  std::printf("knee at 60 mm beyond the straight leg: %.3f deg (soft limit %.1f deg)\n", last_knee * 180 / M_PI,
              k0 * 180 / M_PI);
}

// The kick engine aims the toe disc's centre line at the ball: its parameter is the model's toe
// (the larger of the foot's vertical cylinders), on both feet.
TEST(KickReach, TheEngineAimsTheToeOfTheFootModel) {
  const robot_model::RobotModel& model = DefaultModel();
  const KickEngineParams params;
  for (const Side side : {Side::kLeft, Side::kRight}) {
    const robot_model::Link& foot = model.links()[model.LinkIndex(side == Side::kLeft ? "LFoot" : "RFoot")];
    const robot_model::CollisionShape* toe = nullptr;
    for (const robot_model::CollisionShape& s : foot.collisions) {
      if (s.type == robot_model::CollisionShape::Type::kCylinder && (!toe || s.radius > toe->radius)) toe = &s;
    }
    ASSERT_NE(toe, nullptr);
    EXPECT_NEAR(toe->X_LS.translation().y(), (side == Side::kLeft ? 1 : -1) * params.toe_centre_y_m, 1e-12);
    EXPECT_NEAR(toe->X_LS.translation().x() + toe->radius, 0.10205, 1e-9);  // the nose's front
  }
}

}  // namespace
}  // namespace kickbench::kickstack
