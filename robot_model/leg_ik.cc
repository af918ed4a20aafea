#include "robot_model/leg_ik.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace kickbench::robot_model {
namespace {

Eigen::Matrix3d Rx(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).toRotationMatrix(); }
Eigen::Matrix3d Ry(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).toRotationMatrix(); }

double WrapAngle(double a) { return std::remainder(a, 2.0 * M_PI); }

// Rotation of the HipYawPitch joint: about Rx(tilt) * y.
Eigen::Matrix3d HipYawPitchRotation(const LegGeometry& leg, double angle) {
  return Rx(leg.hip_yaw_pitch_tilt) * Ry(angle) * Rx(-leg.hip_yaw_pitch_tilt);
}

// Knee angle from the hip-ankle distance; sets *reachable to false when clamped.
double KneeFromDistance(const LegGeometry& leg, double distance, bool* reachable) {
  const double l1 = leg.thigh_length, l2 = leg.tibia_length;
  double c = (distance * distance - l1 * l1 - l2 * l2) / (2.0 * l1 * l2);
  if (c > 1.0 + 1e-12 || c < -1.0 - 1e-12) {
    *reachable = false;
  }
  c = std::clamp(c, -1.0, 1.0);
  return std::acos(c);
}

void Finish(const LegGeometry& leg, const Eigen::Isometry3d& X_TSole, bool reachable,
            LegIkResult* r) {
  for (double& a : r->q) a = WrapAngle(a);
  const Eigen::Isometry3d X = LegForwardKinematics(leg, r->q);
  r->position_error = (X.translation() - X_TSole.translation()).norm();
  r->rotation_error =
      Eigen::AngleAxisd(X.linear().transpose() * X_TSole.linear()).angle();
  r->reachable = reachable && r->position_error < 1e-9 && r->rotation_error < 1e-9;
  r->within_limits = true;
  for (int i = 0; i < 6; ++i) {
    if (r->q[i] < leg.lower[i] || r->q[i] > leg.upper[i]) r->within_limits = false;
  }
}

}  // namespace

const char* SideName(Side side) { return side == Side::kLeft ? "left" : "right"; }

LegGeometry GetLegGeometry(const RobotModel& model, Side side) {
  const std::string s = side == Side::kLeft ? "L" : "R";
  static const char* kNames[6] = {"HipYawPitch", "HipRoll", "HipPitch",
                                  "KneePitch",   "AnklePitch", "AnkleRoll"};
  static const Eigen::Vector3d kAxes[6] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(),
                                           Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitY(),
                                           Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitX()};
  auto fail = [&](const std::string& what) {
    throw std::invalid_argument("robot model " + model.name() + ": " + SideName(side) +
                                " leg: " + what);
  };
  LegGeometry leg;
  leg.side = side;
  for (int i = 0; i < 6; ++i) {
    const int j = model.JointIndex(s + kNames[i]);
    const Joint& joint = model.joints()[j];
    leg.joint_index[i] = j;
    leg.lower[i] = joint.lower;
    leg.upper[i] = joint.upper;
    if (!joint.X_PJ.linear().isIdentity(1e-12)) fail(joint.name + " origin must not rotate");
    if (i > 0 && (joint.axis - kAxes[i]).norm() > 1e-9) fail(joint.name + " has an unexpected axis");
    if (i > 0 && joint.parent_link != model.joints()[leg.joint_index[i - 1]].child_link) {
      fail(joint.name + " does not follow " + kNames[i - 1]);
    }
    const Eigen::Vector3d t = joint.X_PJ.translation();
    if (i == 0) {
      if (joint.parent_link != 0) fail(joint.name + " must hang from the torso");
      if (std::abs(joint.axis.x()) > 1e-9) fail(joint.name + " axis must lie in the y-z plane");
      leg.p_THip = t;
      leg.hip_yaw_pitch_tilt = std::atan2(joint.axis.z(), joint.axis.y());
    } else if (i == 3 || i == 4) {
      if (std::abs(t.x()) > 1e-12 || std::abs(t.y()) > 1e-12 || t.z() >= 0) {
        fail(joint.name + " origin must lie straight below its parent");
      }
      (i == 3 ? leg.thigh_length : leg.tibia_length) = -t.z();
    } else if (!t.isZero(1e-12)) {
      fail(joint.name + " origin must coincide with its parent joint");
    }
  }
  leg.sole_frame = model.FrameIndex(s + "Sole");
  const Frame& sole = model.frames()[leg.sole_frame];
  const Eigen::Vector3d t = sole.X_LF.translation();
  if (sole.link != model.joints()[leg.joint_index[5]].child_link || !sole.X_LF.linear().isIdentity(1e-12) ||
      std::abs(t.x()) > 1e-12 || std::abs(t.y()) > 1e-12 || t.z() >= 0) {
    fail(sole.name + " must lie straight below the ankle, on the foot link");
  }
  leg.foot_height = -t.z();
  return leg;
}

