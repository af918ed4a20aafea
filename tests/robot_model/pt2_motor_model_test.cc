// Tests of the PT2 motor model and the prediction over the in-flight commands.
#include "robot_model/pt2_motor_model.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace kickbench::robot_model {
namespace {

// The released B-Human 2015 difference equation written out independently, in its own
// variables (x = T y'), clamping positive velocities only.
struct ReleasedPt2 {
  double T, D, K, V;
  double x = 0.0, y = 0.0;
  void Step(double goal, double dt) {
    const double max_vel = dt * V;
    const double dy = std::fmin(dt / T * x, max_vel);
    const double dx = dt / T * (K * goal - y - 2 * D * x);
    x += dx;
    const double yd = std::fmin(x / T, V);
    x = yd * T;
    y += dy;
  }
};

std::vector<double> RandomCommands(std::mt19937& rng, int n, double amplitude) {
  // Piecewise-constant steps mixed with a smooth swing: both saturating and gentle motion.
  std::uniform_real_distribution<double> level(-amplitude, amplitude);
  std::vector<double> u(n);
  double current = 0.0;
  for (int k = 0; k < n; ++k) {
    if (k % 25 == 0) current = level(rng);
    u[k] = current + 0.2 * amplitude * std::sin(0.07 * k);
  }
  return u;
}

TEST(Pt2MotorModel, OneSubstepPositiveOnlyIsTheReleasedDifferenceEquation) {
  const Pt2Parameters p{0.023186, 0.817387, 8.420235, 1.0};
  Pt2Discretisation disc;
  disc.velocity_limit = VelocityLimit::kPositiveOnly;
  ReleasedPt2 released{p.time_constant_s, p.damping, p.gain, p.max_velocity_rad_s};
  std::mt19937 rng(7);
  const std::vector<double> u = RandomCommands(rng, 300, 0.8);
  Pt2State s;
  double max_velocity = 0.0;
  for (const double c : u) {
    s = Pt2Step(p, disc, s, c);
    released.Step(c, disc.period_s);
    ASSERT_NEAR(s.position_rad, released.y, 1e-12);
    ASSERT_NEAR(s.velocity_rad_s, released.x / p.time_constant_s, 1e-9);
    max_velocity = std::max(max_velocity, s.velocity_rad_s);
  }
  EXPECT_DOUBLE_EQ(max_velocity, p.max_velocity_rad_s);  // the limit was active
}

TEST(Pt2MotorModel, SubstepsConvergeToTheContinuousStepResponse) {
  // Without an active velocity limit the model is the linear PT2 whose step response is known
  // in closed form: y(t) = K u (1 - exp(-D t/T) (cos(w t) + D/sqrt(1-D^2) sin(w t))).
  const Pt2Parameters p{0.03, 0.6, 1e6, 1.0};
  const double u = 0.4;
  const double w = std::sqrt(1.0 - p.damping * p.damping) / p.time_constant_s;
  const auto exact = [&](double t) {
    return u * (1.0 - std::exp(-p.damping * t / p.time_constant_s) *
                          (std::cos(w * t) + p.damping / std::sqrt(1 - p.damping * p.damping) *
                                                 std::sin(w * t)));
  };
  std::vector<double> max_error;
  for (const int n : {10, 100, 1000}) {
    Pt2Discretisation disc;
    disc.substeps = n;
    const std::vector<double> y = SimulatePt2(p, disc, {}, std::vector<double>(30, u));
    double e = 0.0;
    for (int k = 0; k < 30; ++k) e = std::max(e, std::abs(y[k] - exact((k + 1) * 0.01)));
    max_error.push_back(e);
  }
  // First order: ten times the sub-steps, about a tenth of the error.
  EXPECT_LT(max_error[1], 0.15 * max_error[0]);
  EXPECT_LT(max_error[2], 0.15 * max_error[1]);
  EXPECT_LT(max_error[2], 2e-4 * u);
}

TEST(Pt2MotorModel, SymmetricLimitBoundsBothDirections) {
  const Pt2Parameters p{0.02, 0.8, 5.0, 1.0};
  for (const int n : {1, 5}) {
    Pt2Discretisation disc;
    disc.substeps = n;
    for (const double u : {1.0, -1.0}) {
      Pt2State s{0.2, 0.0};
      double previous = s.position_rad;
      double fastest = 0.0;
      for (int k = 0; k < 100; ++k) {
        s = Pt2Step(p, disc, s, u);
        EXPECT_LE(std::abs(s.velocity_rad_s), p.max_velocity_rad_s);
        EXPECT_LE(std::abs(s.position_rad - previous), disc.period_s * p.max_velocity_rad_s + 1e-15);
        fastest = std::max(fastest, std::abs(s.velocity_rad_s));
        previous = s.position_rad;
      }
      EXPECT_DOUBLE_EQ(fastest, p.max_velocity_rad_s);
      EXPECT_NEAR(s.position_rad, u, 1e-9);  // steady state K u
    }
  }
  // The released variant lets negative velocities exceed the limit.
  Pt2Discretisation released;
  released.velocity_limit = VelocityLimit::kPositiveOnly;
  Pt2State s{0.2, 0.0};
  double most_negative = 0.0;
  for (int k = 0; k < 20; ++k) {
    s = Pt2Step(p, released, s, -1.0);
    most_negative = std::min(most_negative, s.velocity_rad_s);
  }
  EXPECT_LT(most_negative, -1.5 * p.max_velocity_rad_s);
}

TEST(Pt2MotorModel, GainScalesTheSteadyState) {
  const Pt2Parameters p{0.025, 0.9, 8.0, 0.9};
  const std::vector<double> y = SimulatePt2(p, {}, {}, std::vector<double>(200, 0.5));
  EXPECT_NEAR(y.back(), 0.45, 1e-9);
}

// A PT2 plant behind a delay of d cycles, measured at each cycle: q(k) = y(k - d).
struct DelayedPlant {
  Pt2Parameters parameters;
  Pt2Discretisation discretisation;
  int delay;
  std::vector<Pt2State> states;  // y(0 .. k)
  explicit DelayedPlant(const Pt2Parameters& p, const Pt2Discretisation& d, int delay_cycles,
                        Pt2State initial)
      : parameters(p), discretisation(d), delay(delay_cycles), states{initial} {}
  double Measure(int k) const { return states[std::max(0, k - delay)].position_rad; }
  void Apply(double u) { states.push_back(Pt2Step(parameters, discretisation, states.back(), u)); }
};

struct PredictionErrors {
  double predicted_max = 0.0, predicted_mean = 0.0, velocity_max = 0.0, raw_mean = 0.0;
};

PredictionErrors RunPrediction(const Pt2Parameters& p, const Pt2Discretisation& disc, int delay,
                               VelocityEstimate estimate, double noise_sd, double quantum,
                               unsigned seed) {
  std::mt19937 rng(seed);
  const std::vector<double> u = RandomCommands(rng, 400, 0.6);
  std::normal_distribution<double> noise(0.0, noise_sd);
  const auto measure = [&](double q) {
    double m = q + (noise_sd > 0 ? noise(rng) : 0.0);
    if (quantum > 0) m = std::round(m / quantum) * quantum;
    return m;
  };
  DelayedPlant plant(p, disc, delay, {0.0, 0.0});
  PredictionErrors e;
  int count = 0;
  double previous_measurement = measure(plant.Measure(0));
  for (int k = 0; k < static_cast<int>(u.size()); ++k) {
    const double measurement = measure(plant.Measure(k));
    if (k >= delay + 1) {
      // Commands u(k-d-1) .. u(k-1).
      std::vector<double> commands(u.begin() + (k - delay - 1), u.begin() + k);
      const Pt2State predicted =
          PredictPt2State(p, disc, previous_measurement, measurement, commands, estimate);
      const Pt2State truth = plant.states[k];
      const double error = std::abs(predicted.position_rad - truth.position_rad);
      e.predicted_max = std::max(e.predicted_max, error);
      e.predicted_mean += error;
      e.velocity_max =
          std::max(e.velocity_max, std::abs(predicted.velocity_rad_s - truth.velocity_rad_s));
      e.raw_mean += std::abs(measurement - truth.position_rad);
      ++count;
    }
    previous_measurement = measurement;
    plant.Apply(u[k]);
  }
  e.predicted_mean /= count;
  e.raw_mean /= count;
  return e;
}

TEST(Pt2Prediction, ReproducesThePresentStateOfTheSameModelExactly) {
  const Pt2Parameters p{0.019, 0.884693, 7.182242, 1.0};
  for (const int substeps : {1, 4}) {
    for (const VelocityLimit limit : {VelocityLimit::kSymmetric, VelocityLimit::kPositiveOnly}) {
      for (const int delay : {0, 1, 3}) {
        Pt2Discretisation disc;
        disc.substeps = substeps;
        disc.velocity_limit = limit;
        const PredictionErrors e =
            RunPrediction(p, disc, delay, VelocityEstimate::kModelConsistent, 0.0, 0.0, 11);
        SCOPED_TRACE(testing::Message() << "substeps " << substeps << " limit "
                                        << VelocityLimitName(limit) << " delay " << delay);
        EXPECT_LT(e.predicted_max, 1e-12);
        EXPECT_LT(e.velocity_max, 1e-9);
        if (delay > 0) {
          EXPECT_GT(e.raw_mean, 1e-3);  // the raw delayed measurement is far off
        }
      }
    }
  }
}

TEST(Pt2Prediction, ImprovesOverTheDelayedMeasurementUnderNoise) {
  // 0.05 deg noise and 12-bit encoder quantisation on the measurement, delay 3 cycles.
  const Pt2Parameters p{0.02, 0.8, 6.0, 1.0};
  const double quantum = 2.0 * M_PI / 4096.0;
  const PredictionErrors e = RunPrediction(p, {}, 3, VelocityEstimate::kModelConsistent,
                                           0.05 * M_PI / 180.0, quantum, 5);
  std::printf("mean |error| with 0.05 deg noise, 12 bit, delay 3: prediction %.3g deg, delayed "
              "measurement %.3g deg\n",
              e.predicted_mean * 180.0 / M_PI, e.raw_mean * 180.0 / M_PI);
  EXPECT_LT(e.predicted_mean, 0.25 * e.raw_mean)
      << "prediction " << e.predicted_mean << " rad, raw " << e.raw_mean << " rad";
  // Without noise the cruder velocity estimates are worse than the model-consistent one.
  const PredictionErrors backward =
      RunPrediction(p, {}, 3, VelocityEstimate::kBackwardDifference, 0.0, 0.0, 5);
  const PredictionErrors zero = RunPrediction(p, {}, 3, VelocityEstimate::kZero, 0.0, 0.0, 5);
  EXPECT_GT(backward.predicted_mean, 1e-5);
  EXPECT_GT(zero.predicted_mean, backward.predicted_mean);
  EXPECT_LT(zero.predicted_mean, e.raw_mean);
}

TEST(Pt2Prediction, LegPredictionEqualsPerJointPrediction) {
  const LegPt2Parameters legs = ReleasedLegPt2Parameters();
  const Pt2Discretisation disc;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> angle(-0.5, 0.5);
  LegJointVector q0, q1;
  std::vector<LegJointVector> commands(4);
  for (int j = 0; j < kNumLegJoints; ++j) {
    q0(j) = angle(rng);
    q1(j) = q0(j) + 0.02 * angle(rng);
    for (auto& c : commands) c(j) = angle(rng);
  }
  const LegJointStates all = PredictLegJointStates(legs, disc, q0, q1, commands);
  for (int j = 0; j < kNumLegJoints; ++j) {
    std::vector<double> u;
    for (const auto& c : commands) u.push_back(c(j));
    const Pt2State s = PredictPt2State(legs.joints[j], disc, q0(j), q1(j), u);
    EXPECT_EQ(all.position_rad(j), s.position_rad);
    EXPECT_EQ(all.velocity_rad_s(j), s.velocity_rad_s);
  }
  EXPECT_THROW(PredictPt2State(legs.joints[0], disc, 0.0, 0.0, {}), std::invalid_argument);
}

TEST(Pt2MotorModel, ReleasedParametersAndJointNames) {
  const LegPt2Parameters p = ReleasedLegPt2Parameters();
  EXPECT_EQ(LegJointName(LegJoint::kLHipPitch), "LHipPitch");
  EXPECT_EQ(FindLegJoint("RAnkleRoll"), static_cast<int>(LegJoint::kRAnkleRoll));
  EXPECT_EQ(FindLegJoint("HeadYaw"), -1);
  EXPECT_DOUBLE_EQ(p[LegJoint::kLHipPitch].time_constant_s, 0.031250);
  EXPECT_DOUBLE_EQ(p[LegJoint::kLHipPitch].damping, 0.637515);
  EXPECT_DOUBLE_EQ(p[LegJoint::kLHipPitch].max_velocity_rad_s, 6.601306);
  EXPECT_DOUBLE_EQ(p[LegJoint::kRAnklePitch].max_velocity_rad_s, 8.306587);
  for (const Pt2Parameters& j : p.joints) {
    EXPECT_NO_THROW(ValidatePt2Parameters(j, "released"));
    EXPECT_EQ(j.gain, 1.0);
    // The released scheme (one Euler step per 10 ms) is stable for these values: dt < 2 D T.
    EXPECT_LT(0.01, 2.0 * j.damping * j.time_constant_s);
  }
}

TEST(Pt2MotorModel, ValidationNamesTheProblem) {
  try {
    ValidatePt2Parameters({-0.02, 0.8, 6.0, 1.0}, "sidecar x.toml [pt2.LHipRoll]");
    FAIL() << "expected an exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "sidecar x.toml [pt2.LHipRoll]: time_constant_s must be a finite number > 0, got -0.02");
  }
  Pt2Discretisation bad;
  bad.substeps = 0;
  EXPECT_THROW(ValidatePt2Discretisation(bad, "x"), std::invalid_argument);
  EXPECT_THROW(ParseVelocityLimit("both", "x"), std::invalid_argument);
  EXPECT_EQ(ParseVelocityLimit("positive_only", "x"), VelocityLimit::kPositiveOnly);
}

}  // namespace
}  // namespace kickbench::robot_model
