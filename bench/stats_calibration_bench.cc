// Statistics that keep their promises (issue 20 item 5; docs/statistics.md), as experiments:
//   BM_RoystonUniformity  Royston's p-value under bivariate normal data (n = 30, 2000 and 20000
//                         data sets, both variants): rejection rates and a Kolmogorov-Smirnov test of
//                         uniformity (its p-value; the p-values go to $KB_ROYSTON_P_CSV if set,
//                         for R's ks.test as an oracle).
//   BM_IntervalCoverage   the 95 % Student-t intervals of summary.json (mean distance, mean
//                         angular deviation, mean lateral and forward location) over 2000 data
//                         sets of 30 kicks: how often they cover the true mean (computed from
//                         2,000,000 draws), for normal and for heavy-tailed (t, 4 df) scatter.
//   BM_ClopperPearson     the fall-rate interval's exact coverage for n = 30 over a grid of
//                         1000 true rates: its minimum (>= 0.95 promised) and mean.
// Deterministic (fixed seeds). Run: build/bench/stats_calibration_bench.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <vector>

#include <Eigen/Cholesky>
#include <boost/math/distributions/binomial.hpp>

#include "harness/random.h"
#include "stats/kick_statistics.h"
#include "stats/proportion.h"
#include "stats/royston.h"

