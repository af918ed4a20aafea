// The distribution of one Monte Carlo perturbation: Gaussian (mean, sd) or uniform [min, max].
//
// Every sample consumes exactly one standard normal draw g from the generator, whatever the
// kind: Gaussian samples are mean + sd g, uniform ones min + (max - min) Phi(g), with Phi the
// standard normal CDF (the probability integral transform: Phi(g) is uniform on (0, 1)). So
// changing one perturbation's distribution, or switching it off (sd = 0), never changes the
// numbers any other perturbation of the trial draws. Units: whatever the caller's quantity
// is (the Perturbations fields say).
#pragma once

#include <string>

#include "harness/random.h"

namespace kickbench::harness {

struct Distribution {
  enum class Kind { kGaussian, kUniform };
  Kind kind = Kind::kGaussian;
  double mean = 0.0;  // kGaussian
  double sd = 0.0;    // kGaussian, >= 0
  double min = 0.0;   // kUniform
  double max = 0.0;   // kUniform, >= min

  static Distribution Gaussian(double sd, double mean = 0.0);
  static Distribution Uniform(double min, double max);

  // One draw (exactly one standard normal from `rng`).
  double Sample(Rng& rng) const;
  // The value it spreads around: the mean, or the middle of the interval.
  double Centre() const;
  // "gaussian(mean=0, sd=0.005)", "uniform(min=-0.01, max=0.01)".
  std::string Describe() const;
};

}  // namespace kickbench::harness
