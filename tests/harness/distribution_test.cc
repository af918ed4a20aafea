// Perturbation distributions: Gaussian draws are the generator's own, uniform draws cover
// [min, max] evenly, and every draw consumes exactly one standard normal, so changing one
// perturbation's distribution leaves the others' numbers alone.
#include "harness/distribution.h"

#include <cmath>

#include <gtest/gtest.h>

namespace kickbench::harness {
namespace {

TEST(DistributionTest, GaussianIsTheGeneratorsOwnDraw) {
  Rng a(42), b(42);
  const Distribution d = Distribution::Gaussian(0.005);
  for (int i = 0; i < 1000; ++i) EXPECT_EQ(d.Sample(a), b.Gaussian(0.0, 0.005));
  const Distribution shifted = Distribution::Gaussian(2.0, 1.0);
  for (int i = 0; i < 1000; ++i) EXPECT_EQ(shifted.Sample(a), 1.0 + 2.0 * b.Gaussian());
}

TEST(DistributionTest, UniformCoversItsIntervalEvenly) {
  Rng rng(7);
  const Distribution d = Distribution::Uniform(-0.01, 0.03);
  const int n = 20000;
  int bins[4] = {0, 0, 0, 0};
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    const double x = d.Sample(rng);
    ASSERT_GE(x, -0.01);
    ASSERT_LE(x, 0.03);
    sum += x;
    ++bins[std::min(3, static_cast<int>((x + 0.01) / 0.01))];
  }
  // Mean within 4 standard errors of the centre (sd of U(a, b): (b - a) / sqrt(12)).
  EXPECT_NEAR(sum / n, d.Centre(), 4 * 0.04 / std::sqrt(12.0) / std::sqrt(n));
  // Each quarter holds a quarter of the draws (binomial sd ~ 61 of 5000).
  for (int b : bins) EXPECT_NEAR(b, n / 4, 300);
}

TEST(DistributionTest, EveryKindConsumesOneStandardNormal) {
  Rng a(3), b(3);
  const Distribution kinds[] = {Distribution::Gaussian(1.0), Distribution::Uniform(0, 1),
                                Distribution::Gaussian(0.0)};
  for (const Distribution& d : kinds) {
    for (int i = 0; i < 5; ++i) d.Sample(a);
    for (int i = 0; i < 5; ++i) b.Gaussian();
    EXPECT_EQ(a.Gaussian(), b.Gaussian()) << d.Describe();
  }
}

}  // namespace
}  // namespace kickbench::harness
