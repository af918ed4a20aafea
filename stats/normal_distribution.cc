#include "stats/normal_distribution.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include <boost/math/distributions/normal.hpp>
#include <boost/math/special_functions/erf.hpp>

namespace kickbench::stats {
namespace {

// Beyond this deviate Q(z) < ~1e-300: switch to the continued fraction in log space.
constexpr double kLogSpaceDeviate = 37.0;
// Below this log probability exp() would leave the normal range of doubles.
constexpr double kLogSpaceLogP = -690.0;
const double kLogSqrt2Pi = 0.5 * std::log(2.0 * std::numbers::pi);

// Mills' ratio R(z) = Q(z)/phi(z) for z >= 1 by the modified Lentz method on
// R = 1/(z + 1/(z + 2/(z + 3/(z + ...)))).
double MillsRatio(double z) {
  constexpr double kTiny = 1e-300;
  double f = z;
  double c = f;
  double d = 0.0;
  for (int k = 1; k < 10000; ++k) {
    d = z + k * d;
    if (std::abs(d) < kTiny) d = kTiny;
    d = 1.0 / d;
    c = z + k / c;
    if (std::abs(c) < kTiny) c = kTiny;
    const double delta = c * d;
    f *= delta;
    if (std::abs(delta - 1.0) < 1e-16) break;
  }
  return 1.0 / f;
}

}  // namespace

double NormalUpperTail(double z) {
  if (std::isnan(z)) throw std::invalid_argument("NormalUpperTail: z is NaN");
  if (z > kLogSpaceDeviate) return std::exp(LogNormalUpperTail(z));  // 0 or subnormal
  return 0.5 * boost::math::erfc(z / std::numbers::sqrt2);
}

double LogNormalUpperTail(double z) {
  if (std::isnan(z)) throw std::invalid_argument("LogNormalUpperTail: z is NaN");
  if (z < 0.0) {
    // Q(z) = 1 - Phi(z) with Phi(z) = Q(-z) small: log1p keeps its digits.
    return std::log1p(-0.5 * boost::math::erfc(-z / std::numbers::sqrt2));
  }
  if (z <= kLogSpaceDeviate) return std::log(0.5 * boost::math::erfc(z / std::numbers::sqrt2));
  if (std::isinf(z)) return -std::numeric_limits<double>::infinity();
  return -0.5 * z * z - kLogSqrt2Pi + std::log(MillsRatio(z));
}

double NormalQuantile(double p) {
  if (!(p > 0.0 && p < 1.0)) {
    throw std::invalid_argument("NormalQuantile: expected 0 < p < 1, got " + std::to_string(p));
  }
  return boost::math::quantile(boost::math::normal_distribution<double>(), p);
}

double NormalQuantileFromLogLower(double log_p) {
  if (!(log_p < 0.0)) {
    throw std::invalid_argument("NormalQuantileFromLogLower: expected log p < 0, got " +
                                std::to_string(log_p));
  }
  if (log_p > -std::numbers::ln2) {
    // p > 1/2: use the complement 1 - p = -expm1(log p), which keeps its digits.
    return -NormalQuantile(-std::expm1(log_p));
  }
  if (log_p > kLogSpaceLogP) return NormalQuantile(std::exp(log_p));
  // Far lower tail: Newton on f(x) = log Phi(x) - log_p, f'(x) = phi(x)/Phi(x).
  // Start from the asymptotic x^2 = t - log(t) - log(2 pi), t = -2 log_p.
  const double t = -2.0 * log_p;
  double x = -std::sqrt(t - std::log(t) - 2.0 * kLogSqrt2Pi);
  for (int iteration = 0; iteration < 100; ++iteration) {
    const double log_phi_lower = LogNormalUpperTail(-x);
    const double log_density = -0.5 * x * x - kLogSqrt2Pi;
    const double step = (log_phi_lower - log_p) / std::exp(log_density - log_phi_lower);
    x -= step;
    if (std::abs(step) <= 1e-15 * std::abs(x)) break;
  }
  return x;
}

double RoystonChiSquareDeviate(double z) {
  if (std::isnan(z)) throw std::invalid_argument("RoystonChiSquareDeviate: z is NaN");
  // Beyond 1e150 the deviate (~z^2) would leave the range of doubles; no data gets there.
  constexpr double kMaxDeviate = 1e150;
  if (z > kMaxDeviate) z = kMaxDeviate;
  if (z <= 0.0) {
    // Phi^-1(q) with q = Q(z)/2 = (1 - Phi(z))/2 equals -sqrt(2) erf_inv(Phi(z)).
    const double lower = 0.5 * boost::math::erfc(-z / std::numbers::sqrt2);  // Phi(z) <= 1/2
    const double e = boost::math::erf_inv(lower);
    return 2.0 * e * e;
  }
  double x;
  if (z <= kLogSpaceDeviate) {
    x = NormalQuantile(0.25 * boost::math::erfc(z / std::numbers::sqrt2));
  } else {
    x = NormalQuantileFromLogLower(LogNormalUpperTail(z) - std::numbers::ln2);
  }
  return x * x;
}

}  // namespace kickbench::stats
