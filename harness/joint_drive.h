// The simulated robot driven by a given sequence of joint commands, with no controller: what
// a joint log's replay (`kickbench replay joints`) and a synthetic log (`kickbench synth
// joints`) run. Suspended: the torso held at 0.6 m, the legs free (the paper's step-response
// rig); standing: on the floor, nothing holding it.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "harness/world.h"
#include "robot_model/robot_model.h"

namespace kickbench::harness {

struct JointDriveOptions {
  bool suspended = true;
  WorldConfig world;      // effects applied already; sensor_noise on or off
  uint64_t seed = 1;      // the encoder-noise stream
  int settle_cycles = 50; // cycles at the first command before the first reading
};

// Places the robot at commands[0] (standing: soles on the floor), holds it for the settling
// cycles, then for each cycle k reads the encoders (returned, num_joints each) and sends
// commands[k] (num_joints, rad). Pure given its inputs.
std::vector<Eigen::VectorXd> DriveJoints(const robot_model::RobotModel& model, const JointDriveOptions& options,
                                         const std::vector<Eigen::VectorXd>& commands);

}  // namespace kickbench::harness
