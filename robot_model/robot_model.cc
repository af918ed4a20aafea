#include "robot_model/robot_model.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <stdexcept>

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <toml++/toml.h>
#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include "robot_model/toml_reader.h"
#include "text/echo.h"
#include "text/input_file.h"

namespace kickbench::robot_model {
namespace {

[[noreturn]] void Fail(const std::string& message) { throw std::invalid_argument(message); }

std::string ReadFile(const std::string& path, const std::string& what) {
  return text::ReadInputFile(path, what + " " + path, what + " " + path + ": cannot open file");
}

// Captures urdfdom's (console_bridge's) error messages instead of printing them, so that a
// malformed URDF becomes one line naming the problem.
class CapturingOutputHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR && first_error.empty()) first_error = text;
  }
  std::string first_error;
};

Eigen::Isometry3d ToIsometry(const urdf::Pose& pose) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y,
                                  pose.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  X.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return X;
}

// Joint names in the order the URDF lists them (urdfdom keeps them in a name-sorted map).
std::vector<std::string> JointOrderInFile(const std::string& xml) {
  std::vector<std::string> names;
  static const std::regex kJoint(R"re(<joint\s+name\s*=\s*"([^"]+)")re");
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), kJoint); it != std::sregex_iterator();
       ++it) {
    names.push_back((*it)[1]);
  }
  return names;
}

// urdfdom links its tree from the joints (shared pointers from parent to child) before it
// checks it, and leaks that tree when the check fails: a joint whose child is its own parent,
// a link with two parent joints, joints in a cycle (found by fuzzing). Refused here first, with
// the XML parser urdfdom uses (TinyXML); anything else malformed is left to urdfdom.
void CheckJointsFormATree(const std::string& xml, const std::string& urdf_path) {
  TiXmlDocument doc;
  doc.Parse(xml.c_str());
  const TiXmlElement* robot = doc.Error() ? nullptr : doc.FirstChildElement("robot");
  if (robot == nullptr) return;
  std::map<std::string, std::string> parent_of;  // child link -> parent link
  for (const TiXmlElement* j = robot->FirstChildElement("joint"); j != nullptr; j = j->NextSiblingElement("joint")) {
    const TiXmlElement* parent = j->FirstChildElement("parent");
    const TiXmlElement* child = j->FirstChildElement("child");
    const char* parent_link = parent != nullptr ? parent->Attribute("link") : nullptr;
    const char* child_link = child != nullptr ? child->Attribute("link") : nullptr;
    if (parent_link == nullptr || child_link == nullptr) continue;
    const char* name = j->Attribute("name");
    const std::string where = "URDF " + urdf_path + ": joint " + text::Quote(name != nullptr ? name : "");
    if (std::string(parent_link) == child_link) {
      Fail(where + ": expected a child link other than its parent, got " + text::Quote(child_link) + " for both");
    }
    if (!parent_of.emplace(child_link, parent_link).second) {
      Fail(where + ": expected each link to be the child of one joint, got a second parent for link " +
           text::Quote(child_link));
    }
  }
  for (const auto& [link, parent] : parent_of) {
    std::string at = link;
    for (size_t steps = 0; parent_of.count(at) != 0; ++steps) {
      if (steps > parent_of.size()) Fail("URDF " + urdf_path + ": the joints form a cycle through link " + text::Quote(link));
      at = parent_of.at(at);
    }
  }
}

// The sidecar's TOML document; a syntax error names the file and the line.
toml::table ReadSidecar(const std::string& sidecar_path) {
  return ParseTomlText(ReadFile(sidecar_path, "sidecar"), sidecar_path);
}

constexpr double kInf = std::numeric_limits<double>::infinity();

ActuatorParams ReadActuatorType(const TomlTableReader& t, const std::string& type) {
  ActuatorParams a;
  a.type = type;
  a.gear_ratio = t.PositiveNumber("gear_ratio");
  a.torque_limit = t.PositiveNumber("torque_limit_Nm");
  a.velocity_limit = t.PositiveNumber("velocity_limit_rad_s");
  a.armature = t.NumberInRange("armature_kg_m2", 0, kInf);
  a.position_gain = t.PositiveNumber("position_gain_per_s");
  a.velocity_time_constant = t.PositiveNumber("velocity_time_constant_s");
  a.speed_loop_gain = t.NumberInRange("speed_loop_gain", 0, kInf);
  t.RejectUnknown();
  return a;
}

}  // namespace

