// Descriptive statistics of samples: mean, standard deviation, Student-t confidence
// intervals, Pearson kurtosis and the Pearson correlation matrix.
//
//   mean      xbar = sum x_i / n
//   sd        s = sqrt(sum (x_i - xbar)^2 / (n - 1))                    (sample, unbiased s^2)
//   CI        xbar -+ t_{(1+c)/2, n-1} s / sqrt(n)                      (Student t, level c)
//   kurtosis  k = n sum d^4 / (sum d^2)^2, d = x - xbar        (Pearson, non-excess, biased;
//             R's moments::kurtosis; 3 for a normal distribution)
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

// sum_i a_i b_i with Neumaier's compensated summation (error ~ eps, independent of n).
// The normality tests use it for the centred sums behind 1 - W. a and b have equal size.
double CompensatedDot(const Eigen::Ref<const Eigen::ArrayXd>& a,
                      const Eigen::Ref<const Eigen::ArrayXd>& b);

// Pearson correlation matrix (p x p) of the columns of data (n x p), unit diagonal.
// Needs n >= 2 and non-constant columns, else throws std::invalid_argument.
Eigen::MatrixXd CorrelationMatrix(const Eigen::Ref<const Eigen::MatrixXd>& data);

}  // namespace kickbench::stats
