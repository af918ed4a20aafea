// The SPL ball on the field: rolling resistance, straightness, slide-to-roll transition.
#include <cmath>

#include <gtest/gtest.h>

#include "harness/standing_sim.h"
#include "tests/robot_model/test_util.h"

namespace kickbench::harness {
namespace {

using robot_model::testing::DefaultModel;

StandingSimResult RollBall(double speed, double heading_deg, bool sliding, double deceleration,
                           double duration) {
  StandingSimOptions o;
  o.duration = duration;
  o.with_robot = false;
  o.p_WBall = Eigen::Vector2d(0.0, 0.0);
  o.ball_speed = speed;
  o.ball_heading = heading_deg * M_PI / 180.0;
  o.ball_sliding = sliding;
  o.world.ball.rolling_deceleration = deceleration;
  return RunStandingSim(DefaultModel(), o);
}

TEST(Ball, RollingDecelerationEqualsConfiguredValueAndRollsStraight) {
  const double configured = BallParams{}.rolling_deceleration;
  for (double speed : {1.0, 2.0, 4.0}) {
    for (double heading : {0.0, 37.0, 90.0, 225.0}) {
      // Roll for the time it takes to lose 60 % of the speed (capped at 3 s).
      const double duration = std::min(3.0, 0.6 * speed / configured);
      const StandingSimResult r = RollBall(speed, heading, false, configured, duration);
      const BallRollSummary& b = r.ball;
      std::printf("v0 %.0f m/s heading %5.1f deg: deceleration %.4f m/s^2 (%.2f %%), drift %.3g mm over %.2f m\n",
                  speed, heading, b.deceleration, 100 * (b.deceleration / configured - 1),
                  b.lateral_drift * 1e3, b.distance);
      EXPECT_NEAR(b.deceleration, configured, 0.02 * configured) << speed << " m/s, " << heading << " deg";
      EXPECT_LT(b.lateral_drift, 0.01 * b.distance);
      EXPECT_NEAR(b.distance, speed * duration - 0.5 * configured * duration * duration,
                  0.02 * b.distance);
    }
  }
}

TEST(Ball, SlidingLaunchSettlesIntoRollingAtOneOverOnePlusK) {
  const BallParams ball;
  const double k = ball.inertia_factor;
  for (double speed : {1.0, 2.0, 4.0}) {
    // Without rolling resistance the transition is the textbook 1 / (1 + k).
    const StandingSimResult r = RollBall(speed, 30.0, true, 0.0, 1.5);
    ASSERT_GT(r.ball.slip_end_time, 0.0);
    std::printf("v0 %.0f m/s: rolling from %.3f s at %.4f m/s = %.4f v0 (1/(1+k) = %.4f)\n", speed,
                r.ball.slip_end_time, r.ball.speed_at_slip_end, r.ball.speed_at_slip_end / speed,
                1 / (1 + k));
    EXPECT_NEAR(r.ball.speed_at_slip_end / speed, 1 / (1 + k), 0.02 / (1 + k));
    // With the default rolling resistance, the resistance torque also opposes the spin-up:
    // v* / v0 = 1 - mu / (mu + (mu - mu_r / r) / k), mu_r = a r (1 + k) / g.
    const StandingSimResult d = RollBall(speed, 30.0, true, ball.rolling_deceleration, 1.5);
    const double mu = ball.friction * WorldConfig{}.floor_friction;
    const double mu_r = ball.rolling_deceleration * ball.radius * (1 + k) / WorldConfig{}.gravity;
    const double expected = 1 - mu / (mu + (mu - mu_r / ball.radius) / k);
    EXPECT_NEAR(d.ball.speed_at_slip_end / speed, expected, 0.02 * expected);
  }
}

}  // namespace
}  // namespace kickbench::harness
