// The servo-paced swing of the DMP kick (KickEngineParams::swing_speed_fraction), closed loop,
// over a set of perturbed full-speed kicks: paced, no kick-leg joint is ever commanded faster
// than the allowed fraction of its servo speed; unpaced, the swing asks for far more. (The
// first wave pinned one chaotic trial's fall instead: trial 13 of suite seed 2, whose unpaced
// swing drove the toe into the floor; falls are judged over 300 kicks in the suites.)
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

SwingRun RunFullSpeedSeed2(int trial, double swing_speed_fraction) {
  const robot_model::RobotModel& model = DefaultModel();
  engine::KickCondition c;  // as `kickbench kick --kick dmp --leg left --name full_speed --seed 2` builds it
  c.name = "full_speed";
  c.kick = kickstack::KickType::kDmp;
  c.leg = robot_model::Side::kLeft;
  c.engine.swing_speed_fraction = swing_speed_fraction;
  const engine::KickSetup setup(model);
  const TrialSpec spec = setup.Spec(c, 2, trial);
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

TEST(SwingPace, PacedStepsNeverExceedTheFractionWhereUnpacedOnesDo) {
  const double fraction = kickstack::KickEngineParams{}.swing_speed_fraction;
  for (const int trial : {0, 1, 2, 13}) {
    const SwingRun unpaced = RunFullSpeedSeed2(trial, 0.0);
    const SwingRun paced = RunFullSpeedSeed2(trial, fraction);
    std::printf("trial %d: unpaced %s, fastest step %.2f x servo speed; paced %s, %.2f x\n", trial,
                TrialStatusName(unpaced.outcome.status), unpaced.worst_speed_ratio, TrialStatusName(paced.outcome.status),
                paced.worst_speed_ratio);
    EXPECT_GT(unpaced.worst_speed_ratio, 2.0) << "trial " << trial;
    EXPECT_LE(paced.worst_speed_ratio, fraction + 1e-9) << "trial " << trial;
    EXPECT_GT(paced.worst_speed_ratio, 0.5 * fraction) << "trial " << trial << ": the pace should bind";
  }
}

}  // namespace
}  // namespace kickbench::harness
