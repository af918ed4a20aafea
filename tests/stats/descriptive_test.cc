#include "stats/descriptive.h"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

namespace kickbench::stats {
namespace {

TEST(Descriptive, SummaryOfAKnownSample) {
  Eigen::VectorXd x(5);
  x << 2.0, 4.0, 4.0, 5.0, 10.0;
  const SampleSummary s = Summarize(x);
  EXPECT_NEAR(s.mean, 5.0, 1e-15);
  EXPECT_NEAR(s.sd, std::sqrt(9.0 + 1.0 + 1.0 + 0.0 + 25.0) / 2.0, 1e-15);
  // t_{0.975, 4} = 2.7764451051977934
  EXPECT_NEAR(s.ci_half_width, 2.7764451051977934 * s.sd / std::sqrt(5.0), 1e-13);
  EXPECT_NEAR(s.ci_high - s.ci_low, 2.0 * s.ci_half_width, 1e-14);
  const SampleSummary s99 = Summarize(x, 0.99);
  EXPECT_NEAR(s99.ci_half_width, 4.6040948713499921 * s.sd / std::sqrt(5.0), 1e-12);
}

TEST(Descriptive, WelchTestOfAKnownPair) {
  Eigen::VectorXd x(5), y(5);
  x << 1.0, 2.0, 3.0, 4.0, 5.0;
  y << 2.0, 4.0, 6.0, 8.0, 10.0;
  // R: t.test(y, x) gives t = 1.8974, df = 5.8824, p-value = 0.1075 (two-sided; the tail
  // integral of the t density, computed independently: 0.107531).
  const WelchTestResult r = WelchTTest(x, y);
  EXPECT_NEAR(r.mean_difference, 3.0, 1e-14);
  EXPECT_NEAR(r.t, 3.0 / std::sqrt(2.5), 1e-12);
  EXPECT_NEAR(r.df, 6.25 / 1.0625, 1e-12);
  EXPECT_NEAR(r.p_two_sided, 0.107531, 2e-6);
  EXPECT_NEAR(r.p_greater, 0.5 * r.p_two_sided, 1e-15);
  // Swapping the samples flips t, keeps the two-sided p, and the one-sided p is the complement.
  const WelchTestResult s = WelchTTest(y, x);
  EXPECT_NEAR(s.t, -r.t, 1e-12);
  EXPECT_NEAR(s.p_two_sided, r.p_two_sided, 1e-12);
  EXPECT_NEAR(s.p_greater, 1.0 - r.p_greater, 1e-12);
  EXPECT_THROW(WelchTTest(x.head(1), y), std::invalid_argument);
  EXPECT_THROW(WelchTTest(Eigen::VectorXd::Ones(3), Eigen::VectorXd::Zero(3)), std::invalid_argument);
}

TEST(Descriptive, KurtosisAndCorrelation) {
  Eigen::VectorXd x(4);
  x << -1.0, -1.0, 1.0, 1.0;
  EXPECT_NEAR(PearsonKurtosis(x), 1.0, 1e-15);  // two-point distribution
  Eigen::MatrixXd data(4, 3);
  data.col(0) = x;
  data.col(1) = -2.0 * x;
  data.col(2) << 1.0, -1.0, 1.0, -1.0;
  const Eigen::MatrixXd r = CorrelationMatrix(data);
  EXPECT_NEAR(r(0, 1), -1.0, 1e-15);
  EXPECT_NEAR(r(0, 2), 0.0, 1e-15);
  EXPECT_EQ(r(2, 2), 1.0);
  EXPECT_THROW(PearsonKurtosis(Eigen::VectorXd::Constant(5, 1.0)), std::invalid_argument);
  EXPECT_THROW(Summarize(Eigen::VectorXd::Constant(1, 1.0)), std::invalid_argument);
}

TEST(Descriptive, MeanIsAccurateWithALargeOffset) {
  Eigen::VectorXd x(3);
  x << 1e9 + 0.1, 1e9 + 0.2, 1e9 + 0.3;
  EXPECT_NEAR(Mean(x) - 1e9, 0.2, 1e-6);
  EXPECT_NEAR(SampleStandardDeviation(x), 0.1, 1e-7);
}

}  // namespace
}  // namespace kickbench::stats
