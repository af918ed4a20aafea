// Replay of measured data (engine/replay.h) on data made by synth (engine/synth.h): a log made
// without effects replays at the measurement-noise level; one made with an effect the replay
// lacks shows it in the residuals; the replay with that effect is back at the noise level.
#include "engine/replay.h"

#include <gtest/gtest.h>

#include "engine/synth.h"
#include "tests/robot_model/test_util.h"

namespace kickbench::engine {
namespace {

using robot_model::testing::DefaultModel;

harness::WorldConfig With(const harness::EffectList& effects) {
  harness::WorldConfig world;
  harness::ApplyEffects(effects, "test", DefaultModel(), &world);
  return world;
}

TEST(Replay, StepLogResidualsAreAtTheNoiseLevelAndShowAHiddenBacklash) {
  const harness::EffectList backlash = {{"backlash", {1.0 * M_PI / 180}, {"LKneePitch", "LHipRoll"}}};
  const std::vector<std::string> joints = {"LHipRoll", "LKneePitch"};
  const std::vector<double> heights = {5 * M_PI / 180};
  const JointLog plain = SynthStepLog(DefaultModel(), With({}), 3, joints, heights);
  const JointLog hidden = SynthStepLog(DefaultModel(), With(backlash), 3, joints, heights);
  // Encoder noise (0.01 deg) and 12-bit quantisation (0.088 deg steps): 0.027 deg rms at most.
  const double noise_rad = std::hypot(0.01, 0.088 / std::sqrt(12.0)) * M_PI / 180;
  const JointReplay a = ReplayJoints(DefaultModel(), plain, With({}));
  EXPECT_LT(a.rms_rad, noise_rad);
  const JointReplay b = ReplayJoints(DefaultModel(), hidden, With({}));
  EXPECT_GT(b.rms_rad, 10 * noise_rad);  // half the width, 0.5 deg, after most moves
  const JointReplay c = ReplayJoints(DefaultModel(), hidden, With(backlash));
  EXPECT_LT(c.rms_rad, noise_rad);
  ASSERT_EQ(a.residuals.size(), 2u);
  EXPECT_EQ(a.residuals[1].channel, "meas_LKneePitch_rad");
  EXPECT_EQ(a.residuals[1].n, plain.t.size());
}

TEST(Replay, BallTrackResidualsShowAHiddenRollingDrag) {
  const harness::EffectList drag = {{"rolling_drag", {0.3}, {}}};
  BallTrackOptions o;
  o.speed_m_s = 1.5;
  o.max_duration_s = 5.0;  // at rest after about 4 s
  const BallTrack plain = SynthBallTrack(DefaultModel(), With({}), 4, o);
  const BallTrack hidden = SynthBallTrack(DefaultModel(), With(drag), 4, o);
  const BallReplay a = ReplayBall(DefaultModel(), plain, With({}));
  const BallReplay b = ReplayBall(DefaultModel(), hidden, With({}));
  const BallReplay c = ReplayBall(DefaultModel(), hidden, With(drag));
  // Vision noise: 10 mm + 2 % of the distance (under 3 m here), per axis.
  EXPECT_LT(a.residuals[0].rms, 0.07);
  EXPECT_GT(b.residuals[0].rms, 2 * a.residuals[0].rms);
  EXPECT_LT(c.residuals[0].rms, 0.07);
  EXPECT_NEAR(a.v_Launch.norm(), 1.5, 0.15);
}

}  // namespace
}  // namespace kickbench::engine
