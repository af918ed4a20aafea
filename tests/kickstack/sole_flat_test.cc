// The sole-flat ankle correction's derivative (KickEngineResources::sole_tilt_per_ankle_rad):
// at the "stand" pose the support ankle's roll and pitch joints turn the sole about its own
// x and y axes by about as much as the joint (docs/kick_engine.md, "Sole-flat correction").
// A correction dq = -alpha / d then turns a sole tilted by alpha against the floor back flat.
#include <cmath>

#include <gtest/gtest.h>

#include "kickstack/kick_engine.h"
#include "robot_model/kinematics.h"
#include "tests/robot_model/test_util.h"

namespace kickbench::kickstack {
namespace {

using robot_model::Side;
using robot_model::testing::DefaultModel;

TEST(SoleFlat, AnkleCorrectionTurnsATiltedSoleBackFlat) {
  const robot_model::RobotModel& model = DefaultModel();
  const auto res = KickEngineResources::Create(model, LoadKeyframeKick(DefaultKeyframeKickPath()));
  for (Side side : {Side::kLeft, Side::kRight}) {
    const Eigen::Vector2d& d = res->sole_tilt_per_ankle_rad[static_cast<int>(side)];
    EXPECT_NEAR(std::abs(d.x()), 1.0, 0.05) << robot_model::SideName(side);
    EXPECT_NEAR(std::abs(d.y()), 1.0, 0.05) << robot_model::SideName(side);
    // A sole tilted by alpha = (0.1, -0.08) rad against the floor, torso upright: the sole in
    // the torso frame is the stand pose's; the corrected ankle leaves it within 0.01 rad of flat.
    const robot_model::LegGeometry& leg = res->balancer->leg(side);
    const Eigen::Vector2d alpha(0.1, -0.08);
    Eigen::VectorXd q = model.Pose("stand");
    q[leg.joint_index[5]] -= alpha.x() / d.x();
    q[leg.joint_index[4]] -= alpha.y() / d.y();
    const Eigen::Matrix3d R_TS0 =
        robot_model::FramePose(model, robot_model::ComputeLinkPoses(model, model.Pose("stand")), leg.sole_frame).linear();
    const Eigen::Matrix3d R_TS1 =
        robot_model::FramePose(model, robot_model::ComputeLinkPoses(model, q), leg.sole_frame).linear();
    // The floor W' in which the uncorrected sole is tilted by alpha: R_W'S0 = Ry(pitch) Rx(roll).
    const Eigen::Matrix3d R_WS0 = (Eigen::AngleAxisd(alpha.y(), Eigen::Vector3d::UnitY()) *
                                   Eigen::AngleAxisd(alpha.x(), Eigen::Vector3d::UnitX()))
                                      .toRotationMatrix();
    const Eigen::Matrix3d R_WT = R_WS0 * R_TS0.transpose();
    const TorsoTilt corrected = RollPitchOf(R_WT * R_TS1);
    EXPECT_LT(std::abs(corrected.roll_rad), 0.01) << robot_model::SideName(side);
    EXPECT_LT(std::abs(corrected.pitch_rad), 0.01) << robot_model::SideName(side);
  }
}

}  // namespace
}  // namespace kickbench::kickstack
