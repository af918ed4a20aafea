// The immutable robot description: links (mass, centre of mass, inertia, collision shapes),
// revolute joints (origin, axis, limits, coupling), named frames (the soles), the actuator,
// sensor and contact parameters of the sidecar, and named poses.
//
// Loaded once from a URDF (read with urdfdom) and a TOML sidecar (docs/robot_model.md), then
// shared read-only by every thread (the Model half of the Model/Data split): all member
// functions are const and thread-safe.
//
// Frames: every link has its own frame with its origin at its parent joint; at the zero
// configuration all link frames are parallel to the root link's frame (the torso frame T:
// x forward, y left, z up, origin at the torso joint centre). Joint axes are unit vectors in
// the child link's frame. Units: SI (m, kg, kg m^2, rad, N m, rad/s).
#pragma once

#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace kickbench::robot_model {

// A primitive collision shape in its link's frame. Cylinders run along the shape's own z axis.
// What it touches comes from the URDF collision's name: a name ending in "_floor" touches only
// the floor, one ending in "_ball" only the ball, any other both (docs/robot_model.md, "Foot":
// the sole box carries the robot, the rounded toe meets the ball).
struct CollisionShape {
  enum class Type { kBox, kSphere, kCylinder };
  enum class Touches { kFloorAndBall, kFloor, kBall };
  Type type = Type::kBox;
  Touches touches = Touches::kFloorAndBall;
  bool TouchesFloor() const { return touches != Touches::kBall; }
  bool TouchesBall() const { return touches != Touches::kFloor; }
  Eigen::Isometry3d X_LS = Eigen::Isometry3d::Identity();  // shape pose in the link frame
  Eigen::Vector3d box_size = Eigen::Vector3d::Zero();       // full edge lengths (m), boxes
  double radius = 0.0;                                      // m, spheres and cylinders
  double length = 0.0;                                      // m, cylinders
};

// The 8 corners of a box shape in the shape's own frame (corner c: bit 0 -> +x, bit 1 -> +y,
// bit 2 -> +z half; corners 0-3 are the bottom face). In the link frame: box.X_LS * corner.
std::array<Eigen::Vector3d, 8> BoxCorners(const CollisionShape& box);

// Points on a shape's edges, in the shape's own frame, whose convex hull is the shape (boxes:
// the 8 corners) or approximates it from inside (cylinders: `rim_points` on each end circle,
// a 32-gon's flats lie 0.5 % of the radius inside the circle); none for spheres. For what
// touches a plane: the lowest point, the support polygon.
std::vector<Eigen::Vector3d> ShapeEdgePoints(const CollisionShape& shape, int rim_points = 32);

struct Link {
  std::string name;
  int parent_joint = -1;  // index into joints(); -1 for the root (torso)
  double mass = 0.0;                                          // kg
  Eigen::Vector3d p_LCom = Eigen::Vector3d::Zero();           // centre of mass, link frame
  Eigen::Matrix3d I_Com = Eigen::Matrix3d::Zero();            // inertia about the CoM, link axes
  std::vector<CollisionShape> collisions;
};

// The servo of one actuator type (see harness/actuator.h for the model that uses it).
struct ActuatorParams {
  std::string type;
  double gear_ratio = 1.0;
  double torque_limit = 0.0;       // N m at the joint (stall torque)
  double velocity_limit = 0.0;     // rad/s at the joint (no-load speed)
  double armature = 0.0;           // kg m^2, reflected rotor inertia about the joint axis
  double position_gain = 0.0;      // 1/s: commanded speed per rad of position error
  double velocity_time_constant = 0.0;  // s: first-order filter of the speed command
  double speed_loop_gain = 0.0;    // extra PWM duty per unit of normalised speed error
};

struct Joint {
  std::string name;
  int parent_link = -1;
  int child_link = -1;
  Eigen::Isometry3d X_PJ = Eigen::Isometry3d::Identity();  // joint frame in the parent link
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();        // unit, in the child link frame
  double lower = 0.0, upper = 0.0;                        // rad
  // Coupling (URDF <mimic>): q = mimic_multiplier * q[mimic_joint] + mimic_offset.
  // RHipYawPitch mimics LHipYawPitch: one motor drives both.
  int mimic_joint = -1;
  double mimic_multiplier = 1.0;
  double mimic_offset = 0.0;
  ActuatorParams actuator;
};

