#include "robot_model/robot_model.h"

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "robot_model/kinematics.h"
#include "tests/robot_model/test_util.h"

namespace kickbench::robot_model {
namespace {

using ::testing::HasSubstr;
using testing::DefaultModel;

TEST(RobotModel, HasAllJointsWithCoupledHipYawPitch) {
  const RobotModel& model = DefaultModel();
  // 26 revolute joints in the URDF, RHipYawPitch driven by the LHipYawPitch motor: 25 DOF.
  EXPECT_EQ(model.num_joints(), 26);
  int independent = 0;
  for (const Joint& j : model.joints()) independent += j.mimic_joint < 0;
  EXPECT_EQ(independent, 25);
  const Joint& r = model.joints()[model.JointIndex("RHipYawPitch")];
  EXPECT_EQ(r.mimic_joint, model.JointIndex("LHipYawPitch"));
  Eigen::VectorXd q = model.ZeroConfiguration();
  q[model.JointIndex("LHipYawPitch")] = -0.3;
  EXPECT_DOUBLE_EQ(model.EnforceCoupling(q)[model.JointIndex("RHipYawPitch")], -0.3);
}

TEST(RobotModel, ZeroPoseMassCenterOfMassAndSoles) {
  const RobotModel& model = DefaultModel();
  EXPECT_NEAR(model.total_mass(), 5.305, 0.001 * 5.305);
  // The masses are placed mirror-symmetrically (robot_model/mirror.h): the CoM is on x-z.
  EXPECT_NEAR(ComputeCenterOfMass(model, model.ZeroConfiguration()).y(), 0.0, 0.0005);
  const auto X = ComputeLinkPoses(model, model.ZeroConfiguration());
  for (const char* sole : {"LSole", "RSole"}) {
    // Foot height 45.19 mm (Aldebaran's documentation): 85 + 100 + 102.9 + 45.19 mm.
    EXPECT_NEAR(FramePose(model, X, model.FrameIndex(sole)).translation().z(), -0.33309, 1e-12);
  }
}

// Characterisation (the model's own figure, no published source): zero-pose CoM x and z
// (21.18, -35.55) mm in the torso frame, measured 2026-12-16 at 9fdfb85 (`kickbench robot info
// --pose zero`, docs/robot_model.md); a corrected inertial table moves it: re-measure, update.
TEST(RobotModel, Characterisation_ZeroPoseCenterOfMassHeightAndForwardOffset) {
  const RobotModel& model = DefaultModel();
  const Eigen::Vector3d com = ComputeCenterOfMass(model, model.ZeroConfiguration());
  EXPECT_NEAR(com.x(), 0.0212, 0.0005);
  EXPECT_NEAR(com.z(), -0.0356, 0.0005);
}

TEST(RobotModel, SidecarParametersAreRead) {
  const RobotModel& model = DefaultModel();
  const Joint& knee = model.joints()[model.JointIndex("LKneePitch")];
  EXPECT_EQ(knee.actuator.type, "leg_131");
  EXPECT_DOUBLE_EQ(knee.actuator.gear_ratio, 130.85);
  // The V5 type-1 motor's 8300 rpm through the 130.85 gear, and its 68 mN m stall torque.
  EXPECT_NEAR(knee.actuator.velocity_limit, 8300 * 2 * M_PI / 60 / 130.85, 1e-8);
  EXPECT_NEAR(knee.actuator.torque_limit, 0.068 * 130.85, 1e-9);
  EXPECT_DOUBLE_EQ(knee.actuator.speed_loop_gain, 19.0);
  EXPECT_EQ(model.actuation().delay_cycles, 3);
  EXPECT_NEAR(model.encoder().resolution(), 2 * M_PI / 4096, 1e-15);
  EXPECT_NEAR(model.Pose("stand")[model.JointIndex("RKneePitch")], 50 * M_PI / 180, 1e-12);
}

// The text of one file of the default description.
std::string DefaultFile(const std::string& name) {
  std::ifstream in(DefaultDataDir() + "/" + name);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// "nao_v5.toml:N", N the first line of the default sidecar that starts with `text`, plus
// `below` (for a line an edit inserts).
std::string SidecarLine(const std::string& text, int below = 0) {
  std::istringstream in(DefaultFile("nao_v5.toml"));
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.rfind(text, 0) == 0) return "nao_v5.toml:" + std::to_string(n + below);
  }
  ADD_FAILURE() << "no line starts with " << text;
  return "";
}

// Copies the default description to a temporary directory, applying a regex edit to one
// of the two files, and returns the loader's error message with the directory taken out of
// the file names.
std::string LoadErrorAfterEdit(const std::string& file, const std::string& pattern,
                               const std::string& replacement) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("kickbench_rm_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  for (const char* name : {"nao_v5.urdf", "nao_v5.toml"}) {
    std::string text = DefaultFile(name);
    if (file == name) {
      const std::string edited = std::regex_replace(text, std::regex(pattern), replacement,
                                                    std::regex_constants::format_first_only);
      EXPECT_NE(edited, text) << "pattern did not match: " << pattern;
      text = edited;
    }
    std::ofstream(dir / name) << text;
  }
  std::string message = "no error";
  try {
    LoadRobotModel((dir / "nao_v5.toml").string());
  } catch (const std::invalid_argument& e) {
    message = e.what();
  }
  fs::remove_all(dir);
  const std::string prefix = (dir / "").string();
  for (size_t at; (at = message.find(prefix)) != std::string::npos;) message.erase(at, prefix.size());
  return message;
}

