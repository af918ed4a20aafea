// Physics throughput of the standing robot with the ball (Release build):
// steps per second and the real-time factor, one world per thread.
#include <benchmark/benchmark.h>

#include "harness/world.h"
#include "robot_model/robot_model.h"

namespace {

using kickbench::harness::SimWorld;
using kickbench::harness::WorldConfig;

const kickbench::robot_model::RobotModel& Model() {
  static const auto model = kickbench::robot_model::LoadRobotModel(
      kickbench::robot_model::DefaultSidecarPath());
  return model;
}

// One iteration = one 10 ms control cycle (sensors + 10 physics steps of 1 ms).
void BM_StandingControlCycle(benchmark::State& state) {
  const auto& model = Model();
  SimWorld world(model, WorldConfig{}, 1 + state.thread_index());
  const Eigen::VectorXd stand = model.Pose("stand");
  world.PlaceRobotStanding(stand);
  world.PlaceBall(Eigen::Vector3d(0.3, 0.0, 0.0325), Eigen::Vector3d(1.0, 0.5, 0.0));
  for (auto _ : state) {
    benchmark::DoNotOptimize(world.ReadSensors());
    world.StepControlCycle(stand);
  }
  const double steps = static_cast<double>(state.iterations()) * 10;
  // Per world (thread): physics steps per wall second and simulated seconds per wall second
  // (the real-time factor). With N threads, the machine's throughput is N times these.
  state.counters["physics_steps_per_s"] =
      benchmark::Counter(steps, benchmark::Counter::kIsRate | benchmark::Counter::kAvgThreads);
  state.counters["real_time_factor"] = benchmark::Counter(
      steps * 1e-3, benchmark::Counter::kIsRate | benchmark::Counter::kAvgThreads);
  state.counters["total_steps_per_s"] = benchmark::Counter(steps, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_StandingControlCycle)->UseRealTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_StandingControlCycle)->Threads(2)->UseRealTime()->Unit(benchmark::kMicrosecond);

// Building a fresh world (done once per trial).
void BM_BuildWorld(benchmark::State& state) {
  const auto& model = Model();
  for (auto _ : state) {
    SimWorld world(model, WorldConfig{}, 1);
    benchmark::DoNotOptimize(&world);
  }
}
BENCHMARK(BM_BuildWorld)->Unit(benchmark::kMicrosecond);

}  // namespace
