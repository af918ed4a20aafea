// The plant-effect library (harness/effects.h): each effect does what its doc line says,
// measured on the simulated robot or ball against the law it models, and the default (no
// effect) leaves the world unchanged.
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "harness/effects.h"
#include "harness/standing_sim.h"
#include "harness/world.h"
#include "tests/robot_model/test_util.h"

namespace kickbench::harness {
namespace {

using robot_model::RobotModel;
using robot_model::testing::DefaultModel;

constexpr double kDeg = M_PI / 180.0;

EffectSetting Setting(const std::string& name, std::vector<double> values, std::vector<std::string> joints = {}) {
  return {name, std::move(values), std::move(joints)};
}

WorldConfig WithEffects(const EffectList& effects, WorldConfig config = {}) {
  ApplyEffects(effects, "test", DefaultModel(), &config);
  return config;
}

// The suspended robot (torso held at 0.6 m, no ball, no noise) in the stand pose.
WorldConfig SuspendedConfig() {
  WorldConfig config;
  config.sensor_noise = false;
  config.fixed_base = true;
  config.with_ball = false;
  return config;
}

struct JointRun {
  std::vector<double> q;        // true angle per control cycle (after the cycle)
  std::vector<double> reading;  // encoder reading per cycle (before the cycle)
  double max_speed = 0.0;       // rad/s over the run
  double max_torque = 0.0;      // N m, the motor's, over the run
};

// Joint `joint` of the suspended robot commanded to stand + offsets[k] at cycle k (holding
// the last offset after the list), for `cycles` control cycles after 30 settling cycles.
JointRun RunJoint(const WorldConfig& config, const std::string& joint, const std::function<double(int)>& offset,
                  int cycles) {
  const RobotModel& model = DefaultModel();
  SimWorld world(model, config, 1);
  const Eigen::VectorXd stand = model.Pose("stand");
  Eigen::Isometry3d X_WT = Eigen::Isometry3d::Identity();
  X_WT.translation().z() = 0.6;
  world.PlaceRobot(X_WT, stand);
  for (int k = 0; k < 30; ++k) {
    world.ReadSensors();
    world.StepControlCycle(stand);
  }
  const int j = model.JointIndex(joint);
  JointRun run;
  for (int k = 0; k < cycles; ++k) {
    run.reading.push_back(world.ReadSensors().joint_angles[j]);
    Eigen::VectorXd command = stand;
    command[j] += offset(k);
    world.StepControlCycle(command);
    run.q.push_back(world.robot_state().q[j]);
    run.max_speed = std::max(run.max_speed, world.last_cycle_extremes().max_abs_velocity[j]);
    run.max_torque = std::max(run.max_torque, world.last_cycle_extremes().max_abs_torque[j]);
  }
  return run;
}

double Stand(const std::string& joint) { return DefaultModel().Pose("stand")[DefaultModel().JointIndex(joint)]; }

// The first cycle whose angle has left the start by more than 0.01 deg.
int FirstMotion(const JointRun& run, double start) {
  for (size_t k = 0; k < run.q.size(); ++k) {
    if (std::abs(run.q[k] - start) > 0.01 * kDeg) return static_cast<int>(k);
  }
  return -1;
}

TEST(EffectsTest, LibraryListsEveryEffectWithUnitsAndRanges) {
  const std::vector<std::string> expected = {
      "command_delay", "command_lag", "backlash", "coulomb_friction", "viscous_friction", "velocity_limit",
      "torque_limit", "encoder_offset", "rolling_deceleration", "rolling_drag", "air_drag", "field_slope",
      "foot_ball_restitution", "ball_floor_friction", "ball_mass", "torso_mass", "foot_floor_friction", "imu_bias"};
  ASSERT_EQ(EffectLibrary().size(), expected.size());
  for (size_t i = 0; i < expected.size(); ++i) {
    const EffectInfo& e = EffectLibrary()[i];
    EXPECT_EQ(e.name, expected[i]);
    EXPECT_FALSE(e.physics.empty());
    EXPECT_FALSE(e.source.empty());
    ASSERT_FALSE(e.params.empty());
    for (const EffectParamInfo& p : e.params) {
      EXPECT_FALSE(p.unit.empty()) << e.name << "." << p.name;
      EXPECT_LE(p.min, p.prior_low) << e.name << "." << p.name;
      EXPECT_LT(p.prior_low, p.prior_high) << e.name << "." << p.name;
      EXPECT_LE(p.prior_high, p.max) << e.name << "." << p.name;
      EXPECT_TRUE(p.off >= p.min && p.off <= p.max) << e.name << "." << p.name;
    }
  }
}

TEST(EffectsTest, ApplyRejectsOutOfRangeUnknownJointsAndDuplicates) {
  const auto message = [](const EffectList& l) {
    try {
      WithEffects(l);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message({Setting("command_lag", {-0.1})}),
            "test: effect 'command_lag': key 'time_constant_s': expected a number in [0, 1], got -0.1");
  EXPECT_EQ(message({Setting("command_delay", {1.5})}),
            "test: effect 'command_delay': key 'extra_cycles': expected a whole number in [0, 10], got 1.5");
  EXPECT_EQ(message({Setting("backlash", {0.01}, {"LKnee"})}),
            "test: effect 'backlash': key 'joints': expected joint names of the model, got 'LKnee'");
  EXPECT_EQ(message({Setting("backlash", {0.01}, {"LKneePitch"}), Setting("backlash", {0.02}, {"LKneePitch"})}),
            "test: effect 'backlash': joint LKneePitch set twice");
  EXPECT_EQ(message({Setting("ball_mass", {0.06}), Setting("ball_mass", {0.05})}),
            "test: effect 'ball_mass': set twice (it acts on the whole ball)");
  EXPECT_EQ(message({Setting("ball_mass", {0.06}, {"LKneePitch"})}),
            "test: effect 'ball_mass': key 'joints': the effect acts on the ball, not on joints");
  EXPECT_EQ(message({Setting("gremlins", {})}), "test: effect 'gremlins': unknown effect (`kickbench effects list` names them)");
}

TEST(EffectsTest, NoEffectLeavesTheWorldBitForBit) {
  // An empty overlay and an overlay of "off" values give the same joint trajectory as none.
  const auto step = [](int) { return 10 * kDeg; };
  const JointRun plain = RunJoint(SuspendedConfig(), "LKneePitch", step, 40);
  const JointRun empty = RunJoint(WithEffects({}, SuspendedConfig()), "LKneePitch", step, 40);
  EXPECT_EQ(plain.q, empty.q);
  const JointRun off = RunJoint(WithEffects({Setting("command_lag", {0.0}), Setting("encoder_offset", {0.0})},
                                            SuspendedConfig()), "LKneePitch", step, 40);
  EXPECT_EQ(plain.q, off.q);
}

TEST(EffectsTest, CommandDelayPostponesTheFirstMotionByWholeCycles) {
  const auto step = [](int) { return 5 * kDeg; };
  const double start = Stand("LKneePitch");
  const int base = FirstMotion(RunJoint(SuspendedConfig(), "LKneePitch", step, 20), start);
  const int delayed = FirstMotion(
      RunJoint(WithEffects({Setting("command_delay", {2}, {"LKneePitch"})}, SuspendedConfig()), "LKneePitch", step, 20),
      start);
  ASSERT_GE(base, 0);
  EXPECT_EQ(delayed - base, 2);
  // Another joint keeps its delay.
  const double hip = Stand("LHipPitch");
  EXPECT_EQ(FirstMotion(RunJoint(WithEffects({Setting("command_delay", {2}, {"LKneePitch"})}, SuspendedConfig()),
                                 "LHipPitch", step, 20), hip),
            FirstMotion(RunJoint(SuspendedConfig(), "LHipPitch", step, 20), hip));
}

TEST(EffectsTest, CommandLagSlowsTheStepByAboutItsTimeConstant) {
  const auto step = [](int) { return 10 * kDeg; };
  const double start = Stand("LKneePitch");
  const auto half_time = [&](const JointRun& r) {
    for (size_t k = 0; k < r.q.size(); ++k) {
      if (r.q[k] - start > 5 * kDeg) return static_cast<double>(k) * 0.01;
    }
    return -1.0;
  };
  const JointRun base = RunJoint(SuspendedConfig(), "LKneePitch", step, 60);
  const JointRun lagged = RunJoint(WithEffects({Setting("command_lag", {0.03})}, SuspendedConfig()), "LKneePitch", step, 60);
  // A first-order lag delays the middle of a fast step by about tau ln 2 (21 ms) or more.
  EXPECT_GE(half_time(lagged) - half_time(base), 0.02);
  EXPECT_LE(half_time(lagged) - half_time(base), 0.05);
  EXPECT_NEAR(lagged.q.back(), base.q.back(), 0.05 * kDeg);  // the same end
}

TEST(EffectsTest, BacklashLeavesHalfItsWidthBehindAfterEachReversal) {
  // Up by 5 deg then down by 2 deg (more than the 1 deg width): the target stays h = 0.5 deg
  // behind the command in the direction of the last move.
  const auto up_down = [](int k) { return k < 50 ? 5 * kDeg : 3 * kDeg; };
  const WorldConfig fx = WithEffects({Setting("backlash", {1 * kDeg}, {"LKneePitch"})}, SuspendedConfig());
  const JointRun base = RunJoint(SuspendedConfig(), "LKneePitch", up_down, 100);
  const JointRun play = RunJoint(fx, "LKneePitch", up_down, 100);
  EXPECT_NEAR(play.q[49] - base.q[49], -0.5 * kDeg, 0.03 * kDeg);  // after the move up
  EXPECT_NEAR(play.q[99] - base.q[99], +0.5 * kDeg, 0.03 * kDeg);  // after the move down
  // A reversal smaller than the width does not move the joint at all.
  const auto wiggle = [](int k) { return k < 50 ? 5 * kDeg : 4.2 * kDeg; };
  const JointRun small = RunJoint(fx, "LKneePitch", wiggle, 100);
  EXPECT_NEAR(small.q[99], small.q[49], 0.01 * kDeg);
}

TEST(EffectsTest, CoulombFrictionStopsTheJointInsideItsDeadZone) {
  // The joint sticks once the servo's holding torque C Kp e falls below the friction torque:
  // the final error grows by at most Fc / (C Kp) and by a good part of it.
  const RobotModel& model = DefaultModel();
  const int j = model.JointIndex("LKneePitch");
  const ServoParams p = MakeServoParams(model, {})[j];
  const double fc = 0.3;
  const double dead_zone = fc / (p.SpeedGain() * p.position_gain);
  const auto step = [](int) { return 10 * kDeg; };
  const JointRun base = RunJoint(SuspendedConfig(), "LKneePitch", step, 100);
  const JointRun fric = RunJoint(WithEffects({Setting("coulomb_friction", {fc}, {"LKneePitch"})}, SuspendedConfig()),
                                 "LKneePitch", step, 100);
  const double extra = std::abs(fric.q.back() - base.q.back());
  EXPECT_LE(extra, 1.1 * dead_zone);
  EXPECT_GE(extra, 0.2 * dead_zone);
  EXPECT_EQ(fric.q[98], fric.q[99]);  // stuck: exactly still
}

TEST(EffectsTest, ViscousFrictionLowersTheFullSpeedPlateauAsTheMotorLineSays) {
  // A long step runs at full duty on the motor's torque-speed line tau_s (1 - v / w0); with
  // friction b v the plateau speed falls from w0 to w0 / (1 + b w0 / tau_s).
  const RobotModel& model = DefaultModel();
  const ServoParams p = MakeServoParams(model, {})[model.JointIndex("LKneePitch")];
  const double b = 0.5;
  const double ratio = 1.0 / (1.0 + b * p.velocity_limit / p.torque_limit);
  const auto step = [](int) { return 60 * kDeg; };
  const JointRun base = RunJoint(SuspendedConfig(), "LKneePitch", step, 60);
  const JointRun visc = RunJoint(WithEffects({Setting("viscous_friction", {b}, {"LKneePitch"})}, SuspendedConfig()),
                                 "LKneePitch", step, 60);
  EXPECT_NEAR(visc.max_speed / base.max_speed, ratio, 0.03) << "predicted " << ratio;
}

TEST(EffectsTest, VelocityLimitScalesTheTopSpeed) {
  const auto step = [](int) { return 60 * kDeg; };
  const JointRun base = RunJoint(SuspendedConfig(), "LKneePitch", step, 60);
  const JointRun slow = RunJoint(WithEffects({Setting("velocity_limit", {0.7}, {"LKneePitch"})}, SuspendedConfig()),
                                 "LKneePitch", step, 60);
  EXPECT_NEAR(slow.max_speed / base.max_speed, 0.7, 0.03);
}

TEST(EffectsTest, TorqueLimitCapsTheMotorTorque) {
  const RobotModel& model = DefaultModel();
  const ServoParams p = MakeServoParams(model, {})[model.JointIndex("LKneePitch")];
  const auto step = [](int) { return 60 * kDeg; };
  const JointRun base = RunJoint(SuspendedConfig(), "LKneePitch", step, 30);
  const JointRun weak = RunJoint(WithEffects({Setting("torque_limit", {0.2}, {"LKneePitch"})}, SuspendedConfig()),
                                 "LKneePitch", step, 30);
  EXPECT_GT(base.max_torque, 0.3 * p.torque_limit);  // the step needs more than the weak motor has
  EXPECT_LE(weak.max_torque, 0.2 * p.torque_limit + 1e-9);
  EXPECT_GT(weak.max_torque, 0.19 * p.torque_limit);  // and it uses all of it
  EXPECT_LT(weak.max_speed, base.max_speed);
}

TEST(EffectsTest, EncoderOffsetShiftsTheReadingAndTheHeldJoint) {
  const double offset = 0.5 * kDeg;
  const auto hold = [](int) { return 0.0; };
  const JointRun base = RunJoint(SuspendedConfig(), "LAnklePitch", hold, 50);
  const JointRun off = RunJoint(WithEffects({Setting("encoder_offset", {offset}, {"LAnklePitch"})}, SuspendedConfig()),
                                "LAnklePitch", hold, 50);
  // The servo holds the reading at the target, so the joint itself sits `offset` below.
  EXPECT_NEAR(off.q.back() - base.q.back(), -offset, 0.02 * kDeg);
  EXPECT_NEAR(off.reading.back() - base.reading.back(), 0.0, 0.09 * kDeg);  // one encoder count
}

// ---- Ball and field: the ball alone (robot far away), rolling from 0.5 m.

BallRollSummary Roll(const EffectList& effects, double speed, bool sliding = false, double duration = 12.0,
                     std::vector<StandingSimSample>* samples = nullptr) {
  StandingSimOptions o;
  o.duration = duration;
  o.with_robot = false;
  o.ball_speed = speed;
  o.ball_sliding = sliding;
  o.world.sensor_noise = false;
  o.world = WithEffects(effects, o.world);
  const StandingSimResult r = RunStandingSim(DefaultModel(), o);
  if (samples != nullptr) *samples = r.samples;
  return r.ball;
}

TEST(EffectsTest, RollingDecelerationReplacesTheModels) {
  EXPECT_NEAR(Roll({}, 1.0).deceleration, 0.3, 0.01);
  EXPECT_NEAR(Roll({Setting("rolling_deceleration", {0.6})}, 1.0).deceleration, 0.6, 0.02);
}

TEST(EffectsTest, RollingDragAddsASpeedProportionalDeceleration) {
  // v' = -a0 - c v from rolling speed v: distance v/c - (a0/c^2) ln(1 + c v / a0).
  const double a0 = 0.3, c = 0.5, v = 1.5;
  const double expected = v / c - a0 / (c * c) * std::log(1 + c * v / a0);
  EXPECT_NEAR(Roll({Setting("rolling_drag", {c})}, v).distance, expected, 0.03 * expected);
}

TEST(EffectsTest, AirDragAndBallMassFollowTheQuadraticLaw) {
  // v' = -a0 - K v^2, K = 0.5 rho Cd A / (m (1 + k)): distance ln(1 + K v^2 / a0) / (2 K).
  const BallParams ball;
  const double a0 = 0.3, cd = 2.0, v = 3.0;
  for (const double mass : {ball.mass, 2 * ball.mass}) {
    const double K = 0.5 * kAirDensity * cd * M_PI * ball.radius * ball.radius / (mass * (1 + ball.inertia_factor));
    const double expected = std::log(1 + K * v * v / a0) / (2 * K);
    const double got = Roll({Setting("air_drag", {cd}), Setting("ball_mass", {mass})}, v).distance;
    EXPECT_NEAR(got, expected, 0.03 * expected) << "mass " << mass;
  }
  EXPECT_LT(Roll({Setting("air_drag", {cd})}, v).distance, v * v / (2 * a0));
}

TEST(EffectsTest, FieldSlopeRollsTheBallDownhillWithTheRollingAcceleration) {
  // A ball at rest on a 5 deg slope (steeper than its rolling resistance holds) accelerates
  // at g sin(s) / (1 + k) - a0 along the downhill direction.
  std::vector<StandingSimSample> samples;
  const double direction = 60 * kDeg;
  Roll({Setting("field_slope", {5, 60})}, 0.0, false, 1.0, &samples);
  const BallParams ball;
  const double a = 9.80665 * std::sin(5 * kDeg) / (1 + ball.inertia_factor) - ball.rolling_deceleration;
  const Eigen::Vector3d d = samples.back().ball.p_WBall - samples.front().ball.p_WBall;
  const double t = samples.back().time - samples.front().time;
  EXPECT_NEAR(std::atan2(d.y(), d.x()), direction, 0.5 * kDeg);
  EXPECT_NEAR(d.head<2>().norm(), 0.5 * a * t * t, 0.05 * 0.5 * a * t * t);
  // A 0.5 deg slope is held by the rolling resistance: the ball stays.
  std::vector<StandingSimSample> gentle;
  Roll({Setting("field_slope", {0.5, 0})}, 0.0, false, 1.0, &gentle);
  EXPECT_LT((gentle.back().ball.p_WBall - gentle.front().ball.p_WBall).norm(), 1e-3);
}

TEST(EffectsTest, BallFloorFrictionSetsTheSlidingTime) {
  // Launched without spin, the ball slides: v' = -mu g, and the spin grows by the friction
  // torque less the model's rolling resistance (mu_r / r = a0 (1 + k) / g): r w' = g (mu -
  // mu_r / r) / k. It rolls when v = r w: t = v0 / (g (mu + (mu - mu_r / r) / k)).
  const BallParams ball;
  const double v = 2.0, g = 9.80665, k = ball.inertia_factor;
  const double resistance = ball.rolling_deceleration * (1 + k) / g;
  for (const double mu : {0.25, 0.8}) {
    // Bullet combines the ball's and the floor's (1.0) coefficients by product.
    const double expected = v / (g * (mu + (mu - resistance) / k));
    EXPECT_NEAR(Roll({Setting("ball_floor_friction", {mu})}, v, true).slip_end_time, expected, 0.011) << "mu " << mu;
  }
}

// ---- Impacts and the body.

// The ball thrown at `speed` (no gravity, no spin) square onto the front of the held
// (fixed-base, so immovable) torso; returns the ball's speed along x after it has left.
double Rebound(const EffectList& effects, double speed) {
  const RobotModel& model = DefaultModel();
  WorldConfig config;
  config.sensor_noise = false;
  config.fixed_base = true;
  config.gravity = 0.0;
  config = WithEffects(effects, config);
  SimWorld world(model, config, 1);
  const Eigen::VectorXd stand = model.Pose("stand");
  world.PlaceRobotStanding(stand);
  const Eigen::Vector3d p_WChest = world.robot_state().X_WT * Eigen::Vector3d(0.2, 0, 0.04);
  world.PlaceBall(p_WChest, Eigen::Vector3d(-speed, 0, 0));
  for (int k = 0; k < 30; ++k) world.StepControlCycle(stand);
  EXPECT_EQ(world.impact().link, 0);  // the torso
  return world.ball_state().v_WBall.x();
}

TEST(EffectsTest, FootBallRestitutionSetsTheRebound) {
  // An immovable body returns e times the approach speed (Newton's restitution).
  EXPECT_NEAR(Rebound({}, 1.0), BallParams{}.restitution, 1e-6);
  EXPECT_NEAR(Rebound({Setting("foot_ball_restitution", {0.2})}, 1.0), 0.2, 1e-6);
  EXPECT_NEAR(Rebound({Setting("foot_ball_restitution", {0.6})}, 1.0), 0.6, 1e-6);
}

// The robot standing in the stand pose (no ball, no noise) with `effects`, after `cycles`.
std::unique_ptr<SimWorld> Standing(const EffectList& effects, int cycles) {
  WorldConfig config;
  config.sensor_noise = false;
  config.with_ball = false;
  auto world = std::make_unique<SimWorld>(DefaultModel(), WithEffects(effects, config), 1);
  const Eigen::VectorXd stand = DefaultModel().Pose("stand");
  world->PlaceRobotStanding(stand);
  for (int k = 0; k < cycles; ++k) world->StepControlCycle(stand);
  return world;
}

TEST(EffectsTest, TorsoMassAddsItsWeightToTheFloorForce) {
  const RobotModel& model = DefaultModel();
  const auto floor_force = [&](const EffectList& effects) {
    const auto world = Standing(effects, 100);
    return std::pair(world->last_cycle_contacts().floor_normal_force, world->CenterOfMassFromBullet());
  };
  const auto [f0, com0] = floor_force({});
  const auto [f1, com1] = floor_force({Setting("torso_mass", {0.5, 0.04, 0.0, 0.0})});
  EXPECT_NEAR(f0, model.total_mass() * 9.80665, 0.01 * f0);
  EXPECT_NEAR(f1 - f0, 0.5 * 9.80665, 0.1);
  EXPECT_GT(com1.x() - com0.x(), 0.0);  // the mass sits ahead of the torso's centre
}

TEST(EffectsTest, FootFloorFrictionLetsAPushedRobotSlide) {
  // A 5 N push at the torso (a tenth of the weight) against mu = 0.05 (holds 2.6 N) and the
  // default 1.0.
  const auto slide = [&](const EffectList& effects) {
    const auto world = Standing(effects, 20);
    const Eigen::Vector3d p0 = world->robot_state().X_WT.translation();
    world->SetExternalTorsoForce(Eigen::Vector3d(5.0, 0, 0));
    for (int k = 0; k < 50; ++k) world->StepControlCycle(DefaultModel().Pose("stand"));
    return (world->robot_state().X_WT.translation() - p0).x();
  };
  EXPECT_LT(std::abs(slide({})), 0.005);
  EXPECT_GT(slide({Setting("foot_floor_friction", {0.05})}), 0.02);
}

TEST(EffectsTest, ImuBiasOffsetsTheAngleEstimatesOnly) {
  const RobotModel& model = DefaultModel();
  const auto read = [&](const EffectList& effects) {
    WorldConfig config;
    config.sensor_noise = false;
    config.fixed_base = true;
    config.with_ball = false;
    SimWorld world(model, WithEffects(effects, config), 1);
    world.PlaceRobotStanding(model.Pose("stand"));
    return world.ReadSensors();
  };
  const SensorReading a = read({});
  const SensorReading b = read({Setting("imu_bias", {0.01, -0.02})});
  EXPECT_DOUBLE_EQ(b.torso_roll - a.torso_roll, 0.01);
  EXPECT_DOUBLE_EQ(b.torso_pitch - a.torso_pitch, -0.02);
  EXPECT_EQ(a.joint_angles, b.joint_angles);
  EXPECT_EQ(a.gyro, b.gyro);
}

}  // namespace
}  // namespace kickbench::harness
