#include "stats/descriptive.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <boost/math/distributions/students_t.hpp>

namespace kickbench::stats {

double Mean(const Eigen::Ref<const Eigen::VectorXd>& x) {
  if (x.size() == 0) throw std::invalid_argument("mean of an empty sample");
  // Two-pass: the correction term removes most of the rounding of the first pass.
  const double first = x.sum() / static_cast<double>(x.size());
  return first + (x.array() - first).sum() / static_cast<double>(x.size());
}

double SampleStandardDeviation(const Eigen::Ref<const Eigen::VectorXd>& x) {
  if (x.size() < 2) {
    throw std::invalid_argument("standard deviation needs at least 2 values, got " +
                                std::to_string(x.size()));
  }
  const double mean = Mean(x);
  return std::sqrt((x.array() - mean).square().sum() / static_cast<double>(x.size() - 1));
}

SampleSummary Summarize(const Eigen::Ref<const Eigen::VectorXd>& x, double confidence) {
  if (x.size() < 2) {
    throw std::invalid_argument("a summary with a confidence interval needs at least 2 values, got " +
                                std::to_string(x.size()));
  }
  if (!(confidence > 0.0 && confidence < 1.0)) {
    throw std::invalid_argument("confidence level must be in (0, 1), got " +
                                std::to_string(confidence));
  }
  if (!x.allFinite()) throw std::invalid_argument("summary of a sample with NaN or infinite values");
  SampleSummary s;
  s.n = static_cast<int>(x.size());
  s.mean = Mean(x);
  s.sd = SampleStandardDeviation(x);
  s.standard_error = s.sd / std::sqrt(static_cast<double>(s.n));
  s.confidence = confidence;
  const boost::math::students_t_distribution<double> t(s.n - 1);
  s.ci_half_width = boost::math::quantile(t, 0.5 * (1.0 + confidence)) * s.standard_error;
  s.ci_low = s.mean - s.ci_half_width;
  s.ci_high = s.mean + s.ci_half_width;
  return s;
}

WelchTestResult WelchTTest(const Eigen::Ref<const Eigen::VectorXd>& x,
                           const Eigen::Ref<const Eigen::VectorXd>& y) {
  if (x.size() < 2 || y.size() < 2) {
    throw std::invalid_argument("Welch test needs at least 2 values per sample, got " +
                                std::to_string(x.size()) + " and " + std::to_string(y.size()));
  }
  if (!x.allFinite() || !y.allFinite()) throw std::invalid_argument("Welch test of a sample with NaN or infinite values");
  const double nx = static_cast<double>(x.size()), ny = static_cast<double>(y.size());
  const double vx = std::pow(SampleStandardDeviation(x), 2) / nx;
  const double vy = std::pow(SampleStandardDeviation(y), 2) / ny;
  if (!(vx + vy > 0.0)) throw std::invalid_argument("Welch test of two constant samples");
  WelchTestResult r;
  r.mean_difference = Mean(y) - Mean(x);
  r.t = r.mean_difference / std::sqrt(vx + vy);
  r.df = (vx + vy) * (vx + vy) / (vx * vx / (nx - 1.0) + vy * vy / (ny - 1.0));
  const boost::math::students_t_distribution<double> dist(r.df);
  r.p_two_sided = 2.0 * boost::math::cdf(boost::math::complement(dist, std::abs(r.t)));
  r.p_greater = boost::math::cdf(boost::math::complement(dist, r.t));
  return r;
}

double PearsonKurtosis(const Eigen::Ref<const Eigen::VectorXd>& x) {
  if (x.size() < 2) throw std::invalid_argument("kurtosis needs at least 2 values");
  const Eigen::ArrayXd d = x.array() - Mean(x);
  const double m2 = d.square().sum();
  if (!(m2 > 0.0)) throw std::invalid_argument("kurtosis of a constant sample");
  return static_cast<double>(x.size()) * d.square().square().sum() / (m2 * m2);
}

double CompensatedDot(const Eigen::Ref<const Eigen::ArrayXd>& a,
                      const Eigen::Ref<const Eigen::ArrayXd>& b) {
  if (a.size() != b.size()) throw std::invalid_argument("CompensatedDot: sizes differ");
  double sum = 0.0;
  double compensation = 0.0;
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    const double term = a(i) * b(i);
    const double t = sum + term;
    compensation += std::abs(sum) >= std::abs(term) ? (sum - t) + term : (term - t) + sum;
    sum = t;
  }
  return sum + compensation;
}

Eigen::MatrixXd CorrelationMatrix(const Eigen::Ref<const Eigen::MatrixXd>& data) {
  const Eigen::Index n = data.rows();
  const Eigen::Index p = data.cols();
  if (n < 2) throw std::invalid_argument("correlation needs at least 2 rows");
  Eigen::MatrixXd centred(n, p);
  for (Eigen::Index j = 0; j < p; ++j) {
    centred.col(j) = data.col(j).array() - Mean(data.col(j));
    const double norm = centred.col(j).norm();
    if (!(norm > 0.0)) {
      throw std::invalid_argument("correlation of a constant column (column " +
                                  std::to_string(j + 1) + ")");
    }
    centred.col(j) /= norm;
  }
  Eigen::MatrixXd r = centred.transpose() * centred;
  for (Eigen::Index j = 0; j < p; ++j) {
    r(j, j) = 1.0;
    for (Eigen::Index k = j + 1; k < p; ++k) {
      const double v = std::clamp(r(j, k), -1.0, 1.0);
      r(j, k) = v;
      r(k, j) = v;
    }
  }
  return r;
}

}  // namespace kickbench::stats
