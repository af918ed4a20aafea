#include "kickstack/zmp_estimator.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "robot_model/kinematics.h"
#include "tests/robot_model/test_util.h"

namespace kickbench::kickstack {
namespace {

using robot_model::Side;
using robot_model::testing::DefaultModel;

// The model's view of the stand pose: CoM and torso orientation in the left sole frame.
struct Kinematic {
  Eigen::Vector3d p_SCom;
  Eigen::Matrix3d R_ST;
};
Kinematic KinematicView(const robot_model::RobotModel& model, const Eigen::VectorXd& q,
                        Side support) {
  const auto X_TL = robot_model::ComputeLinkPoses(model, q);
  const Eigen::Isometry3d X_TS = robot_model::FramePose(
      model, X_TL, model.FrameIndex(support == Side::kLeft ? "LSole" : "RSole"));
  return {X_TS.inverse() * robot_model::ComputeCenterOfMass(model, X_TL),
          X_TS.linear().transpose()};
}

// A reading consistent with the model at rest: the IMU's orientation is the model's and the
// accelerometer reads gravity (plus a_S if given) in the torso frame.
ZmpEstimatorInput RestInput(const Eigen::VectorXd& q, const Kinematic& k, Side support,
                            const Eigen::Vector3d& a_S = Eigen::Vector3d::Zero()) {
  ZmpEstimatorInput in;
  in.joint_angles = q;
  in.imu_tilt = RollPitchOf(k.R_ST);
  in.accel_T = k.R_ST.transpose() * (a_S + Eigen::Vector3d(0, 0, kStandardGravity));
  in.support = support;
  return in;
}

TEST(ZmpEstimator, AtRestTheZmpIsTheCenterOfMassProjection) {
  const robot_model::RobotModel& model = DefaultModel();
  Eigen::VectorXd q = model.Pose("stand");
  q[model.JointIndex("LHipRoll")] = 0.05;  // something asymmetric
  q[model.JointIndex("RAnklePitch")] -= 0.1;
  q = model.EnforceCoupling(q);
  for (Side support : {Side::kLeft, Side::kRight}) {
    for (ComOrientation orientation : {ComOrientation::kModel, ComOrientation::kImu}) {
      ZmpEstimatorParams params;
      params.com_orientation = orientation;
      ZmpEstimator estimator(model, params);
      const Kinematic k = KinematicView(model, q, support);
      estimator.Reset(q);
      ZmpEstimate e;
      for (int i = 0; i < 5; ++i) {
        e = estimator.Update(RestInput(q, k, support));
        estimator.RecordCommand(q);
      }
      EXPECT_LT((e.p_SCom - k.p_SCom).norm(), 1e-12);
      EXPECT_LT((e.p_SZmp - k.p_SCom.head<2>()).norm(), 1e-12);
      EXPECT_LT((e.p_SZmpCartTable - k.p_SCom.head<2>()).norm(), 1e-12);
      EXPECT_LT(e.tilt_offset.norm(), 1e-12);
      EXPECT_LT((e.q_predicted - q).norm(), 1e-12);
    }
  }
}

// Gravity is removed with the IMU's orientation: a torso acceleration a_S read through a
// tilted accelerometer gives exactly the cart-table shift -(c_z / g) a_S.
TEST(ZmpEstimator, CartTableShiftFromTheAccelerometer) {
  const robot_model::RobotModel& model = DefaultModel();
  const Eigen::VectorXd q = model.Pose("stand");
  const Kinematic k = KinematicView(model, q, Side::kLeft);
  ZmpEstimatorParams params;
  params.accel_average_cycles = 1;
  ZmpEstimator estimator(model, params);
  estimator.Reset(q);
  const Eigen::Vector3d a_S(0.8, -0.5, 0.3);
  const ZmpEstimate e = estimator.Update(RestInput(q, k, Side::kLeft, a_S));
  EXPECT_LT((e.a_STorso_xy - a_S.head<2>()).norm(), 1e-12);
  const Eigen::Vector2d expected = k.p_SCom.head<2>() - k.p_SCom.z() / kStandardGravity * a_S.head<2>();
  EXPECT_LT((e.p_SZmpCartTable - expected).norm(), 1e-12);
  // 0.8 m/s^2 forward moves the ZMP about 21 mm back.
  EXPECT_NEAR(e.p_SZmpCartTable.x() - k.p_SCom.x(), -0.0214, 0.0005);
}

// The moving average of the accelerometer: a step of a_S after one reading at rest.
TEST(ZmpEstimator, AveragesTheAccelerometer) {
  const robot_model::RobotModel& model = DefaultModel();
  const Eigen::VectorXd q = model.Pose("stand");
  const Kinematic k = KinematicView(model, q, Side::kLeft);
  ZmpEstimator estimator(model);  // default: 4 cycles
  ASSERT_EQ(estimator.params().accel_average_cycles, 4);
  estimator.Reset(q);
  estimator.Update(RestInput(q, k, Side::kLeft));
  const Eigen::Vector3d a_S(1.0, 0.0, 0.0);
  // (Until 4 readings have arrived, the mean of those there are.)
  for (int i = 1; i <= 6; ++i) {
    const ZmpEstimate e = estimator.Update(RestInput(q, k, Side::kLeft, a_S));
    EXPECT_NEAR(e.a_STorso_xy.x(), i < 4 ? i / (i + 1.0) : 1.0, 1e-12) << i;
  }
}

// The tilt augmentation's sign: the IMU measuring the torso 0.1 rad further back (pitch) and
// 0.1 rad further right (roll) than the model expects moves the default estimate 3 mm back
// and 3 mm right (towards the edges it tilts over); the printed gain moves it the other way.
// The plain cart-table estimate does not move. With ComOrientation::kImu the CoM itself
// moves about c_z per rad.
TEST(ZmpEstimator, TiltAugmentationSign) {
  const robot_model::RobotModel& model = DefaultModel();
  const Eigen::VectorXd q = model.Pose("stand");
  const Kinematic k = KinematicView(model, q, Side::kLeft);
  const TorsoTilt gamma = RollPitchOf(k.R_ST);
  TorsoTilt phi = gamma;
  phi.pitch_rad -= 0.1;  // further back
  phi.roll_rad += 0.1;   // further right
  const Eigen::Matrix3d R_imu =
      (Eigen::AngleAxisd(phi.pitch_rad, Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(phi.roll_rad, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  auto run = [&](ZmpEstimatorParams params) {
    ZmpEstimator estimator(model, params);
    estimator.Reset(q);
    ZmpEstimatorInput in;
    in.joint_angles = q;
    in.imu_tilt = phi;
    in.accel_T = R_imu.transpose() * Eigen::Vector3d(0, 0, kStandardGravity);  // at rest
    return estimator.Update(in);
  };
  const ZmpEstimate towards = run(ZmpEstimatorParams{});
  EXPECT_NEAR(towards.p_SZmp.x() - k.p_SCom.x(), -0.003, 1e-9);
  EXPECT_NEAR(towards.p_SZmp.y() - k.p_SCom.y(), -0.003, 1e-9);
  EXPECT_LT((towards.p_SZmpCartTable - k.p_SCom.head<2>()).norm(), 1e-9);
  ZmpEstimatorParams printed;
  printed.tilt_gain_m_per_rad = ReleasedTiltGain();
  const ZmpEstimate away = run(printed);
  EXPECT_NEAR(away.p_SZmp.x() - k.p_SCom.x(), 0.003, 1e-9);
  EXPECT_NEAR(away.p_SZmp.y() - k.p_SCom.y(), 0.003, 1e-9);
  ZmpEstimatorParams imu;
  imu.com_orientation = ComOrientation::kImu;
  imu.tilt_gain_m_per_rad.setZero();
  const ZmpEstimate rotated = run(imu);
  EXPECT_LT(rotated.p_SZmp.x() - k.p_SCom.x(), -0.02);  // about -c_z * 0.1
  EXPECT_LT(rotated.p_SZmp.y() - k.p_SCom.y(), -0.02);
}

// The motor model's prediction: a 0.2 rad knee step sent 2 cycles ago (d = 3: both commands
// in flight, none acting yet) moves the predicted knee towards the command at the command's
// arrival, not at present; the open-loop model follows the commands alone.
TEST(ZmpEstimator, PredictsTheJointsOverTheCommandsInFlight) {
  const robot_model::RobotModel& model = DefaultModel();
  const Eigen::VectorXd q = model.Pose("stand");
  const int knee = model.JointIndex("LKneePitch");
  Eigen::VectorXd u = q;
  u[knee] += 0.2;
  const Kinematic k = KinematicView(model, q, Side::kLeft);
  auto predicted_knee = [&](ZmpEstimatorParams params) {
    ZmpEstimator estimator(model, params);
    estimator.Reset(q);
    estimator.RecordCommand(u);
    estimator.RecordCommand(u);
    return estimator.Update(RestInput(q, k, Side::kLeft)).q_predicted[knee] - q[knee];
  };
  ZmpEstimatorParams present;
  present.horizon = PredictionHorizon::kPresent;
  EXPECT_NEAR(predicted_knee(present), 0.0, 1e-12);
  const double arrival = predicted_knee(ZmpEstimatorParams{});
  EXPECT_GT(arrival, 0.005);
  EXPECT_LT(arrival, 0.2);
  // Against the motor model run by hand: rest, then the two in-flight commands.
  const robot_model::Pt2Parameters p = ZmpEstimatorParams{}.motor[robot_model::LegJoint::kLKneePitch];
  robot_model::Pt2State s{q[knee], 0.0};
  s = robot_model::Pt2Step(p, {}, s, q[knee]);
  s = robot_model::Pt2Step(p, {}, s, u[knee]);
  s = robot_model::Pt2Step(p, {}, s, u[knee]);
  EXPECT_NEAR(arrival, s.position_rad - q[knee], 1e-12);

  // Open loop: measurements after Reset are ignored.
  ZmpEstimatorParams open;
  open.motor_mode = MotorModelMode::kOpenLoop;
  open.horizon = PredictionHorizon::kPresent;
  ZmpEstimator estimator(model, open);
  estimator.Reset(q);
  Eigen::VectorXd wrong = q;
  wrong[knee] -= 0.3;
  const double y = estimator.Update(RestInput(wrong, k, Side::kLeft)).q_predicted[knee];
  EXPECT_NEAR(y, q[knee], 1e-12);
}

TEST(ZmpEstimator, ServoEquivalentMotorModel) {
  const robot_model::RobotModel& model = DefaultModel();
  const ZmpEstimatorParams p = SimulatedRobotZmpEstimatorParams(model);
  const robot_model::Pt2Parameters& knee = p.motor[robot_model::LegJoint::kLKneePitch];
  // Kp 30/s, tau_v 12 ms (docs/harness.md): T = 20 ms, D = 0.833.
  EXPECT_NEAR(knee.time_constant_s, 0.02, 1e-9);
  EXPECT_NEAR(knee.damping, 1.0 / (2 * 0.02 * 30), 1e-9);
  EXPECT_EQ(p.delay_cycles, model.actuation().delay_cycles);
}

TEST(ZmpEstimator, RejectsBadInput) {
  const robot_model::RobotModel& model = DefaultModel();
  ZmpEstimatorParams p;
  p.accel_average_cycles = 0;
  try {
    ZmpEstimator e(model, p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("accel_average_cycles"), std::string::npos);
  }
  p = {};
  p.delay_cycles = 0;
  EXPECT_THROW(ZmpEstimator(model, p), std::invalid_argument);
  ZmpEstimator estimator(model);
  ZmpEstimatorInput in;
  in.joint_angles = Eigen::VectorXd::Zero(5);
  try {
    estimator.Update(in);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("got 5"), std::string::npos);
  }
}

}  // namespace
}  // namespace kickbench::kickstack
