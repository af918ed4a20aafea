#include "stats/royston.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include <boost/math/distributions/chi_squared.hpp>

#include "stats/descriptive.h"
#include "stats/normal_distribution.h"
#include "stats/shapiro_francia.h"
#include "stats/shapiro_wilk.h"

namespace kickbench::stats {
namespace {

std::string ColumnLabel(const RoystonOptions& options, int j) {
  if (j < static_cast<int>(options.column_names.size())) {
    return "column '" + options.column_names[j] + "'";
  }
  return "column " + std::to_string(j + 1);
}

}  // namespace

const char* ToString(RoystonVariant variant) {
  return variant == RoystonVariant::kMvn ? "mvn" : "sw-only";
}

const char* ToString(UnivariateTest test) {
  return test == UnivariateTest::kShapiroWilk ? "SW" : "SF";
}

RoystonVariant ParseRoystonVariant(const std::string& text) {
  if (text == "mvn") return RoystonVariant::kMvn;
  if (text == "sw-only") return RoystonVariant::kShapiroWilkOnly;
  throw std::invalid_argument("Royston variant: expected 'mvn' or 'sw-only', got '" + text + "'");
}

RoystonResult RoystonTest(const Eigen::Ref<const Eigen::MatrixXd>& data,
                          const RoystonOptions& options) {
  const int n = static_cast<int>(data.rows());
  const int p = static_cast<int>(data.cols());
  if (n < 4 || n > 2000) {
    throw std::invalid_argument("Royston test needs 4 <= n <= 2000 observations, got n = " +
                                std::to_string(n));
  }
  if (p < 2) {
    throw std::invalid_argument("Royston test needs at least 2 columns, got " +
                                std::to_string(p));
  }
  for (int j = 0; j < p; ++j) {
    for (int i = 0; i < n; ++i) {
      if (!std::isfinite(data(i, j))) {
        throw std::invalid_argument("Royston test: " + ColumnLabel(options, j) + ", row " +
                                    std::to_string(i + 1) + " is not a finite number");
      }
    }
    if (data.col(j).maxCoeff() == data.col(j).minCoeff()) {
      throw std::invalid_argument("Royston test: " + ColumnLabel(options, j) +
                                  " is constant (all " + std::to_string(n) +
                                  " values equal), expected varying data");
    }
  }

  RoystonResult result;
  result.n = n;
  result.p = p;
  result.variant = options.variant;
  result.columns.resize(p);
  double sum_chi_square = 0.0;
  for (int j = 0; j < p; ++j) {
    RoystonColumn& column = result.columns[j];
    column.kurtosis = PearsonKurtosis(data.col(j));
    if (options.variant == RoystonVariant::kMvn && column.kurtosis > 3.0) {
      const ShapiroFranciaStatistic sf = ShapiroFranciaW(data.col(j));
      column.test = UnivariateTest::kShapiroFrancia;
      column.w = sf.w;
      column.one_minus_w = sf.one_minus_w;
    } else {
      const ShapiroWilkResult sw = ShapiroWilk(data.col(j));
      column.test = UnivariateTest::kShapiroWilk;
      column.w = sw.w;
      column.one_minus_w = sw.one_minus_w;
    }
    column.z = ShapiroWilkNormalDeviate(n, std::log(column.one_minus_w));
    column.chi_square = RoystonChiSquareDeviate(column.z);
    sum_chi_square += column.chi_square;
  }

  const double log_n = std::log(static_cast<double>(n));
  result.nu = 0.21364 + 0.015124 * log_n * log_n - 0.0018034 * log_n * log_n * log_n;
  result.correlation = CorrelationMatrix(data);
  double sum_c = 0.0;
  for (int i = 0; i < p; ++i) {
    for (int j = 0; j < p; ++j) {
      if (i == j) continue;
      const double r = result.correlation(i, j);
      sum_c += std::pow(r, 5) * (1.0 - 0.715 * std::pow(1.0 - r, 0.715) / result.nu);
    }
  }
  result.c_bar = sum_c / static_cast<double>(p * p - p);
  const double denominator = 1.0 + (p - 1) * result.c_bar;
  if (!(denominator > 0.0)) {
    throw std::invalid_argument(
        "Royston test: equivalent degrees of freedom undefined (1 + (p - 1) c_bar = " +
        std::to_string(denominator) + " <= 0)");
  }
  result.e = p / denominator;
  result.h = result.e * sum_chi_square / p;
  const boost::math::chi_squared_distribution<double> chi_square(result.e);
  result.p_value = boost::math::cdf(boost::math::complement(chi_square, result.h));
  return result;
}

}  // namespace kickbench::stats
