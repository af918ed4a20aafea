// Welch's t-test against R 4.2's t.test (var.equal = FALSE), values printed with 17 digits.
#include "stats/welch.h"

#include <stdexcept>

#include <gtest/gtest.h>

namespace kickbench::stats {
namespace {

Eigen::VectorXd V(std::initializer_list<double> x) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(x.size()));
  int i = 0;
  for (double xi : x) v[i++] = xi;
  return v;
}

TEST(WelchTest, MatchesRTwoSided) {
  // R: a <- c(2.1,2.5,2.3,2.8,2.6,2.2,2.4); b <- c(1.9,2.0,2.4,1.8,2.1,2.2,1.7,2.0,1.95)
  //    t.test(a, b): t = 3.5587130178032407, df = 12.024580885656391, p = 0.0039212074769202823
  const WelchResult r = WelchTTest(V({2.1, 2.5, 2.3, 2.8, 2.6, 2.2, 2.4}),
                                   V({1.9, 2.0, 2.4, 1.8, 2.1, 2.2, 1.7, 2.0, 1.95}));
  EXPECT_NEAR(r.t, 3.5587130178032407, 1e-12);
  EXPECT_NEAR(r.df, 12.024580885656391, 1e-10);
  EXPECT_NEAR(r.p_value / 0.0039212074769202823, 1.0, 1e-9);
}

TEST(WelchTest, MatchesROneSided) {
  // t.test(b, a, alternative = "less")$p.value = 0.0019606037384601411 (half the two-sided p)
  const Eigen::VectorXd a = V({2.1, 2.5, 2.3, 2.8, 2.6, 2.2, 2.4});
  const Eigen::VectorXd b = V({1.9, 2.0, 2.4, 1.8, 2.1, 2.2, 1.7, 2.0, 1.95});
  EXPECT_NEAR(WelchTTest(b, a, Alternative::kLess).p_value / 0.0019606037384601411, 1.0, 1e-9);
  EXPECT_NEAR(WelchTTest(a, b, Alternative::kGreater).p_value / 0.0019606037384601411, 1.0, 1e-9);
  // x <- c(0.40,0.41,0.39,0.43,0.38); y <- c(0.43,0.44,0.42,0.47,0.40,0.45)
  // t.test(x, y, alternative = "less"): t = -2.5137917447891756, df = 8.9917580569198723,
  // p = 0.016563146259706642
  const WelchResult r = WelchTTest(V({0.40, 0.41, 0.39, 0.43, 0.38}), V({0.43, 0.44, 0.42, 0.47, 0.40, 0.45}),
                                   Alternative::kLess);
  EXPECT_NEAR(r.t, -2.5137917447891756, 1e-12);
  EXPECT_NEAR(r.df, 8.9917580569198723, 1e-10);
  EXPECT_NEAR(r.p_value / 0.016563146259706642, 1.0, 1e-9);
  // The wrong direction gives the complement.
  EXPECT_NEAR(WelchTTest(V({0.40, 0.41, 0.39, 0.43, 0.38}), V({0.43, 0.44, 0.42, 0.47, 0.40, 0.45}),
                         Alternative::kGreater).p_value,
              1 - 0.016563146259706642, 1e-9);
}

TEST(WelchTest, RejectsBadInput) {
  EXPECT_THROW(WelchTTest(V({1.0}), V({1.0, 2.0})), std::invalid_argument);
  EXPECT_THROW(WelchTTest(V({1.0, 1.0}), V({2.0, 2.0})), std::invalid_argument);
  EXPECT_THROW(WelchTTest(V({1.0, NAN}), V({2.0, 3.0})), std::invalid_argument);
}

}  // namespace
}  // namespace kickbench::stats
