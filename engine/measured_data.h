// The measured data a team records, read with one-line errors and written in the same format
// (by `kickbench synth`, and for tests). Formats (docs/measured_data.md, with examples):
//
//   kick outcomes   CSV, one row per kick: condition, ball_rest_x_m, ball_rest_y_m [, fell,
//                   ball_start_x_m, ball_start_y_m]; `fell` is 0/1 (or false/true); conditions
//                   are those of the suite that says what each was.
//   joint log       CSV, one row per control cycle: t_s, then cmd_<Joint>_rad and
//                   meas_<Joint>_rad for any subset of the model's joints (both for each);
//                   meas at t_k is the encoder read at t_k, cmd at t_k the command sent right
//                   after it. Optional comment lines before the header, `# rig: suspended` (the
//                   torso held, legs free: the paper's step responses) or `# rig: standing`.
//                   Rows at the robot's control period (10 ms), strictly increasing times.
//   ball track      CSV: t_s, ball_x_m, ball_y_m, strictly increasing times (any rate).
//   aggregates      a paper's table per condition: the suites' [conditions.reference] tables.
//
// Frames: the field, x forward from the robot's start pose, as trials.csv. SI units.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "robot_model/robot_model.h"

namespace kickbench::engine {

struct MeasuredKick {
  std::string condition;
  Eigen::Vector2d p_Rest = Eigen::Vector2d::Zero();   // m
  bool has_fell = false, fell = false;
  bool has_start = false;
  Eigen::Vector2d p_Start = Eigen::Vector2d::Zero();  // m
};
std::vector<MeasuredKick> ReadMeasuredKicks(const std::string& path);
std::vector<MeasuredKick> ParseMeasuredKicks(const std::string& text, const std::string& source);
std::string MeasuredKicksCsv(const std::vector<MeasuredKick>& kicks);

enum class Rig { kSuspended, kStanding };
const char* RigName(Rig rig);  // "suspended", "standing"

struct JointLog {
  Rig rig = Rig::kSuspended;
  std::vector<std::string> joints;  // model joint names, in column order
  Eigen::VectorXd t;                // s (samples)
  Eigen::MatrixXd cmd, meas;        // rad (samples x joints)
};
// `model` checks the joint names (and `control_period` the rows' interval).
JointLog ReadJointLog(const std::string& path, const robot_model::RobotModel& model);
JointLog ParseJointLog(const std::string& text, const std::string& source, const robot_model::RobotModel& model);
std::string JointLogCsv(const JointLog& log);

struct BallTrack {
  Eigen::VectorXd t;  // s
  Eigen::MatrixXd p;  // m (samples x 2)
};
BallTrack ReadBallTrack(const std::string& path);
BallTrack ParseBallTrack(const std::string& text, const std::string& source);
std::string BallTrackCsv(const BallTrack& track);

}  // namespace kickbench::engine
