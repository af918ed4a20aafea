// Tests of the PT2 identification: recovery of known parameters from synthetic step responses
// (noise-free and with encoder noise and quantisation), the uncertainty estimate, the options.
#include "robot_model/motor_identification.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace kickbench::robot_model {
namespace {

constexpr int kDelay = 3;          // response delay of the synthetic plant = skip_samples
constexpr int kSamples = 40;       // 0.4 s per step response
const double kQuantum = 2.0 * M_PI / 4096.0;    // 12-bit encoder
const double kNoiseSd = 0.05 * M_PI / 180.0;    // 0.05 deg

// Step heights [rad], both signs: the large ones run into the velocity limit.
const std::vector<double> kHeights = {0.05, 0.15, 0.3, 0.6, 1.0, -0.05, -0.15, -0.3, -0.6, -1.0};

std::vector<Pt2Parameters> RandomParameterSets(int n, unsigned seed) {
  std::mt19937 rng(seed);
  // Around the released values (T 0.019 .. 0.031 s, D 0.64 .. 0.97, Vmax 4.1 .. 8.4 rad/s).
  std::uniform_real_distribution<double> t(0.015, 0.035), d(0.6, 1.0), v(4.0, 9.0);
  std::vector<Pt2Parameters> sets;
  for (int i = 0; i < n; ++i) sets.push_back({t(rng), d(rng), v(rng), 1.0});
  return sets;
}

// Step responses of `p` (delay kDelay) from random rest angles; with noise_sd > 0 the
// measurement gets Gaussian noise and is quantised to the encoder resolution.
std::vector<StepResponse> MakeResponses(const Pt2Parameters& p, const Pt2Discretisation& disc,
                                        double noise_sd, int repetitions, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> rest(-0.4, 0.4);
  std::normal_distribution<double> noise(0.0, noise_sd > 0 ? noise_sd : 1.0);
  std::vector<StepResponse> responses;
  int id = 0;
  for (int r = 0; r < repetitions; ++r) {
    for (const double h : kHeights) {
      const double y0 = rest(rng);
      StepResponse s = SimulatePt2StepResponse(p, disc, "LHipPitch", id++, y0, y0 + h, kSamples,
                                               kDelay);
      if (noise_sd > 0) {
        for (double& m : s.measured_rad) m = std::round((m + noise(rng)) / kQuantum) * kQuantum;
      }
      responses.push_back(std::move(s));
    }
  }
  return responses;
}

struct RelativeErrors {
  double t = 0, d = 0, v = 0;
  void Update(const Pt2Parameters& truth, const Pt2Parameters& fit) {
    t = std::max(t, std::abs(fit.time_constant_s / truth.time_constant_s - 1.0));
    d = std::max(d, std::abs(fit.damping / truth.damping - 1.0));
    v = std::max(v, std::abs(fit.max_velocity_rad_s / truth.max_velocity_rad_s - 1.0));
  }
};

MotorIdentificationOptions Options() {
  MotorIdentificationOptions o;
  o.skip_samples = kDelay;
  return o;
}

TEST(MotorIdentification, RecoversTenRandomParameterSetsWithoutNoise) {
  RelativeErrors worst;
  double slowest_fit_s = 0.0;
  int set = 0;
  for (const Pt2Parameters& truth : RandomParameterSets(10, 2024)) {
    const std::vector<StepResponse> data = MakeResponses(truth, {}, 0.0, 1, 100 + set++);
    const Pt2Fit fit = FitPt2(data, Options());
    EXPECT_TRUE(fit.velocity_limit_active);
    EXPECT_TRUE(fit.warnings.empty()) << testing::PrintToString(fit.warnings);
    EXPECT_LT(fit.cost, 1e-20);
    worst.Update(truth, fit.parameters);
    slowest_fit_s = std::max(slowest_fit_s, fit.fit_time_s);
  }
  std::printf("noise-free recovery, worst relative error: T %.2e  D %.2e  Vmax %.2e  "
              "(slowest fit %.1f ms)\n",
              worst.t, worst.d, worst.v, 1e3 * slowest_fit_s);
  EXPECT_LT(worst.t, 1e-3);
  EXPECT_LT(worst.d, 1e-3);
  EXPECT_LT(worst.v, 1e-3);
}

TEST(MotorIdentification, RecoversTenRandomParameterSetsWithNoiseAndQuantisation) {
  RelativeErrors worst;
  double worst_z = 0.0;  // |error| / standard error
  int set = 0;
  for (const Pt2Parameters& truth : RandomParameterSets(10, 2024)) {
    const std::vector<StepResponse> data = MakeResponses(truth, {}, kNoiseSd, 1, 200 + set++);
    const Pt2Fit fit = FitPt2(data, Options());
    EXPECT_TRUE(fit.velocity_limit_active);
    worst.Update(truth, fit.parameters);
    worst_z = std::max({worst_z,
                        std::abs(fit.parameters.time_constant_s - truth.time_constant_s) /
                            fit.standard_error.time_constant_s,
                        std::abs(fit.parameters.damping - truth.damping) /
                            fit.standard_error.damping,
                        std::abs(fit.parameters.max_velocity_rad_s - truth.max_velocity_rad_s) /
                            fit.standard_error.max_velocity_rad_s});
    EXPECT_NEAR(fit.cost, Pt2FitCost(fit.parameters, data, Options(), fit.rest_rad),
                1e-12 * fit.cost);
    ASSERT_EQ(fit.rest_rad.size(), data.size());
    // The noise estimate sees the 0.05 deg noise plus the quantisation (q^2 / 12).
    EXPECT_NEAR(fit.noise_sd_rad, std::sqrt(kNoiseSd * kNoiseSd + kQuantum * kQuantum / 12),
                0.25 * kNoiseSd);
  }
  std::printf("noisy recovery (0.05 deg, 12 bit), worst relative error: T %.2e  D %.2e  "
              "Vmax %.2e, worst |error| / standard error %.2f\n",
              worst.t, worst.d, worst.v, worst_z);
  EXPECT_LT(worst.t, 0.02);
  EXPECT_LT(worst.d, 0.02);
  EXPECT_LT(worst.v, 0.02);
  EXPECT_LT(worst_z, 5.0);
}

TEST(MotorIdentification, StandardErrorsMatchTheScatterOverNoiseRealisations) {
  const Pt2Parameters truth{0.025, 0.8, 6.0, 1.0};
  const int n = 30;
  std::vector<Pt2Parameters> estimates;
  Pt2Parameters mean_se{0, 0, 0, 0};
  for (int i = 0; i < n; ++i) {
    const Pt2Fit fit = FitPt2(MakeResponses(truth, {}, kNoiseSd, 1, 1000 + i), Options());
    estimates.push_back(fit.parameters);
    mean_se.time_constant_s += fit.standard_error.time_constant_s / n;
    mean_se.damping += fit.standard_error.damping / n;
    mean_se.max_velocity_rad_s += fit.standard_error.max_velocity_rad_s / n;
  }
  const auto scatter = [&](auto member) {
    double sum = 0, sum2 = 0;
    for (const Pt2Parameters& e : estimates) {
      sum += e.*member;
      sum2 += (e.*member) * (e.*member);
    }
    return std::sqrt((sum2 - sum * sum / n) / (n - 1));
  };
  const double ratio_t = scatter(&Pt2Parameters::time_constant_s) / mean_se.time_constant_s;
  const double ratio_d = scatter(&Pt2Parameters::damping) / mean_se.damping;
  const double ratio_v = scatter(&Pt2Parameters::max_velocity_rad_s) / mean_se.max_velocity_rad_s;
  std::printf("empirical scatter / predicted standard error: T %.2f  D %.2f  Vmax %.2f\n",
              ratio_t, ratio_d, ratio_v);
  // 30 realisations: the sample SD itself scatters by about 13 %.
  for (const double r : {ratio_t, ratio_d, ratio_v}) {
    EXPECT_GT(r, 0.6);
    EXPECT_LT(r, 1.6);
  }
}

TEST(MotorIdentification, OtherSchemesAndFreeGain) {
  const Pt2Parameters truth{0.03, 0.7, 5.0, 1.0};
  {
    MotorIdentificationOptions o = Options();
    o.discretisation.substeps = 5;
    o.discretisation.velocity_limit = VelocityLimit::kPositiveOnly;
    const Pt2Fit fit = FitPt2(MakeResponses(truth, o.discretisation, 0.0, 1, 9), o);
    EXPECT_NEAR(fit.parameters.time_constant_s, truth.time_constant_s, 1e-3 * 0.03);
    EXPECT_NEAR(fit.parameters.damping, truth.damping, 1e-3 * 0.7);
    EXPECT_NEAR(fit.parameters.max_velocity_rad_s, truth.max_velocity_rad_s, 1e-3 * 5.0);
  }
  {
    MotorIdentificationOptions o = Options();
    o.fit_rest_position = false;
    const Pt2Fit fit = FitPt2(MakeResponses(truth, o.discretisation, 0.0, 1, 10), o);
    EXPECT_NEAR(fit.parameters.time_constant_s, truth.time_constant_s, 1e-3 * 0.03);
    EXPECT_NEAR(fit.parameters.damping, truth.damping, 1e-3 * 0.7);
    EXPECT_NEAR(fit.parameters.max_velocity_rad_s, truth.max_velocity_rad_s, 1e-3 * 5.0);
  }
  {
    Pt2Parameters with_gain = truth;
    with_gain.gain = 0.95;
    MotorIdentificationOptions o = Options();
    o.fit_gain = true;
    std::vector<StepResponse> data;
    // Steps from 0 (the gain acts on the absolute command).
    for (int i = 0; i < 8; ++i) {
      data.push_back(SimulatePt2StepResponse(with_gain, {}, "RKneePitch", i, 0.0, kHeights[i],
                                             kSamples, kDelay));
    }
    const Pt2Fit fit = FitPt2(data, o);
    EXPECT_NEAR(fit.parameters.gain, 0.95, 1e-6);
    EXPECT_NEAR(fit.parameters.time_constant_s, truth.time_constant_s, 1e-6);
    EXPECT_GT(fit.standard_error.gain, 0.0);
  }
  {
    // Fitted with the wrong (fixed) gain the fit is worse: the gain is not silently ignored.
    Pt2Parameters with_gain = truth;
    with_gain.gain = 0.9;
    std::vector<StepResponse> data;
    for (int i = 0; i < 8; ++i) {
      data.push_back(SimulatePt2StepResponse(with_gain, {}, "RKneePitch", i, 0.0, kHeights[i],
                                             kSamples, kDelay));
    }
    EXPECT_GT(FitPt2(data, Options()).cost, 1e-6);
  }
}

TEST(MotorIdentification, SmallStepsOnlyLeaveVmaxUnidentifiedAndSaySo) {
  const Pt2Parameters truth{0.03, 0.8, 8.0, 1.0};
  std::vector<StepResponse> data;
  for (int i = 0; i < 4; ++i) {
    data.push_back(SimulatePt2StepResponse(truth, {}, "LAnkleRoll", i, 0.1,
                                           0.1 + (i % 2 ? 0.03 : -0.03) * (1 + i), kSamples,
                                           kDelay));
  }
  const Pt2Fit fit = FitPt2(data, Options());
  EXPECT_FALSE(fit.velocity_limit_active);
  EXPECT_TRUE(std::isinf(fit.standard_error.max_velocity_rad_s));
  EXPECT_LE(fit.parameters.max_velocity_rad_s, truth.max_velocity_rad_s);
  EXPECT_NEAR(fit.parameters.time_constant_s, truth.time_constant_s, 1e-6);
  ASSERT_FALSE(fit.warnings.empty());
  EXPECT_THAT(fit.warnings.front(), testing::HasSubstr("only a lower bound"));
  // The reported Vmax still reproduces the data exactly.
  EXPECT_LT(Pt2FitCost(fit.parameters, data, Options(), fit.rest_rad), 1e-20);
}

TEST(MotorIdentification, WarnsWhenTheVelocityLimitIsOnlyGrazed) {
  // Vmax 0.02 % below the peak velocity of the largest step: the limit is active in a single
  // sample, by a hair.
  Pt2Parameters truth{0.03, 0.8, 1e3, 1.0};
  Pt2State s;
  double peak = 0.0;
  for (int k = 0; k < 30; ++k) {
    s = Pt2Step(truth, {}, s, 0.6);
    peak = std::max(peak, s.velocity_rad_s);
  }
  truth.max_velocity_rad_s = peak * (1.0 - 2e-4);
  std::vector<StepResponse> data;
  for (int i = 0; i < 4; ++i) {
    data.push_back(SimulatePt2StepResponse(truth, {}, "LHipRoll", i, 0.0, 0.15 * (i + 1),
                                           kSamples, kDelay));
  }
  const Pt2Fit fit = FitPt2(data, Options());
  EXPECT_TRUE(fit.velocity_limit_active);
  EXPECT_NEAR(fit.parameters.max_velocity_rad_s, truth.max_velocity_rad_s, 1e-6);
  ASSERT_EQ(fit.warnings.size(), 1u);
  EXPECT_THAT(fit.warnings.front(), testing::HasSubstr("only grazed"));
}

TEST(MotorIdentification, CostIsThePapersWeightedSumAndModelResponseAligns) {
  const Pt2Parameters truth{0.02, 0.9, 6.0, 1.0};
  const StepResponse r = SimulatePt2StepResponse(truth, {}, "LHipRoll", 0, 0.0, 0.3, 20, kDelay);
  const std::vector<double> m = Pt2ModelResponse(truth, r, Options());
  ASSERT_EQ(m.size(), 20u - kDelay);
  for (std::size_t i = 0; i < m.size(); ++i) EXPECT_DOUBLE_EQ(m[i], r.measured_rad[i + kDelay]);
  // A detuned model: J = sum 0.85^i (m(i) - s(i + 3))^2, checked by hand.
  Pt2Parameters other = truth;
  other.time_constant_s = 0.03;
  const std::vector<double> mo = Pt2ModelResponse(other, r, Options());
  double j = 0.0;
  for (std::size_t i = 0; i < mo.size(); ++i) {
    j += std::pow(0.85, i) * std::pow(mo[i] - r.measured_rad[i + kDelay], 2);
  }
  EXPECT_NEAR(Pt2FitCost(other, {&r, 1}, Options()), j, 1e-15);
  EXPECT_GT(j, 1e-4);
}

TEST(MotorIdentification, PerJointGroupingAndInputErrors) {
  const Pt2Parameters a{0.02, 0.9, 6.0, 1.0}, b{0.035, 0.7, 4.5, 1.0};
  std::vector<StepResponse> data;
  for (int i = 0; i < 8; ++i) {
    data.push_back(SimulatePt2StepResponse(i % 2 ? b : a, {}, i % 2 ? "RHipRoll" : "LHipRoll", i,
                                           0.0, kHeights[i / 2 * 2], kSamples, kDelay));
  }
  const std::vector<Pt2Fit> fits = FitPt2PerJoint(data, Options());
  ASSERT_EQ(fits.size(), 2u);
  EXPECT_EQ(fits[0].joint, "LHipRoll");
  EXPECT_EQ(fits[1].joint, "RHipRoll");
  EXPECT_EQ(fits[0].num_responses, 4);
  EXPECT_NEAR(fits[0].parameters.time_constant_s, 0.02, 1e-6);
  EXPECT_NEAR(fits[1].parameters.time_constant_s, 0.035, 1e-6);

  EXPECT_THROW(FitPt2({}, Options()), std::invalid_argument);
  StepResponse short_response = SimulatePt2StepResponse(a, {}, "LHipRoll", 7, 0.0, 0.3, 5, 3);
  short_response.first_line = 42;
  try {
    FitPt2({&short_response, 1}, Options());
    FAIL() << "expected an exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "step response LHipRoll/7 (line 42): expected at least skip_samples + 3 = 6 "
              "samples, got 5");
  }
  MotorIdentificationOptions bad = Options();
  bad.decay = 1.5;
  EXPECT_THROW(FitPt2(data, bad), std::invalid_argument);
}

}  // namespace
}  // namespace kickbench::robot_model
