// Tests of kickstack/kmc_kick.h and kickstack/kmc_export.h: the measured origins and the leg,
// arm and head IK reproduce the pose they come from; the file's PID (balanceCOM) drives the
// commanded CoM to its reference; a kick with the other leg is the mirror image; the exported
// reference kick reads back to its trajectories at every control cycle.
#include "kickstack/kmc_kick.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "kickstack/keyframe_kick.h"
#include "kickstack/kmc_export.h"
#include "robot_model/kinematics.h"
#include "robot_model/mirror.h"

namespace kickbench::kickstack {
namespace {

using robot_model::Side;

const std::string kData = std::string(KICKBENCH_SOURCE_DIR) + "/tests/data/kmc/";

const robot_model::RobotModel& Model() {
  static const robot_model::RobotModel model = robot_model::LoadRobotModel(robot_model::DefaultSidecarPath());
  return model;
}

std::string V3(const Eigen::Vector3d& v) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "{x = %.17g; y = %.17g; z = %.17g;}", v.x(), v.y(), v.z());
  return buf;
}
std::string V2(const Eigen::Vector3d& v) {
  char buf[120];
  std::snprintf(buf, sizeof buf, "{x = %.17g; y = %.17g;}", v.x(), v.y());
  return buf;
}

// One phase of `duration_ms` that keeps every channel at `hold` (file units) with the CoM
// reference `com` and the given gains.
std::string HoldingFile(const KmcOrigins& hold, const Eigen::Vector3d& com, int duration_ms, double kp, double ki) {
  std::string s = "footOrigin = {x = 0; y = 50; z = -230;}; footRotOrigin = {x = 0; y = 0; z = 0;};\n"
                  "armOrigin = {x = 0; y = 113; z = 80;}; handRotOrigin = {x = 0; y = 0; z = 0;};\n"
                  "comOrigin = {x = 0; y = 0;}; headOrigin = {x = 0; y = 0;};\n";
  char gains[200];
  std::snprintf(gains, sizeof gains, "kpx = %g; kix = %g; kdx = 0; kpy = %g; kiy = %g; kdy = 0;\n", kp, ki, kp, ki);
  s += gains;
  s += "loop = false; ignoreHead = false; standLeft = true;\nphaseParameters = [ { duration = " + std::to_string(duration_ms) +
       ";\n";
  for (int c = 0; c < kNumKmcChannels; ++c) {
    const Eigen::Vector3d v = c == static_cast<int>(KmcChannel::kCom) ? com : hold[c];
    const auto f = c >= kNumKmcLimbs ? V2 : V3;
    s += std::string(KmcChannelKey(static_cast<KmcChannel>(c))) + "1 = " + f(v) + ";\n";
    s += std::string(KmcChannelKey(static_cast<KmcChannel>(c))) + "2 = " + f(v) + ";\n";
  }
  return s + "odometryOffset = {x = 0; y = 0; z = 0;}; } ];\n";
}

// Runs a controller kinematically: every measurement is the previous command.
std::vector<Eigen::VectorXd> RunKinematically(Controller& c, const Eigen::VectorXd& q0, int max_cycles) {
  ControllerInput in;
  in.joint_angles = q0;
  in.accel = Eigen::Vector3d(0, 0, 9.81);
  std::vector<Eigen::VectorXd> commands;
  for (int k = 0; k < max_cycles && !c.Done(); ++k) {
    commands.push_back(c.Step(in));
    in.joint_angles = commands.back();
    in.time_s += 0.01;
  }
  return commands;
}

TEST(KmcKickTest, MeasuredOriginsReproduceThePose) {
  const auto res = KmcKickResources::Create(Model(), LoadKmc(kData + "every_feature.kmc"));
  Eigen::VectorXd q = Model().Pose("stand");
  // Off the symmetric stand: arms and legs moved a little (HipYawPitch stays 0).
  // (Sole orientations the file can state: pitch then roll, Ry Rx, so the legs' roll only at
  // the ankle.)
  for (const char* name : {"LShoulderPitch", "RShoulderRoll", "LElbowYaw", "RElbowRoll", "LKneePitch", "RAnklePitch",
                           "LAnkleRoll", "HeadYaw"}) {
    q[Model().JointIndex(name)] += 0.1;
  }
  q = Model().ClampToLimits(q);
  const KmcOrigins o = MeasuredKmcOrigins(Model(), q);
  const Eigen::VectorXd back = KmcJointCommand(*res, o, Eigen::Vector2d::Zero(), Model().Pose("stand"), q);
  for (int j = 0; j < q.size(); ++j) {
    const std::string& name = Model().joints()[j].name;
    if (name.find("Wrist") != std::string::npos || name.find("Hand") != std::string::npos) continue;  // not driven
    EXPECT_NEAR(back[j], q[j], 1e-6) << name;
  }
}

