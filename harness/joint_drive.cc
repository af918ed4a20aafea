#include "harness/joint_drive.h"

#include <stdexcept>

namespace kickbench::harness {

std::vector<Eigen::VectorXd> DriveJoints(const robot_model::RobotModel& model, const JointDriveOptions& options,
                                         const std::vector<Eigen::VectorXd>& commands) {
  if (commands.empty()) throw std::invalid_argument("joint drive: no commands");
  WorldConfig config = options.world;
  config.fixed_base = options.suspended;
  config.with_ball = false;
  SimWorld world(model, config, options.seed);
  if (options.suspended) {
    Eigen::Isometry3d X_WT = Eigen::Isometry3d::Identity();
    X_WT.translation().z() = 0.6;
    world.PlaceRobot(X_WT, commands[0]);
  } else {
    world.PlaceRobotStanding(commands[0]);
  }
  for (int k = 0; k < options.settle_cycles; ++k) {
    world.ReadSensors();
    world.StepControlCycle(commands[0]);
  }
  std::vector<Eigen::VectorXd> readings;
  readings.reserve(commands.size());
  for (const Eigen::VectorXd& command : commands) {
    readings.push_back(world.ReadSensors().joint_angles);
    world.StepControlCycle(command);
  }
  return readings;
}

}  // namespace kickbench::harness
