#include "kickstack/whole_body_balance.h"

#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "robot_model/kinematics.h"
#include "tests/robot_model/test_util.h"

namespace kickbench::kickstack {
namespace {

using robot_model::Side;
using robot_model::testing::DefaultModel;

Eigen::Isometry3d SolePose(double x, double y, double z, double yaw = 0.0) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(x, y, z);
  return X;
}

// Targets over the support sole (160 x 89 mm: x in [-50, 110] mm, the outer edge 50.02 mm and
// the inner one 38.77 mm from the ankle), both supports, CoM heights 245, 255, 262 mm (z_h)
// and four kick-sole poses (on the floor 100 mm beside the support sole, lifted 30 mm, lifted
// and 40 mm forward or back). Inside the region the NAO's legs can reach with the kick sole
// there (x from -45 to +45 mm, y from 12 mm inside the inner edge to 5 mm inside the ankle)
// every target is reached within 0.5 mm, the support sole exactly at S and the kick sole where
// asked, within the joint limits, for the heights 255 and 262 mm. Over the whole sole, every target is either reached or
// flagged (not reachable / clamped): never a silent miss.
TEST(WholeBodyBalance, ReachesComTargetsOverTheSupportSoleWithTheSolesWhereAsked) {
  const robot_model::RobotModel& model = DefaultModel();
  const WholeBodyBalancer balancer(model);
  const Eigen::VectorXd stand = model.Pose("stand");
  const int lh = model.JointIndex("LHipYawPitch");
  const int rh = model.JointIndex("RHipYawPitch");
  double worst_com = 0, worst_support = 0, worst_kick = 0;
  int in_region = 0, region_total = 0, whole = 0, whole_reached = 0, flagged = 0, rotation_steps = 0;
  for (Side support : {Side::kLeft, Side::kRight}) {
    const double s = support == Side::kLeft ? 1.0 : -1.0;  // +y towards the outer edge is s
    const Eigen::Isometry3d kick_poses[] = {
        SolePose(0.0, -s * 0.100, 0.0), SolePose(0.0, -s * 0.100, 0.03),
        SolePose(0.04, -s * 0.100, 0.03), SolePose(-0.04, -s * 0.100, 0.03)};
    for (const Eigen::Isometry3d& X_SK : kick_poses) {
      for (double z : {0.245, 0.255, 0.262}) {
        for (double x = -0.045; x <= 0.1051; x += 0.01) {
          for (double yy = -0.0338; yy <= 0.04501; yy += 0.0077) {
            WholeBodyBalanceRequest request;
            request.support = support;
            request.X_SK = X_SK;
            request.q_upper = stand;
            request.p_SCom = Eigen::Vector3d(x, s * yy, z);
            const WholeBodyBalanceResult r = balancer.Solve(request);
            const bool region = x <= 0.0451 && yy >= -0.0262 && yy <= -0.005 && z >= 0.255;
            const bool reached = r.reachable && r.within_limits && r.com_error < 0.0005 &&
                                 r.support_sole_error < 1e-9 && r.kick_sole_error < 1e-9;
            ++whole;
            region_total += region;
            whole_reached += reached;
            if (!reached) {
              ASSERT_FALSE(region) << x << " " << yy << " " << z << " CoM error " << r.com_error << " reach " << r.reachable << " lim " << r.within_limits << " kick " << r.kick_sole_error << " kick pose " << X_SK.translation().transpose() << " support " << (support == Side::kLeft);
              // A miss is flagged.
              ASSERT_TRUE(!r.reachable || !r.within_limits) << x << " " << yy << " " << z;
              ++flagged;
              continue;
            }
            in_region += region;
            rotation_steps += r.rotation_steps;
            worst_com = std::max(worst_com, r.com_error);
            worst_support = std::max(worst_support, r.support_sole_error);
            worst_kick = std::max(worst_kick, r.kick_sole_error);
            // Independently by forward kinematics, and the shared joint.
            const auto X_TL = robot_model::ComputeLinkPoses(model, r.q);
            const Eigen::Vector3d com = r.X_ST * robot_model::ComputeCenterOfMass(model, X_TL);
            ASSERT_LT((com - request.p_SCom).norm(), 0.0005);
            ASSERT_EQ(r.q[rh], r.q[lh]);
          }
        }
      }
    }
  }
  std::printf("whole-body balance: %d targets in the region all reached; over the whole sole "
              "%d of %d reached, %d flagged; worst CoM error %.3g mm, support sole %.2g m, "
              "kick sole %.2g m, %d rotation corrections\n",
              in_region, whole_reached, whole, flagged, worst_com * 1e3, worst_support,
              worst_kick, rotation_steps);
  EXPECT_EQ(in_region, region_total);
  EXPECT_GT(region_total, 400);
}

// The kick sole's yaw can only be reached as far as the shared HipYawPitch allows: with the
// support leg's priority the support sole is exact and the kick sole's position too, whatever
// yaw is asked for.
TEST(WholeBodyBalance, SupportLegHasPriorityOverTheSharedHipYawPitch) {
  const robot_model::RobotModel& model = DefaultModel();
  const WholeBodyBalancer balancer(model);
  WholeBodyBalanceRequest request;
  request.support = Side::kRight;
  request.q_upper = model.Pose("stand");
  request.X_SK = SolePose(0.02, 0.10, 0.03, 0.3);
  request.p_SCom = Eigen::Vector3d(0.01, 0.0, 0.255);
  const WholeBodyBalanceResult r = balancer.Solve(request);
  EXPECT_LT(r.com_error, 0.0005);
  EXPECT_LT(r.support_sole_error, 1e-9);
  // The support sole is flat (its full pose is reached): torso upright in S was the start.
  const auto X_TL = robot_model::ComputeLinkPoses(model, r.q);
  const Eigen::Isometry3d X_SS =
      r.X_ST * robot_model::FramePose(model, X_TL, balancer.leg(Side::kRight).sole_frame);
  EXPECT_LT((X_SS.linear() - Eigen::Matrix3d::Identity()).norm(), 1e-9);
  std::printf("kick-sole yaw 0.3 rad asked (support right): kick sole position residual %.2f mm, "
              "rotation residual %.4f rad\n", r.kick_sole_error * 1e3, r.kick_sole_rotation_error);
}

// Where translation alone cannot reach the target (the CoM asked too high: the support leg
// stretched, IK at its reach), the torso rotation stage acts and reduces the error compared
// to the same iterations without it.
TEST(WholeBodyBalance, TorsoRotationActsWhenTranslationSaturates) {
  const robot_model::RobotModel& model = DefaultModel();
  WholeBodyBalanceParams no_rotation;
  no_rotation.rotation_iterations = 0;
  const WholeBodyBalancer with(model), without(model, no_rotation);
  WholeBodyBalanceRequest request;
  request.support = Side::kLeft;
  request.q_upper = model.Pose("stand");
  request.X_SK = SolePose(0.0, -0.1, 0.03);
  request.p_SCom = Eigen::Vector3d(0.03, -0.02, 0.30);
  const WholeBodyBalanceResult a = with.Solve(request);
  const WholeBodyBalanceResult b = without.Solve(request);
  std::printf("unreachable height: CoM error %.2f mm with rotation (%d steps), %.2f mm without\n",
              a.com_error * 1e3, a.rotation_steps, b.com_error * 1e3);
  EXPECT_FALSE(b.reachable);
  EXPECT_GT(a.rotation_steps, 0);
  const Eigen::Vector2d ea = (a.p_SCom - request.p_SCom).head<2>();
  const Eigen::Vector2d eb = (b.p_SCom - request.p_SCom).head<2>();
  EXPECT_LT(ea.norm(), eb.norm());
}

TEST(WholeBodyBalance, RejectsBadInput) {
  const robot_model::RobotModel& model = DefaultModel();
  WholeBodyBalanceParams p;
  p.rotation_tolerance_rad = 0;
  EXPECT_THROW(WholeBodyBalancer(model, p), std::invalid_argument);
  const WholeBodyBalancer balancer(model);
  WholeBodyBalanceRequest request;
  request.q_upper = Eigen::VectorXd::Zero(3);
  try {
    balancer.Solve(request);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("q_upper"), std::string::npos);
  }
}

}  // namespace
}  // namespace kickbench::kickstack