// Rule "the file's PID on the commanded posture" (balanceCOM), one cycle in closed form: the
// CoM of the posture with the last offsets (0 at the start) in H, turned into the support sole
// (the right one at the start, toLeftSupport = false), against the reference; the offsets
// o = atan2(b, h) and the legs solved again with them. The CoM and frames are recomputed here
// from the model's FK, not through the controller's code.
TEST(KmcKickTest, FilePidOffsetsOfTheFirstCycle) {
  const robot_model::RobotModel& model = Model();
  const Eigen::VectorXd stand = model.Pose("stand");
  const KmcOrigins hold = MeasuredKmcOrigins(model, stand);
  const Eigen::Vector3d com_ref(14, 3, 0);
  const double kp = 0.3, ki = 0.04;
  const KmcMotion m = ParseKmc(HoldingFile(hold, com_ref, 3000, kp, ki), "hold.kmc");
  KmcKickParams params;
  params.settle_duration_s = 0.0;
  const auto res = KmcKickResources::Create(model, m, params);
  KmcKick kick(res, Side::kRight);
  ControllerInput in;
  in.joint_angles = stand;
  const Eigen::VectorXd command = kick.Step(in);  // no settle: the first cycle is phase 0 at u = 0
  const Eigen::VectorXd q1 = KmcJointCommand(*res, hold, Eigen::Vector2d::Zero(), stand, stand);
  const auto X = robot_model::ComputeLinkPoses(model, q1);
  const Eigen::Vector3d p_THipMid = 0.5 * (robot_model::GetLegGeometry(model, Side::kLeft).p_THip +
                                           robot_model::GetLegGeometry(model, Side::kRight).p_THip);
  const Eigen::Vector3d c_H = (robot_model::ComputeCenterOfMass(model, q1) - p_THipMid) * 1000;
  const Eigen::Matrix3d R = robot_model::FramePose(model, X, model.FrameIndex("RSole")).linear();
  // At u = 0 of phase 0 the CoM reference is the engine's origin (0, 0), not the file's comTra.
  const Eigen::Vector3d ref(0, 0, hold[static_cast<int>(KmcChannel::kLeftFootTra)].z());
  const Eigen::Vector3d e = R.transpose() * c_H - ref;
  const double h = c_H.z() - ref.z();
  const Eigen::Vector2d o(std::atan2(-(kp * e.y() + ki * e.y()), h), std::atan2(kp * e.x() + ki * e.x(), h));
  EXPECT_GT(o.norm(), 0.005);  // the stand's CoM is ~7 mm ahead of the hip middle
  const Eigen::VectorXd expected = KmcJointCommand(*res, hold, o, stand, q1);
  EXPECT_LT((command - expected).cwiseAbs().maxCoeff(), 1e-9);
  // A pitch offset alone turns both hip pitches by it and nothing else in the legs.
  const Eigen::VectorXd pitched = KmcJointCommand(*res, hold, Eigen::Vector2d(0, 0.05), stand, q1);
  for (Side side : {Side::kLeft, Side::kRight}) {
    const robot_model::LegGeometry leg = robot_model::GetLegGeometry(model, side);
    for (int j = 0; j < 6; ++j) {
      EXPECT_NEAR(pitched[leg.joint_index[j]] - q1[leg.joint_index[j]], j == 2 ? 0.05 : 0.0, 1e-9) << j;
    }
  }
}

