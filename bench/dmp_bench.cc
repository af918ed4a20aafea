// Google Benchmark of the DMP: one 10 ms control step of the 3-dimensional kick DMP (35
// kernels, 4 sub-steps), with the default RK4 and the released Euler integration, and the
// imitation of the reference kick.
#include <benchmark/benchmark.h>

#include "kickstack/dmp.h"
#include "kickstack/keyframe_kick.h"

namespace kickbench::kickstack {
namespace {

const Demonstration& Demo() {
  static const Demonstration demo =
      SampleKickFootTrajectory(LoadKeyframeKick(DefaultKeyframeKickPath()), 0.01);
  return demo;
}

void StepBenchmark(benchmark::State& state, DmpIntegrator integrator) {
  DmpParameters p;
  p.integrator = integrator;
  p.num_kernels = static_cast<int>(state.range(0));
  const DmpModel model = DmpModel::Imitate(p, Demo());
  const DmpRequest request = model.DemonstrationRequest();
  DmpState st = StartDmp(model, request);
  int step = 0;
  for (auto _ : state) {
    if (++step == 96) {  // stay inside the kick: restart every 0.96 s of DMP time
      state.PauseTiming();
      st = StartDmp(model, request);
      step = 0;
      state.ResumeTiming();
    }
    StepDmp(model, 0.01, &st);
    benchmark::DoNotOptimize(st.y.data());
  }
  state.SetLabel("one 10 ms step, 3 dims, 4 sub-steps");
}

void BM_DmpStepRk4(benchmark::State& state) { StepBenchmark(state, DmpIntegrator::kRungeKutta4); }
void BM_DmpStepEuler(benchmark::State& state) { StepBenchmark(state, DmpIntegrator::kEuler); }
BENCHMARK(BM_DmpStepRk4)->Arg(35)->Arg(100);
BENCHMARK(BM_DmpStepEuler)->Arg(35)->Arg(100);

void BM_DmpImitate(benchmark::State& state) {
  DmpParameters p;
  p.num_kernels = static_cast<int>(state.range(0));
  for (auto _ : state) {
    const DmpModel model = DmpModel::Imitate(p, Demo());
    benchmark::DoNotOptimize(model.weights().data());
  }
}
BENCHMARK(BM_DmpImitate)->Arg(35)->Arg(100)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace kickbench::kickstack