std::array<Eigen::Vector3d, 8> BoxCorners(const CollisionShape& box) {
  std::array<Eigen::Vector3d, 8> corners;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d corner((c & 1 ? 0.5 : -0.5) * box.box_size.x(),
                                 (c & 2 ? 0.5 : -0.5) * box.box_size.y(),
                                 (c & 4 ? 0.5 : -0.5) * box.box_size.z());
    corners[c] = corner;
  }
  return corners;
}

std::vector<Eigen::Vector3d> ShapeEdgePoints(const CollisionShape& shape, int rim_points) {
  std::vector<Eigen::Vector3d> points;
  if (shape.type == CollisionShape::Type::kBox) {
    for (const Eigen::Vector3d& c : BoxCorners(shape)) points.push_back(c);
  } else if (shape.type == CollisionShape::Type::kCylinder) {
    for (const double z : {-0.5 * shape.length, 0.5 * shape.length}) {
      for (int k = 0; k < rim_points; ++k) {
        const double a = 2 * M_PI * k / rim_points;
        points.emplace_back(shape.radius * std::cos(a), shape.radius * std::sin(a), z);
      }
    }
  }
  return points;
}

double EncoderParams::resolution() const { return 2.0 * M_PI / std::ldexp(1.0, bits); }

RobotModel::RobotModel(std::string name, std::vector<Link> links, std::vector<Joint> joints,
                       std::vector<Frame> frames)
    : name_(std::move(name)),
      links_(std::move(links)),
      joints_(std::move(joints)),
      frames_(std::move(frames)) {
  auto check = [](bool ok, const std::string& what) {
    if (!ok) Fail("robot model: " + what);
  };
  check(!links_.empty(), "has no links");
  check(links_[0].parent_joint == -1, "link 0 must be the root");
  for (int j = 0; j < num_joints(); ++j) {
    const Joint& joint = joints_[j];
    check(joint.parent_link >= 0 && joint.parent_link < joint.child_link &&
              joint.child_link < num_links(),
          "joint " + joint.name + " breaks the depth-first order");
    check(links_[joint.child_link].parent_joint == j, "joint " + joint.name + " child mismatch");
    check(std::abs(joint.axis.norm() - 1.0) < 1e-9, "joint " + joint.name + " axis not unit");
    check(joint.lower <= joint.upper, "joint " + joint.name + " lower limit above upper");
    check(joint.mimic_joint < j, "joint " + joint.name + " mimics a later joint");
  }
  for (const Link& link : links_) {
    check(link.mass > 0, "link " + link.name + " has no mass");
    total_mass_ += link.mass;
  }
}

int RobotModel::LinkIndex(const std::string& name) const {
  for (int i = 0; i < num_links(); ++i) {
    if (links_[i].name == name) return i;
  }
  Fail("robot model " + name_ + ": no link named '" + name + "'");
}

std::optional<int> RobotModel::FindJoint(const std::string& name) const {
  for (int i = 0; i < num_joints(); ++i) {
    if (joints_[i].name == name) return i;
  }
  return std::nullopt;
}

int RobotModel::JointIndex(const std::string& name) const {
  if (auto j = FindJoint(name)) return *j;
  Fail("robot model " + name_ + ": no joint named '" + name + "'");
}

int RobotModel::FrameIndex(const std::string& name) const {
  for (int i = 0; i < static_cast<int>(frames_.size()); ++i) {
    if (frames_[i].name == name) return i;
  }
  Fail("robot model " + name_ + ": no frame named '" + name + "'");
}

Eigen::VectorXd RobotModel::EnforceCoupling(const Eigen::VectorXd& q) const {
  Eigen::VectorXd out = q;
  for (int j = 0; j < num_joints(); ++j) {
    const Joint& joint = joints_[j];
    if (joint.mimic_joint >= 0) {
      out[j] = joint.mimic_multiplier * out[joint.mimic_joint] + joint.mimic_offset;
    }
  }
  return out;
}

Eigen::VectorXd RobotModel::ClampToLimits(const Eigen::VectorXd& q) const {
  Eigen::VectorXd out = q;
  for (int j = 0; j < num_joints(); ++j) {
    out[j] = std::clamp(out[j], joints_[j].lower, joints_[j].upper);
  }
  return EnforceCoupling(out);
}

Eigen::VectorXd RobotModel::Pose(const std::string& name) const {
  if (name == "zero") return ZeroConfiguration();
  auto it = poses_.find(name);
  if (it == poses_.end()) {
    std::string known;
    for (const auto& [k, v] : poses_) known += (known.empty() ? "" : ", ") + k;
    Fail("robot model " + name_ + ": no pose named '" + name + "' (known: zero, " + known + ")");
  }
  return it->second;
}

