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
