// Descriptive statistics of samples: mean, standard deviation, Student-t confidence
// intervals, Pearson kurtosis and the Pearson correlation matrix.
//
//   mean      xbar = sum x_i / n
//   sd        s = sqrt(sum (x_i - xbar)^2 / (n - 1))                    (sample, unbiased s^2)
//   CI        xbar -+ t_{(1+c)/2, n-1} s / sqrt(n)                      (Student t, level c)
//   kurtosis  k = n sum d^4 / (sum d^2)^2, d = x - xbar        (Pearson, non-excess, biased;
//             R's moments::kurtosis; 3 for a normal distribution)
//   Welch     t = (ybar - xbar) / sqrt(s_x^2 / n_x + s_y^2 / n_y), Welch-Satterthwaite
//             df = (v_x + v_y)^2 / (v_x^2 / (n_x - 1) + v_y^2 / (n_y - 1)), v = s^2 / n;
//             p from the Student t distribution with df (R's t.test(x, y), var.equal = FALSE)
//
// Units are those of the data. All functions are pure and thread-safe; sums are two-pass
// (centred) for accuracy. Vectors are (n), matrices (n x p), one column per variable.
#pragma once

#include <Eigen/Core>

namespace kickbench::stats {

// Mean, dispersion and confidence interval of one sample.
struct SampleSummary {
  int n = 0;
  double mean = 0.0;
  double sd = 0.0;               // sample standard deviation (n - 1 in the denominator)
  double standard_error = 0.0;   // sd / sqrt(n)
  double confidence = 0.95;      // level of the interval below
  double ci_half_width = 0.0;    // t_{(1+confidence)/2, n-1} * standard_error
  double ci_low = 0.0;           // mean - ci_half_width
  double ci_high = 0.0;          // mean + ci_half_width
};

// Mean of x (n >= 1). Throws std::invalid_argument for an empty sample.
double Mean(const Eigen::Ref<const Eigen::VectorXd>& x);

// Sample standard deviation (n >= 2). Throws std::invalid_argument for n < 2.
double SampleStandardDeviation(const Eigen::Ref<const Eigen::VectorXd>& x);

// Summary with a Student-t confidence interval; needs n >= 2, 0 < confidence < 1, finite x.
// Throws std::invalid_argument otherwise.
SampleSummary Summarize(const Eigen::Ref<const Eigen::VectorXd>& x, double confidence = 0.95);

// Pearson kurtosis k (see above). Needs n >= 2 and a non-constant x, else throws
// std::invalid_argument.
double PearsonKurtosis(const Eigen::Ref<const Eigen::VectorXd>& x);

// Welch's two-sample t test of the means of x and y (unequal variances; see above).
struct WelchTestResult {
  double mean_difference = 0.0;  // ybar - xbar
  double t = 0.0;                // (ybar - xbar) / standard error
  double df = 0.0;               // Welch-Satterthwaite degrees of freedom
  double p_two_sided = 1.0;      // P(|T| >= |t|)
  double p_greater = 1.0;        // one-sided, alternative mean(y) > mean(x): P(T >= t)
};
// Needs n >= 2 finite values in each sample and not both constant; std::invalid_argument
// otherwise.
WelchTestResult WelchTTest(const Eigen::Ref<const Eigen::VectorXd>& x,
                           const Eigen::Ref<const Eigen::VectorXd>& y);

// sum_i a_i b_i with Neumaier's compensated summation (error ~ eps, independent of n).
// The normality tests use it for the centred sums behind 1 - W. a and b have equal size.
double CompensatedDot(const Eigen::Ref<const Eigen::ArrayXd>& a,
                      const Eigen::Ref<const Eigen::ArrayXd>& b);

// Pearson correlation matrix (p x p) of the columns of data (n x p), unit diagonal.
// Needs n >= 2 and non-constant columns, else throws std::invalid_argument.
Eigen::MatrixXd CorrelationMatrix(const Eigen::Ref<const Eigen::MatrixXd>& data);

}  // namespace kickbench::stats