std::vector<std::string> RobotModel::PoseNames() const {
  std::vector<std::string> names;
  for (const auto& [k, v] : poses_) names.push_back(k);
  return names;
}

void RobotModel::SetSensorParams(const EncoderParams& encoder, const ImuParams& imu) {
  encoder_ = encoder;
  imu_ = imu;
}

void RobotModel::SetActuator(int joint, const ActuatorParams& actuator) {
  joints_.at(joint).actuator = actuator;
}

void RobotModel::AddPose(const std::string& name, const Eigen::VectorXd& q) {
  if (q.size() != num_joints()) Fail("robot model: pose " + name + " has the wrong size");
  poses_[name] = EnforceCoupling(q);
}

RobotModel LoadRobotModel(const std::string& urdf_path, const std::string& sidecar_path) {
  // --- URDF ---
  const std::string xml = ReadFile(urdf_path, "URDF");
  CheckJointsFormATree(xml, urdf_path);
  CapturingOutputHandler handler;
  console_bridge::useOutputHandler(&handler);
  urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDF(xml);
  console_bridge::restorePreviousOutputHandler();
  if (!urdf) {
    std::string why = handler.first_error.empty() ? "not a valid URDF" : handler.first_error;
    while (!why.empty() && (why.back() == '\n' || why.back() == ' ')) why.pop_back();
    std::replace(why.begin(), why.end(), '\n', ' ');
    Fail("URDF " + urdf_path + ": " + why);
  }
  const std::vector<std::string> file_order = JointOrderInFile(xml);
  auto order_of = [&](const std::string& joint_name) {
    auto it = std::find(file_order.begin(), file_order.end(), joint_name);
    return static_cast<int>(it - file_order.begin());
  };

  std::vector<Link> links;
  std::vector<Joint> joints;
  std::vector<Frame> frames;
  std::vector<std::string> mimic_names;

  auto make_link = [&](const urdf::Link& ul) {
    Link link;
    link.name = ul.name;
    if (ul.inertial) {
      const Eigen::Isometry3d X_LI = ToIsometry(ul.inertial->origin);
      Eigen::Matrix3d I;
      I << ul.inertial->ixx, ul.inertial->ixy, ul.inertial->ixz, ul.inertial->ixy,
          ul.inertial->iyy, ul.inertial->iyz, ul.inertial->ixz, ul.inertial->iyz,
          ul.inertial->izz;
      link.mass = ul.inertial->mass;
      link.p_LCom = X_LI.translation();
      link.I_Com = X_LI.linear() * I * X_LI.linear().transpose();
    }
    for (const auto& c : ul.collision_array) {
      if (!c || !c->geometry) continue;
      CollisionShape s;
      s.X_LS = ToIsometry(c->origin);
      const auto ends_with = [&](const std::string& suffix) {
        return c->name.size() >= suffix.size() && c->name.compare(c->name.size() - suffix.size(), suffix.size(), suffix) == 0;
      };
      if (ends_with("_floor")) s.touches = CollisionShape::Touches::kFloor;
      if (ends_with("_ball")) s.touches = CollisionShape::Touches::kBall;
      switch (c->geometry->type) {
        case urdf::Geometry::BOX: {
          const auto* box = static_cast<const urdf::Box*>(c->geometry.get());
          s.type = CollisionShape::Type::kBox;
          s.box_size = Eigen::Vector3d(box->dim.x, box->dim.y, box->dim.z);
          break;
        }
        case urdf::Geometry::SPHERE:
          s.type = CollisionShape::Type::kSphere;
          s.radius = static_cast<const urdf::Sphere*>(c->geometry.get())->radius;
          break;
        case urdf::Geometry::CYLINDER: {
          const auto* cyl = static_cast<const urdf::Cylinder*>(c->geometry.get());
          s.type = CollisionShape::Type::kCylinder;
          s.radius = cyl->radius;
          s.length = cyl->length;
          break;
        }
        default:
          Fail("URDF " + urdf_path + ": link '" + ul.name +
               "': collision geometry must be box, sphere or cylinder, got a mesh");
      }
      link.collisions.push_back(s);
    }
    return link;
  };

  // Depth-first walk from the root; children in file order.
  std::function<void(const urdf::Link&, int)> walk = [&](const urdf::Link& ul, int link_index) {
    std::vector<urdf::JointSharedPtr> children(ul.child_joints.begin(), ul.child_joints.end());
    std::sort(children.begin(), children.end(),
              [&](const auto& a, const auto& b) { return order_of(a->name) < order_of(b->name); });
    for (const auto& uj : children) {
      urdf::LinkConstSharedPtr child = urdf->getLink(uj->child_link_name);
      if (uj->type == urdf::Joint::FIXED) {
        if ((child->inertial && child->inertial->mass > 0) || !child->child_joints.empty()) {
          Fail("URDF " + urdf_path + ": fixed joint '" + uj->name +
               "': expected a massless leaf link (a frame), got link '" + child->name +
               "' with mass or children");
        }
        frames.push_back({child->name, link_index, ToIsometry(uj->parent_to_joint_origin_transform)});
        continue;
      }
      if (uj->type != urdf::Joint::REVOLUTE) {
        Fail("URDF " + urdf_path + ": joint '" + uj->name +
             "': expected type revolute or fixed, got another type");
      }
      if (!uj->limits) Fail("URDF " + urdf_path + ": joint '" + uj->name + "': missing <limit>");
      Joint joint;
      joint.name = uj->name;
      joint.parent_link = link_index;
      joint.X_PJ = ToIsometry(uj->parent_to_joint_origin_transform);
      joint.axis = Eigen::Vector3d(uj->axis.x, uj->axis.y, uj->axis.z);
      if (joint.axis.norm() < 1e-9) Fail("URDF " + urdf_path + ": joint '" + uj->name + "': zero axis");
      joint.axis.normalize();
      joint.lower = uj->limits->lower;
      joint.upper = uj->limits->upper;
      joint.actuator.torque_limit = uj->limits->effort;
      joint.actuator.velocity_limit = uj->limits->velocity;
      if (uj->mimic) {
        joint.mimic_multiplier = uj->mimic->multiplier;
        joint.mimic_offset = uj->mimic->offset;
      }
      mimic_names.push_back(uj->mimic ? uj->mimic->joint_name : "");
      Link link = make_link(*child);
      if (!(link.mass > 0)) {
        Fail("URDF " + urdf_path + ": link '" + child->name + "': expected <inertial> with mass > 0");
      }
      link.parent_joint = static_cast<int>(joints.size());
      joint.child_link = static_cast<int>(links.size());
      links.push_back(link);
      joints.push_back(joint);
      walk(*child, joint.child_link);
    }
  };
  urdf::LinkConstSharedPtr root = urdf->getRoot();
  links.push_back(make_link(*root));
  if (!(links[0].mass > 0)) Fail("URDF " + urdf_path + ": root link '" + root->name + "' has no mass");
  walk(*root, 0);
  for (size_t j = 0; j < joints.size(); ++j) {
    if (mimic_names[j].empty()) continue;
    int target = -1;
    for (size_t k = 0; k < joints.size(); ++k) {
      if (joints[k].name == mimic_names[j]) target = static_cast<int>(k);
    }
    if (target < 0 || target >= static_cast<int>(j)) {
      Fail("URDF " + urdf_path + ": joint '" + joints[j].name + "': mimics '" + mimic_names[j] +
           "', expected an earlier revolute joint");
    }
    joints[j].mimic_joint = target;
  }
  RobotModel model(urdf->getName(), std::move(links), std::move(joints), std::move(frames));

  // --- Sidecar ---
  const toml::table doc = ReadSidecar(sidecar_path);
  const TomlTableReader top(sidecar_path, doc);
  {
    const TomlTableReader robot = top.Table("robot");
    robot.String("name");
    robot.String("urdf");
    robot.RejectUnknown();
  }
  std::map<std::string, ActuatorParams> types;
  std::vector<std::string> type_names;
  {
    const TomlTableReader t = top.Table("actuator_types");
    for (const auto& [k, v] : t.table()) {
      const std::string type(k.str());
      types[type] = ReadActuatorType(t.Table(type), type);
      type_names.push_back(type);
    }
  }
  {
    const TomlTableReader map = top.Table("joint_actuators");
    for (int j = 0; j < model.num_joints(); ++j) {
      const Joint& joint = model.joints()[j];
      const std::string type = map.Choice(joint.name, type_names);
      ActuatorParams a = types.at(type);
      auto mismatch = [&](double urdf_value, double sidecar_value) {
        return std::abs(urdf_value - sidecar_value) > 1e-9 * std::max(1.0, std::abs(sidecar_value));
      };
      if (mismatch(joint.actuator.torque_limit, a.torque_limit) ||
          mismatch(joint.actuator.velocity_limit, a.velocity_limit)) {
        std::ostringstream expected, got;
        expected << "an actuator type with the effort " << joint.actuator.torque_limit << " N m and velocity "
                 << joint.actuator.velocity_limit << " rad/s of URDF " << urdf_path;
        got << "'" << type << "' with torque_limit_Nm " << a.torque_limit << " and velocity_limit_rad_s "
            << a.velocity_limit;
        map.Fail(joint.name, expected.str(), got.str());
      }
      model.SetActuator(j, a);
    }
    map.RejectUnknown();
  }
  {
    const TomlTableReader t = top.Table("actuation");
    ActuationParams a;
    a.control_period = t.PositiveNumber("control_period_s");
    a.delay_cycles = static_cast<int>(t.Integer("delay_cycles", 1, 1000000));
    t.RejectUnknown();
    model.SetActuationParams(a);
  }
  {
    const TomlTableReader sensors = top.Table("sensors");
    const TomlTableReader enc = sensors.Table("encoder");
    EncoderParams encoder;
    encoder.bits = static_cast<int>(enc.Integer("bits", 1, 1000000));
    encoder.noise_sd = enc.NumberInRange("noise_sd_deg", 0, kInf) * M_PI / 180.0;
    enc.RejectUnknown();
    const TomlTableReader imu_t = sensors.Table("imu");
    ImuParams imu;
    const std::vector<double> p_TImu = imu_t.Numbers("position_in_torso_m", 3);
    imu.p_TImu = Eigen::Vector3d(p_TImu[0], p_TImu[1], p_TImu[2]);
    imu.angle_noise_sd = imu_t.NumberInRange("angle_noise_sd_deg", 0, kInf) * M_PI / 180.0;
    imu.gyro_noise_sd = imu_t.NumberInRange("gyro_noise_sd_rad_s", 0, kInf);
    imu.accel_noise_sd = imu_t.NumberInRange("accel_noise_sd_m_s2", 0, kInf);
    imu_t.RejectUnknown();
    sensors.RejectUnknown();
    model.SetSensorParams(encoder, imu);
  }
  {
    const TomlTableReader t = top.Table("contact");
    ContactParams c;
    c.foot_friction = t.NumberInRange("foot_friction", 0, kInf);
    c.link_friction = t.NumberInRange("link_friction", 0, kInf);
    c.restitution = t.NumberInRange("restitution", 0, kInf);
    t.RejectUnknown();
    model.SetContactParams(c);
  }
  {
    std::set<std::string> joint_names;
    for (const Joint& joint : model.joints()) joint_names.insert(joint.name);
    const TomlTableReader poses = top.Table("poses");
    for (const auto& [k, v] : poses.table()) {
      const std::string pose_name(k.str());
      const TomlTableReader p = poses.Table(pose_name);
      p.RejectUnknown(joint_names);
      Eigen::VectorXd q = model.ZeroConfiguration();
      for (const auto& [jk, jv] : p.table()) {
        const std::string joint_name(jk.str());
        const int j = model.JointIndex(joint_name);
        q[j] = p.Number(joint_name) * M_PI / 180.0;
        const Joint& joint = model.joints()[j];
        if (q[j] < joint.lower - 1e-12 || q[j] > joint.upper + 1e-12) {
          std::ostringstream range;
          range << "an angle within [" << joint.lower * 180 / M_PI << ", " << joint.upper * 180 / M_PI
                << "] deg";
          p.Fail(joint_name, range.str());
        }
      }
      model.AddPose(pose_name, q);
    }
  }
  // The PT2 motor-model tables are read by robot_model/pt2_parameters_io.h.
  top.RejectUnknown({"pt2"});
  return model;
}

RobotModel LoadRobotModel(const std::string& sidecar_path) {
  const toml::table doc = ReadSidecar(sidecar_path);
  const std::string urdf = TomlTableReader(sidecar_path, doc).Table("robot").String("urdf");
  const std::filesystem::path urdf_path = std::filesystem::path(sidecar_path).parent_path() / urdf;
  return LoadRobotModel(urdf_path.string(), sidecar_path);
}

std::string DefaultDataDir() {
  if (const char* dir = std::getenv("KICKBENCH_DATA_DIR"); dir != nullptr && *dir != '\0') {
    return dir;
  }
  return KICKBENCH_DEFAULT_DATA_DIR;
}

std::string DefaultSidecarPath() { return DefaultDataDir() + "/nao_v5.toml"; }

}  // namespace kickbench::robot_model
