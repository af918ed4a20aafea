#include "harness/distribution.h"

#include <cmath>
#include <cstdio>

namespace kickbench::harness {

Distribution Distribution::Gaussian(double sd, double mean) {
  Distribution d;
  d.kind = Kind::kGaussian;
  d.mean = mean;
  d.sd = sd;
  return d;
}

Distribution Distribution::Uniform(double min, double max) {
  Distribution d;
  d.kind = Kind::kUniform;
  d.min = min;
  d.max = max;
  return d;
}

double Distribution::Sample(Rng& rng) const {
  const double g = rng.Gaussian();
  if (kind == Kind::kGaussian) return mean + sd * g;
  const double u = 0.5 * std::erfc(-g / std::sqrt(2.0));  // Phi(g), uniform on (0, 1)
  return min + (max - min) * u;
}

double Distribution::Centre() const { return kind == Kind::kGaussian ? mean : 0.5 * (min + max); }

std::string Distribution::Describe() const {
  char buf[96];
  if (kind == Kind::kGaussian) {
    std::snprintf(buf, sizeof buf, "gaussian(mean=%g, sd=%g)", mean, sd);
  } else {
    std::snprintf(buf, sizeof buf, "uniform(min=%g, max=%g)", min, max);
  }
  return buf;
}

}  // namespace kickbench::harness
