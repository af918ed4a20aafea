// The interface between the simulated (or a real) robot and a 100 Hz motion controller.
//
// Every control cycle the controller gets what the robot's sensors report (never ground
// truth) and returns the joint command of that cycle. Controllers are per trial (not
// shared between threads).
#pragma once

#include <string>

#include <Eigen/Core>

namespace kickbench::kickstack {

struct ControllerInput {
  double time_s = 0.0;
  Eigen::VectorXd joint_angles;   // rad (num_joints), encoders
  double torso_roll = 0.0;        // rad, IMU angle estimate
  double torso_pitch = 0.0;       // rad
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();   // rad/s, torso frame
  Eigen::Vector3d accel = Eigen::Vector3d::Zero();  // m/s^2, specific force, torso frame
};

class Controller {
 public:
  virtual ~Controller() = default;
  // The joint command (num_joints, rad) for this cycle.
  virtual Eigen::VectorXd Step(const ControllerInput& input) = 0;
  // True once the motion has ended (the robot then holds its last command).
  virtual bool Done() const = 0;
  // The current phase, for traces and logs ("weight_shift", "kick", ...).
  virtual std::string Phase() const = 0;
};

// Holds one configuration for ever (a robot standing still).
class HoldPoseController : public Controller {
 public:
  explicit HoldPoseController(Eigen::VectorXd q) : q_(std::move(q)) {}
  Eigen::VectorXd Step(const ControllerInput&) override { return q_; }
  bool Done() const override { return true; }
  std::string Phase() const override { return "hold"; }

 private:
  Eigen::VectorXd q_;
};

}  // namespace kickbench::kickstack
