#include "stats/shapiro_francia.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "stats/descriptive.h"
#include "stats/normal_distribution.h"

namespace kickbench::stats {

ShapiroFranciaStatistic ShapiroFranciaW(const Eigen::Ref<const Eigen::VectorXd>& x) {
  const int n = static_cast<int>(x.size());
  if (n < 3 || n > 5000) {
    throw std::invalid_argument("Shapiro-Francia W' needs 3 <= n <= 5000 values, got n = " +
                                std::to_string(n));
  }
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(x(i))) {
      throw std::invalid_argument("Shapiro-Francia test: value " + std::to_string(i + 1) +
                                  " is not finite");
    }
  }
  std::vector<double> sorted(x.data(), x.data() + n);
  std::sort(sorted.begin(), sorted.end());
  const double range = sorted.back() - sorted.front();
  if (!(range > 0.0)) {
    throw std::invalid_argument("Shapiro-Francia test: all " + std::to_string(n) +
                                " values are identical");
  }
  Eigen::ArrayXd scores(n);
  Eigen::ArrayXd scaled(n);
  for (int i = 0; i < n; ++i) {
    scores(i) = NormalQuantile((i + 1 - 0.375) / (n + 0.25));
    scaled(i) = (sorted[i] - sorted.front()) / range;  // W' is shift and scale invariant
  }
  const Eigen::ArrayXd cm = scores - Mean(scores.matrix());
  const Eigen::ArrayXd cx = scaled - Mean(scaled.matrix());
  const double ssm = CompensatedDot(cm, cm);
  const double ssx = CompensatedDot(cx, cx);
  const double sxm = CompensatedDot(cm, cx);
  const double s = std::sqrt(ssm * ssx);
  ShapiroFranciaStatistic result;
  result.n = n;
  result.one_minus_w =
      std::clamp((s - sxm) * (s + sxm) / (ssm * ssx), std::numeric_limits<double>::min(), 1.0);
  result.w = 1.0 - result.one_minus_w;
  return result;
}

ShapiroFranciaResult ShapiroFrancia(const Eigen::Ref<const Eigen::VectorXd>& x) {
  if (x.size() < 5) {
    throw std::invalid_argument("Shapiro-Francia test needs 5 <= n <= 5000 values, got n = " +
                                std::to_string(x.size()));
  }
  const ShapiroFranciaStatistic statistic = ShapiroFranciaW(x);
  const double u = std::log(static_cast<double>(statistic.n));
  const double v = std::log(u);
  const double mu = -1.2725 + 1.0521 * (v - u);
  const double sigma = 1.0308 - 0.26758 * (v + 2.0 / u);
  ShapiroFranciaResult result;
  result.n = statistic.n;
  result.w = statistic.w;
  result.one_minus_w = statistic.one_minus_w;
  result.z = (std::log(statistic.one_minus_w) - mu) / sigma;
  result.p_value = NormalUpperTail(result.z);
  return result;
}

}  // namespace kickbench::stats
