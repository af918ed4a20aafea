// The per-cycle trace of one kick: trace.csv (ZMP reference and estimate, CoM, kick foot
// commanded and simulated, centre of pressure, ball, torso, every joint's command and reading)
// and its figures (ZMP against time, the robot at the key moments); the torso pose and the
// true joint angles (for the 3-D view, engine/view.h).
#pragma once

#include <string>

#include "engine/condition.h"
#include "engine/view.h"
#include "harness/trial.h"
#include "robot_model/robot_model.h"

namespace kickbench::engine {

// Runs `spec` once more with an observer (which only reads: the outcome is the untraced
// trial's, bit for bit) and writes DIR/trace.csv, the figures and DIR/view.html (the 3-D view,
// engine/view.h, titled `title`, default "<condition>, trial <index>"). Returns the outcome.
harness::TrialOutcome WriteKickTrace(const robot_model::RobotModel& model, const KickSetup& setup,
                                     const KickCondition& c, const harness::TrialSpec& spec,
                                     const std::string& dir, const std::string& title = "");

// The view's title and facts for a trial: status, distance, angle, ball rest, contact, seed.
ViewInfo TrialViewInfo(const std::string& title, const harness::TrialOutcome& outcome);

}  // namespace kickbench::engine
