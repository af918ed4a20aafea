// Forward kinematics, whole-body centre of mass and Jacobians of a RobotModel.
//
// All poses are in the torso frame T (the root link's frame) unless a base pose X_WT is
// given, in which case they are in the world frame W. Link i's pose X_TL[i] is
//   X_TL[child] = X_TL[parent] * X_PJ * Rot(axis, q[joint])
// (the joint frame coincides with the child link frame). Units: m, rad.
// Free functions on a const model: thread-safe.
#pragma once

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "robot_model/robot_model.h"

namespace kickbench::robot_model {

// Poses of every link, (num_links), in the torso frame. q: (num_joints), rad. Coupled joints
// are taken as given (call model.EnforceCoupling first if q may violate the coupling).
std::vector<Eigen::Isometry3d> ComputeLinkPoses(const RobotModel& model, const Eigen::VectorXd& q);

// The same, in the world frame for a torso pose X_WT.
std::vector<Eigen::Isometry3d> ComputeLinkPoses(const RobotModel& model, const Eigen::VectorXd& q,
                                                const Eigen::Isometry3d& X_WT);

// Pose of a named frame (e.g. "LSole") given the link poses (any common frame).
Eigen::Isometry3d FramePose(const RobotModel& model, const std::vector<Eigen::Isometry3d>& X_link,
                            int frame_index);

// Roll and pitch (rad) of a rotation, in the z-y-x (yaw-pitch-roll) convention: (roll, pitch).
// The one roll-pitch function of the project (the IMU reading, the ZMP estimator's tilt).
Eigen::Vector2d RollPitch(const Eigen::Matrix3d& R);

// Whole-body centre of mass in the frame of the given link poses (m).
Eigen::Vector3d ComputeCenterOfMass(const RobotModel& model,
                                    const std::vector<Eigen::Isometry3d>& X_link);
// Whole-body centre of mass in the torso frame (m).
Eigen::Vector3d ComputeCenterOfMass(const RobotModel& model, const Eigen::VectorXd& q);

// Geometric Jacobian of a frame's origin and orientation in the torso frame,
// (6 x num_joints): rows 0-2 angular velocity, rows 3-5 translational velocity of the frame
// origin, both in T, per unit joint velocity. The torso is held fixed. Coupled joints get
// their own columns; add the RHipYawPitch column into LHipYawPitch's for the coupled motor.
Eigen::MatrixXd ComputeFrameJacobian(const RobotModel& model, const Eigen::VectorXd& q,
                                     int frame_index);

// Jacobian of the whole-body CoM in the torso frame, (3 x num_joints), torso fixed.
Eigen::MatrixXd ComputeCenterOfMassJacobian(const RobotModel& model, const Eigen::VectorXd& q);

}  // namespace kickbench::robot_model
