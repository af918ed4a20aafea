// Google Benchmark of the per-cycle balance work: one ZMP estimator update (PT2 prediction of
// the 12 leg joints over the in-flight commands, forward kinematics, CoM, filter; released
// n = 1 scheme and the simulated servos' n = 10 scheme) and one whole-body balance solve
// (17 translation + up to 20 rotation leg-IK/CoM evaluations).
#include <benchmark/benchmark.h>

#include "kickstack/whole_body_balance.h"
#include "kickstack/zmp_estimator.h"
#include "robot_model/robot_model.h"

namespace kickbench::kickstack {
namespace {

const robot_model::RobotModel& Model() {
  static const robot_model::RobotModel model =
      robot_model::LoadRobotModel(robot_model::DefaultSidecarPath());
  return model;
}

void RunEstimator(benchmark::State& state, const ZmpEstimatorParams& params) {
  const robot_model::RobotModel& model = Model();
  ZmpEstimator estimator(model, params);
  const Eigen::VectorXd stand = model.Pose("stand");
  estimator.Reset(stand);
  ZmpEstimatorInput in;
  in.joint_angles = stand;
  in.accel_T = Eigen::Vector3d(0.1, 0.0, 9.8);
  const int knee = model.JointIndex("LKneePitch");
  Eigen::VectorXd u = stand;
  int k = 0;
  for (auto _ : state) {
    u[knee] = stand[knee] + 0.01 * (k++ % 7);
    ZmpEstimate e = estimator.Update(in);
    benchmark::DoNotOptimize(e.p_SZmp);
    estimator.RecordCommand(u);
  }
}

void BM_ZmpEstimatorUpdateReleasedPt2(benchmark::State& state) {
  RunEstimator(state, ZmpEstimatorParams{});
}
BENCHMARK(BM_ZmpEstimatorUpdateReleasedPt2);

void BM_ZmpEstimatorUpdateSimulatedServos(benchmark::State& state) {
  RunEstimator(state, SimulatedRobotZmpEstimatorParams(Model()));
}
BENCHMARK(BM_ZmpEstimatorUpdateSimulatedServos);

void BM_WholeBodyBalanceSolve(benchmark::State& state) {
  const robot_model::RobotModel& model = Model();
  const WholeBodyBalancer balancer(model);
  WholeBodyBalanceRequest request;
  request.support = robot_model::Side::kLeft;
  request.q_upper = model.Pose("stand");
  request.X_SK.translation() = Eigen::Vector3d(0.02, -0.1, 0.02);
  int k = 0;
  for (auto _ : state) {
    request.p_SCom = Eigen::Vector3d(0.015 + 0.001 * (k++ % 5), -0.012, 0.255);
    WholeBodyBalanceResult r = balancer.Solve(request);
    benchmark::DoNotOptimize(r.q);
  }
}
BENCHMARK(BM_WholeBodyBalanceSolve);

}  // namespace
}  // namespace kickbench::kickstack
