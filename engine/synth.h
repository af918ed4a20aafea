// Measured-like data from the simulation (`kickbench synth`): the plant with an overlay of
// effects (harness/effects.h) and a seed, observed through a measurement-noise model per kind
// of data, written in the formats a team records (engine/measured_data.h). The data hold only
// what a real log holds: nothing in them names the effects (the truth goes to a separate file).
//
// Measurement-noise models (docs/measured_data.md):
//   joints: the robot's own encoders: 12-bit quantisation and the model's Gaussian noise.
//   ball:   vision at the camera rate (30 Hz): Gaussian per axis, sd 10 mm + 2 % of the ball's
//           distance from the robot (at the origin).
//   kicks:  a tape measure on the rest (and start) positions: Gaussian per axis, sd 5 mm.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/executor.h"
#include "engine/measured_data.h"
#include "engine/suite.h"
#include "harness/world.h"
#include "robot_model/robot_model.h"

namespace kickbench::engine {

// joints, protocol "steps": the suspended robot; each joint of `joints` in turn steps away from
// the stand pose by +h, back, -h, back for h in `heights_rad`, each step held `hold_cycles`.
JointLog SynthStepLog(const robot_model::RobotModel& model, const harness::WorldConfig& world, uint64_t seed,
                      const std::vector<std::string>& joints, const std::vector<double>& heights_rad,
                      int hold_cycles = 40);
// joints, protocol "kick": one kick of `condition` (its trial `index` of a suite seeded `seed`)
// on the standing robot with its controller; the leg joints' commands and encoder readings.
// The condition's own effects are the plant's; its perturbations are off but for the sensor
// noise (the plant is the model with the overlay).
JointLog SynthKickLog(const robot_model::RobotModel& model, const KickCondition& condition, uint64_t seed,
                      int index = 0);

struct BallTrackOptions {
  Eigen::Vector2d p_Start = Eigen::Vector2d(0.2, 0.0);  // m
  double speed_m_s = 2.0;
  double heading_rad = 0.0;
  bool sliding = true;         // launched without spin, as a kick does
  double rate_hz = 30.0;
  double noise_sd_m = 0.01;    // vision noise at the robot
  double noise_per_m = 0.02;   // growth with distance
  double max_duration_s = 15.0;
};
BallTrack SynthBallTrack(const robot_model::RobotModel& model, const harness::WorldConfig& world, uint64_t seed,
                         const BallTrackOptions& options);

// kicks: every condition of `suite` (its own trial count and effects plus `extra`), the
// outcomes as a tape measure reports them (noise sd `tape_sd_m`), seeded `seed` for the noise.
std::vector<MeasuredKick> SynthKicks(const robot_model::RobotModel& model, const Suite& suite,
                                     const harness::EffectList& extra, const std::string& extra_source,
                                     uint64_t seed, const Executor& executor, double tape_sd_m = 0.005);

}  // namespace kickbench::engine
