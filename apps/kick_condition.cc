#include "apps/kick_condition.h"

#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>
#include <stdexcept>

#include "apps/output.h"
#include "robot_model/kinematics.h"
#include "stats/kick_statistics.h"

namespace kickbench::apps {

kickstack::KickType ParseKickType(const std::string& option, const std::string& value) {
  if (value == "dmp") return kickstack::KickType::kDmp;
  if (value == "keyframe") return kickstack::KickType::kKeyframe;
  throw std::invalid_argument(option + ": expected keyframe or dmp, got '" + value + "'");
}

robot_model::Side ParseLeg(const std::string& option, const std::string& value) {
  if (value == "left") return robot_model::Side::kLeft;
  if (value == "right") return robot_model::Side::kRight;
  throw std::invalid_argument(option + ": expected left or right, got '" + value + "'");
}

KickSetup::KickSetup(const robot_model::RobotModel& model)
    : model_(model),
      resources_(kickstack::KickEngineResources::Create(
          model, kickstack::LoadKeyframeKick(kickstack::DefaultKeyframeKickPath()))) {}

Eigen::Vector2d KickSetup::NominalBall(robot_model::Side leg) const {
  const auto X = robot_model::ComputeLinkPoses(model_, model_.Pose("stand"));
  const auto& geometry = resources_->balancer->leg(leg);
  const Eigen::Vector3d p_TKick = robot_model::FramePose(model_, X, geometry.sole_frame).translation();
  const kickstack::KickEngineParams& p = resources_->params;
  Eigen::Vector3d end = resources_->kick_dmp->demo_goal_position();
  if (leg == robot_model::Side::kRight) end.y() = -end.y();
  // Inverse of the engine's kick target: ball.x = goal.x + foot length + radius, ball.y = goal.y.
  return Eigen::Vector2d(p_TKick.x() + end.x() + p.foot_length_m + p.ball_radius_m, p_TKick.y() + end.y());
}

harness::TrialSpec KickSetup::Spec(const KickCondition& c, uint64_t suite_seed, int index) const {
  harness::TrialSpec s;
  s.condition = c.name;
  s.index = index;
  s.seed = harness::TrialSeed(suite_seed, c.name, index);
  s.p_WBall = NominalBall(c.leg) + c.ball_offset;
  s.kick_direction = 0.0;
  s.perturbations = c.perturbations;
  return s;
}

harness::ControllerFactory KickSetup::Factory(const KickCondition& c) const {
  auto resources = resources_;
  return [resources, c](const robot_model::RobotModel&, const harness::TrialSpec&,
                        const harness::TrialContext& context) {
    kickstack::KickRequest r;
    r.type = c.kick;
    r.kick_leg = c.leg;
    r.p_WBall = context.p_WBall_perceived;
    r.speed_fraction = c.speed_fraction;
    return std::make_unique<kickstack::KickEngine>(resources, r);
  };
}

namespace {

nlohmann::json Summary(const stats::SampleSummary& s, double scale = 1.0) {
  return {{"mean", s.mean * scale}, {"sd", s.sd * scale},
          {"ci95_low", s.ci_low * scale}, {"ci95_high", s.ci_high * scale}};
}

}  // namespace

nlohmann::json SummarizeCondition(const KickCondition& c, const std::vector<harness::TrialOutcome>& outcomes) {
  const int n = static_cast<int>(outcomes.size());
  Eigen::MatrixXd start(n, 2), rest(n, 2);
  std::map<std::string, int> statuses;
  int falls = 0;
  double contact_speed = 0;
  int contacts = 0;
  for (int i = 0; i < n; ++i) {
    start.row(i) = outcomes[i].p_WBallStart.transpose();
    rest.row(i) = outcomes[i].p_WBallRest.transpose();
    ++statuses[outcomes[i].status];
    falls += outcomes[i].fell;
    if (outcomes[i].contact_time >= 0) {
      contact_speed += outcomes[i].contact_link_speed;
      ++contacts;
    }
  }
  nlohmann::json j;
  j["condition"] = c.name;
  j["kick"] = kickstack::KickTypeName(c.kick);
  j["leg"] = robot_model::SideName(c.leg);
  j["ball_offset_mm"] = {c.ball_offset.x() * 1e3, c.ball_offset.y() * 1e3};
  j["speed_fraction"] = c.speed_fraction;
  j["kicks"] = n;
  j["falls"] = falls;
  j["statuses"] = statuses;
  j["mean_contact_speed_m_s"] = contacts > 0 ? contact_speed / contacts : 0.0;
  if (n >= 2) {
    const stats::KickStatistics s = stats::ComputeKickStatistics(start, rest);
    j["avg_distance_m"] = s.distance_m.mean;
    j["distance_m"] = Summary(s.distance_m);
    j["avg_angular_deviation_deg"] = s.angular_deviation_deg.mean;
    j["angular_deviation_deg"] = Summary(s.angular_deviation_deg);
    j["avg_ball_location_cm"] = {s.lateral_m.mean * 100, s.forward_m.mean * 100};
    j["lateral_cm"] = Summary(s.lateral_m, 100);
    j["forward_cm"] = Summary(s.forward_m, 100);
    if (s.royston) {
      j["royston_h"] = s.royston->h;
      j["royston_p"] = s.royston->p_value;
      j["normal"] = s.normally_distributed;
    } else {
      j["royston_h"] = nullptr;
      j["royston_p"] = nullptr;
      j["royston_unavailable"] = s.royston_unavailable;
    }
  }
  return j;
}

void PrintConditionTable(const std::vector<nlohmann::json>& summaries) {
  std::printf("%-16s %5s %5s %9s %9s %18s %8s %9s %6s\n", "condition", "kicks", "falls", "dist_m",
              "angle_deg", "location_cm", "H", "p", "normal");
  for (const auto& s : summaries) {
    const bool has_h = s.contains("royston_h") && !s["royston_h"].is_null();
    std::printf("%-16s %5d %5d %9.2f %9.2f (%7.2f, %7.2f) %8.3f %9.3g %6s\n",
                s["condition"].get<std::string>().c_str(), s["kicks"].get<int>(), s["falls"].get<int>(),
                s.value("avg_distance_m", 0.0), s.value("avg_angular_deviation_deg", 0.0),
                s.contains("avg_ball_location_cm") ? s["avg_ball_location_cm"][0].get<double>() : 0.0,
                s.contains("avg_ball_location_cm") ? s["avg_ball_location_cm"][1].get<double>() : 0.0,
                has_h ? s["royston_h"].get<double>() : NAN, has_h ? s["royston_p"].get<double>() : NAN,
                has_h ? (s["normal"].get<bool>() ? "yes" : "no") : "-");
  }
}

void WriteKickTrace(const robot_model::RobotModel& model, const KickSetup& setup,
                    const KickCondition& c, const harness::TrialSpec& spec, const std::string& dir) {
  std::ostringstream csv;
  csv << "t_s,phase,zmp_ref_x_m,zmp_ref_y_m,zmp_est_x_m,zmp_est_y_m,com_target_x_m,com_target_y_m,"
         "com_target_z_m,com_est_x_m,com_est_y_m,com_est_z_m,kick_foot_x_m,kick_foot_y_m,kick_foot_z_m,"
         "cop_x_m,cop_y_m,floor_force_N,torso_tilt_deg,ball_x_m,ball_y_m,ball_z_m,torso_roll_cmd_deg,"
         "torso_pitch_cmd_deg,torso_roll_imu_deg,torso_pitch_imu_deg";
  for (const auto& j : model.joints()) csv << ",cmd_" << j.name << "_rad";
  for (const auto& j : model.joints()) csv << ",meas_" << j.name << "_rad";
  csv << "\n";
  char buf[64];
  auto put = [&](double x) {
    std::snprintf(buf, sizeof buf, ",%.6g", x);
    csv << buf;
  };
  const harness::TrialObserver observer = [&](const harness::SimWorld& world, const kickstack::Controller& ctrl,
                                              const harness::SensorReading& reading,
                                              const Eigen::VectorXd& command) {
    const auto& engine = dynamic_cast<const kickstack::KickEngine&>(ctrl);
    const kickstack::KickEngineTrace& t = engine.trace();
    std::snprintf(buf, sizeof buf, "%.3f", reading.time);
    csv << buf << "," << ctrl.Phase();
    for (double x : {t.zmp_reference.x(), t.zmp_reference.y(), t.zmp_estimate.x(), t.zmp_estimate.y(),
                     t.com_target.x(), t.com_target.y(), t.com_target.z(), t.com_estimate.x(),
                     t.com_estimate.y(), t.com_estimate.z(), t.kick_foot.x(), t.kick_foot.y(), t.kick_foot.z(),
                     world.last_cycle_contacts().p_WCop.x(), world.last_cycle_contacts().p_WCop.y(),
                     world.last_cycle_contacts().floor_normal_force, world.TorsoTilt() * 180 / M_PI,
                     world.ball_state().p_WBall.x(), world.ball_state().p_WBall.y(),
                     world.ball_state().p_WBall.z(), t.torso_command.roll_rad * 180 / M_PI,
                     t.torso_command.pitch_rad * 180 / M_PI, reading.torso_roll * 180 / M_PI,
                     reading.torso_pitch * 180 / M_PI}) {
      put(x);
    }
    for (int j = 0; j < command.size(); ++j) put(command[j]);
    for (int j = 0; j < reading.joint_angles.size(); ++j) put(reading.joint_angles[j]);
    csv << "\n";
  };
  harness::RunTrial(model, spec, setup.Factory(c), observer);
  WriteFileAtomically(dir + "/trace.csv", csv.str());
}

}  // namespace kickbench::apps
