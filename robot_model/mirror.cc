#include "robot_model/mirror.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <optional>
#include <stdexcept>
#include <tuple>

namespace kickbench::robot_model {
namespace {

const Eigen::Matrix3d kM = Eigen::Vector3d(1, -1, 1).asDiagonal();

Eigen::Isometry3d Mirror(const Eigen::Isometry3d& X) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = kM * X.linear() * kM;
  out.translation() = kM * X.translation();
  return out;
}

Eigen::Vector3d MirrorAxis(const Eigen::Vector3d& a) { return -(kM * a); }

// "LThigh" <-> "RThigh"; a name without a side is its own mirror.
std::string MirrorName(const std::string& name) {
  if (name.size() > 1 && (name[0] == 'L' || name[0] == 'R') && std::isupper(static_cast<unsigned char>(name[1]))) {
    return (name[0] == 'L' ? "R" : "L") + name.substr(1);
  }
  return name;
}

bool OnSide(const std::string& name, Side side) {
  return MirrorName(name) != name && name[0] == (side == Side::kLeft ? 'L' : 'R');
}

std::optional<int> FindLink(const RobotModel& model, const std::string& name) {
  for (int i = 0; i < model.num_links(); ++i) {
    if (model.links()[i].name == name) return i;
  }
  return std::nullopt;
}

// The mirror joint's limits: [lo, hi] of the source, negated and swapped when sign = -1.
std::pair<double, double> MirrorLimits(const Joint& j, double sign) {
  return sign > 0 ? std::make_pair(j.lower, j.upper) : std::make_pair(-j.upper, -j.lower);
}

}  // namespace

std::vector<JointMirror> JointMirrorMap(const RobotModel& model) {
  std::vector<JointMirror> map(model.num_joints());
  for (int j = 0; j < model.num_joints(); ++j) {
    const Joint& joint = model.joints()[j];
    const std::optional<int> m = model.FindJoint(MirrorName(joint.name));
    if (!m) throw std::invalid_argument("robot " + model.name() + ": joint " + joint.name + " has no mirror joint " + MirrorName(joint.name));
    const double dot = MirrorAxis(joint.axis).dot(model.joints()[*m].axis);
    if (std::abs(std::abs(dot) - 1.0) > 1e-9) {
      throw std::invalid_argument("robot " + model.name() + ": joint " + model.joints()[*m].name +
                                  ": expected the mirror of " + joint.name + "'s axis, got an axis at " +
                                  std::to_string(std::acos(std::clamp(dot, -1.0, 1.0)) * 180 / M_PI) + " deg to it");
    }
    // An opening rather than an angle (the NAO's Hand: 0 closed .. 1 open, on a massless
    // stand-in joint) keeps its sign: a one-sided range that the axis sign would map outside
    // the mirror joint's range.
    const Joint& other = model.joints()[*m];
    const bool opening = joint.lower >= 0 && other.lower >= 0 && joint.upper > 0;
    map[j] = {*m, dot > 0 || opening ? 1.0 : -1.0};
  }
  return map;
}

Eigen::VectorXd MirrorConfiguration(const std::vector<JointMirror>& map, const Eigen::VectorXd& q) {
  Eigen::VectorXd out(q.size());
  for (size_t j = 0; j < map.size(); ++j) out[map[j].joint] = map[j].sign * q[j];
  return out;
}

