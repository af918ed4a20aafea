// Physics blow-ups (issue 20): a trial whose state turns non-finite or explodes ends within one
// control cycle with status `diverged` and a diagnostic naming the time, the part and the
// quantity; it is never mistaken for a fall or a kick.
#include <cmath>
#include <memory>

#include <gtest/gtest.h>

#include "harness/trial.h"
#include "tests/robot_model/test_util.h"

namespace kickbench::harness {
namespace {

using robot_model::testing::DefaultModel;

// Holds the stand pose, then from cycle `bad_cycle` on commands `value` to joint `joint`.
class SabotageController : public kickstack::Controller {
 public:
  SabotageController(Eigen::VectorXd q, int joint, double value, int bad_cycle)
      : q_(std::move(q)), joint_(joint), value_(value), bad_cycle_(bad_cycle) {}
  Eigen::VectorXd Step(const kickstack::ControllerInput&) override {
    Eigen::VectorXd q = q_;
    if (cycle_++ >= bad_cycle_) q[joint_] = value_;
    return q;
  }
  bool Done() const override { return false; }
  std::string Phase() const override { return "sabotage"; }

 private:
  Eigen::VectorXd q_;
  int joint_;
  double value_;
  int bad_cycle_, cycle_ = 0;
};

TrialOutcome Sabotaged(double value) {
  const robot_model::RobotModel& model = DefaultModel();
  TrialSpec spec;
  spec.condition = "sabotage";
  spec.seed = 7;
  spec.max_duration = 2.0;
  const int knee = model.JointIndex("LKneePitch");
  return RunTrial(model, spec, [&](const robot_model::RobotModel& m, const TrialSpec&, const TrialContext&) {
    return std::make_unique<SabotageController>(m.Pose("stand"), knee, value, 50);
  });
}

TEST(Divergence, ANonFiniteCommandEndsTheTrialWithinOneCycleAsDiverged) {
  const TrialOutcome o = Sabotaged(NAN);
  EXPECT_EQ(o.status, TrialStatus::kDiverged);
  EXPECT_FALSE(o.fell);
  EXPECT_STREQ(TrialStatusName(o.status), "diverged");
  // The command of cycle 50 reaches the servo after the 3-cycle delay line: cycle 52 (t = 0.52 s
  // to 0.53 s) is the first with it; the trial ends at that cycle's end.
  EXPECT_NEAR(o.sim_time_s, 0.53, 1e-9);
  EXPECT_NE(o.divergence.find("t = 0.530 s: "), std::string::npos) << o.divergence;
  EXPECT_NE(o.divergence.find("not finite"), std::string::npos) << o.divergence;
}

TEST(Divergence, AHealthyTrialHasNoDiagnostic) {
  const TrialOutcome o = Sabotaged(Eigen::VectorXd(DefaultModel().Pose("stand"))[DefaultModel().JointIndex("LKneePitch")]);
  EXPECT_NE(o.status, TrialStatus::kDiverged);
  EXPECT_TRUE(o.divergence.empty());
}

}  // namespace
}  // namespace kickbench::harness
