// The ZMP estimator of paper section 3: the PT2 motor model's prediction of the joint state,
// forward kinematics for the centre of mass, the IMU's torso acceleration in place of the CoM
// acceleration, and the tilt augmentation. docs/balance.md, "ZMP estimator".
//
// Per control cycle k (sensor reading at t_k = k dt, then the command u(k) is sent):
//
//  1. Joint state (robot_model/pt2_motor_model.h). The command of cycle j acts on the servos
//     from cycle j + d - 1 on (d = model.actuation().delay_cycles, 3 = 30 ms; harness/
//     actuator.h), so during cycle k - 1 the servo target was u(k - d) and the commands
//     u(k - d + 1) .. u(k - 1) are in flight. kReinitialiseEachCycle (default): the leg joints'
//     PT2 models are re-initialised from q(k - 1), q(k) and u(k - d) (model-consistent
//     velocity) and run over the d - 1 in-flight commands; kOpenLoop (the paper's wording:
//     initialised from the sensors at Reset, then never updated from them) runs the model on
//     the commands alone. Horizon kCommandArrival (default): the state when the newest command
//     u(k - 1) reaches the servos, t_k + (d - 1) dt, "where the motor will be when the command
//     reaches it" (paper section 2); kPresent: the state at t_k (no in-flight roll). Head and
//     arm joints are not modelled: their newest command is taken as reached.
//  2. CoM by forward kinematics of the predicted q, in the support-sole frame S (origin at the
//     sole point under the ankle, x forward, y left, z up). kModel (default, the paper): the
//     support foot is flat on the floor, so S is the kinematic sole frame and the torso
//     orientation in S is the model's, gamma = R_ST = R_TS^T. kImu: S is taken horizontal, the
//     torso's roll and pitch are the IMU's phi (the yaw stays the model's); tilting the robot
//     over a sole edge then moves the CoM itself (about c_z per rad), see docs/balance.md.
//  3. Torso acceleration o'' from the accelerometer's specific force f_T (torso frame):
//     a_S = R_ST(phi) f_T - (0, 0, g), with the IMU's roll and pitch (gravity removed with the
//     measured orientation: with the model's, a tilt would leak g dTheta into a_S), averaged
//     over the last `accel_average_cycles` readings (noise 0.1 m/s^2 is 2.7 mm of ZMP).
//  4. zmp_cart_table = c_xy - (c_z / g) o''_xy (paper eq. 4 with o'' for c''), and
//     zmp = c'_xy - (c_z / g) o''_xy with c'_xy = c_xy + P (gamma - phi) (paper eq. 5):
//       c_x' = c_x + P_x (pitch_model - pitch_imu),  c_y' = c_y + P_y (roll_model - roll_imu).
//     Default P = kTowardsTiltGain = (-0.030, +0.030) m/rad: the sign that moves the estimate
//     TOWARDS the edge the robot tips over, with our angles (right-handed about S: pitch > 0
//     leaning forward, roll > 0 leaning right), determined in the simulation by tilting the
//     robot over its heels and over a sole's outer edge, by a hand as in the paper's Fig. 3a
//     and tipping freely (tests/harness/zmp_estimator_test.cc: the IMU then measures more
//     tilt than the foot-flat model). It is the negative of the paper's printed P =
//     (30, -30) in this form, i.e. c_x' = c_x + 30 (pitch_imu - pitch_model), c_y' = c_y -
//     30 (roll_imu - roll_model) in mm, where the reference prints c_x - 30 (...) and
//     c_y + 30 (...): the printed signs belong to a convention with the opposite angle (or
//     difference) sign. ReleasedTiltGain() (kickstack/zmp.h) gives the printed one.
//
// Units: SI (m, rad, m/s^2). Frames: T torso, S support sole. One estimator per trial (it
// keeps the command history and filter state); not thread-safe, distinct estimators are
// independent. The RobotModel must outlive the estimator.
#pragma once

#include <deque>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "kickstack/zmp.h"
#include "robot_model/leg_ik.h"
#include "robot_model/pt2_motor_model.h"
#include "robot_model/robot_model.h"

