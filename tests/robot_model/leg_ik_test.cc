#include "robot_model/leg_ik.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "robot_model/kinematics.h"
#include "tests/robot_model/test_util.h"

namespace kickbench::robot_model {
namespace {

using testing::DefaultModel;
using testing::RandomConfiguration;

double RotationError(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
}

TEST(LegIk, ChainForwardKinematicsEqualsModel) {
  const RobotModel& model = DefaultModel();
  std::mt19937_64 rng(7);
  for (Side side : {Side::kLeft, Side::kRight}) {
    const LegGeometry leg = GetLegGeometry(model, side);
    for (int i = 0; i < 100; ++i) {
      const Eigen::VectorXd q = RandomConfiguration(model, rng);
      const Eigen::Isometry3d a = LegForwardKinematics(leg, GetLegAngles(leg, q));
      const Eigen::Isometry3d b = FramePose(model, ComputeLinkPoses(model, q), leg.sole_frame);
      EXPECT_LT((a.translation() - b.translation()).norm(), 1e-12);
      EXPECT_LT(RotationError(a, b), 1e-12);
    }
  }
}

// 10,000 random reachable pairs of sole poses (random configurations within the limits, the
// HipYawPitch shared): IK then FK reproduces both poses.
TEST(LegIk, RoundTripsTenThousandRandomPosesWithSharedHipYawPitch) {
  const RobotModel& model = DefaultModel();
  const LegGeometry left = GetLegGeometry(model, Side::kLeft);
  const LegGeometry right = GetLegGeometry(model, Side::kRight);
  std::mt19937_64 rng(42);
  double worst_position = 0, worst_rotation = 0, worst_angle = 0;
  int other_branch = 0;
  for (int i = 0; i < 10000; ++i) {
    Eigen::VectorXd q = RandomConfiguration(model, rng);
    // The forward-bending knee branch: IK returns knee >= 0.
    for (int j : {left.joint_index[3], right.joint_index[3]}) q[j] = std::abs(q[j]);
    const auto X = ComputeLinkPoses(model, q);
    const Eigen::Isometry3d X_TL = FramePose(model, X, left.sole_frame);
    const Eigen::Isometry3d X_TR = FramePose(model, X, right.sole_frame);
    const Side priority = i % 2 ? Side::kLeft : Side::kRight;
    const LegsIkResult r = SolveLegsIk(left, right, X_TL, X_TR, priority);
    ASSERT_TRUE(r.left.reachable && r.right.reachable) << "sample " << i;
    ASSERT_EQ(r.left.q[0], r.right.q[0]);
    for (const auto& [leg, res, target] :
         {std::tuple{left, r.left, X_TL}, std::tuple{right, r.right, X_TR}}) {
      const Eigen::Isometry3d fk = LegForwardKinematics(leg, res.q);
      worst_position = std::max(worst_position, (fk.translation() - target.translation()).norm());
      worst_rotation = std::max(worst_rotation, RotationError(fk, target));
      double diff = 0;
      for (int k = 0; k < 6; ++k) {
        diff = std::max(diff, std::abs(std::remainder(res.q[k] - q[leg.joint_index[k]], 2 * M_PI)));
      }
      if (diff > 1e-6) {
        ++other_branch;
        EXPECT_FALSE(res.within_limits) << "a second solution within the limits, sample " << i;
      } else {
        worst_angle = std::max(worst_angle, diff);
      }
    }
  }
  RecordProperty("worst_position_m", std::to_string(worst_position));
  std::printf("IK round trip: worst position %.3g m, worst rotation %.3g rad, worst joint %.3g rad;"
              " %d of 20000 leg solutions on another branch (outside the limits)\n",
              worst_position, worst_rotation, worst_angle, other_branch);
  EXPECT_LT(worst_position, 1e-5);                 // 0.01 mm
  EXPECT_LT(worst_rotation, 0.01 * M_PI / 180.0);  // 0.01 degree
}

TEST(LegIk, UnreachableTargetsReportFailureNeverNaN) {
  const RobotModel& model = DefaultModel();
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (Side side : {Side::kLeft, Side::kRight}) {
    const LegGeometry leg = GetLegGeometry(model, side);
    int unreachable = 0;
    for (int i = 0; i < 2000; ++i) {
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      X.translation() = Eigen::Vector3d(u(rng), u(rng), u(rng));  // up to 1 m: mostly out of reach
      X.linear() = Eigen::Quaterniond::UnitRandom().toRotationMatrix();
      for (const LegIkResult& r : {SolveLegIk(leg, X), SolveLegIkWithHipYawPitch(leg, X, u(rng))}) {
        for (double a : r.q) ASSERT_TRUE(std::isfinite(a));
        if (!r.reachable) {
          ++unreachable;
          EXPECT_TRUE(r.position_error > 1e-9 || r.rotation_error > 1e-9);
        }
      }
    }
    EXPECT_GT(unreachable, 3000);
  }
  // Straight below the hip, beyond the leg's length: the straight leg pointing there.
  const LegGeometry leg = GetLegGeometry(model, Side::kLeft);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = leg.p_THip + Eigen::Vector3d(0, 0, -0.5);
  const LegIkResult r = SolveLegIk(leg, X);
  EXPECT_FALSE(r.reachable);
  EXPECT_NEAR(r.q[3], 0.0, 1e-12);
  EXPECT_NEAR(r.position_error, 0.5 - (leg.thigh_length + leg.tibia_length + leg.foot_height), 1e-9);
}

TEST(LegIk, ReportsAnglesOutsideLimits) {
  const RobotModel& model = DefaultModel();
  const LegGeometry leg = GetLegGeometry(model, Side::kLeft);
  LegAngles q = {0, 0, 0, 0, 0, 0};
  q[2] = 1.0;  // hip pitch 57 deg: above its 27.7 deg upper limit
  q[3] = 0.3;
  const LegIkResult r = SolveLegIk(leg, LegForwardKinematics(leg, q));
  EXPECT_TRUE(r.reachable);
  EXPECT_FALSE(r.within_limits);
}

}  // namespace
}  // namespace kickbench::robot_model
