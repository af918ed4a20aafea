// Analytic inverse kinematics of the NAO legs, with the shared HipYawPitch joint.
//
// Chain (torso frame T): hip point H -> HipYawPitch (axis y tilted by -+45 deg about x) ->
// HipRoll (x) -> HipPitch (y) -> thigh l1 -> KneePitch (y) -> tibia l2 -> AnklePitch (y) ->
// AnkleRoll (x) -> sole at foot height h below the ankle point. The three hip axes meet at
// H and both ankle axes at the ankle point A, so the solution is closed form:
//  1. A = p_TSole + R_TSole (0, 0, h); the knee follows from |A - H| (law of cosines,
//     knee >= 0: the forward-bending branch).
//  2. Ankle roll and pitch follow from the hip seen from the foot, R_TSole^T (H - A).
//  3. The hip rotation R_TSole Rx(-roll) Ry(-(knee + pitch)) is split into HipYawPitch,
//     HipRoll, HipPitch (a Y-X-Y Euler split after undoing the 45 deg tilt).
// With HipYawPitch given (the other leg set it: one motor drives both), the remaining five
// joints reach the sole position exactly and the sole orientation up to the yaw that the
// given HipYawPitch fixes (the "nearest solution": its residual is reported).
// Unreachable positions (|A - H| > l1 + l2, or too close) give the straight (or fully bent)
// leg pointing at the target, reachable = false; the result is never NaN.
// Units: m, rad. Thread-safe (pure functions of const data).
#pragma once

#include <array>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "robot_model/robot_model.h"

namespace kickbench::robot_model {

enum class Side { kLeft, kRight };
const char* SideName(Side side);  // "left" / "right"

// Joint order of a leg: HipYawPitch, HipRoll, HipPitch, KneePitch, AnklePitch, AnkleRoll.
using LegAngles = std::array<double, 6>;

// The leg's geometry and joint indices, read from (and checked against) a RobotModel.
struct LegGeometry {
  Side side = Side::kLeft;
  Eigen::Vector3d p_THip = Eigen::Vector3d::Zero();  // hip point in the torso frame
  double hip_yaw_pitch_tilt = 0.0;   // a: HipYawPitch axis = Rx(a) * y (left -45 deg)
  double thigh_length = 0.0;         // l1, hip -> knee
  double tibia_length = 0.0;         // l2, knee -> ankle
  double foot_height = 0.0;          // h, ankle -> sole
  std::array<int, 6> joint_index{};  // into the model's configuration vector
  std::array<double, 6> lower{}, upper{};
  int sole_frame = -1;
};

// Throws std::invalid_argument if the model's leg does not have the NAO leg's structure.
LegGeometry GetLegGeometry(const RobotModel& model, Side side);

struct LegIkResult {
  LegAngles q{};
  bool reachable = false;        // the target pose is reached (residuals below 1e-9)
  bool within_limits = false;    // every angle within its joint limits
  double position_error = 0.0;   // m, |p_fk - p_target|
  double rotation_error = 0.0;   // rad, angle of R_fk^T R_target
};

// Sole pose of a leg for given angles, in the torso frame.
Eigen::Isometry3d LegForwardKinematics(const LegGeometry& leg, const LegAngles& q);

// Full 6-DOF solution (HipYawPitch free).
LegIkResult SolveLegIk(const LegGeometry& leg, const Eigen::Isometry3d& X_TSole);

// Five-DOF solution with HipYawPitch fixed to `hip_yaw_pitch`.
LegIkResult SolveLegIkWithHipYawPitch(const LegGeometry& leg, const Eigen::Isometry3d& X_TSole,
                                      double hip_yaw_pitch);

struct LegsIkResult {
  LegIkResult left, right;
};

// Both legs: the `priority` leg is solved with all six joints, the other with its
// HipYawPitch (the shared motor).
LegsIkResult SolveLegsIk(const LegGeometry& left, const LegGeometry& right,
                         const Eigen::Isometry3d& X_TLeftSole,
                         const Eigen::Isometry3d& X_TRightSole, Side priority = Side::kLeft);

// Writes a leg's angles into a full configuration q (num_joints).
void SetLegAngles(const LegGeometry& leg, const LegAngles& angles, Eigen::VectorXd* q);
LegAngles GetLegAngles(const LegGeometry& leg, const Eigen::VectorXd& q);

}  // namespace kickbench::robot_model