namespace kickbench::kickstack {

// P moving the augmented estimate towards the edge the robot tilts over (see above), m/rad.
inline Eigen::Vector2d TowardsTiltGain() { return -ReleasedTiltGain(); }

enum class MotorModelMode { kReinitialiseEachCycle, kOpenLoop };
enum class PredictionHorizon { kCommandArrival, kPresent };
enum class ComOrientation { kModel, kImu };

struct ZmpEstimatorParams {
  robot_model::LegPt2Parameters motor = robot_model::ReleasedLegPt2Parameters();
  robot_model::Pt2Discretisation discretisation;  // the scheme `motor` belongs to
  MotorModelMode motor_mode = MotorModelMode::kReinitialiseEachCycle;
  PredictionHorizon horizon = PredictionHorizon::kCommandArrival;
  ComOrientation com_orientation = ComOrientation::kModel;
  int delay_cycles = 3;            // command to first measured motion (model.actuation())
  int accel_average_cycles = 4;    // moving average of a_S, >= 1
  Eigen::Vector2d tilt_gain_m_per_rad = TowardsTiltGain();  // P
  double gravity_mps2 = kStandardGravity;
};

// The PT2 parameters equivalent to the servo model of the RobotModel's actuators (harness/
// actuator.h: speed command Kp (q* - q), speed lag tau_v): T = sqrt(tau_v / Kp),
// D = 1 / (2 T Kp), Vmax = the actuator's velocity limit, K = 1. With them and
// `SimulatedServoDiscretisation()` (10 Euler sub-steps, symmetric limit) the motor model
// matches the simulated robot's joints.
robot_model::LegPt2Parameters Pt2ParametersOfModelServos(const robot_model::RobotModel& model);
robot_model::Pt2Discretisation SimulatedServoDiscretisation();
// ZmpEstimatorParams for the simulated robot: the servo-equivalent PT2 model and the model's
// delay.
ZmpEstimatorParams SimulatedRobotZmpEstimatorParams(const robot_model::RobotModel& model);

// One cycle's sensor input.
struct ZmpEstimatorInput {
  Eigen::VectorXd joint_angles;   // measured q(k), rad (num_joints)
  TorsoTilt imu_tilt;             // phi: the IMU's torso roll and pitch, rad
  Eigen::Vector3d accel_T = Eigen::Vector3d::Zero();  // specific force, torso frame, m/s^2
                                                      // (+g up at rest)
  robot_model::Side support = robot_model::Side::kLeft;
};

struct ZmpEstimate {
  Eigen::Vector2d p_SZmp = Eigen::Vector2d::Zero();           // tilt-augmented (eq. 5), m
  Eigen::Vector2d p_SZmpCartTable = Eigen::Vector2d::Zero();  // plain cart-table (eq. 4), m
  Eigen::Vector3d p_SCom = Eigen::Vector3d::Zero();           // CoM of the predicted q, m
  Eigen::Vector2d p_SComAugmented = Eigen::Vector2d::Zero();  // c' (eq. 5), m
  Eigen::Vector2d tilt_offset = Eigen::Vector2d::Zero();      // P (gamma - phi), m
  Eigen::Vector2d a_STorso_xy = Eigen::Vector2d::Zero();      // filtered o''_xy, m/s^2
  TorsoTilt model_tilt;     // gamma: torso roll/pitch in S of the predicted q, foot flat
  TorsoTilt measured_tilt;  // phi
  Eigen::VectorXd q_predicted;  // (num_joints), rad; each leg its own HipYawPitch
  Eigen::Isometry3d X_ST = Eigen::Isometry3d::Identity();  // torso in S (kModel or kImu)
};

class ZmpEstimator {
 public:
  // Throws std::invalid_argument for invalid parameters (naming the field).
  ZmpEstimator(const robot_model::RobotModel& model, ZmpEstimatorParams params = {});

  // Starts from rest: q_measured (num_joints) is the present state and every command in the
  // history (the ones in flight) is `q_commanded` (defaults to q_measured). Clears the filter.
  void Reset(const Eigen::VectorXd& q_measured);
  void Reset(const Eigen::VectorXd& q_measured, const Eigen::VectorXd& q_commanded);

  // The estimate of cycle k from its sensor reading. Call RecordCommand(u(k)) after sending
  // the cycle's command. Throws std::invalid_argument for wrong sizes. Reset is implied on
  // the first call if it was never called (with the measured angles).
  ZmpEstimate Update(const ZmpEstimatorInput& input);

  // The command u(k) sent this cycle (num_joints, rad).
  void RecordCommand(const Eigen::VectorXd& command);

  const ZmpEstimatorParams& params() const { return params_; }

 private:
  Eigen::VectorXd PredictJoints(const Eigen::VectorXd& q_measured);

  const robot_model::RobotModel& model_;
  ZmpEstimatorParams params_;
  std::vector<int> leg_joint_index_;   // (12) model joint index per LegJoint
  int support_frame_[2] = {-1, -1};    // sole frame of the left, right leg
  bool initialised_ = false;
  Eigen::VectorXd previous_measured_;
  std::deque<Eigen::VectorXd> commands_;  // u(k - d) .. u(k - 1), oldest first (d entries)
  robot_model::LegJointStates open_loop_state_;  // kOpenLoop: model state at t_k
  std::deque<Eigen::Vector2d> accel_history_;
};

// Roll and pitch (rad) of a rotation in the z-y-x convention R = Rz(yaw) Ry(pitch) Rx(roll).
TorsoTilt RollPitchOf(const Eigen::Matrix3d& R);

}  // namespace kickbench::kickstack
