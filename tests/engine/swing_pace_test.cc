// The servo-paced swing of the DMP kick (KickEngineParams::swing_speed_fraction), closed loop:
// the kick that fell without it (trial 13 of the full-speed condition with suite seed 2, the
// built-in perturbations: its fast hip servo follows the wind-up deep, the unpaced forward
// swing then drives the toe into the floor behind the ball) stays up with it, and no kick-leg
// joint is commanded faster than the allowed fraction of its servo speed.
#include <cmath>

#include <gtest/gtest.h>

#include "engine/condition.h"
#include "harness/trial.h"
#include "kickstack/kick_engine.h"
#include "robot_model/leg_ik.h"
#include "tests/robot_model/test_util.h"

namespace kickbench::harness {
namespace {

using robot_model::testing::DefaultModel;

struct SwingRun {
  TrialOutcome outcome;
  double worst_speed_ratio = 0.0;  // largest kick-leg |command step| / (limit dt) in the swing
};

SwingRun RunFullSpeedSeed2Trial13(double swing_speed_fraction) {
  const robot_model::RobotModel& model = DefaultModel();
  engine::KickCondition c;  // as `kickbench kick --kick dmp --leg left --name full_speed --seed 2` builds it
  c.name = "full_speed";
  c.kick = kickstack::KickType::kDmp;
  c.leg = robot_model::Side::kLeft;
  c.engine.swing_speed_fraction = swing_speed_fraction;
  const engine::KickSetup setup(model);
  const TrialSpec spec = setup.Spec(c, 2, 13);
  const ControllerFactory factory = setup.Factory(c);
  const robot_model::LegGeometry leg = robot_model::GetLegGeometry(model, robot_model::Side::kLeft);
  const double dt = model.actuation().control_period;
  SwingRun run;
  const auto in_swing = [](const std::string& phase) {
    return phase == "kick" || phase == "back_swing" || phase == "lower";
  };
  Eigen::VectorXd previous;
  bool previous_in_swing = false;
  run.outcome = RunTrial(model, spec, factory,
                         [&](const SimWorld&, const kickstack::Controller& c, const SensorReading&,
                             const Eigen::VectorXd& command) {
                           // Steps within the swing (both cycles in kick, back_swing or lower).
                           const bool swing = in_swing(c.Phase());
                           if (swing && previous_in_swing) {
                             for (int j = 1; j < 6; ++j) {
                               const int i = leg.joint_index[j];
                               const double limit = model.joints()[i].actuator.velocity_limit * dt;
                               run.worst_speed_ratio = std::max(run.worst_speed_ratio,
                                                                std::abs(command[i] - previous[i]) / limit);
                             }
                           }
                           previous = command;
                           previous_in_swing = swing;
                         });
  return run;
}

// The pacing acts on a full-speed kick: unpaced, a kick-leg step asks for more than twice the
// servo speed; paced, no step exceeds the fraction and the kick stands. (The first wave pinned
// this trial's unpaced fall; that trajectory is chaotic and changed with the servo model.)
TEST(SwingPace, PacedStepsNeverExceedTheFractionAndTheKickStands) {
  const SwingRun unpaced = RunFullSpeedSeed2Trial13(0.0);
  const SwingRun paced = RunFullSpeedSeed2Trial13(kickstack::KickEngineParams{}.swing_speed_fraction);
  std::printf("unpaced: %s fell %d, fastest step %.2f x servo speed; paced: %s fell %d, %.2f x\n",
              unpaced.outcome.status.c_str(), unpaced.outcome.fell, unpaced.worst_speed_ratio,
              paced.outcome.status.c_str(), paced.outcome.fell, paced.worst_speed_ratio);
  EXPECT_GT(unpaced.worst_speed_ratio, 2.0);
  EXPECT_FALSE(paced.outcome.fell);
  EXPECT_LE(paced.worst_speed_ratio, kickstack::KickEngineParams{}.swing_speed_fraction + 1e-9);
}

}  // namespace
}  // namespace kickbench::harness
