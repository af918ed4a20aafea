// Welch's two-sample t-test (unequal variances): is the mean of sample a different from,
// less than or greater than the mean of sample b? Used to compare kick variants (e.g. the
// paper's Table 4: mean distance at 1/2 speed < 3/4 speed < full speed).
//
//   t  = (mean_a - mean_b) / sqrt(s_a^2 / n_a + s_b^2 / n_b)
//   df = (s_a^2/n_a + s_b^2/n_b)^2 / ((s_a^2/n_a)^2/(n_a - 1) + (s_b^2/n_b)^2/(n_b - 1))
//                                                         (Welch-Satterthwaite)
//   p  = P(T_df >= |t|) * 2 (two-sided), P(T_df <= t) (a less), P(T_df >= t) (a greater)
// with T_df Student's t distribution (Boost.Math). Equals R's t.test(a, b) (var.equal =
// FALSE). Units are the data's; pure and thread-safe.
#pragma once

#include <Eigen/Core>

namespace kickbench::stats {

enum class Alternative {
  kTwoSided,  // mean_a != mean_b
  kLess,      // mean_a < mean_b
  kGreater,   // mean_a > mean_b
};

struct WelchResult {
  double mean_a = 0.0;
  double mean_b = 0.0;
  double t = 0.0;
  double df = 0.0;
  double p_value = 0.0;  // for the requested alternative
};

// Needs n >= 2 in each sample, finite values and not both samples constant; throws
// std::invalid_argument otherwise.
WelchResult WelchTTest(const Eigen::Ref<const Eigen::VectorXd>& a, const Eigen::Ref<const Eigen::VectorXd>& b,
                       Alternative alternative = Alternative::kTwoSided);

}  // namespace kickbench::stats