TEST(RobotModelErrors, MissingFile) {
  try {
    LoadRobotModel("/nonexistent/robot.toml");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/robot.toml: cannot open file"));
  }
}

TEST(RobotModelErrors, MalformedUrdf) {
  const std::string msg = LoadErrorAfterEdit("nao_v5.urdf", "</robot>", "");
  EXPECT_THAT(msg, HasSubstr("nao_v5.urdf"));
  EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
}

TEST(RobotModelErrors, UrdfLinkWithoutMass) {
  const std::string msg = LoadErrorAfterEdit(
      "nao_v5.urdf", R"(<mass value="0.30142"/>)", R"(<mass value="0"/>)");
  EXPECT_THAT(msg, HasSubstr("LTibia"));
}

// Found by fuzzing: urdfdom leaked its link tree when a joint's child was its own parent (or a
// link had two parents) and parseURDF then failed; such joints are refused before urdfdom runs.
TEST(RobotModelErrors, UrdfJointsThatDoNotFormATree) {
  EXPECT_EQ(LoadErrorAfterEdit("nao_v5.urdf", R"(<child link="RTibia"/>)", R"(<child link="RThigh"/>)"),
            "URDF nao_v5.urdf: joint 'RKneePitch': expected a child link other than its parent, got 'RThigh' for both");
  EXPECT_EQ(LoadErrorAfterEdit("nao_v5.urdf", R"(<child link="RTibia"/>)", R"(<child link="LTibia"/>)"),
            "URDF nao_v5.urdf: joint 'RKneePitch': expected each link to be the child of one joint, got a second "
            "parent for link 'LTibia'");
}

// Sidecar errors are one line "file:line: key '<dotted key>': expected ..., got ..."
// (robot_model/toml_reader.h).
TEST(RobotModelErrors, SidecarUnknownKey) {
  const std::string msg = LoadErrorAfterEdit("nao_v5.toml", R"(bits = 12)", "bits = 12\nbitz = 3");
  EXPECT_EQ(msg, SidecarLine("bits = 12", 1) +
                     ": unknown key 'sensors.encoder.bitz' (expected one of bits, noise_sd_deg)");
}

TEST(RobotModelErrors, SidecarWrongType) {
  const std::string msg =
      LoadErrorAfterEdit("nao_v5.toml", R"(delay_cycles = 3)", R"(delay_cycles = "three")");
  EXPECT_EQ(msg, SidecarLine("delay_cycles = ") +
                     ": key 'actuation.delay_cycles': expected an integer in [1, 1000000], got string "
                     "'three'");
}