std::vector<std::string> MirrorAsymmetries(const RobotModel& model, double tolerance) {
  const std::vector<JointMirror> map = JointMirrorMap(model);
  std::vector<std::string> out;
  char line[320];
  auto check = [&](const std::string& what, double differs) {
    if (differs > tolerance) out.push_back(what);
  };
  for (const Link& link : model.links()) {
    const std::string mname = MirrorName(link.name);
    const std::optional<int> m = FindLink(model, mname);
    if (!m) {
      out.push_back("link " + link.name + ": no mirror link " + mname);
      continue;
    }
    if (mname < link.name) continue;  // each pair once; unpaired links against themselves
    const Link& other = model.links()[*m];
    std::snprintf(line, sizeof line, "link %s: mass %.6g kg vs %s's %.6g kg", other.name.c_str(), other.mass,
                  link.name.c_str(), link.mass);
    check(line, std::abs(other.mass - link.mass));
    const Eigen::Vector3d c = kM * link.p_LCom;
    std::snprintf(line, sizeof line, "link %s: centre of mass (%.6g, %.6g, %.6g) m vs the mirror of %s's (%.6g, %.6g, %.6g)",
                  other.name.c_str(), other.p_LCom.x(), other.p_LCom.y(), other.p_LCom.z(), link.name.c_str(), c.x(),
                  c.y(), c.z());
    check(line, (other.p_LCom - c).cwiseAbs().maxCoeff());
    std::snprintf(line, sizeof line, "link %s: inertia differs from the mirror of %s's by %.3g kg m^2",
                  other.name.c_str(), link.name.c_str(), (other.I_Com - kM * link.I_Com * kM).cwiseAbs().maxCoeff());
    check(line, (other.I_Com - kM * link.I_Com * kM).cwiseAbs().maxCoeff());
    bool shapes_differ = other.collisions.size() != link.collisions.size();
    for (size_t s = 0; !shapes_differ && s < link.collisions.size(); ++s) {
      const CollisionShape& a = link.collisions[s];
      const CollisionShape& b = other.collisions[s];
      shapes_differ = a.type != b.type || a.touches != b.touches || (b.X_LS.matrix() - Mirror(a.X_LS).matrix()).cwiseAbs().maxCoeff() > tolerance ||
                      (a.box_size - b.box_size).cwiseAbs().maxCoeff() > tolerance ||
                      std::abs(a.radius - b.radius) > tolerance || std::abs(a.length - b.length) > tolerance;
    }
    if (shapes_differ) out.push_back("link " + other.name + ": collision shapes differ from the mirror of " + link.name + "'s");
  }
  for (const Joint& joint : model.joints()) {
    const std::string mname = MirrorName(joint.name);
    if (mname < joint.name) continue;
    const std::optional<int> m = model.FindJoint(mname);
    if (!m) {
      out.push_back("joint " + joint.name + ": no mirror joint " + mname);
      continue;
    }
    const Joint& other = model.joints()[*m];
    const double dot = MirrorAxis(joint.axis).dot(other.axis);
    if (std::abs(std::abs(dot) - 1.0) > tolerance) {
      out.push_back("joint " + other.name + ": axis is not the mirror of " + joint.name + "'s");
      continue;
    }
    const double sign = map[model.JointIndex(joint.name)].sign;
    check("joint " + other.name + ": origin differs from the mirror of " + joint.name + "'s",
          (other.X_PJ.matrix() - Mirror(joint.X_PJ).matrix()).cwiseAbs().maxCoeff());
    const auto [lo, hi] = MirrorLimits(joint, sign);
    std::snprintf(line, sizeof line, "joint %s: limits [%.6g, %.6g] rad vs the mirror of %s's [%.6g, %.6g]",
                  other.name.c_str(), other.lower, other.upper, joint.name.c_str(), lo, hi);
    check(line, std::max(std::abs(other.lower - lo), std::abs(other.upper - hi)));
    const ActuatorParams& a = joint.actuator;
    const ActuatorParams& b = other.actuator;
    const double actuator_differs =
        std::max({std::abs(a.gear_ratio - b.gear_ratio), std::abs(a.torque_limit - b.torque_limit),
                  std::abs(a.velocity_limit - b.velocity_limit), std::abs(a.armature - b.armature),
                  std::abs(a.position_gain - b.position_gain),
                  std::abs(a.velocity_time_constant - b.velocity_time_constant),
                  std::abs(a.speed_loop_gain - b.speed_loop_gain), a.type == b.type ? 0.0 : 1.0});
    check("joint " + other.name + ": actuator differs from " + joint.name + "'s", actuator_differs);
  }
  for (const Frame& frame : model.frames()) {
    const std::string mname = MirrorName(frame.name);
    if (mname < frame.name) continue;
    int m = -1;
    for (int f = 0; f < static_cast<int>(model.frames().size()); ++f) {
      if (model.frames()[f].name == mname) m = f;
    }
    if (m < 0) {
      out.push_back("frame " + frame.name + ": no mirror frame " + mname);
      continue;
    }
    check("frame " + mname + ": pose differs from the mirror of " + frame.name + "'s",
          (model.frames()[m].X_LF.matrix() - Mirror(frame.X_LF).matrix()).cwiseAbs().maxCoeff());
  }
  std::snprintf(line, sizeof line, "imu: position y = %.6g m, not on the torso's x-z plane", model.imu().p_TImu.y());
  check(line, std::abs(model.imu().p_TImu.y()));
  for (const std::string& pose : model.PoseNames()) {
    const Eigen::VectorXd q = model.Pose(pose);
    check("pose " + pose + ": not its own mirror image", (MirrorConfiguration(map, q) - q).cwiseAbs().maxCoeff());
  }
  return out;
}

