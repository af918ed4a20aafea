// Reference values: R 4.2 (Box.test, p.adjust), commands in the comments.
#include "stats/time_series.h"

#include <gtest/gtest.h>

namespace kickbench::stats {
namespace {

// set.seed(5); e <- rnorm(40); x <- round(e + 0.3*c(0, head(e,-1)), 4)
const std::vector<double> kSeries = {
    -0.8409, 1.1321,  -0.8402, -0.3065, 1.7325,  -0.0895, -0.653,  -0.777,  -0.4764, 0.0524,
    1.2691,  -0.4335, -1.3209, -0.4817, -1.119,  -0.4605, -0.639,  -2.3632, -0.4144, -0.1871,
    0.8227,  1.212,   1.7505,  1.1471,  1.031,   -0.0478, 1.3305,  1.9244,  -0.2074, -1.0499,
    0.0601,  1.2045,  2.5484,  1.8817,  1.8444,  1.3953,  -0.7241, -2.3033, -2.3623, -0.6713};

TEST(LjungBox, MatchesR) {
  const Eigen::Map<const Eigen::VectorXd> x(kSeries.data(), static_cast<Eigen::Index>(kSeries.size()));
  const LjungBoxResult r10 = LjungBox(x, 10);  // Box.test(x, lag=10, type="Ljung-Box")
  EXPECT_NEAR(r10.q, 16.49521656, 1e-7);
  EXPECT_NEAR(r10.p, 0.08630679592, 1e-9);
  const LjungBoxResult r3 = LjungBox(x, 3);
  EXPECT_NEAR(r3.q, 13.5608011, 1e-6);
  EXPECT_NEAR(r3.p, 0.00356823501, 1e-9);
  EXPECT_THROW(LjungBox(x, 40), std::invalid_argument);
}

TEST(HolmAdjust, MatchesR) {
  // p.adjust(c(0.01, 0.04, 0.03, 0.005, 0.2, 0.5), "holm")
  const std::vector<double> a = HolmAdjust({0.01, 0.04, 0.03, 0.005, 0.2, 0.5});
  const std::vector<double> expected = {0.05, 0.12, 0.12, 0.03, 0.4, 0.5};
  ASSERT_EQ(a.size(), expected.size());
  for (size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], expected[i], 1e-12) << i;
}

TEST(ScaledChiSquare, MatchesTheMomentsItWasGiven) {
  const ScaledChiSquare d = ScaledChiSquare::FromMoments(30.0, 120.0);
  EXPECT_NEAR(d.Mean(), 30.0, 1e-12);
  EXPECT_NEAR(2.0 * d.scale * d.scale * d.dof, 120.0, 1e-9);
  EXPECT_NEAR(d.UpperTail(d.Quantile(0.95)), 0.05, 1e-9);
  // An unscaled chi^2(10): qchisq(0.95, 10) = 18.30703805.
  const ScaledChiSquare c = ScaledChiSquare::FromMoments(10.0, 20.0);
  EXPECT_NEAR(c.Quantile(0.95), 18.30703805, 1e-6);
}

}  // namespace
}  // namespace kickbench::stats
