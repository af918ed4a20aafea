// Shared helpers of the robot_model tests.
#pragma once

#include <random>

#include <Eigen/Core>

#include "robot_model/robot_model.h"

namespace kickbench::robot_model::testing {

inline const RobotModel& DefaultModel() {
  static const RobotModel model = LoadRobotModel(DefaultSidecarPath());
  return model;
}

// A configuration drawn uniformly within the joint limits (coupling enforced).
inline Eigen::VectorXd RandomConfiguration(const RobotModel& model, std::mt19937_64& rng) {
  Eigen::VectorXd q(model.num_joints());
  for (int j = 0; j < model.num_joints(); ++j) {
    std::uniform_real_distribution<double> u(model.joints()[j].lower, model.joints()[j].upper);
    q[j] = u(rng);
  }
  return model.EnforceCoupling(q);
}

}  // namespace kickbench::robot_model::testing
