// Google Benchmark of the ZMP preview controller: one 10 ms control step (one axis and the
// two-axis wrapper, 50 previews), the gain computation (both DAREs by the released fixed-point
// iteration plus the preview gains), and the independent Schur solution of the controller DARE.
#include <cmath>
#include <memory>
#include <vector>

#include <benchmark/benchmark.h>

#include "kickstack/preview_controller.h"
#include "kickstack/riccati.h"

namespace kickbench::kickstack {
namespace {

std::shared_ptr<const PreviewGains> DefaultGains() {
  static const auto gains =
      std::make_shared<const PreviewGains>(ComputePreviewGains(PreviewControllerParams{}));
  return gains;
}

void BM_PreviewControllerStep(benchmark::State& state) {
  PreviewController controller(DefaultGains());
  controller.Reset(0.0, 0.0, 0.0);
  std::vector<double> preview(50);
  for (int j = 0; j < 50; ++j) preview[j] = 0.05 * std::sin(0.05 * j);
  double measured = 0.0;
  for (auto _ : state) {
    const CartTableTarget t = controller.Step(measured, measured, preview);
    measured = 0.5 * t.com_m;  // keep the state bounded and the loop data-dependent
    benchmark::DoNotOptimize(t);
  }
  state.SetLabel("one axis, 50 previews, with observer feedback");
}
BENCHMARK(BM_PreviewControllerStep);

void BM_PreviewController2dStep(benchmark::State& state) {
  PreviewController2d controller(DefaultGains());
  controller.Reset(Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero());
  std::vector<Eigen::Vector2d> preview(50);
  for (int j = 0; j < 50; ++j) preview[j] = {0.025, 0.05 * std::sin(0.05 * j)};
  Eigen::Vector2d measured = Eigen::Vector2d::Zero();
  for (auto _ : state) {
    const CartTableTarget2d t = controller.Step(measured, measured, preview);
    measured = 0.5 * t.com_m;
    benchmark::DoNotOptimize(t);
  }
  state.SetLabel("x and y, 50 previews each");
}
BENCHMARK(BM_PreviewController2dStep);

void BM_ComputePreviewGains(benchmark::State& state) {
  PreviewControllerParams params;
  params.r = state.range(0) == 0 ? kPreviewRSimulatedRobot : kPreviewRRealRobot;
  int iterations = 0;
  for (auto _ : state) {
    const PreviewGains gains = ComputePreviewGains(params);
    iterations = gains.controller_dare.iterations + gains.observer_dare.iterations;
    benchmark::DoNotOptimize(gains.gd.data());
  }
  state.counters["dare_iterations"] = iterations;
  state.SetLabel(state.range(0) == 0 ? "R = 0.1 (simulated robot)" : "R = 0.7 (real robot)");
}
BENCHMARK(BM_ComputePreviewGains)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_SolveControllerDareBySchur(benchmark::State& state) {
  const PreviewControllerParams params;
  const CartTableSystem s = MakeCartTableSystem(params);
  const Eigen::Matrix<double, 1, 1> r(params.r);
  for (auto _ : state) {
    const Eigen::MatrixXd p = SolveDareBySchur(s.a, s.b, s.q, r);
    benchmark::DoNotOptimize(p.data());
  }
  state.SetLabel("4 x 4 controller DARE, 8 x 8 symplectic matrix");
}
BENCHMARK(BM_SolveControllerDareBySchur)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace kickbench::kickstack
