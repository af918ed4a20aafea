// The robot's mirror image about the torso's x-z plane (y -> -y): which joint is whose mirror,
// how configurations map, where a model departs from mirror symmetry, and a mirror-symmetric
// copy of a model (the plant of issue 13's left/right symmetry study, docs/kick_engine.md).
//
// Mirroring M = diag(1, -1, 1) maps a point p to M p, a rotation R to M R M, an inertia I to
// M I M, and a rotation axis a (an axial vector) to -M a. Joint j's mirror is the joint whose
// name swaps a leading 'L' and 'R' (itself for the head and torso chain); its sign s = +-1 says
// whether the mirror joint's axis is -M a_j (s = +1) or its negative (s = -1), so that the
// mirror image of configuration q is q'[mirror(j)] = s_j q[j]: roll and yaw joints change
// sign, pitch joints and the NAO's HipYawPitch keep it, and so does the Hand's opening (0..1). Link frames are parallel to the
// torso's at the zero configuration, so the axes are compared in one frame.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "robot_model/leg_ik.h"
#include "robot_model/robot_model.h"

namespace kickbench::robot_model {

struct JointMirror {
  int joint = -1;     // index of the mirror joint
  double sign = 1.0;  // q[joint] = sign * q[this] in the mirror image
};

// Per joint; throws std::invalid_argument if a joint's mirror is missing or its axis is not
// the mirror of this one's (the model then has no mirror image).
std::vector<JointMirror> JointMirrorMap(const RobotModel& model);

// The mirror image of a configuration (or of any per-joint angle vector, e.g. noise).
Eigen::VectorXd MirrorConfiguration(const std::vector<JointMirror>& map, const Eigen::VectorXd& q);

// Every place where `model` differs from its own mirror image by more than `tolerance`
// (relative to the value's scale, in SI): "RAnklePitch: limits [-1.1863, 0.932006] vs the
// mirrored left [-1.18944, 0.922581]", one line each. Empty: the model is mirror-symmetric.
std::vector<std::string> MirrorAsymmetries(const RobotModel& model, double tolerance = 1e-9);

// A copy of `model` in which the side opposite `source` is the exact mirror image of `source`
// (links, collision shapes, joints, limits, actuators, frames, poses) and the unpaired links
// (torso, neck, head) are made symmetric (centre of mass at y = 0, inertia averaged with its
// mirror image). The name gains " (mirror-symmetric, <side> side)".
RobotModel MirrorSymmetricModel(const RobotModel& model, Side source = Side::kLeft);

}  // namespace kickbench::robot_model