// A frame rigidly attached to a link (the URDF's massless links on fixed joints: the soles).
struct Frame {
  std::string name;
  int link = -1;
  Eigen::Isometry3d X_LF = Eigen::Isometry3d::Identity();
};

struct EncoderParams {
  int bits = 12;                 // resolution 2 pi / 2^bits rad
  double noise_sd = 0.0;         // rad, Gaussian before quantisation
  double resolution() const;     // rad
};

struct ImuParams {
  Eigen::Vector3d p_TImu = Eigen::Vector3d::Zero();  // m, in the torso frame
  double angle_noise_sd = 0.0;   // rad
  double gyro_noise_sd = 0.0;    // rad/s
  double accel_noise_sd = 0.0;   // m/s^2
};

struct ContactParams {
  double foot_friction = 1.0;
  double link_friction = 0.8;
  double restitution = 0.0;
};

struct ActuationParams {
  double control_period = 0.01;  // s
  int delay_cycles = 3;          // command at cycle k -> first measured motion at k + delay
};

// Joint indices are positions in joints() and in every configuration vector q
// (num_joints()), in the order of a depth-first walk from the torso.
class RobotModel {
 public:
  // Builds a model from parsed parts; checks the tree (used by the loader and by tests).
  RobotModel(std::string name, std::vector<Link> links, std::vector<Joint> joints,
             std::vector<Frame> frames);

  const std::string& name() const { return name_; }
  const std::vector<Link>& links() const { return links_; }
  const std::vector<Joint>& joints() const { return joints_; }
  const std::vector<Frame>& frames() const { return frames_; }
  int num_links() const { return static_cast<int>(links_.size()); }
  int num_joints() const { return static_cast<int>(joints_.size()); }
  double total_mass() const { return total_mass_; }

  // Index by name; throws std::invalid_argument naming the unknown name.
  int LinkIndex(const std::string& name) const;
  int JointIndex(const std::string& name) const;
  int FrameIndex(const std::string& name) const;
  std::optional<int> FindJoint(const std::string& name) const;

  // The configuration with every coupled joint set from the joint it follows.
  Eigen::VectorXd EnforceCoupling(const Eigen::VectorXd& q) const;
  // q clamped into the joint limits (and coupled).
  Eigen::VectorXd ClampToLimits(const Eigen::VectorXd& q) const;
  Eigen::VectorXd ZeroConfiguration() const { return Eigen::VectorXd::Zero(num_joints()); }

  // Named poses of the sidecar ("stand"), as configurations. Throws for an unknown name.
  Eigen::VectorXd Pose(const std::string& name) const;
  std::vector<std::string> PoseNames() const;

  const EncoderParams& encoder() const { return encoder_; }
  const ImuParams& imu() const { return imu_; }
  const ContactParams& contact() const { return contact_; }
  const ActuationParams& actuation() const { return actuation_; }

  // Set by the loader (the parts of the sidecar that are not per link or joint).
  void SetSensorParams(const EncoderParams& encoder, const ImuParams& imu);
  void SetContactParams(const ContactParams& contact) { contact_ = contact; }
  void SetActuationParams(const ActuationParams& actuation) { actuation_ = actuation; }
  void SetActuator(int joint, const ActuatorParams& actuator);
  void AddPose(const std::string& name, const Eigen::VectorXd& q);

 private:
  std::string name_;
  std::vector<Link> links_;
  std::vector<Joint> joints_;
  std::vector<Frame> frames_;
  std::map<std::string, Eigen::VectorXd> poses_;
  EncoderParams encoder_;
  ImuParams imu_;
  ContactParams contact_;
  ActuationParams actuation_;
  double total_mass_ = 0.0;
};

// Loads a URDF and its TOML sidecar. Every error (missing or malformed file, unknown or
// missing key, wrong type, a URDF and sidecar that disagree) is a std::invalid_argument with a
// one-line message naming the file, the key or element, what was expected and what was found.
RobotModel LoadRobotModel(const std::string& urdf_path, const std::string& sidecar_path);

// Loads a sidecar and the URDF it names (its `robot.urdf` key, relative to the sidecar).
RobotModel LoadRobotModel(const std::string& sidecar_path);

// The directory holding the default robot description: $KICKBENCH_DATA_DIR if set, else the
// source tree's robot_model/data (compiled in).
std::string DefaultDataDir();
// DefaultDataDir() + "/nao_v5.toml".
std::string DefaultSidecarPath();

}  // namespace kickbench::robot_model