TEST(RobotModelErrors, SidecarMissingKey) {
  const std::string msg = LoadErrorAfterEdit("nao_v5.toml", R"(noise_sd_deg = 0.01)", "");
  EXPECT_EQ(msg, SidecarLine("[sensors.encoder]") + ": missing key 'sensors.encoder.noise_sd_deg'");
}

TEST(RobotModelErrors, SidecarNonFiniteOrMisshapenVector) {
  const std::string line = SidecarLine("position_in_torso_m = ");
  EXPECT_EQ(LoadErrorAfterEdit("nao_v5.toml", R"(position_in_torso_m = \[[^\]]*\])",
                               "position_in_torso_m = [nan, 0.0, 0.0]"),
            line + ": key 'sensors.imu.position_in_torso_m': expected an array of 3 numbers, got an array "
                   "[ nan, 0.0, 0.0 ]");
  EXPECT_EQ(LoadErrorAfterEdit("nao_v5.toml", R"(position_in_torso_m = \[[^\]]*\])",
                               "position_in_torso_m = [1.0, 2.0]"),
            line + ": key 'sensors.imu.position_in_torso_m': expected an array of 3 numbers, got an array "
                   "[ 1.0, 2.0 ]");
}

TEST(RobotModelErrors, SidecarUnknownActuatorType) {
  const std::string msg =
      LoadErrorAfterEdit("nao_v5.toml", R"(HeadYaw = "arm_150")", R"(HeadYaw = "arm_151")");
  EXPECT_EQ(msg, SidecarLine("HeadYaw = ") +
                     ": key 'joint_actuators.HeadYaw': expected \"arm_150\", \"arm_173\", \"hand\", "
                     "\"leg_131\", \"leg_201\" or \"wrist_51\", got string 'arm_151'");
}

TEST(RobotModelErrors, SidecarDisagreesWithUrdf) {
  const std::string msg = LoadErrorAfterEdit("nao_v5.toml", R"(torque_limit_Nm = 8.8978)",
                                             "torque_limit_Nm = 9.5");
  // LHipPitch is the first joint of type leg_131 in the model's joint order.
  EXPECT_EQ(msg, SidecarLine("LHipPitch = \"") +
                     ": key 'joint_actuators.LHipPitch': expected an actuator type with the effort 8.8978 N m "
                     "and velocity 6.64252 rad/s of URDF nao_v5.urdf, got 'leg_131' with torque_limit_Nm 9.5 "
                     "and velocity_limit_rad_s 6.64252");
}

TEST(RobotModelErrors, PoseOutsideLimits) {
  const std::string msg = LoadErrorAfterEdit("nao_v5.toml", R"(LKneePitch = 50.0)", "LKneePitch = 150.0");
  EXPECT_EQ(msg, SidecarLine("LKneePitch = 50") +
                     ": key 'poses.stand.LKneePitch': expected an angle within [-5.29, 121.04] deg, got "
                     "floating-point 150.0");
}

TEST(RobotModelErrors, PoseOfAnUnknownJoint) {
  const std::string msg = LoadErrorAfterEdit("nao_v5.toml", R"(LKneePitch = 50.0)", "LKnee = 50.0");
  EXPECT_THAT(msg, ::testing::StartsWith(SidecarLine("LKneePitch = 50") +
                                       ": unknown key 'poses.stand.LKnee' (expected one of HeadPitch, "));
  EXPECT_THAT(msg, ::testing::EndsWith(", RWristYaw)"));
}

TEST(RobotModelErrors, SidecarSyntax) {
  const std::string msg = LoadErrorAfterEdit("nao_v5.toml", R"(\[contact\])", "[contact");
  EXPECT_THAT(msg, ::testing::StartsWith(SidecarLine("[contact]") + ": invalid TOML: "));
  EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
}

}  // namespace
}  // namespace kickbench::robot_model