RobotModel MirrorSymmetricModel(const RobotModel& model, Side source) {
  const std::vector<JointMirror> map = JointMirrorMap(model);
  std::vector<Link> links = model.links();
  std::vector<Joint> joints = model.joints();
  std::vector<Frame> frames = model.frames();
  for (Link& link : links) {
    const std::string mname = MirrorName(link.name);
    if (mname == link.name) {  // unpaired: symmetric about its own x-z plane
      link.p_LCom.y() = 0.0;
      link.I_Com = 0.5 * (link.I_Com + kM * link.I_Com * kM);
      continue;
    }
    if (OnSide(link.name, source)) continue;
    const Link& from = model.links()[model.LinkIndex(mname)];
    link.mass = from.mass;
    link.p_LCom = kM * from.p_LCom;
    link.I_Com = kM * from.I_Com * kM;
    link.collisions = from.collisions;
    for (CollisionShape& s : link.collisions) s.X_LS = Mirror(s.X_LS);
  }
  for (int j = 0; j < model.num_joints(); ++j) {
    Joint& joint = joints[j];
    if (MirrorName(joint.name) == joint.name || OnSide(joint.name, source)) continue;
    const int from_index = map[j].joint;  // the map is its own inverse
    const Joint& from = model.joints()[from_index];
    joint.X_PJ = Mirror(from.X_PJ);
    std::tie(joint.lower, joint.upper) = MirrorLimits(from, map[from_index].sign);
    joint.actuator = from.actuator;
  }
  for (Frame& frame : frames) {
    const std::string mname = MirrorName(frame.name);
    if (mname == frame.name || OnSide(frame.name, source)) continue;
    for (const Frame& from : model.frames()) {
      if (from.name == mname) frame.X_LF = Mirror(from.X_LF);
    }
  }
  RobotModel out(model.name() + " (mirror-symmetric, " + SideName(source) + " side)", std::move(links),
                 std::move(joints), std::move(frames));
  ImuParams imu = model.imu();
  imu.p_TImu.y() = 0.0;
  out.SetSensorParams(model.encoder(), imu);
  out.SetContactParams(model.contact());
  out.SetActuationParams(model.actuation());
  for (int j = 0; j < model.num_joints(); ++j) out.SetActuator(j, out.joints()[j].actuator);
  for (const std::string& pose : model.PoseNames()) {
    Eigen::VectorXd q = model.Pose(pose);
    const Eigen::VectorXd mirrored = MirrorConfiguration(map, q);
    for (int j = 0; j < model.num_joints(); ++j) {
      const std::string& name = model.joints()[j].name;
      if (MirrorName(name) != name && !OnSide(name, source)) q[j] = mirrored[j];
    }
    out.AddPose(pose, q);
  }
  return out;
}

}  // namespace kickbench::robot_model
