// Benchmarks of the PT2 motor model: one prediction of the 12 leg joints over 3 in-flight
// cycles (what the controller does every 10 ms), and one joint's identification.
#include <cmath>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "robot_model/motor_identification.h"
#include "robot_model/pt2_motor_model.h"

namespace kickbench::robot_model {
namespace {

// Arg: sub-steps per period (1: closed-form velocity; > 1: the root search).
void BM_PredictLegJointStates3InFlight(benchmark::State& state) {
  const LegPt2Parameters legs = ReleasedLegPt2Parameters();
  Pt2Discretisation disc;
  disc.substeps = static_cast<int>(state.range(0));
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> angle(-0.5, 0.5);
  LegJointVector q0, q1;
  std::vector<LegJointVector> commands(4);  // u(k-4) .. u(k-1): 1 + 3 in flight
  for (int j = 0; j < kNumLegJoints; ++j) {
    q0(j) = angle(rng);
    q1(j) = q0(j) + 0.03 * angle(rng);
    for (auto& c : commands) c(j) = q1(j) + 0.2 * angle(rng);
  }
  for (auto _ : state) {
    benchmark::DoNotOptimize(q1);
    const LegJointStates s = PredictLegJointStates(legs, disc, q0, q1, commands);
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_PredictLegJointStates3InFlight)->Arg(1)->Arg(4);

// Arg: number of step responses (40 samples each, heights +-0.05 .. +-1.0 rad, noisy).
void BM_FitOneJoint(benchmark::State& state) {
  const Pt2Parameters truth = ReleasedLegPt2Parameters()[LegJoint::kLHipPitch];
  const std::vector<double> heights = {0.05, 0.15, 0.3, 0.6, 1.0, -0.05, -0.15, -0.3, -0.6, -1.0};
  std::mt19937 rng(2);
  std::normal_distribution<double> noise(0.0, 0.05 * M_PI / 180.0);
  const double quantum = 2.0 * M_PI / 4096.0;
  std::vector<StepResponse> data;
  for (int i = 0; i < state.range(0); ++i) {
    StepResponse r = SimulatePt2StepResponse(truth, {}, "LHipPitch", i, 0.1,
                                             0.1 + heights[i % heights.size()], 40, 3);
    for (double& m : r.measured_rad) m = std::round((m + noise(rng)) / quantum) * quantum;
    data.push_back(std::move(r));
  }
  const MotorIdentificationOptions options;
  for (auto _ : state) {
    const Pt2Fit fit = FitPt2(data, options);
    benchmark::DoNotOptimize(fit.parameters);
  }
}
BENCHMARK(BM_FitOneJoint)->Arg(10)->Arg(40)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace kickbench::robot_model
