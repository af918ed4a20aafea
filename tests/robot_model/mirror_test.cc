// The mirror image of the robot (robot_model/mirror.h): the joint map, the published NAO's
// departures from symmetry, and the mirror-symmetric copy used by the left/right study.
#include "robot_model/mirror.h"

#include <gtest/gtest.h>

#include <cstdio>

#include "robot_model/kinematics.h"
#include "tests/robot_model/test_util.h"

namespace kickbench::robot_model {
namespace {

TEST(Mirror, RollAndYawJointsChangeSignPitchJointsDoNot) {
  const RobotModel& model = testing::DefaultModel();
  const std::vector<JointMirror> map = JointMirrorMap(model);
  auto expect = [&](const std::string& joint, const std::string& mirror, double sign) {
    const JointMirror& m = map[model.JointIndex(joint)];
    EXPECT_EQ(model.joints()[m.joint].name, mirror) << joint;
    EXPECT_EQ(m.sign, sign) << joint;
  };
  expect("LHipRoll", "RHipRoll", -1);
  expect("RAnkleRoll", "LAnkleRoll", -1);
  expect("LKneePitch", "RKneePitch", 1);
  expect("LHipYawPitch", "RHipYawPitch", 1);  // the right axis is the left's mirror image
  expect("HeadYaw", "HeadYaw", -1);
  expect("HeadPitch", "HeadPitch", 1);
  expect("LElbowYaw", "RElbowYaw", -1);
  expect("LHand", "RHand", 1);  // an opening, 0..1
}

TEST(Mirror, MirroredConfigurationsGiveMirroredSolePoses) {
  const RobotModel& model = testing::DefaultModel();
  const std::vector<JointMirror> map = JointMirrorMap(model);
  Eigen::VectorXd q = model.Pose("stand");
  for (int j = 0; j < q.size(); ++j) q[j] += 0.05 * std::sin(1.7 * j + 0.3);
  q = model.EnforceCoupling(q);
  const Eigen::VectorXd qm = MirrorConfiguration(map, q);
  const std::vector<Eigen::Isometry3d> X = ComputeLinkPoses(model, q);
  const std::vector<Eigen::Isometry3d> Xm = ComputeLinkPoses(model, qm);
  const Eigen::Matrix3d M = Eigen::Vector3d(1, -1, 1).asDiagonal();
  const Eigen::Isometry3d L = FramePose(model, X, model.FrameIndex("LSole")), R = FramePose(model, Xm, model.FrameIndex("RSole"));
  EXPECT_LT((R.translation() - M * L.translation()).norm(), 1e-12);
  EXPECT_LT((R.linear() - M * L.linear() * M).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Mirror, ThePublishedNaoDepartsFromSymmetryOnlyWhereItsDataDo) {
  const std::vector<std::string> asym = MirrorAsymmetries(testing::DefaultModel());
  for (const std::string& a : asym) std::printf("%s\n", a.c_str());
  // The published right ankle pitch limits differ by 0.18 deg; the torso, neck and head have
  // small products of inertia (and nothing else of theirs is off the x-z plane); the IMU sits
  // 6 mm left of the torso's centre (Aldebaran's inertial unit position).
  bool ankle = false;
  for (const std::string& a : asym) {
    ankle |= a.rfind("joint RAnklePitch: limits", 0) == 0;
    const bool known = a.rfind("joint RAnklePitch: limits", 0) == 0 || a.rfind("link Head: inertia", 0) == 0 ||
                       a.rfind("link Neck: inertia", 0) == 0 || a.rfind("link torso: inertia", 0) == 0 || a.rfind("imu: position y", 0) == 0;
    EXPECT_TRUE(known) << a;
  }
  EXPECT_TRUE(ankle);
}

TEST(Mirror, TheMirrorSymmetricModelHasNoAsymmetryAndKeepsTheSourceSide) {
  const RobotModel& model = testing::DefaultModel();
  const RobotModel sym = MirrorSymmetricModel(model, Side::kLeft);
  EXPECT_TRUE(MirrorAsymmetries(sym).empty()) << MirrorAsymmetries(sym).front();
  const int left = model.JointIndex("LAnklePitch"), right = model.JointIndex("RAnklePitch");
  EXPECT_EQ(sym.joints()[left].lower, model.joints()[left].lower);
  EXPECT_EQ(sym.joints()[right].lower, model.joints()[left].lower);
  EXPECT_EQ(sym.joints()[right].upper, model.joints()[left].upper);
  EXPECT_NEAR(sym.total_mass(), model.total_mass(), 1e-12);
  const RobotModel from_right = MirrorSymmetricModel(model, Side::kRight);
  EXPECT_EQ(from_right.joints()[left].upper, model.joints()[right].upper);
}

}  // namespace
}  // namespace kickbench::robot_model
