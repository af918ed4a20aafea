#include "stats/shapiro_wilk.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "stats/descriptive.h"
#include "stats/normal_distribution.h"

namespace kickbench::stats {
namespace {

// Polynomial coefficients of AS R94 (Royston 1995), lowest order first.
constexpr double kGamma[2] = {-2.273, 0.459};
constexpr double kC1[6] = {0.0, 0.221157, -0.147981, -2.07119, 4.434685, -2.706056};
constexpr double kC2[6] = {0.0, 0.042981, -0.293762, -1.752461, 5.682633, -3.582633};
constexpr double kC3[4] = {0.544, -0.39978, 0.025054, -6.714e-4};
constexpr double kC4[4] = {1.3822, -0.77857, 0.062767, -0.0020322};
constexpr double kC5[4] = {-1.5861, -0.31082, -0.083751, 0.0038915};
constexpr double kC6[3] = {-0.4803, -0.082676, 0.0030302};

template <int N>
double Polynomial(const double (&c)[N], double x) {
  double value = c[N - 1];
  for (int k = N - 2; k >= 0; --k) value = value * x + c[k];
  return value;
}

}  // namespace

Eigen::VectorXd ShapiroWilkCoefficients(int n) {
  if (n < 3 || n > 5000) {
    throw std::invalid_argument("Shapiro-Wilk coefficients need 3 <= n <= 5000, got n = " +
                                std::to_string(n));
  }
  const int half = n / 2;
  Eigen::VectorXd a(half);
  if (n == 3) {
    a(0) = std::sqrt(0.5);
    return a;
  }
  // m_i for the upper half, as positive values: m_{n+1-i} = -Phi^-1((i - 3/8)/(n + 1/4)).
  Eigen::VectorXd m(half);
  for (int i = 1; i <= half; ++i) m(i - 1) = -NormalQuantile((i - 0.375) / (n + 0.25));
  const double summ2 = 2.0 * m.squaredNorm();
  const double ssumm2 = std::sqrt(summ2);
  const double rsn = 1.0 / std::sqrt(static_cast<double>(n));
  const double a1 = Polynomial(kC1, rsn) + m(0) / ssumm2;
  int first_scaled;
  double fac;
  if (n > 5) {
    const double a2 = m(1) / ssumm2 + Polynomial(kC2, rsn);
    fac = std::sqrt((summ2 - 2.0 * m(0) * m(0) - 2.0 * m(1) * m(1)) /
                    (1.0 - 2.0 * a1 * a1 - 2.0 * a2 * a2));
    a(1) = a2;
    first_scaled = 2;
  } else {
    fac = std::sqrt((summ2 - 2.0 * m(0) * m(0)) / (1.0 - 2.0 * a1 * a1));
    first_scaled = 1;
  }
  a(0) = a1;
  for (int i = first_scaled; i < half; ++i) a(i) = m(i) / fac;
  return a;
}

double ShapiroWilkNormalDeviate(int n, double log_one_minus_w) {
  if (n < 4) {
    throw std::invalid_argument("Shapiro-Wilk normalising transform needs n >= 4, got n = " +
                                std::to_string(n));
  }
  const double an = n;
  if (n <= 11) {
    const double gamma = Polynomial(kGamma, an);
    // Outside the domain (W below the transform's range): the deviate of gamma - y = 1e-308,
    // finite and far in the tail. (R's swilk returns p = 1e-99 there.) Never reached by data:
    // the minimum possible W of a sample of size n keeps y below gamma.
    const double gap = std::max(gamma - log_one_minus_w, 1e-308);
    const double y = -std::log(gap);
    return (y - Polynomial(kC3, an)) / std::exp(Polynomial(kC4, an));
  }
  const double log_n = std::log(an);
  return (log_one_minus_w - Polynomial(kC5, log_n)) / std::exp(Polynomial(kC6, log_n));
}

ShapiroWilkResult ShapiroWilk(const Eigen::Ref<const Eigen::VectorXd>& x) {
  const int n = static_cast<int>(x.size());
  if (n < 3 || n > 5000) {
    throw std::invalid_argument("Shapiro-Wilk test needs 3 <= n <= 5000 values, got n = " +
                                std::to_string(n));
  }
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(x(i))) {
      throw std::invalid_argument("Shapiro-Wilk test: value " + std::to_string(i + 1) +
                                  " is not finite");
    }
  }
  std::vector<double> sorted(x.data(), x.data() + n);
  std::sort(sorted.begin(), sorted.end());
  const double range = sorted.back() - sorted.front();
  if (!(range > 0.0)) {
    throw std::invalid_argument("Shapiro-Wilk test: all " + std::to_string(n) +
                                " values are identical");
  }
  const Eigen::VectorXd a = ShapiroWilkCoefficients(n);
  const int half = n / 2;

  // W = squared correlation of the coefficient vector with the sorted sample. The sample is
  // shifted and scaled to [0, 1] first (W is invariant), which keeps the centred sums exact
  // for data with a large offset.
  Eigen::VectorXd coefficient(n);
  Eigen::VectorXd scaled(n);
  for (int i = 0; i < n; ++i) {
    scaled(i) = (sorted[i] - sorted.front()) / range;
    if (i < half) {
      coefficient(i) = -a(i);
    } else if (i >= n - half) {
      coefficient(i) = a(n - 1 - i);
    } else {
      coefficient(i) = 0.0;  // middle value of an odd sample
    }
  }
  const Eigen::ArrayXd ca = coefficient.array() - Mean(coefficient);
  const Eigen::ArrayXd cx = scaled.array() - Mean(scaled);
  const double ssa = CompensatedDot(ca, ca);
  const double ssx = CompensatedDot(cx, cx);
  const double sax = CompensatedDot(ca, cx);
  const double ssassx = std::sqrt(ssa * ssx);
  double w1 = (ssassx - sax) * (ssassx + sax) / (ssa * ssx);
  w1 = std::clamp(w1, std::numeric_limits<double>::min(), 1.0);

  ShapiroWilkResult result;
  result.n = n;
  result.one_minus_w = w1;
  result.w = 1.0 - w1;
  if (n == 3) {
    // Exact distribution for n = 3 (Shapiro and Wilk 1965): W >= 3/4.
    constexpr double kSixOverPi = 6.0 / std::numbers::pi;
    const double p = kSixOverPi * (std::asin(std::sqrt(result.w)) - std::numbers::pi / 3.0);
    result.p_value = std::clamp(p, 0.0, 1.0);
    const double clamped = std::clamp(result.p_value, 1e-300, 1.0 - 1e-16);
    result.z = -NormalQuantile(clamped);
    return result;
  }
  result.z = ShapiroWilkNormalDeviate(n, std::log(w1));
  result.p_value = NormalUpperTail(result.z);
  return result;
}

}  // namespace kickbench::stats
