// The per-cycle trace of one kick: trace.csv (ZMP reference and estimate, CoM, kick foot
// commanded and simulated, centre of pressure, ball, torso, every joint's command and reading)
// and its figures (ZMP against time, the robot at the key moments).
#pragma once

#include <string>

#include "engine/condition.h"
#include "harness/trial.h"
#include "robot_model/robot_model.h"

namespace kickbench::engine {

// Runs `spec` once more with an observer and writes DIR/trace.csv (+ figures).
void WriteKickTrace(const robot_model::RobotModel& model, const KickSetup& setup, const KickCondition& c,
                    const harness::TrialSpec& spec, const std::string& dir);

}  // namespace kickbench::engine
