// Kick throughput and the gap to the physics limit (Release build; docs/performance.md):
//   BM_KickTrial       one whole trial (fresh world, perturbations, the DMP kick engine closed
//                      loop, until the ball rests) per iteration on one thread: wall time per
//                      kick and the real-time factor (simulated / wall seconds).
//   BM_BarePhysics     the same world (robot with its servos, ball, floor, same settings)
//                      stepped with the recorded commands of one DMP kick: no controller, no
//                      sensors read, no outcome extraction. Per physics step.
//   BM_FullStack       the same kick as a trial (sensors, the kick engine: DMP, preview
//                      balance, IK, ZMP estimator; outcome extraction). Per physics step.
//   BM_Kicks/threads/fast_forward/kicks
//                      kicks per second of the DMP left condition (seed 1) on 1 or 2 threads,
//                      with and without the fast-forward, at 30, 120 and 480 kicks (linearity).
// Run: build/bench/kick_bench --benchmark_format=json > kick.json (the context block holds the
// machine and the date).
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "engine/condition.h"
#include "harness/trial.h"
#include "robot_model/robot_model.h"

namespace {

namespace kb = kickbench;

const kb::robot_model::RobotModel& Model() {
  static const auto model = kb::robot_model::LoadRobotModel(kb::robot_model::DefaultSidecarPath());
  return model;
}

// The suite's `dmp_left` condition (engine/condition.h), seed 1.
const kb::engine::KickSetup& Setup() {
  static const kb::engine::KickSetup setup(Model());
  return setup;
}

kb::engine::KickCondition DmpLeft() {
  kb::engine::KickCondition c;
  c.name = "dmp_left";
  c.kick = kb::kickstack::KickType::kDmp;
  c.leg = kb::robot_model::Side::kLeft;
  return c;
}

kb::harness::ControllerFactory DmpKickFactory() { return Setup().Factory(DmpLeft()); }

std::vector<kb::harness::TrialSpec> Specs(int n) { return Setup().Specs(DmpLeft(), 1, n); }

void BM_KickTrial(benchmark::State& state) {
  const auto specs = Specs(8);
  const auto factory = DmpKickFactory();
  double simulated = 0;
  int i = 0;
  for (auto _ : state) {
    const auto outcome = kb::harness::RunTrial(Model(), specs[i++ % specs.size()], factory);
    simulated += outcome.sim_time_s;
  }
  state.counters["kicks_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()),
                                                     benchmark::Counter::kIsRate);
  state.counters["real_time_factor"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_KickTrial)->Unit(benchmark::kSecond)->UseRealTime()->MinTime(5.0);

// The commands of trial 0 (recorded once) and its simulated duration.
struct Recording {
  std::vector<Eigen::VectorXd> commands;
  double sim_time_s = 0;
};
const Recording& Recorded() {
  static const Recording r = [] {
    Recording rec;
    kb::harness::TrialSpec spec = Setup().Spec(DmpLeft(), 1, 0);
    spec.world.fast_forward = false;  // every cycle's command
    const kb::harness::TrialOutcome o = kb::harness::RunTrial(
        Model(), spec, Setup().Factory(DmpLeft()),
        [&](const kb::harness::SimWorld&, const kb::kickstack::Controller&, const kb::harness::SensorReading&,
            const Eigen::VectorXd& command) { rec.commands.push_back(command); });
    rec.sim_time_s = o.sim_time_s;
    return rec;
  }();
  return r;
}

void BM_BarePhysics(benchmark::State& state) {
  const Recording& rec = Recorded();
  const kb::harness::TrialSpec spec = Setup().Spec(DmpLeft(), 1, 0);
  int64_t steps = 0;
  for (auto _ : state) {
    kb::harness::SimWorld world(Model(), spec.world, spec.seed);
    world.PlaceRobotStanding(Model().Pose("stand"));
    world.PlaceBall(Eigen::Vector3d(spec.p_WBall.x(), spec.p_WBall.y(), spec.world.ball.radius));
    for (const Eigen::VectorXd& c : rec.commands) world.StepControlCycle(c);
    steps += static_cast<int64_t>(rec.commands.size()) * 10;
  }
  // Wall seconds per physics step (printed with an SI prefix: 150u is 150 us).
  state.counters["s_per_physics_step"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_BarePhysics)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0);

void BM_FullStack(benchmark::State& state) {
  const kb::harness::TrialSpec spec = Setup().Spec(DmpLeft(), 1, 0);
  const auto factory = Setup().Factory(DmpLeft());
  int64_t steps = 0;
  kb::harness::TrialSpec full = spec;
  full.world.fast_forward = false;  // every physics step with the robot, as the bare run
  for (auto _ : state) {
    const kb::harness::TrialOutcome o = kb::harness::RunTrial(Model(), full, factory);
    steps += static_cast<int64_t>(std::lround(o.sim_time_s / spec.world.physics_step));
  }
  state.counters["s_per_physics_step"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_FullStack)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0);

void BM_Kicks(benchmark::State& state) {
  kb::engine::KickCondition c = DmpLeft();
  c.world.fast_forward = state.range(1) != 0;
  const auto specs = Setup().Specs(c, 1, static_cast<int>(state.range(2)));
  const auto factory = Setup().Factory(c);
  double simulated = 0;
  for (auto _ : state) {
    for (const auto& o : kb::harness::RunTrials(Model(), specs, factory, static_cast<int>(state.range(0)))) {
      simulated += o.sim_time_s;
    }
  }
  const double kicks = static_cast<double>(specs.size()) * static_cast<double>(state.iterations());
  state.counters["kicks_per_s"] = benchmark::Counter(kicks, benchmark::Counter::kIsRate);
  state.counters["real_time_factor"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Kicks)
    ->ArgNames({"threads", "fast_forward", "kicks"})
    ->Args({1, 0, 30})->Args({2, 0, 30})->Args({1, 1, 30})->Args({2, 1, 30})
    ->Args({2, 1, 120})->Args({2, 1, 480})
    ->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

}  // namespace