Eigen::Isometry3d LegForwardKinematics(const LegGeometry& leg, const LegAngles& q) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = leg.p_THip;
  X.linear() = HipYawPitchRotation(leg, q[0]) * Rx(q[1]) * Ry(q[2]);
  X.translate(Eigen::Vector3d(0, 0, -leg.thigh_length));
  X.rotate(Ry(q[3]));
  X.translate(Eigen::Vector3d(0, 0, -leg.tibia_length));
  X.rotate(Ry(q[4]) * Rx(q[5]));
  X.translate(Eigen::Vector3d(0, 0, -leg.foot_height));
  return X;
}

namespace {

// How far the angles lie outside their limits (rad, summed); 0 within the limits.
double LimitViolation(const LegGeometry& leg, const LegAngles& q) {
  double v = 0;
  for (int i = 0; i < 6; ++i) v += std::max(0.0, leg.lower[i] - q[i]) + std::max(0.0, q[i] - leg.upper[i]);
  return v;
}

// Of the two branches (branch = +1 / -1), the one within the limits, else the one nearer.
template <typename SolveBranch>
LegIkResult BestBranch(const LegGeometry& leg, const Eigen::Isometry3d& X_TSole,
                       SolveBranch solve) {
  LegIkResult best;
  double best_violation = 0;
  for (double branch : {1.0, -1.0}) {
    bool reachable = true;
    LegIkResult r;
    r.q = solve(branch, &reachable);
    Finish(leg, X_TSole, reachable, &r);
    const double violation = LimitViolation(leg, r.q) + (r.reachable ? 0.0 : 1e3);
    if (branch > 0 || violation < best_violation) {
      best = r;
      best_violation = violation;
    }
  }
  return best;
}

}  // namespace

LegIkResult SolveLegIk(const LegGeometry& leg, const Eigen::Isometry3d& X_TSole) {
  const double l1 = leg.thigh_length, l2 = leg.tibia_length;
  const Eigen::Matrix3d& R = X_TSole.linear();
  const Eigen::Vector3d p_TAnkle = X_TSole * Eigen::Vector3d(0, 0, leg.foot_height);
  // The hip seen from the foot: v = Rx(-roll) w, w = Ry(-pitch) u,
  // u = Ry(-knee)(0,0,l1) + (0,0,l2). w lies in the x-z plane; its z has either sign
  // (branch), which decides ankle roll up to pi.
  const Eigen::Vector3d v = R.transpose() * (leg.p_THip - p_TAnkle);
  return BestBranch(leg, X_TSole, [&](double branch, bool* reachable) {
    const double knee = KneeFromDistance(leg, (p_TAnkle - leg.p_THip).norm(), reachable);
    const double ankle_roll = std::atan2(branch * v.y(), branch * v.z());
    const double wx = v.x(), wz = branch * std::hypot(v.y(), v.z());
    const double ux = -l1 * std::sin(knee), uz = l1 * std::cos(knee) + l2;
    const double ankle_pitch = std::atan2(ux, uz) - std::atan2(wx, wz);
    // Hip rotation M = R_hyp(a0) Rx(a1) Ry(a2); N = Rx(-tilt) M = Ry(a0) Rx(a1 - tilt) Ry(a2).
    const Eigen::Matrix3d M = R * Rx(-ankle_roll) * Ry(-(knee + ankle_pitch));
    const Eigen::Matrix3d N = Rx(-leg.hip_yaw_pitch_tilt) * M;
    // sin(a1 - tilt) has the sign of -tilt over the whole HipRoll range (left +, right -).
    const double sgn = leg.hip_yaw_pitch_tilt < 0 ? 1.0 : -1.0;
    const double a0 = std::atan2(sgn * N(0, 1), sgn * N(2, 1));
    const double beta = sgn * std::atan2(std::hypot(N(0, 1), N(2, 1)), N(1, 1));
    const double a2 = std::atan2(sgn * N(1, 0), -sgn * N(1, 2));
    return LegAngles{a0, beta + leg.hip_yaw_pitch_tilt, a2, knee, ankle_pitch, ankle_roll};
  });
}

