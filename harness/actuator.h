// The actuator plant of one joint: command delay line and position servo.
//
// Delay: the command issued at control cycle k (time k T, T = 10 ms) becomes the servo's
// target for the physics steps of cycle k + d - 1, i.e. from time (k + d - 1) T on, so the
// encoder sample taken at (k + d) T is the first to show motion: "d cycles from command to
// first measured motion" (d = 3 by default, 30 ms, the paper's Sect. 2.1; some worn joints
// d = 4).
//
// Servo: a position controller commanding a speed, and a motor that follows it:
//   w* = clamp(Kp (q_target - q), -omega_max, omega_max)              (commanded speed)
//   tau_v qdot' = w* - qdot   with |tau| <= tau_max                     (speed lag)
// The lag is integrated implicitly by Bullet's joint-motor constraint: each physics step
// asks for qdot(t + dt) = qdot + f (w* - qdot), f = 1 - exp(-dt / tau_v), with an impulse
// of at most tau_max dt. It is unconditionally stable for light links, no joint is driven
// faster than omega_max, no torque exceeds tau_max, and the position response is PT2-like
// (T = sqrt(tau_v / Kp), D = 1 / (2 T Kp)), as the paper's motor model assumes. The
// reflected rotor inertia (armature) is added to the link about the joint axis.
// Units: rad, rad/s, N m, s.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "robot_model/robot_model.h"

namespace kickbench::harness {

// Per-robot deviations of one joint's actuator from the model (robot-to-robot variation,
// worn joints). Scales multiply the model's values.
struct JointVariation {
  double gain_scale = 1.0;
  double torque_scale = 1.0;
  double velocity_scale = 1.0;
  double armature_scale = 1.0;
  int delay_cycles = 0;  // 0: the model's delay
};

struct ServoParams {
  double position_gain = 0.0;         // 1/s
  double velocity_time_constant = 0.0;  // s
  double torque_limit = 0.0;          // N m
  double velocity_limit = 0.0;        // rad/s
};

// The servo parameters of every joint (num_joints), after variation (may be empty).
std::vector<ServoParams> MakeServoParams(const robot_model::RobotModel& model,
                                         const std::vector<JointVariation>& variation);

// The commanded speed w* of one joint (see above). Pure function.
inline double ServoSpeedCommand(const ServoParams& p, double q_target, double q) {
  const double w = p.position_gain * (q_target - q);
  return w > p.velocity_limit ? p.velocity_limit : (w < -p.velocity_limit ? -p.velocity_limit : w);
}

// A per-joint delay line of whole command vectors.
class CommandDelayLine {
 public:
  // delay_cycles: (num_joints), each >= 1. Filled with `initial` (the pose held before any
  // command).
  CommandDelayLine(const std::vector<int>& delay_cycles, const Eigen::VectorXd& initial);

  // Pushes the command of the current cycle; returns the targets the servos act on during
  // this cycle's physics steps (num_joints).
  const Eigen::VectorXd& Push(const Eigen::VectorXd& command);

  // Resets every slot to `q` (e.g. when the robot is placed).
  void Fill(const Eigen::VectorXd& q);

  // The commands not yet acting on joint j's servo, oldest first (delay_cycles[j] - 1 of
  // them): what a motor model must roll forward to predict the present state.
  std::vector<double> InFlight(int joint) const;

 private:
  std::vector<int> delay_;
  std::vector<Eigen::VectorXd> history_;  // ring buffer, history_[head_] newest
  int head_ = 0;
  Eigen::VectorXd active_;
};

}  // namespace kickbench::harness
