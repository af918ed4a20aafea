#include "stats/normal_distribution.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <boost/math/distributions/normal.hpp>
#include <gtest/gtest.h>

namespace kickbench::stats {
namespace {

TEST(NormalDistribution, UpperTailMatchesBoostInTheRangeOfDoubles) {
  const boost::math::normal_distribution<double> normal;
  for (double z = -10.0; z <= 37.0; z += 0.37) {
    const double expected = boost::math::cdf(boost::math::complement(normal, z));
    EXPECT_NEAR(NormalUpperTail(z), expected, 1e-14 * expected) << z;
    EXPECT_NEAR(LogNormalUpperTail(z), std::log(expected), 1e-13 * std::abs(std::log(expected)) + 1e-16)
        << z;
  }
}

TEST(NormalDistribution, LogUpperTailIsContinuousAcrossTheSwitchToTheContinuedFraction) {
  // Both branches evaluated at the same point must agree: below the switch via erfc, the
  // continued fraction is checked against the asymptotic series at 37 and 50.
  const double just_below = LogNormalUpperTail(37.0);
  const double just_above = LogNormalUpperTail(std::nextafter(37.0, 100.0));
  EXPECT_NEAR(just_below, just_above, 1e-12 * std::abs(just_below));
  for (const double z : {37.5, 50.0, 1e3, 1e6}) {
    // log Q(z) = -z^2/2 - log(z sqrt(2 pi)) + log(sum_k (-1)^k (2k-1)!! / z^(2k))
    const double z2 = z * z;
    double term = 1.0, sum = 1.0;
    for (int k = 1; k <= 8; ++k) {
      term *= -(2.0 * k - 1.0) / z2;
      sum += term;
    }
    const double series = std::log(sum);
    const double expected = -0.5 * z2 - std::log(z * std::sqrt(2.0 * M_PI)) + series;
    EXPECT_NEAR(LogNormalUpperTail(z), expected, 1e-14 * std::abs(expected)) << z;
  }
  EXPECT_EQ(NormalUpperTail(50.0), 0.0);  // underflows, no NaN
  EXPECT_EQ(LogNormalUpperTail(std::numeric_limits<double>::infinity()),
            -std::numeric_limits<double>::infinity());
}

TEST(NormalDistribution, QuantileFromLogInvertsTheLogTail) {
  for (const double x : {-0.3, -1.0, -5.0, -20.0, -37.0, -38.0, -40.0, -100.0, -1e3, -1e5}) {
    const double log_p = LogNormalUpperTail(-x);  // log Phi(x)
    EXPECT_NEAR(NormalQuantileFromLogLower(log_p), x, 1e-12 * std::abs(x)) << x;
  }
  EXPECT_NEAR(NormalQuantileFromLogLower(std::log(0.975)), 1.959963984540054, 1e-13);
  EXPECT_NEAR(NormalQuantileFromLogLower(std::log(0.5)), 0.0, 1e-15);
  EXPECT_THROW(NormalQuantileFromLogLower(0.0), std::invalid_argument);
  EXPECT_THROW(NormalQuantile(0.0), std::invalid_argument);
  EXPECT_THROW(NormalQuantile(1.0), std::invalid_argument);
}

TEST(NormalDistribution, RoystonDeviateEqualsTheNaiveFormulaWhereThatIsAccurate) {
  // (Phi^-1(Phi(-z)/2))^2 evaluated as written loses digits for z < -3 (Phi(-z)/2 -> 1/2);
  // there the series erf_inv(y) = sqrt(pi)/2 (y + pi y^3/12 + 7 pi^2 y^5/480 + ...) with
  // y = Phi(z) gives the reference: R = 2 erf_inv(y)^2.
  const boost::math::normal_distribution<double> normal;
  for (double z = -3.0; z <= 30.0; z += 0.25) {
    const double naive =
        std::pow(boost::math::quantile(normal, boost::math::cdf(normal, -z) / 2.0), 2);
    EXPECT_NEAR(RoystonChiSquareDeviate(z), naive, 1e-12 * naive) << z;
  }
  for (double z = -20.0; z <= -3.0; z += 0.25) {
    const double y = boost::math::cdf(normal, z);
    const double e = 0.5 * std::sqrt(M_PI) *
                     (y + M_PI * y * y * y / 12.0 + 7.0 * M_PI * M_PI * std::pow(y, 5) / 480.0);
    const double expected = 2.0 * e * e;
    EXPECT_NEAR(RoystonChiSquareDeviate(z), expected, 1e-12 * expected) << z;
  }
}

TEST(NormalDistribution, RoystonDeviateIsFiniteAndIncreasingForExtremeDeviates) {
  double previous = 0.0;
  for (const double z : {-1e300, -40.0, 0.0, 10.0, 37.0, 38.0, 39.0, 60.0, 1e3, 1e8, 1e200}) {
    const double r = RoystonChiSquareDeviate(z);
    EXPECT_TRUE(std::isfinite(r)) << z;
    EXPECT_GE(r, previous) << z;
    previous = r;
  }
  EXPECT_EQ(RoystonChiSquareDeviate(-std::numeric_limits<double>::infinity()), 0.0);
  EXPECT_TRUE(std::isfinite(RoystonChiSquareDeviate(std::numeric_limits<double>::infinity())));
  // For large z, R ~ z^2 + 2 log 2 + lower-order terms: continuous across z = 37.
  EXPECT_NEAR(RoystonChiSquareDeviate(37.0), RoystonChiSquareDeviate(std::nextafter(37.0, 40.0)),
              1e-10 * RoystonChiSquareDeviate(37.0));
}

}  // namespace
}  // namespace kickbench::stats
