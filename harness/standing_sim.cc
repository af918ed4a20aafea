#include "harness/standing_sim.h"

#include <chrono>
#include <cmath>
#include <ostream>

#include "robot_model/units.h"
#include "stats/csv_writer.h"

namespace kickbench::harness {

StandingSimResult RunStandingSim(const robot_model::RobotModel& model,
                                 const StandingSimOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  WorldConfig config = o.world;
  config.with_ball = true;
  SimWorld world(model, config, o.seed);
  const Eigen::VectorXd command = model.Pose(o.pose);
  world.PlaceRobotStanding(command, 0.0,
                           o.with_robot ? Eigen::Vector2d::Zero() : Eigen::Vector2d(-50.0, -50.0));
  // No robot: out of the Bullet world altogether, so that a step moves the ball alone (as the
  // kicks' fast-forward does; the ball's motion is the same, far faster).
  if (!o.with_robot) world.ReleaseRobot();
  const double r = config.ball.radius;
  const Eigen::Vector3d dir(std::cos(o.ball_heading), std::sin(o.ball_heading), 0.0);
  const Eigen::Vector3d v = o.ball_speed * dir;
  const Eigen::Vector3d w = o.ball_sliding ? Eigen::Vector3d::Zero()
                                           : Eigen::Vector3d(Eigen::Vector3d::UnitZ().cross(v) / r);
  world.PlaceBall(Eigen::Vector3d(o.p_WBall.x(), o.p_WBall.y(), r), v, w);

  StandingSimResult result;
  const int cycles = static_cast<int>(std::lround(o.duration / model.actuation().control_period));
  double z_min = 1e9, z_max = -1e9;
  for (int k = 0; k <= cycles; ++k) {
    const SensorReading reading = world.ReadSensors();
    const RobotState s = world.robot_state();
    StandingSimSample sample;
    sample.time = world.time();
    sample.p_WTorso = s.X_WT.translation();
    const Eigen::Vector2d rp = RollPitch(s.X_WT.linear());
    sample.torso_roll = rp.x();
    sample.torso_pitch = rp.y();
    sample.torso_tilt = world.TorsoTilt();
    sample.ball = world.ball_state();
    sample.q_command = command;
    sample.q_measured = reading.joint_angles;
    if (!result.fell && world.Fallen()) {
      result.fell = true;
      result.fall_time = sample.time;
    }
    if (sample.time >= 0.5 - 1e-9) {
      z_min = std::min(z_min, sample.p_WTorso.z());
      z_max = std::max(z_max, sample.p_WTorso.z());
      result.max_tilt_after_0_5s = std::max(result.max_tilt_after_0_5s, sample.torso_tilt);
    }
    result.samples.push_back(std::move(sample));
    if (k < cycles) world.StepControlCycle(command);
  }
  result.torso_height_change_after_0_5s = z_max > z_min ? z_max - z_min : 0.0;
  result.ball = AnalyzeBallRoll(result.samples, r, o.ball_heading);
  result.wall_time =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

BallRollSummary AnalyzeBallRoll(const std::vector<StandingSimSample>& samples, double radius,
                                double heading) {
  BallRollSummary out;
  if (samples.empty()) return out;
  const Eigen::Vector2d dir(std::cos(heading), std::sin(heading));
  const Eigen::Vector2d normal(-dir.y(), dir.x());
  const Eigen::Vector2d p0 = samples.front().ball.p_WBall.head<2>();
  const double t0 = samples.front().time;
  auto speed = [](const StandingSimSample& s) { return s.ball.v_WBall.head<2>().norm(); };
  // Slip speed of the contact point: v + w x (-r z).
  auto slip = [&](const StandingSimSample& s) {
    const Eigen::Vector3d v_contact =
        s.ball.v_WBall + s.ball.w_WBall.cross(Eigen::Vector3d(0, 0, -radius));
    return v_contact.head<2>().norm();
  };
  size_t roll_start = 0;
  for (size_t i = 0; i < samples.size(); ++i) {
    if (slip(samples[i]) < 1e-3 * std::max(1.0, speed(samples[i]))) {
      roll_start = i;
      out.slip_end_time = samples[i].time - t0;
      out.speed_at_slip_end = speed(samples[i]);
      break;
    }
  }
  for (const auto& s : samples) {
    const Eigen::Vector2d d = s.ball.p_WBall.head<2>() - p0;
    out.lateral_drift = std::max(out.lateral_drift, std::abs(d.dot(normal)));
    if (out.stop_time < 0 && speed(s) < 1e-3 && s.time > t0) out.stop_time = s.time - t0;
  }
  out.distance = (samples.back().ball.p_WBall.head<2>() - p0).norm();
  // Least-squares slope of speed over time in the rolling phase.
  const double v_start = speed(samples[roll_start]);
  double n = 0, st = 0, sv = 0, stt = 0, stv = 0;
  for (size_t i = roll_start; i < samples.size(); ++i) {
    const double v = speed(samples[i]);
    if (v < 0.05 * v_start) break;
    const double t = samples[i].time;
    n += 1;
    st += t;
    sv += v;
    stt += t * t;
    stv += t * v;
  }
  if (n >= 3) out.deceleration = -(n * stv - st * sv) / (n * stt - st * st);
  return out;
}

void WriteStandingTraceCsv(const robot_model::RobotModel& model,
                           const std::vector<StandingSimSample>& samples, std::ostream& out) {
  stats::CsvWriter csv;
  const auto put = [&](const std::string& name, double value) { csv.Number(name, value, "%.9g"); };
  for (const auto& s : samples) {
    csv.Number("t_s", s.time, "%.3f");
    for (int i = 0; i < 3; ++i) put(std::string("torso_") + "xyz"[i] + "_m", s.p_WTorso[i]);
    put("torso_roll_deg", s.torso_roll * kDegPerRad);
    put("torso_pitch_deg", s.torso_pitch * kDegPerRad);
    put("torso_tilt_deg", s.torso_tilt * kDegPerRad);
    for (int i = 0; i < 3; ++i) put(std::string("ball_") + "xyz"[i] + "_m", s.ball.p_WBall[i]);
    put("ball_vx_m_s", s.ball.v_WBall.x());
    put("ball_vy_m_s", s.ball.v_WBall.y());
    for (int j = 0; j < s.q_command.size(); ++j) put("cmd_" + model.joints()[j].name + "_rad", s.q_command[j]);
    for (int j = 0; j < s.q_measured.size(); ++j) put("meas_" + model.joints()[j].name + "_rad", s.q_measured[j]);
    csv.EndRow();
  }
  out << csv.str();
}

}  // namespace kickbench::harness