LegIkResult SolveLegIkWithHipYawPitch(const LegGeometry& leg, const Eigen::Isometry3d& X_TSole,
                                      double hip_yaw_pitch) {
  const double l1 = leg.thigh_length, l2 = leg.tibia_length;
  const Eigen::Matrix3d R_hyp = HipYawPitchRotation(leg, hip_yaw_pitch);
  const Eigen::Vector3d p_TAnkle = X_TSole * Eigen::Vector3d(0, 0, leg.foot_height);
  // Ankle relative to the hip, in the frame after HipYawPitch: d = Rx(roll) Ry(pitch) u.
  // Ry(pitch) u lies in the x-z plane with z of either sign (branch: below or above the hip).
  const Eigen::Vector3d d = R_hyp.transpose() * (p_TAnkle - leg.p_THip);
  return BestBranch(leg, X_TSole, [&](double branch, bool* reachable) {
    const double knee = KneeFromDistance(leg, d.norm(), reachable);
    const double hip_roll = std::atan2(branch * d.y(), -branch * d.z());
    // In the leg plane, angles measured from -z so that a straight leg is 0 (no wrap at pi).
    const double qx = d.x(), qz = -branch * std::hypot(d.y(), d.z());
    const double ux = -l2 * std::sin(knee), uz = -l1 - l2 * std::cos(knee);
    const double hip_pitch = std::atan2(-qx, -qz) - std::atan2(-ux, -uz);
    // What is left for the ankle: K = Ry(hip_pitch + knee + ankle_pitch) Rx(ankle_roll).
    const Eigen::Matrix3d K = Rx(-hip_roll) * R_hyp.transpose() * X_TSole.linear();
    const double ankle_roll = std::atan2(-K(1, 2), K(1, 1));
    const double theta = std::atan2(-K(2, 0), K(0, 0));
    return LegAngles{hip_yaw_pitch, hip_roll, hip_pitch, knee, theta - hip_pitch - knee, ankle_roll};
  });
}

LegsIkResult SolveLegsIk(const LegGeometry& left, const LegGeometry& right,
                         const Eigen::Isometry3d& X_TLeftSole,
                         const Eigen::Isometry3d& X_TRightSole, Side priority) {
  LegsIkResult r;
  if (priority == Side::kLeft) {
    r.left = SolveLegIk(left, X_TLeftSole);
    r.right = SolveLegIkWithHipYawPitch(right, X_TRightSole, r.left.q[0]);
  } else {
    r.right = SolveLegIk(right, X_TRightSole);
    r.left = SolveLegIkWithHipYawPitch(left, X_TLeftSole, r.right.q[0]);
  }
  return r;
}

void SetLegAngles(const LegGeometry& leg, const LegAngles& angles, Eigen::VectorXd* q) {
  for (int i = 0; i < 6; ++i) (*q)[leg.joint_index[i]] = angles[i];
}

LegAngles GetLegAngles(const LegGeometry& leg, const Eigen::VectorXd& q) {
  LegAngles a;
  for (int i = 0; i < 6; ++i) a[i] = q[leg.joint_index[i]];
  return a;
}

}  // namespace kickbench::robot_model