namespace {

namespace kb = kickbench;

constexpr int kSets = 2000;
constexpr int kKicks = 30;

// Asymptotic Kolmogorov distribution with Stephens' small-sample correction: P(D_n > d).
double KolmogorovP(double d, int n) {
  const double s = std::sqrt(static_cast<double>(n));
  const double lambda = (s + 0.12 + 0.11 / s) * d;
  double p = 0.0;
  for (int k = 1; k <= 100; ++k) p += 2.0 * ((k % 2) ? 1.0 : -1.0) * std::exp(-2.0 * k * k * lambda * lambda);
  return std::clamp(p, 0.0, 1.0);
}

// A kick's displacement: forward 2.5 m, lateral 0.1 m, sd 0.4 / 0.3 m, correlation 0.3;
// heavy: the same scale with t (4 df) marginals (a normal over sqrt(chi^2_4 / 4)).
Eigen::Vector2d Draw(kb::harness::Rng& rng, bool heavy) {
  const Eigen::Vector2d mean(2.5, 0.1);
  Eigen::Matrix2d cov;
  cov << 0.16, 0.3 * 0.4 * 0.3, 0.3 * 0.4 * 0.3, 0.09;
  const Eigen::Matrix2d L = cov.llt().matrixL();
  Eigen::Vector2d z(rng.Gaussian(), rng.Gaussian());
  if (heavy) {
    double chi2 = 0;
    for (int i = 0; i < 4; ++i) chi2 += std::pow(rng.Gaussian(), 2);
    z *= std::sqrt(2.0 / chi2);  // bivariate t_4 with unit variances: sqrt(4 / chi2) / sqrt(2)
  }
  return mean + L * z;
}

void BM_RoystonUniformity(benchmark::State& state) {
  const int sets = static_cast<int>(state.range(0));
  kb::stats::RoystonOptions options;
  options.variant = state.range(1) == 0 ? kb::stats::RoystonVariant::kMvn : kb::stats::RoystonVariant::kShapiroWilkOnly;
  std::vector<double> p;
  for (auto _ : state) {
    kb::harness::Rng rng(20261218);
    p.clear();
    for (int s = 0; s < sets; ++s) {
      Eigen::MatrixXd x(kKicks, 2);
      for (int i = 0; i < kKicks; ++i) x.row(i) = Draw(rng, false).transpose();
      p.push_back(kb::stats::RoystonTest(x, options).p_value);
    }
  }
  std::vector<double> sorted = p;
  std::sort(sorted.begin(), sorted.end());
  double d = 0;
  for (int i = 0; i < sets; ++i) {
    d = std::max({d, (i + 1.0) / sets - sorted[i], sorted[i] - static_cast<double>(i) / sets});
  }
  const auto rate = [&](double alpha) {
    return static_cast<double>(std::count_if(p.begin(), p.end(), [&](double v) { return v < alpha; })) / sets;
  };
  state.counters["rejection_rate_at_0.05"] = rate(0.05);
  state.counters["rejection_rate_at_0.01"] = rate(0.01);
  state.counters["rejection_rate_at_0.10"] = rate(0.10);
  state.counters["ks_D"] = d;
  state.counters["ks_p"] = KolmogorovP(d, sets);
  if (const char* path = std::getenv("KB_ROYSTON_P_CSV"); path != nullptr && state.range(1) == 0 && sets == kSets) {
    std::ofstream out(path);
    out << "p\n";
    for (double v : p) out << v << "\n";
  }
}
// variant 0: the MVN package's (Shapiro-Francia for leptokurtic columns, the default of the
// tables), 1: Shapiro-Wilk for every column (Royston's original).
BENCHMARK(BM_RoystonUniformity)
    ->ArgNames({"sets", "variant"})
    ->Args({kSets, 0})->Args({20000, 0})->Args({kSets, 1})->Args({20000, 1})
    ->Iterations(1)->Unit(benchmark::kSecond);

void BM_IntervalCoverage(benchmark::State& state) {
  const bool heavy = state.range(0) != 0;
  // The true means, from 2,000,000 draws (own stream).
  kb::harness::Rng truth_rng(heavy ? 11 : 10);
  double distance = 0, angle = 0, lateral = 0, forward = 0;
  constexpr int kTruth = 2000000;
  for (int i = 0; i < kTruth; ++i) {
    const Eigen::Vector2d d = Draw(truth_rng, heavy);  // (forward, lateral)
    distance += d.norm();
    angle += std::abs(std::atan2(d.y(), d.x())) * 180 / M_PI;
    forward += d.x();
    lateral += d.y();
  }
  distance /= kTruth, angle /= kTruth, lateral /= kTruth, forward /= kTruth;
  int cover_distance = 0, cover_angle = 0, cover_lateral = 0, cover_forward = 0;
  for (auto _ : state) {
    kb::harness::Rng rng(heavy ? 21 : 20);
    for (int s = 0; s < kSets; ++s) {
      Eigen::MatrixXd start = Eigen::MatrixXd::Zero(kKicks, 2), rest(kKicks, 2);
      for (int i = 0; i < kKicks; ++i) rest.row(i) = Draw(rng, heavy).transpose();
      const kb::stats::KickStatistics k = kb::stats::ComputeKickStatistics(start, rest);
      const auto covers = [](const kb::stats::SampleSummary& x, double v) { return x.ci_low <= v && v <= x.ci_high; };
      cover_distance += covers(k.distance_m, distance);
      cover_angle += covers(k.angular_deviation_deg, angle);
      cover_lateral += covers(k.lateral_m, lateral);
      cover_forward += covers(k.forward_m, forward);
    }
  }
  state.counters["coverage_distance"] = static_cast<double>(cover_distance) / kSets;
  state.counters["coverage_angular_deviation"] = static_cast<double>(cover_angle) / kSets;
  state.counters["coverage_lateral"] = static_cast<double>(cover_lateral) / kSets;
  state.counters["coverage_forward"] = static_cast<double>(cover_forward) / kSets;
  // The Monte Carlo error of a coverage near 0.95 over 2000 sets: sd 0.0049.
}
BENCHMARK(BM_IntervalCoverage)->ArgName("heavy_tails")->Arg(0)->Arg(1)->Iterations(1)->Unit(benchmark::kSecond);

void BM_ClopperPearson(benchmark::State& state) {
  double min_coverage = 1.0, sum = 0;
  constexpr int kGrid = 1000;
  for (auto _ : state) {
    // The intervals of each count once; the exact coverage at rate p sums the binomial
    // probabilities of the counts whose interval holds p.
    std::vector<kb::stats::ProportionInterval> ci;
    for (int k = 0; k <= kKicks; ++k) ci.push_back(kb::stats::ClopperPearson(k, kKicks));
    min_coverage = 1.0, sum = 0;
    for (int g = 1; g <= kGrid; ++g) {
      const double p = (g - 0.5) / kGrid;
      const boost::math::binomial_distribution<double> b(kKicks, p);
      double c = 0;
      for (int k = 0; k <= kKicks; ++k) {
        if (ci[k].lower <= p && p <= ci[k].upper) c += boost::math::pdf(b, k);
      }
      min_coverage = std::min(min_coverage, c);
      sum += c;
    }
  }
  state.counters["min_coverage"] = min_coverage;
  state.counters["mean_coverage"] = sum / kGrid;
}
BENCHMARK(BM_ClopperPearson)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace
