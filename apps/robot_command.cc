// `kickbench robot info [--pose zero|stand] [--json] [--robot SIDECAR.toml]`
#include <cmath>
#include <cstdio>
#include <iostream>

#include <nlohmann/json.hpp>

#include "apps/command.h"
#include "apps/output.h"
#include "robot_model/kinematics.h"
#include "robot_model/robot_model.h"

namespace kickbench::apps {
namespace {

struct RobotInfoOptions {
  std::string pose = "zero";
  std::string robot;
  bool json = false;
};

nlohmann::json Vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

int RunRobotInfo(const RobotInfoOptions& o) {
  const robot_model::RobotModel model =
      LoadRobotOption(o.robot);
  const Eigen::VectorXd q = model.Pose(o.pose);
  const auto X = robot_model::ComputeLinkPoses(model, q);
  const Eigen::Vector3d com = robot_model::ComputeCenterOfMass(model, X);
  nlohmann::json j;
  j["robot"] = model.name();
  j["pose"] = o.pose;
  j["frame"] = "torso (x forward, y left, z up, origin at the torso joint centre)";
  j["total_mass_kg"] = model.total_mass();
  j["com_in_torso_m"] = Vec(com);
  j["links"] = nlohmann::json::array();
  for (int i = 0; i < model.num_links(); ++i) {
    j["links"].push_back({{"name", model.links()[i].name},
                          {"mass_kg", model.links()[i].mass},
                          {"origin_in_torso_m", Vec(X[i].translation())}});
  }
  j["frames"] = nlohmann::json::array();
  for (int f = 0; f < static_cast<int>(model.frames().size()); ++f) {
    j["frames"].push_back({{"name", model.frames()[f].name},
                           {"origin_in_torso_m", Vec(robot_model::FramePose(model, X, f).translation())}});
  }
  j["joints"] = nlohmann::json::array();
  for (const auto& joint : model.joints()) {
    nlohmann::json e = {{"name", joint.name},
                        {"axis", Vec(joint.axis)},
                        {"lower_rad", joint.lower},
                        {"upper_rad", joint.upper},
                        {"velocity_limit_rad_s", joint.actuator.velocity_limit},
                        {"torque_limit_Nm", joint.actuator.torque_limit},
                        {"gear_ratio", joint.actuator.gear_ratio},
                        {"angle_rad", q[&joint - &model.joints()[0]]}};
    if (joint.mimic_joint >= 0) e["coupled_to"] = model.joints()[joint.mimic_joint].name;
    j["joints"].push_back(e);
  }
  if (o.json) {
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::printf("%s, pose '%s' (torso frame, mm)\n", model.name().c_str(), o.pose.c_str());
  std::printf("total mass  %.4f kg\n", model.total_mass());
  std::printf("CoM         (%.2f, %.2f, %.2f) mm\n", com.x() * 1e3, com.y() * 1e3, com.z() * 1e3);
  for (int f = 0; f < static_cast<int>(model.frames().size()); ++f) {
    const Eigen::Vector3d p = robot_model::FramePose(model, X, f).translation();
    std::printf("%-11s (%.2f, %.2f, %.2f) mm\n", model.frames()[f].name.c_str(), p.x() * 1e3,
                p.y() * 1e3, p.z() * 1e3);
  }
  std::printf("\n%-15s %9s %9s %9s %8s %9s  %s\n", "joint", "angle_deg", "lower_deg", "upper_deg",
              "vmax_r/s", "tmax_Nm", "coupling");
  for (const auto& joint : model.joints()) {
    const int idx = static_cast<int>(&joint - &model.joints()[0]);
    std::printf("%-15s %9.2f %9.2f %9.2f %8.2f %9.2f  %s\n", joint.name.c_str(), q[idx] * 180 / M_PI,
                joint.lower * 180 / M_PI, joint.upper * 180 / M_PI, joint.actuator.velocity_limit,
                joint.actuator.torque_limit,
                joint.mimic_joint >= 0 ? ("= " + model.joints()[joint.mimic_joint].name).c_str() : "");
  }
  return 0;
}

}  // namespace

void RegisterRobotCommand(CLI::App& app, CommandRegistry& registry) {
  CLI::App* robot = app.add_subcommand("robot", "The robot description: mass, CoM, frames, joints");
  robot->require_subcommand(1);
  auto o = std::make_shared<RobotInfoOptions>();
  CLI::App* info = robot->add_subcommand("info", "Total mass, CoM and link origins in the torso frame, joints with limits");
  info->add_option("--pose", o->pose, "Configuration: zero (all joints 0) or a pose of the sidecar (stand)")
      ->capture_default_str();
  AddRobotOption(info, &o->robot);
  info->add_flag("--json", o->json, "Machine-readable output on stdout");
  registry.Add(info, [o] { return RunRobotInfo(*o); });
}

}  // namespace kickbench::apps
