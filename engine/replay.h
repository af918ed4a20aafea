// Replay of measured data in simulation (`kickbench replay`): the simulated robot or ball is
// driven with what the log says was done, and its response is set beside what was measured,
// channel by channel, with residuals (measured minus simulated) and a figure.
//   joints: the logged commands drive the robot on the log's rig (the other joints hold the
//           stand pose); the simulated encoders (quantised, no noise: the model's prediction)
//           beside the logged ones.
//   ball:   the simulated ball starts where a line fitted to the track's first samples puts it
//           at the first time, along that line, at the launch speed that fits those samples
//           best; the simulated track is sampled at the logged times.
//   kicks:  each measured condition's kicks are simulated through its suite (as many kicks as
//           were measured), the per-condition means beside the measured ones.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "engine/executor.h"
#include "engine/measured_data.h"
#include "engine/suite.h"
#include "harness/world.h"
#include "robot_model/robot_model.h"

namespace kickbench::engine {

// Residuals of one channel, measured minus simulated.
struct ChannelResidual {
  std::string channel;
  std::string unit;
  int n = 0;
  double mean = 0.0, rms = 0.0, max_abs = 0.0;
};
ChannelResidual Residual(const std::string& channel, const std::string& unit, const Eigen::VectorXd& measured,
                         const Eigen::VectorXd& simulated);

struct JointReplay {
  JointLog log;
  Eigen::MatrixXd sim;  // rad (samples x log joints)
  std::vector<ChannelResidual> residuals;  // one per joint, "meas_<Joint>_rad"
  double rms_rad = 0.0;                    // over every channel and sample
};
// The simulated encoder readings (samples x log joints, rad) for the log's commands on its rig:
// without `noise_seed` noise-free (the model's prediction), with it the model's encoder noise
// from that seed (a measured-like realisation: the discrepancy workflow's null samples).
Eigen::MatrixXd SimulateJointLog(const robot_model::RobotModel& model, const JointLog& log, harness::WorldConfig world,
                                 std::optional<uint64_t> noise_seed = std::nullopt);
// `world`: the plant (effects applied); its sensor noise is switched off here.
JointReplay ReplayJoints(const robot_model::RobotModel& model, const JointLog& log, harness::WorldConfig world);

struct BallReplay {
  BallTrack track;
  Eigen::MatrixXd sim;      // m (samples x 2) at the track's times
  Eigen::Vector2d p_Launch = Eigen::Vector2d::Zero(), v_Launch = Eigen::Vector2d::Zero();  // the fitted start
  std::vector<ChannelResidual> residuals;  // ball_x_m, ball_y_m
  double final_error_m = 0.0;              // distance between the last measured and simulated points
};
// fit_samples: how many of the first samples fix the launch (>= 2): a line through them gives
// the start point and heading, and the launch speed is the one whose simulated positions fit
// them best. sliding: launched without spin (a kicked ball), else rolling.
BallReplay ReplayBall(const robot_model::RobotModel& model, const BallTrack& track, harness::WorldConfig world,
                      int fit_samples = 10, bool sliding = true);

struct KickReplayCondition {
  std::string condition;
  int n = 0;
  Eigen::Vector2d measured_mean = Eigen::Vector2d::Zero(), simulated_mean = Eigen::Vector2d::Zero();  // rest, m
  double measured_distance_m = 0, simulated_distance_m = 0;  // mean start-to-rest
  double measured_sd_m = 0, simulated_sd_m = 0;              // distance SD
  int measured_falls = 0, simulated_falls = 0;
  std::vector<Eigen::Vector2d> measured_rest, simulated_rest;
};
struct KickReplay {
  std::vector<KickReplayCondition> conditions;
  std::vector<ChannelResidual> residuals;  // per condition: distance_m and rest_x_m, rest_y_m of the means
};
// The measured conditions must be in `suite` (their start, when not measured, is the suite's
// nominal ball); `extra` effects (may be empty) are added to every condition's own.
KickReplay ReplayKicks(const robot_model::RobotModel& model, const Suite& suite, const std::vector<MeasuredKick>& kicks,
                       const harness::EffectList& extra, const std::string& extra_source, const Executor& executor);

// Writes DIR/replay.csv (every channel: measured, simulated), DIR/residuals.csv, DIR/replay.json
// (`context` plus the residuals) and the figure DIR/replay_plot.png (logged vs simulated; for
// joints also DIR/residual_plot.png, the residuals over time).
void WriteJointReplay(const std::string& dir, const JointReplay& r, const nlohmann::json& context);
void WriteBallReplay(const std::string& dir, const BallReplay& r, const nlohmann::json& context);
void WriteKickReplay(const std::string& dir, const KickReplay& r, const nlohmann::json& context);

// The residual table as text for the terminal.
std::string ResidualTable(const std::vector<ChannelResidual>& residuals);

}  // namespace kickbench::engine
