// A standing robot and a rolling ball: the `kickbench sim` run and the ball-physics checks.
//
// The robot is placed in a pose (default "stand") and holds it (the command never changes);
// the ball is launched at a speed and heading, either rolling without slip (spin = v / r) or
// sliding without spin. Every control cycle is recorded. Thread-safe: builds its own world.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "harness/world.h"
#include "robot_model/robot_model.h"

namespace kickbench::harness {

struct StandingSimOptions {
  double duration = 10.0;            // s
  uint64_t seed = 1;
  std::string pose = "stand";
  bool with_robot = true;            // false: the robot is placed far away (ball-only checks)
  Eigen::Vector2d p_WBall = Eigen::Vector2d(0.5, 0.0);  // ball start on the field, m
  double ball_speed = 0.0;           // m/s
  double ball_heading = 0.0;         // rad, direction of travel from +x towards +y
  bool ball_sliding = false;         // true: launched without spin
  WorldConfig world;
};

// One control cycle of the run.
struct StandingSimSample {
  double time = 0.0;
  Eigen::Vector3d p_WTorso = Eigen::Vector3d::Zero();
  double torso_roll = 0.0, torso_pitch = 0.0, torso_tilt = 0.0;  // rad (truth)
  BallState ball;
  Eigen::VectorXd q_command, q_measured;  // rad (num_joints)
};

struct BallRollSummary {
  double distance = 0.0;          // m, start to final position (horizontal)
  double lateral_drift = 0.0;     // m, largest distance from the launch line
  double deceleration = 0.0;      // m/s^2, least-squares slope of the speed while rolling
  double stop_time = -1.0;        // s after launch at which the speed fell below 1 mm/s; -1: never
  double slip_end_time = -1.0;    // s at which the contact point stopped slipping
  double speed_at_slip_end = 0.0; // m/s
};

struct StandingSimResult {
  std::vector<StandingSimSample> samples;
  bool fell = false;
  double fall_time = -1.0;
  double torso_height_change_after_0_5s = 0.0;  // m, max - min after 0.5 s
  double max_tilt_after_0_5s = 0.0;             // rad
  BallRollSummary ball;
  double wall_time = 0.0;                       // s
};

StandingSimResult RunStandingSim(const robot_model::RobotModel& model,
                                 const StandingSimOptions& options);

// Summary of a ball trajectory (samples of one run), launched at `launch_speed` along
// `heading`. The deceleration is fitted over the rolling phase, from the end of slipping to
// the speed falling below 5 % of its value there.
BallRollSummary AnalyzeBallRoll(const std::vector<StandingSimSample>& samples, double radius,
                                double heading);

// Writes the per-cycle trace as CSV (header row, SI units in the column names).
void WriteStandingTraceCsv(const robot_model::RobotModel& model,
                           const std::vector<StandingSimSample>& samples, std::ostream& out);

}  // namespace kickbench::harness
