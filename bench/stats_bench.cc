// Speed of the normality tests (build in Release): Shapiro-Wilk AS R94 for n = 30..5000 and
// Royston's H test on (30 x 2) and (2000 x 3) data, the sizes of a paper condition and of
// the test's upper limit.
#include <random>

#include <benchmark/benchmark.h>

#include "stats/royston.h"
#include "stats/shapiro_wilk.h"

namespace {

Eigen::MatrixXd NormalData(int n, int p, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd data(n, p);
  for (int j = 0; j < p; ++j) {
    for (int i = 0; i < n; ++i) data(i, j) = normal(rng);
  }
  return data;
}

void BM_ShapiroWilk(benchmark::State& state) {
  const Eigen::VectorXd x = NormalData(static_cast<int>(state.range(0)), 1, 1).col(0);
  for (auto _ : state) benchmark::DoNotOptimize(kickbench::stats::ShapiroWilk(x).p_value);
  state.SetComplexityN(state.range(0));
}
BENCHMARK(BM_ShapiroWilk)->Arg(30)->Arg(300)->Arg(5000)->Complexity();

void BM_Royston(benchmark::State& state) {
  const Eigen::MatrixXd data =
      NormalData(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)), 2);
  for (auto _ : state) benchmark::DoNotOptimize(kickbench::stats::RoystonTest(data).p_value);
}
BENCHMARK(BM_Royston)->Args({30, 2})->Args({2000, 3});

}  // namespace