// Rule "autoComTra": constant feet in left support: the first cycle's reference is the left
// sole + 30 mm forward (y clamped to <= 0); the next cycle locks the support leg and takes the
// whole-mm mean of the references with y + 10.
TEST(KmcKickTest, AutoComReferenceFollowsTheReleasesRules) {
  const Eigen::VectorXd stand = Model().Pose("stand");
  KmcOrigins hold = KmcChannelValues(Model(), stand, Side::kLeft);
  hold[static_cast<int>(KmcChannel::kLeftFootTra)] = Eigen::Vector3d(0.4, -5.3, -230);
  hold[static_cast<int>(KmcChannel::kRightFootTra)] = Eigen::Vector3d(0, -100, -200);
  std::string text = HoldingFile(hold, Eigen::Vector3d::Zero(), 1000, 0.3, 0.04);
  text.replace(text.find("loop = false;"), 13, "loop = false; autoComTra = true; preview = 20;");
  const KmcMotion m = ParseKmc(text, "auto.kmc");
  ASSERT_TRUE(m.auto_com_tra);
  const KmcTrajectory t(m, hold);
  KmcAutoComReference a(m, t, hold);
  const Eigen::Vector3d l = hold[static_cast<int>(KmcChannel::kLeftFootTra)];
  const Eigen::Vector3d r = hold[static_cast<int>(KmcChannel::kRightFootTra)];
  EXPECT_LT((a.Update(0, 0, 0.01, l, r) - Eigen::Vector3d(30.4, -5.3, -230)).norm(), 1e-12);
  EXPECT_LT((a.Update(0, 10, 0.01, l, r) - Eigen::Vector3d(30, -5 + 10, -230)).norm(), 1e-12);
  // Double support (feet symmetric): (r.x + 30, 0, r.z).
  KmcOrigins both = hold;
  both[static_cast<int>(KmcChannel::kLeftFootTra)] = Eigen::Vector3d(3, 50, -230);
  both[static_cast<int>(KmcChannel::kRightFootTra)] = Eigen::Vector3d(3, -50, -225);
  std::string text2 = HoldingFile(both, Eigen::Vector3d::Zero(), 1000, 0.3, 0.04);
  text2.replace(text2.find("loop = false;"), 13, "loop = false; autoComTra = true; preview = 20;");
  const KmcMotion m2 = ParseKmc(text2, "auto2.kmc");
  const KmcTrajectory t2(m2, both);
  KmcAutoComReference d(m2, t2, both);
  EXPECT_LT((d.Update(0, 0, 0.01, both[0], both[2]) - Eigen::Vector3d(33, 0, -225)).norm(), 1e-12);
}

// Rule "mirroring": on a mirror-symmetric robot, the file kicked with the other leg gives the
// mirror image of every command.
TEST(KmcKickTest, OtherLegIsTheMirrorImage) {
  const robot_model::RobotModel sym = robot_model::MirrorSymmetricModel(Model());
  const auto map = robot_model::JointMirrorMap(sym);
  KmcKickParams params;
  params.settle_duration_s = 0.0;
  const auto res = KmcKickResources::Create(sym, LoadKmc(kData + "every_feature.kmc"), params);
  KmcKick own(res, Side::kLeft), other(res, Side::kRight);
  ASSERT_FALSE(own.mirrored());
  ASSERT_TRUE(other.mirrored());
  const Eigen::VectorXd stand = sym.Pose("stand");
  const auto a = RunKinematically(own, stand, 400);
  const auto b = RunKinematically(other, robot_model::MirrorConfiguration(map, stand), 400);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GT(a.size(), 200u);
  double worst = 0;
  for (size_t k = 0; k < a.size(); ++k) {
    worst = std::max(worst, (robot_model::MirrorConfiguration(map, a[k]) - b[k]).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-6);
}

// Acceptance: the reference kick exported and read back gives the same foot, CoM and arm (and
// head) trajectories to 1e-9 (mm or rad) at every control cycle.
TEST(KmcExportTest, ReferenceKickReadsBackAtEveryControlCycle) {
  const auto resources = KickEngineResources::Create(Model(), LoadKeyframeKick(DefaultKeyframeKickPath()));
  for (Side leg : {Side::kLeft, Side::kRight}) {
    const ReferenceKickSamples s = SampleReferenceKick(resources, leg);
    ASSERT_GT(s.values.size(), 200u);
    const KmcMotion back = ParseKmc(WriteKmc(ReferenceKickAsKmc(s, "reference_kick")), "reference_kick.kmc");
    EXPECT_EQ(back.phases.size() + 1, s.values.size());
    EXPECT_EQ(back.KicksWithLeftFoot(), leg == Side::kLeft);
    const KmcTrajectory t(back, s.values.front());
    KmcPhaseClock clock(t, KmcPhaseClock::Mode::kContinuous, s.dt_s);
    double worst = 0;
    for (size_t n = 0; n < s.values.size(); ++n) {
      ASSERT_TRUE(clock.Next());
      for (int c = 0; c < kNumKmcChannels; ++c) {
        const auto ch = static_cast<KmcChannel>(c);
        worst = std::max(worst, (t.AtTime(ch, n * s.dt_s).position - s.values[n][c]).cwiseAbs().maxCoeff());
        worst = std::max(worst, (t.At(ch, clock.phase(), clock.fraction()).position - s.values[n][c]).cwiseAbs().maxCoeff());
      }
    }
    EXPECT_LT(worst, 1e-9) << robot_model::SideName(leg);
    EXPECT_FALSE(clock.Next());
    // The kick foot really moves (the channels are not trivially constant).
    const int kick = static_cast<int>(leg == Side::kLeft ? KmcChannel::kLeftFootTra : KmcChannel::kRightFootTra);
    double lift = 0;
    for (const KmcOrigins& v : s.values) lift = std::max(lift, v[kick].z() - s.values.front()[kick].z());
    EXPECT_GT(lift, 30.0);
  }
}

}  // namespace
}  // namespace kickbench::kickstack
