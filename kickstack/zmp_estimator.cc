#include "kickstack/zmp_estimator.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "robot_model/kinematics.h"

namespace kickbench::kickstack {

using robot_model::kNumLegJoints;
using robot_model::LegJointVector;
using robot_model::LegPt2Parameters;
using robot_model::RobotModel;

TorsoTilt RollPitchOf(const Eigen::Matrix3d& R) {
  TorsoTilt t;
  const Eigen::Vector2d rp = robot_model::RollPitch(R);
  t.roll_rad = rp.x();
  t.pitch_rad = rp.y();
  return t;
}

LegPt2Parameters Pt2ParametersOfModelServos(const RobotModel& model) {
  LegPt2Parameters p;
  for (int i = 0; i < kNumLegJoints; ++i) {
    const auto name = std::string(robot_model::kLegJointNames[i]);
    const robot_model::ActuatorParams& a = model.joints()[model.JointIndex(name)].actuator;
    if (!(a.position_gain > 0) || !(a.velocity_time_constant > 0) || !(a.velocity_limit > 0)) {
      throw std::invalid_argument("Pt2ParametersOfModelServos: joint " + name +
                                  " has no servo parameters (position gain, speed lag, "
                                  "velocity limit must be > 0)");
    }
    robot_model::Pt2Parameters& j = p.joints[i];
    j.time_constant_s = std::sqrt(a.velocity_time_constant / a.position_gain);
    j.damping = 1.0 / (2.0 * j.time_constant_s * a.position_gain);
    j.max_velocity_rad_s = a.velocity_limit;
    j.gain = 1.0;
  }
  return p;
}

robot_model::Pt2Discretisation SimulatedServoDiscretisation() {
  robot_model::Pt2Discretisation d;
  d.period_s = 0.01;
  d.substeps = 10;
  d.velocity_limit = robot_model::VelocityLimit::kSymmetric;
  return d;
}

ZmpEstimatorParams SimulatedRobotZmpEstimatorParams(const RobotModel& model) {
  ZmpEstimatorParams p;
  p.motor = Pt2ParametersOfModelServos(model);
  p.discretisation = SimulatedServoDiscretisation();
  p.discretisation.period_s = model.actuation().control_period;
  p.delay_cycles = model.actuation().delay_cycles;
  return p;
}

ZmpEstimator::ZmpEstimator(const RobotModel& model, ZmpEstimatorParams params)
    : model_(model), params_(std::move(params)) {
  for (int i = 0; i < kNumLegJoints; ++i) {
    robot_model::ValidatePt2Parameters(
        params_.motor.joints[i],
        "ZmpEstimatorParams.motor." + std::string(robot_model::kLegJointNames[i]));
  }
  robot_model::ValidatePt2Discretisation(params_.discretisation,
                                         "ZmpEstimatorParams.discretisation");
  if (params_.delay_cycles < 1) {
    throw std::invalid_argument("ZmpEstimatorParams.delay_cycles: expected >= 1, got " +
                                std::to_string(params_.delay_cycles));
  }
  if (params_.accel_average_cycles < 1) {
    throw std::invalid_argument("ZmpEstimatorParams.accel_average_cycles: expected >= 1, got " +
                                std::to_string(params_.accel_average_cycles));
  }
  if (!(params_.gravity_mps2 > 0)) {
    throw std::invalid_argument("ZmpEstimatorParams.gravity_mps2: expected > 0, got " +
                                std::to_string(params_.gravity_mps2));
  }
  if (!params_.tilt_gain_m_per_rad.allFinite()) {
    throw std::invalid_argument("ZmpEstimatorParams.tilt_gain_m_per_rad: expected finite values");
  }
  leg_joint_index_.resize(kNumLegJoints);
  for (int i = 0; i < kNumLegJoints; ++i) {
    leg_joint_index_[i] = model_.JointIndex(std::string(robot_model::kLegJointNames[i]));
  }
  support_frame_[0] = model_.FrameIndex("LSole");
  support_frame_[1] = model_.FrameIndex("RSole");
}

void ZmpEstimator::Reset(const Eigen::VectorXd& q_measured) { Reset(q_measured, q_measured); }

void ZmpEstimator::Reset(const Eigen::VectorXd& q_measured, const Eigen::VectorXd& q_commanded) {
  const int n = model_.num_joints();
  if (q_measured.size() != n || q_commanded.size() != n) {
    throw std::invalid_argument("ZmpEstimator::Reset: expected " + std::to_string(n) +
                                " joint angles, got " + std::to_string(q_measured.size()) +
                                " measured and " + std::to_string(q_commanded.size()) +
                                " commanded");
  }
  previous_measured_ = q_measured;
  commands_.assign(params_.delay_cycles, q_commanded);
  open_loop_state_ = {};
  for (int i = 0; i < kNumLegJoints; ++i) {
    open_loop_state_.position_rad[i] = q_measured[leg_joint_index_[i]];
  }
  accel_history_.clear();
  initialised_ = true;
}

void ZmpEstimator::RecordCommand(const Eigen::VectorXd& command) {
  if (command.size() != model_.num_joints()) {
    throw std::invalid_argument("ZmpEstimator::RecordCommand: expected " +
                                std::to_string(model_.num_joints()) + " joint angles, got " +
                                std::to_string(command.size()));
  }
  if (!initialised_) Reset(command);
  commands_.push_back(command);
  while (static_cast<int>(commands_.size()) > params_.delay_cycles) commands_.pop_front();
}

Eigen::VectorXd ZmpEstimator::PredictJoints(const Eigen::VectorXd& q_measured) {
  // commands_[0] = u(k - d): the servo target of the cycle that ended at t_k; the rest are
  // in flight, oldest first.
  const int d = params_.delay_cycles;
  const int used = params_.horizon == PredictionHorizon::kCommandArrival ? d : 1;
  auto leg = [&](const Eigen::VectorXd& q) {
    LegJointVector v;
    for (int i = 0; i < kNumLegJoints; ++i) v[i] = q[leg_joint_index_[i]];
    return v;
  };
  std::vector<LegJointVector> leg_commands;
  leg_commands.reserve(used);
  for (int c = 0; c < used; ++c) leg_commands.push_back(leg(commands_[c]));

  LegJointVector predicted;
  if (params_.motor_mode == MotorModelMode::kReinitialiseEachCycle) {
    const robot_model::LegJointStates s = robot_model::PredictLegJointStates(
        params_.motor, params_.discretisation, leg(previous_measured_), leg(q_measured),
        leg_commands);
    predicted = s.position_rad;
  } else {
    // The model's own state at t_k: one cycle on u(k - d), then the in-flight ones on a copy.
    for (int i = 0; i < kNumLegJoints; ++i) {
      robot_model::Pt2State s{open_loop_state_.position_rad[i],
                              open_loop_state_.velocity_rad_s[i]};
      s = robot_model::Pt2Step(params_.motor.joints[i], params_.discretisation, s,
                               leg_commands[0][i]);
      open_loop_state_.position_rad[i] = s.position_rad;
      open_loop_state_.velocity_rad_s[i] = s.velocity_rad_s;
      for (int c = 1; c < used; ++c) {
        s = robot_model::Pt2Step(params_.motor.joints[i], params_.discretisation, s,
                                 leg_commands[c][i]);
      }
      predicted[i] = s.position_rad;
    }
  }
  // Head and arms: the newest command is taken as reached (not modelled). Each leg keeps its
  // own HipYawPitch: the two joints share one motor but not their load, and on the simulated
  // robot they deflect differently (enforcing the coupling here put the left joint's angle
  // into the right leg's chain, so a right-leg support was estimated with the kick leg's
  // joint: docs/kick_engine.md, "The right-leg asymmetry").
  Eigen::VectorXd q = commands_.back();
  for (int i = 0; i < kNumLegJoints; ++i) q[leg_joint_index_[i]] = predicted[i];
  return q;
}

ZmpEstimate ZmpEstimator::Update(const ZmpEstimatorInput& input) {
  const int n = model_.num_joints();
  if (input.joint_angles.size() != n) {
    throw std::invalid_argument("ZmpEstimator::Update: expected " + std::to_string(n) +
                                " joint angles, got " + std::to_string(input.joint_angles.size()));
  }
  if (!initialised_) Reset(input.joint_angles);

  ZmpEstimate e;
  e.q_predicted = PredictJoints(input.joint_angles);
  previous_measured_ = input.joint_angles;

  // Kinematics: CoM and support sole in T, then in S.
  const std::vector<Eigen::Isometry3d> X_TL = robot_model::ComputeLinkPoses(model_, e.q_predicted);
  const Eigen::Vector3d p_TCom = robot_model::ComputeCenterOfMass(model_, X_TL);
  const int frame = support_frame_[input.support == robot_model::Side::kLeft ? 0 : 1];
  const Eigen::Isometry3d X_TS = robot_model::FramePose(model_, X_TL, frame);
  const Eigen::Isometry3d X_ST_model = X_TS.inverse();
  e.model_tilt = RollPitchOf(X_ST_model.linear());
  e.measured_tilt = input.imu_tilt;

  // The torso orientation with the IMU's roll and pitch and the model's yaw.
  const Eigen::Matrix3d& R_model = X_ST_model.linear();
  const double yaw = std::atan2(R_model(1, 0), R_model(0, 0));
  const Eigen::Matrix3d R_ST_imu =
      (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
       Eigen::AngleAxisd(input.imu_tilt.pitch_rad, Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(input.imu_tilt.roll_rad, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();

  if (params_.com_orientation == ComOrientation::kModel) {
    e.X_ST = X_ST_model;
  } else {
    // Horizontal S at the sole point: the torso-to-sole vector rotated with phi.
    e.X_ST.linear() = R_ST_imu;
    e.X_ST.translation() = -R_ST_imu * X_TS.translation();
  }
  e.p_SCom = e.X_ST * p_TCom;

  // Torso acceleration, gravity removed with the measured orientation, averaged.
  const Eigen::Vector3d a_S =
      R_ST_imu * input.accel_T - Eigen::Vector3d(0.0, 0.0, params_.gravity_mps2);
  accel_history_.push_back(a_S.head<2>());
  while (static_cast<int>(accel_history_.size()) > params_.accel_average_cycles) {
    accel_history_.pop_front();
  }
  e.a_STorso_xy.setZero();
  for (const Eigen::Vector2d& a : accel_history_) e.a_STorso_xy += a;
  e.a_STorso_xy /= static_cast<double>(accel_history_.size());

  e.tilt_offset = TiltComOffset(e.model_tilt, e.measured_tilt, params_.tilt_gain_m_per_rad);
  e.p_SComAugmented = e.p_SCom.head<2>() + e.tilt_offset;
  e.p_SZmpCartTable = CartTableZmp(e.p_SCom, e.a_STorso_xy, params_.gravity_mps2);
  e.p_SZmp = TiltAugmentedZmp(e.p_SCom, e.a_STorso_xy, e.model_tilt, e.measured_tilt,
                              params_.tilt_gain_m_per_rad, params_.gravity_mps2);
  return e;
}

}  // namespace kickbench::kickstack
