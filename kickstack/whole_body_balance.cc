#include "kickstack/whole_body_balance.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "robot_model/kinematics.h"

namespace kickbench::kickstack {

using robot_model::Side;

WholeBodyBalancer::WholeBodyBalancer(const robot_model::RobotModel& model,
                                     WholeBodyBalanceParams params)
    : model_(model),
      params_(params),
      left_(robot_model::GetLegGeometry(model, Side::kLeft)),
      right_(robot_model::GetLegGeometry(model, Side::kRight)) {
  auto check = [](int v, const char* name) {
    if (v < 0) {
      throw std::invalid_argument(std::string("WholeBodyBalanceParams.") + name +
                                  ": expected >= 0, got " + std::to_string(v));
    }
  };
  check(params_.translation_iterations, "translation_iterations");
  check(params_.rotation_iterations, "rotation_iterations");
  check(params_.final_translation_iterations, "final_translation_iterations");
  if (!(params_.rotation_tolerance_rad > 0)) {
    throw std::invalid_argument("WholeBodyBalanceParams.rotation_tolerance_rad: expected > 0, got " +
                                std::to_string(params_.rotation_tolerance_rad));
  }
}

WholeBodyBalanceResult WholeBodyBalancer::Evaluate(const WholeBodyBalanceRequest& request,
                                                   const Eigen::Isometry3d& X_ST) const {
  WholeBodyBalanceResult r;
  const Eigen::Isometry3d X_TS = X_ST.inverse();
  const Eigen::Isometry3d X_TK = X_TS * request.X_SK;
  const bool left_support = request.support == Side::kLeft;
  const Eigen::Isometry3d& X_TL = left_support ? X_TS : X_TK;
  const Eigen::Isometry3d& X_TR = left_support ? X_TK : X_TS;
  const robot_model::LegsIkResult ik =
      robot_model::SolveLegsIk(left_, right_, X_TL, X_TR, request.support);
  Eigen::VectorXd q = request.q_upper;
  robot_model::SetLegAngles(left_, ik.left.q, &q);
  robot_model::SetLegAngles(right_, ik.right.q, &q);
  q = model_.EnforceCoupling(q);
  const Eigen::VectorXd clamped = model_.ClampToLimits(q);
  r.within_limits = (clamped - q).cwiseAbs().maxCoeff() == 0.0;
  // The kick leg's orientation is reached only up to the shared joint's yaw: its position
  // counts.
  const robot_model::LegIkResult& support_ik = left_support ? ik.left : ik.right;
  const robot_model::LegIkResult& kick_ik = left_support ? ik.right : ik.left;
  r.reachable = support_ik.reachable && kick_ik.position_error < 1e-9;
  r.q = clamped;
  r.X_ST = X_ST;
  const std::vector<Eigen::Isometry3d> X_TLink = robot_model::ComputeLinkPoses(model_, r.q);
  const robot_model::LegGeometry& support = leg(request.support);
  const robot_model::LegGeometry& kick =
      leg(left_support ? Side::kRight : Side::kLeft);
  // The CoM relative to where the support sole actually is (the robot stands on it): equal
  // to X_ST c_T when the support leg reaches S, and the physically meaningful one when it
  // does not (an unreachable or clamped support leg cannot move the CoM beyond its reach).
  const Eigen::Isometry3d X_TS_actual = robot_model::FramePose(model_, X_TLink, support.sole_frame);
  r.p_SCom = X_TS_actual.inverse() * robot_model::ComputeCenterOfMass(model_, X_TLink);
  r.com_error = (r.p_SCom - request.p_SCom).norm();
  const Eigen::Isometry3d X_SS = X_ST * X_TS_actual;
  const Eigen::Isometry3d X_SK = X_ST * robot_model::FramePose(model_, X_TLink, kick.sole_frame);
  r.support_sole_error = X_SS.translation().norm();
  r.kick_sole_error = (X_SK.translation() - request.X_SK.translation()).norm();
  r.kick_sole_rotation_error =
      Eigen::AngleAxisd(X_SK.linear().transpose() * request.X_SK.linear()).angle();
  return r;
}

WholeBodyBalanceResult WholeBodyBalancer::Solve(const WholeBodyBalanceRequest& request) const {
  if (request.q_upper.size() != model_.num_joints()) {
    throw std::invalid_argument("WholeBodyBalanceRequest.q_upper: expected " +
                                std::to_string(model_.num_joints()) + " joint angles, got " +
                                std::to_string(request.q_upper.size()));
  }
  Eigen::Isometry3d X_ST = Eigen::Isometry3d::Identity();
  if (request.has_initial_X_ST) {
    X_ST = request.X_ST_initial;
  } else {
    X_ST.translation() =
        request.p_SCom - robot_model::ComputeCenterOfMass(model_, model_.EnforceCoupling(request.q_upper));
  }
  WholeBodyBalanceResult r = Evaluate(request, X_ST);
  auto translate = [&](int iterations) {
    for (int i = 0; i < iterations; ++i) {
      X_ST.translation() += request.p_SCom - r.p_SCom;
      r = Evaluate(request, X_ST);
    }
  };
  int rotation_steps = 0;
  auto rotate = [&](int axis) {
    for (int i = 0; i < params_.rotation_iterations; ++i) {
      const Eigen::Vector3d e = request.p_SCom - r.p_SCom;
      const double h = std::max(r.p_SCom.z(), 1e-3);
      const double angle = axis == 1 ? std::atan2(e.x(), h) : -std::atan2(e.y(), h);
      if (std::abs(angle) < params_.rotation_tolerance_rad) break;
      const Eigen::Vector3d unit = axis == 1 ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitX();
      X_ST = Eigen::Isometry3d(Eigen::AngleAxisd(angle, unit)) * X_ST;
      r = Evaluate(request, X_ST);
      ++rotation_steps;
    }
  };
  translate(params_.translation_iterations);
  rotate(1);  // pitch
  rotate(0);  // roll
  translate(params_.final_translation_iterations);
  r.rotation_steps = rotation_steps;
  return r;
}

}  // namespace kickbench::kickstack
