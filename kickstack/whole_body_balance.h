// Whole-body balance: the joint command that puts the centre of mass at a target in the
// support-sole frame with both soles where asked (kickstack reference, "Engine state machine
// and balance"; docs/balance.md, "Whole-body balance").
//
// Unknown: the torso pose X_ST in the support-sole frame S (x forward, y left, z up, origin
// at the sole point under the ankle). Given X_ST, the legs follow from the analytic leg IK
// (robot_model/leg_ik.h) with the soles at X_TS = X_ST^-1 (support) and X_TK = X_TS X_SK
// (kick sole). The SUPPORT leg has priority: it is solved with all six joints, so the support
// sole is reached exactly; the kick leg gets the support leg's HipYawPitch (one motor drives
// both) and reaches its position exactly and its orientation up to the yaw that the shared
// joint fixes (robot_model/leg_ik.h). The angles are clamped into the joint limits. Then the
// CoM by forward kinematics, relative to the support sole where q puts it,
// c_S = X_TS(q)^-1 c_T(q) (= X_ST c_T(q) whenever the support leg reaches S), and the error
// e = c* - c_S.
//
//  1. translation_iterations (7) times:   p_ST += e
//  2. torso pitch, up to rotation_iterations (10) times:  X_ST <- Ry(dp) X_ST,
//     dp = atan2(e_x, h) with h = c_S,z (rotation about the sole point moves the upper body
//     by about h dp); stop once |dp| < rotation_tolerance (0.0005 rad). Then roll likewise,
//     X_ST <- Rx(dr) X_ST, dr = -atan2(e_y, h).
//  3. final_translation_iterations (10) more translation steps.
// A torso translation moves the CoM by less than itself (the feet stay), so stage 1 converges
// geometrically (the moving mass fraction per step). Stage 2 matters only where translation
// leaves an error (a leg at its reach or a joint limit); otherwise its first correction is
// already below the tolerance and the torso keeps the start orientation.
// Units: m, rad. The balancer holds const data only: Solve is thread-safe.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "robot_model/leg_ik.h"
#include "robot_model/robot_model.h"

namespace kickbench::kickstack {

struct WholeBodyBalanceParams {
  int translation_iterations = 7;
  int rotation_iterations = 10;          // per axis
  double rotation_tolerance_rad = 0.0005;
  int final_translation_iterations = 10;
};

struct WholeBodyBalanceRequest {
  robot_model::Side support = robot_model::Side::kLeft;
  Eigen::Vector3d p_SCom = Eigen::Vector3d::Zero();             // CoM target, m, frame S
  Eigen::Isometry3d X_SK = Eigen::Isometry3d::Identity();       // kick sole in S
  // The other joints (arms, head; num_joints, rad): taken as given. Leg entries ignored.
  Eigen::VectorXd q_upper;
  // Start torso pose in S (warm start, e.g. last cycle's X_ST). If not set: the torso
  // upright in S (R_ST = identity) and placed so that the CoM of q_upper (its leg angles
  // included, e.g. the stand pose) would be at the target.
  bool has_initial_X_ST = false;
  Eigen::Isometry3d X_ST_initial = Eigen::Isometry3d::Identity();
};

struct WholeBodyBalanceResult {
  Eigen::VectorXd q;              // the joint command (num_joints), coupling enforced
  Eigen::Isometry3d X_ST = Eigen::Isometry3d::Identity();  // torso pose found
  Eigen::Vector3d p_SCom = Eigen::Vector3d::Zero();        // CoM of q, support sole frame
  double com_error = 0.0;         // m, |p_SCom - target|
  double support_sole_error = 0.0;  // m, position error of the support sole
  double kick_sole_error = 0.0;     // m, position error of the kick sole
  double kick_sole_rotation_error = 0.0;  // rad (the shared HipYawPitch's yaw residual)
  bool reachable = false;         // the support sole pose and the kick sole position are
                                  // reached by the IK (before clamping)
  bool within_limits = false;     // no angle needed clamping
  int rotation_steps = 0;         // torso rotation corrections applied (stage 2)
};

class WholeBodyBalancer {
 public:
  // Throws std::invalid_argument if the model's legs do not have the NAO structure or the
  // iteration counts are negative / the tolerance not > 0.
  explicit WholeBodyBalancer(const robot_model::RobotModel& model,
                             WholeBodyBalanceParams params = {});

  // Throws std::invalid_argument if q_upper has the wrong size.
  WholeBodyBalanceResult Solve(const WholeBodyBalanceRequest& request) const;

  // The joint angles and CoM (frame S) for a given torso pose: one leg-IK evaluation.
  WholeBodyBalanceResult Evaluate(const WholeBodyBalanceRequest& request,
                                  const Eigen::Isometry3d& X_ST) const;

  const robot_model::LegGeometry& leg(robot_model::Side side) const {
    return side == robot_model::Side::kLeft ? left_ : right_;
  }

 private:
  const robot_model::RobotModel& model_;
  WholeBodyBalanceParams params_;
  robot_model::LegGeometry left_, right_;
};

}  // namespace kickbench::kickstack
