#include "robot_model/kinematics.h"

#include <algorithm>
#include <cmath>

namespace kickbench::robot_model {

Eigen::Vector2d RollPitch(const Eigen::Matrix3d& R) {
  return Eigen::Vector2d(std::atan2(R(2, 1), R(2, 2)), std::asin(std::clamp(-R(2, 0), -1.0, 1.0)));
}

namespace {

// True if link `link` lies in the subtree moved by joint `joint`.
bool IsMovedBy(const RobotModel& model, int joint, int link) {
  const int child = model.joints()[joint].child_link;
  while (link >= child) {
    if (link == child) return true;
    const int pj = model.links()[link].parent_joint;
    if (pj < 0) return false;
    link = model.joints()[pj].parent_link;
  }
  return false;
}

}  // namespace

std::vector<Eigen::Isometry3d> ComputeLinkPoses(const RobotModel& model, const Eigen::VectorXd& q) {
  return ComputeLinkPoses(model, q, Eigen::Isometry3d::Identity());
}

std::vector<Eigen::Isometry3d> ComputeLinkPoses(const RobotModel& model, const Eigen::VectorXd& q,
                                                const Eigen::Isometry3d& X_WT) {
  std::vector<Eigen::Isometry3d> X(model.num_links());
  X[0] = X_WT;
  for (int j = 0; j < model.num_joints(); ++j) {
    const Joint& joint = model.joints()[j];
    Eigen::Isometry3d X_JC = Eigen::Isometry3d::Identity();
    X_JC.linear() = Eigen::AngleAxisd(q[j], joint.axis).toRotationMatrix();
    X[joint.child_link] = X[joint.parent_link] * joint.X_PJ * X_JC;
  }
  return X;
}

Eigen::Isometry3d FramePose(const RobotModel& model, const std::vector<Eigen::Isometry3d>& X_link,
                            int frame_index) {
  const Frame& frame = model.frames().at(frame_index);
  return X_link[frame.link] * frame.X_LF;
}

Eigen::Vector3d ComputeCenterOfMass(const RobotModel& model,
                                    const std::vector<Eigen::Isometry3d>& X_link) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int i = 0; i < model.num_links(); ++i) {
    const Link& link = model.links()[i];
    sum += link.mass * (X_link[i] * link.p_LCom);
  }
  return sum / model.total_mass();
}

Eigen::Vector3d ComputeCenterOfMass(const RobotModel& model, const Eigen::VectorXd& q) {
  return ComputeCenterOfMass(model, ComputeLinkPoses(model, q));
}

Eigen::MatrixXd ComputeFrameJacobian(const RobotModel& model, const Eigen::VectorXd& q,
                                     int frame_index) {
  const auto X = ComputeLinkPoses(model, q);
  const Frame& frame = model.frames().at(frame_index);
  const Eigen::Vector3d p_TF = (X[frame.link] * frame.X_LF).translation();
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(6, model.num_joints());
  for (int j = 0; j < model.num_joints(); ++j) {
    if (!IsMovedBy(model, j, frame.link)) continue;
    const Joint& joint = model.joints()[j];
    const Eigen::Isometry3d& X_TC = X[joint.child_link];
    const Eigen::Vector3d w = X_TC.linear() * joint.axis;
    J.block<3, 1>(0, j) = w;
    J.block<3, 1>(3, j) = w.cross(p_TF - X_TC.translation());
  }
  return J;
}

Eigen::MatrixXd ComputeCenterOfMassJacobian(const RobotModel& model, const Eigen::VectorXd& q) {
  const auto X = ComputeLinkPoses(model, q);
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(3, model.num_joints());
  for (int i = 0; i < model.num_links(); ++i) {
    const Link& link = model.links()[i];
    const Eigen::Vector3d p_TCom = X[i] * link.p_LCom;
    for (int j = 0; j < model.num_joints(); ++j) {
      if (!IsMovedBy(model, j, i)) continue;
      const Joint& joint = model.joints()[j];
      const Eigen::Isometry3d& X_TC = X[joint.child_link];
      const Eigen::Vector3d w = X_TC.linear() * joint.axis;
      J.col(j) += link.mass * w.cross(p_TCom - X_TC.translation());
    }
  }
  return J / model.total_mass();
}

}  // namespace kickbench::robot_model
