#include "stats/time_series.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include <boost/math/distributions/chi_squared.hpp>

namespace kickbench::stats {

LjungBoxResult LjungBox(const Eigen::Ref<const Eigen::VectorXd>& x, int lags) {
  const Eigen::Index n = x.size();
  if (lags < 1 || lags >= n) throw std::invalid_argument("LjungBox: expected 1 <= lags < n");
  const Eigen::VectorXd d = x.array() - x.mean();
  const double c0 = d.squaredNorm();
  LjungBoxResult r;
  r.lags = lags;
  if (c0 <= 0.0) return r;  // a constant series: nothing to correlate
  for (int k = 1; k <= lags; ++k) {
    const double rk = d.head(n - k).dot(d.tail(n - k)) / c0;
    r.q += rk * rk / static_cast<double>(n - k);
  }
  r.q *= static_cast<double>(n) * static_cast<double>(n + 2);
  r.p = ChiSquareUpperTail(r.q, lags);
  return r;
}

std::vector<double> HolmAdjust(const std::vector<double>& p) {
  const size_t m = p.size();
  std::vector<size_t> order(m);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return p[a] < p[b]; });
  std::vector<double> adjusted(m);
  double running = 0.0;
  for (size_t i = 0; i < m; ++i) {
    running = std::max(running, std::min(1.0, static_cast<double>(m - i) * p[order[i]]));
    adjusted[order[i]] = running;
  }
  return adjusted;
}

ScaledChiSquare ScaledChiSquare::FromMoments(double mean, double variance) {
  if (!(mean > 0.0) || !(variance > 0.0)) throw std::invalid_argument("ScaledChiSquare: expected mean > 0 and variance > 0");
  return {variance / (2.0 * mean), 2.0 * mean * mean / variance};
}

double ScaledChiSquare::UpperTail(double x) const { return ChiSquareUpperTail(x / scale, dof); }

double ScaledChiSquare::Quantile(double p) const { return scale * ChiSquareQuantile(p, dof); }

double ChiSquareUpperTail(double x, double dof) {
  if (!(x > 0.0)) return 1.0;
  if (std::isinf(x)) return 0.0;
  return boost::math::cdf(boost::math::complement(boost::math::chi_squared(dof), x));
}

double ChiSquareQuantile(double p, double dof) { return boost::math::quantile(boost::math::chi_squared(dof), p); }

}  // namespace kickbench::stats
