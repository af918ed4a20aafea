// The Shapiro-Wilk test of normality, W statistic and p-value by Royston's algorithm AS R94
// (Royston 1995, Appl. Statist. 44(4):547-551; the algorithm behind R's shapiro.test),
// in double precision, for complete samples of 3 <= n <= 5000.
//
// With x_(1) <= ... <= x_(n) the ordered sample, m_i = Phi^-1((i - 3/8)/(n + 1/4)) and
// u = 1/sqrt(n), the coefficients are (Royston 1992)
//   a_n = m_n / sqrt(m'm) + c1(u),   a_{n-1} = m_{n-1} / sqrt(m'm) + c2(u)   (only n > 5),
//   a_i = m_i / sqrt(eps) otherwise, eps chosen so that a'a = 1; a_{n+1-i} = -a_i;
//   c1, c2 Royston's quintic polynomials (n = 3: a_3 = sqrt(1/2)), and
//   W = corr(a, x_())^2, computed as 1 - W = (S - sax)(S + sax)/(ssa ssx), S = sqrt(ssa ssx),
//   which keeps the digits of W near 1.
// p-value (upper tail of W's normalising transform):
//   n = 3:        p = (6/pi) (asin(sqrt(W)) - asin(sqrt(3/4)))                      exact
//   4 <= n <= 11: y = -log(gamma - log(1 - W)), gamma = -2.273 + 0.459 n,
//                 mu, sigma cubic in n;      12 <= n: y = log(1 - W), mu, sigma polynomials
//                 in log n;       z = (y - mu) / sigma, p = Q(z) (normal upper tail).
// (Royston's H test, royston.h, reuses the same normalisation of W.)
//
// Thread-safe, pure. Units: W, p and z are dimensionless; x has any unit (scale-invariant).
#pragma once

#include <Eigen/Core>

namespace kickbench::stats {

// Result of ShapiroWilk(). W is in (0, 1]; one_minus_w = 1 - W computed without cancellation
// (clamped below at the smallest normal double so that its logarithm stays finite).
struct ShapiroWilkResult {
  int n = 0;
  double w = 0.0;
  double one_minus_w = 0.0;
  // Normal deviate of the p-value: p_value = Q(z). For n = 3, z = Q^-1(p) with p clamped to
  // [1e-300, 1 - 1e-16] so that z is finite.
  double z = 0.0;
  double p_value = 1.0;   // in [0, 1]; underflows gracefully to 0, never NaN
};

// Shapiro-Wilk W and p-value of the sample x (n values, any order).
// Preconditions (else std::invalid_argument with a one-line message): 3 <= n <= 5000, every
// value finite, not all values equal.
ShapiroWilkResult ShapiroWilk(const Eigen::Ref<const Eigen::VectorXd>& x);

// The n/2 largest coefficients of AS R94 for sample size n (3 <= n <= 5000), positive and
// decreasing: element 0 weights the largest value x_(n) (and, negated, the smallest x_(1)),
// element 1 x_(n-1), ...; the middle value of an odd sample has weight 0. Exposed for tests
// (published tables) and benchmarks.
Eigen::VectorXd ShapiroWilkCoefficients(int n);

// Normal deviate z of W's normalising transform for 4 <= n (the p-value is Q(z)), given
// log(1 - W). Shared with Royston's H test; for 4 <= n <= 11 a log(1 - W) at or above
// gamma(n) (outside the transform's domain) gives the finite deviate of gamma - y = 1e-308.
double ShapiroWilkNormalDeviate(int n, double log_one_minus_w);

}  // namespace kickbench::stats
