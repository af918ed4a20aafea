// Tests of kickstack/dmp.h: goal attainment, imitation of the reference kick, temporal scaling,
// the scaling term A, continuity under changes during execution, integration accuracy.
#include "kickstack/dmp.h"

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "kickstack/keyframe_kick.h"

namespace kickbench::kickstack {
namespace {

constexpr double kDt = 0.01;  // the 100 Hz control cycle

Demonstration ReferenceDemo(double dt = kDt) {
  return SampleKickFootTrajectory(LoadKeyframeKick(DefaultKeyframeKickPath()), dt);
}

DmpModel WithParameters(const DmpModel& m, const DmpParameters& p) {
  return DmpModel(p, m.weights(), m.demo_start_position(), m.demo_start_velocity(),
                  m.demo_goal_position(), m.demo_goal_velocity(), m.demo_duration_s());
}

double RmsError(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return std::sqrt((a - b).rowwise().squaredNorm().mean());
}

// The largest backward travel of x: max over t of (max_{t' <= t} x(t') - x(t)).
double BackSwing(const DmpTrajectory& tr) {
  double best = -1e300, back = 0.0;
  for (int k = 0; k < tr.position.rows(); ++k) {
    best = std::max(best, tr.position(k, 0));
    back = std::max(back, best - tr.position(k, 0));
  }
  return back;
}

// An independent reference integrator: classic RK4 on (y, z, s) at step h, written from the
// paper's equations with the model's kernels and the state's target and A.
Eigen::MatrixXd ReferenceRk4(const DmpModel& model, const DmpRequest& request, double h,
                             int samples_every, int num_samples) {
  const DmpState st = StartDmp(model, request);
  const DmpParameters& p = model.parameters();
  const double tau = request.duration_s;
  auto rates = [&](double t, const Eigen::VectorXd& y, const Eigen::VectorXd& z, double s,
                   Eigen::VectorXd* yd, Eigen::VectorXd* zd, double* sd) {
    const TargetPoint g = st.target.Evaluate(t);
    const Eigen::VectorXd f = model.Forcing(s);
    *yd = z / tau;
    *zd = (p.alpha_z * (p.beta_z * (g.position - y) + tau * g.velocity - z) +
           tau * tau * g.acceleration + s * f.cwiseProduct(st.scaling)) /
          tau;
    *sd = -model.alpha_s() * s / tau;
  };
  Eigen::VectorXd y = request.start_position, z = tau * request.start_velocity;
  double s = 1.0, t = 0.0;
  Eigen::MatrixXd out(num_samples, y.size());
  out.row(0) = y.transpose();
  for (int k = 1; k < num_samples; ++k) {
    for (int j = 0; j < samples_every; ++j) {
      Eigen::VectorXd y1, z1, y2, z2, y3, z3, y4, z4;
      double s1, s2, s3, s4;
      rates(t, y, z, s, &y1, &z1, &s1);
      rates(t + h / 2, y + h / 2 * y1, z + h / 2 * z1, s + h / 2 * s1, &y2, &z2, &s2);
      rates(t + h / 2, y + h / 2 * y2, z + h / 2 * z2, s + h / 2 * s2, &y3, &z3, &s3);
      rates(t + h, y + h * y3, z + h * z3, s + h * s3, &y4, &z4, &s4);
      y += h / 6 * (y1 + 2 * y2 + 2 * y3 + y4);
      z += h / 6 * (z1 + 2 * z2 + 2 * z3 + z4);
      s += h / 6 * (s1 + 2 * s2 + 2 * s3 + s4);
      t += h;
    }
    out.row(k) = y.transpose();
  }
  return out;
}

TEST(QuinticTargetTest, MeetsItsBoundaryConditions) {
  Eigen::VectorXd y0(2), yd0(2), ydd0(2), g(2), gd(2);
  y0 << 0.1, -0.2;
  yd0 << 0.5, 0.0;
  ydd0 << 0.0, 3.0;
  g << -0.3, 0.4;
  gd << 2.0, -1.0;
  const QuinticTarget q(y0, yd0, ydd0, g, gd, 0.8);
  const TargetPoint a = q.Evaluate(0.0), b = q.Evaluate(0.8 - 1e-12), c = q.Evaluate(1.0);
  EXPECT_LT((a.position - y0).norm(), 1e-12);
  EXPECT_LT((a.velocity - yd0).norm(), 1e-12);
  EXPECT_LT((a.acceleration - ydd0).norm(), 1e-10);
  EXPECT_LT((b.position - g).norm(), 1e-9);
  EXPECT_LT((b.velocity - gd).norm(), 1e-9);
  EXPECT_LT(b.acceleration.norm(), 1e-8);
  // After tau: constant velocity.
  EXPECT_LT((c.position - (g + 0.2 * gd)).norm(), 1e-12);
  EXPECT_LT(c.acceleration.norm(), 1e-12);
  // A target that starts later.
  const QuinticTarget late(y0, yd0, ydd0, g, gd, 0.8, 0.3);
  const TargetPoint d = late.Evaluate(0.3), e = late.Evaluate(0.8 - 1e-12);
  EXPECT_LT((d.position - y0).norm() + (d.velocity - yd0).norm(), 1e-12);
  EXPECT_LT((d.acceleration - ydd0).norm(), 1e-10);
  EXPECT_LT((e.position - g).norm() + (e.velocity - gd).norm(), 1e-8);
  EXPECT_THROW(QuinticTarget(y0, yd0, ydd0, g, gd, 0.3, 0.3), std::invalid_argument);
}

TEST(DmpTest, KernelsFollowTheReleasedLayout) {
  const DmpModel m(DmpParameters{}, Eigen::MatrixXd::Zero(35, 1), Eigen::VectorXd::Zero(1),
                   Eigen::VectorXd::Zero(1), Eigen::VectorXd::Ones(1), Eigen::VectorXd::Zero(1),
                   0.96);
  EXPECT_NEAR(m.alpha_s(), std::log(10.0), 1e-12);
  EXPECT_DOUBLE_EQ(m.centers()(0), 1.0);
  EXPECT_NEAR(m.centers()(34), 0.1, 1e-12);
  // Centres evenly spaced in time: c_{i+1} / c_i constant.
  EXPECT_NEAR(m.centers()(11) / m.centers()(10), m.centers()(31) / m.centers()(30), 1e-12);
  // Neighbouring kernels overlap by 0.15.
  const double c5 = m.centers()(5), c6 = m.centers()(6);
  EXPECT_NEAR(std::exp(-m.widths()(5) * (c6 - c5) * (c6 - c5)), 0.15, 1e-12);
  EXPECT_DOUBLE_EQ(m.widths()(34), m.widths()(33));
}

TEST(DmpTest, WithoutForcingReachesRandomGoalsAtTau) {
  std::mt19937 rng(20240401);
  std::uniform_real_distribution<double> pos(-0.2, 0.2), vel(-1.0, 1.0), speed(0.3, 3.0);
  std::uniform_int_distribution<int> steps(50, 200), sign(0, 1);
  const DmpModel model(DmpParameters{}, Eigen::MatrixXd::Zero(35, 3), Eigen::VectorXd::Zero(3),
                       Eigen::VectorXd::Zero(3), Eigen::VectorXd::Zero(3),
                       Eigen::VectorXd::Zero(3), 1.0);
  DmpParameters euler_parameters;
  euler_parameters.integrator = DmpIntegrator::kEuler;
  const DmpModel euler = WithParameters(model, euler_parameters);
  double worst_pos = 0, worst_vel = 0, worst_pos_euler = 0, worst_vel_euler = 0;
  for (int trial = 0; trial < 50; ++trial) {
    DmpRequest r;
    r.start_position = Eigen::Vector3d(pos(rng), pos(rng), pos(rng));
    r.start_velocity = Eigen::Vector3d(vel(rng), vel(rng), vel(rng));
    r.goal_position = Eigen::Vector3d(pos(rng), pos(rng), pos(rng));
    r.goal_velocity = Eigen::Vector3d::Zero(3);
    for (int d = 0; d < 3; ++d) r.goal_velocity(d) = (sign(rng) ? 1 : -1) * speed(rng);
    const int n = steps(rng);
    r.duration_s = n * kDt;
    for (const DmpModel* m : {&model, &euler}) {
      const DmpTrajectory tr = RollOutDmp(*m, r, kDt);
      ASSERT_EQ(tr.position.rows(), n + 1);
      EXPECT_NEAR(tr.t_s.back(), r.duration_s, 1e-9);
      const Eigen::VectorXd y = tr.position.row(n).transpose();
      const Eigen::VectorXd v = tr.velocity.row(n).transpose();
      double pos_err = (y - r.goal_position).cwiseAbs().maxCoeff();
      double vel_err = ((v - r.goal_velocity).cwiseAbs().array() /
                        r.goal_velocity.cwiseAbs().array()).maxCoeff();
      if (m == &model) {
        EXPECT_LT(pos_err, 1e-4) << "trial " << trial;
        EXPECT_LT(vel_err, 0.01) << "trial " << trial;
        worst_pos = std::max(worst_pos, pos_err);
        worst_vel = std::max(worst_vel, vel_err);
      } else {
        worst_pos_euler = std::max(worst_pos_euler, pos_err);
        worst_vel_euler = std::max(worst_vel_euler, vel_err);
      }
    }
  }
  std::printf("[ measured ] no forcing, 50 random requests: |y(tau) - g| <= %.3g mm, "
              "|y'(tau) - g'| <= %.3g %% (RK4); Euler x4 would give %.3g mm, %.3g %%\n",
              worst_pos * 1e3, worst_vel * 100, worst_pos_euler * 1e3, worst_vel_euler * 100);
}

struct ImitationResult {
  double rms_m, max_m, end_position_m, end_velocity_relative;
};

ImitationResult Imitate(const DmpParameters& p, const Demonstration& demo_for_fit) {
  const Demonstration demo = ReferenceDemo();  // evaluated on the 10 ms grid
  const DmpModel m = DmpModel::Imitate(p, demo_for_fit);
  const DmpTrajectory tr = RollOutDmp(m, m.DemonstrationRequest(), kDt);
  const int K = demo.num_samples();
  EXPECT_EQ(tr.position.rows(), K);
  ImitationResult r;
  r.rms_m = RmsError(tr.position, demo.position);
  r.max_m = (tr.position - demo.position).rowwise().norm().maxCoeff();
  r.end_position_m = (tr.position.row(K - 1) - demo.position.row(K - 1)).norm();
  r.end_velocity_relative =
      (tr.velocity.row(K - 1) - demo.velocity.row(K - 1)).norm() / demo.velocity.row(K - 1).norm();
  return r;
}

TEST(DmpTest, ImitatesTheReferenceKick) {
  const Demonstration demo = ReferenceDemo();
  ASSERT_EQ(demo.num_samples(), 97);
  for (int kernels : {35, 100}) {
    DmpParameters p;
    p.num_kernels = kernels;
    const ImitationResult r = Imitate(p, demo);
    std::printf("[ measured ] imitation, %d kernels (least squares, default): RMS %.3f mm, max "
                "%.3f mm, end position %.3f mm, end velocity %.3f %%\n",
                kernels, r.rms_m * 1e3, r.max_m * 1e3, r.end_position_m * 1e3,
                r.end_velocity_relative * 100);
    EXPECT_LT(r.rms_m, kernels == 35 ? 1e-3 : 0.3e-3);
    EXPECT_LT(r.end_position_m, 0.5e-3);
    EXPECT_LT(r.end_velocity_relative, 0.01);
    // The released alternatives, for the record (docs/dmp.md).
    DmpParameters lwr = p;
    lwr.imitation = ImitationMethod::kLocallyWeighted;
    const ImitationResult l = Imitate(lwr, demo);
    DmpParameters coarse = p;
    coarse.imitation_dt_s = 0;
    const ImitationResult c = Imitate(coarse, demo);
    std::printf("[ measured ]   LWR (released): RMS %.3f mm, end %.3f mm, %.2f %%;"
                " least squares on the 10 ms samples: RMS %.3f mm, end %.3f mm, %.2f %%\n",
                l.rms_m * 1e3, l.end_position_m * 1e3, l.end_velocity_relative * 100,
                c.rms_m * 1e3, c.end_position_m * 1e3, c.end_velocity_relative * 100);
    // Why the default is the default (docs/dmp.md): least squares on the finely resampled
    // demonstration fits better than the released LWR and than least squares on the 10 ms
    // samples, in the path and at the end (measured: 0.12 against 1.96 and 0.83 mm RMS at 35
    // kernels, 0.011 against 0.27 and 0.92 mm at 100).
    EXPECT_LT(r.rms_m, 0.5 * l.rms_m);
    EXPECT_LT(r.rms_m, 0.5 * c.rms_m);
    EXPECT_LT(r.end_position_m, l.end_position_m);
    EXPECT_LT(r.end_position_m, c.end_position_m);
  }
}

TEST(DmpTest, TemporalScalingKeepsThePathInNormalisedTime) {
  const DmpModel model = DmpModel::Imitate(DmpParameters{}, ReferenceDemo());
  const DmpRequest demo_request = model.DemonstrationRequest();
  const double tau = demo_request.duration_s;
  // Reference: the unscaled DMP at 0.1 ms.
  const double h = 1e-4;
  const int ref_n = static_cast<int>(std::lround(tau / h));
  const Eigen::MatrixXd ref = ReferenceRk4(model, demo_request, h, 1, ref_n + 1);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> factor(0.5, 2.0);
  std::vector<double> ks = {0.5, 2.0};
  for (int i = 0; i < 4; ++i) ks.push_back(factor(rng));
  double worst = 0;
  for (double k : ks) {
    DmpRequest r = demo_request;
    r.duration_s = k * tau;
    r.start_velocity /= k;
    r.goal_velocity /= k;
    const int steps = static_cast<int>(std::floor(r.duration_s / kDt + 1e-9));
    const DmpTrajectory tr = RollOutDmp(model, StartDmp(model, r), kDt, steps);
    double err = 0;
    for (int j = 0; j <= steps; ++j) {
      // The reference at the same normalised time, interpolated linearly (0.1 ms apart).
      const double u = tr.t_s[j] / r.duration_s * ref_n;
      const int i0 = std::min(ref_n - 1, static_cast<int>(std::floor(u)));
      const double f = u - i0;
      const Eigen::RowVectorXd y_ref = (1 - f) * ref.row(i0) + f * ref.row(i0 + 1);
      err = std::max(err, (tr.position.row(j) - y_ref).norm());
    }
    EXPECT_LT(err, 1e-3) << "k = " << k;
    worst = std::max(worst, err);
    std::printf("[ measured ] temporal scaling k = %.3f (tau = %.3f s): max path error %.4f mm\n",
                k, r.duration_s, err * 1e3);
  }
  std::printf("[ measured ] temporal scaling k in [0.5, 2]: worst %.4f mm\n", worst * 1e3);
}

TEST(DmpTest, ScalingTermFollowsTheChosenRule) {
  const DmpModel model = DmpModel::Imitate(DmpParameters{}, ReferenceDemo());
  // Only x carries a demonstrated velocity change above 0.5 m/s (z: 0.296 m/s, y: 0).
  EXPECT_EQ(model.velocity_scaled(), (std::vector<bool>{true, false, false}));
  const Eigen::Vector3d v0 = model.demo_start_velocity();
  const Eigen::Vector3d request(1.0, 0.0, 0.0);
  const double tau = model.demo_duration_s();
  const Eigen::VectorXd A = model.ScalingTerm(v0, request, tau);
  EXPECT_NEAR(A(0), (1.0 - v0(0)) / (model.demo_goal_velocity()(0) - v0(0)), 1e-12);
  EXPECT_EQ(A(1), 1.0);
  EXPECT_EQ(A(2), 1.0);
  // A = 0 is kept when the goal velocity equals the start velocity.
  EXPECT_EQ(model.ScalingTerm(v0, v0, tau)(0), 0.0);
  // Normalised-time velocities: doubling tau doubles A.
  EXPECT_NEAR(model.ScalingTerm(v0, request, 2 * tau)(0), 2 * A(0), 1e-12);
  // The released rule: every axis, 0 / NaN / inf replaced by 1, no tau factor.
  DmpParameters released;
  released.velocity_scaling = VelocityScaling::kReleased;
  const DmpModel rel = WithParameters(model, released);
  const Eigen::VectorXd B = rel.ScalingTerm(v0, request, 2 * tau);
  EXPECT_NEAR(B(0), A(0), 1e-12);
  EXPECT_EQ(B(1), 1.0);  // 0 / 0
  EXPECT_EQ(B(2), 1.0);  // (0 - 0) / (-0.296 - 0) = 0 -> 1
  DmpParameters none;
  none.velocity_scaling = VelocityScaling::kNone;
  EXPECT_EQ(WithParameters(model, none).ScalingTerm(v0, request, tau), Eigen::VectorXd::Ones(3));
}

TEST(DmpTest, GoalVelocitySweepWindUpGrowsWithAAndDeformsMoreWithout) {
  const Demonstration demo = ReferenceDemo();
  const DmpModel with_a = DmpModel::Imitate(DmpParameters{}, demo);
  DmpParameters none;
  none.velocity_scaling = VelocityScaling::kNone;
  const DmpModel without_a = WithParameters(with_a, none);
  const double start_velocity = with_a.demo_start_velocity()(0);
  const double demo_velocity = with_a.demo_goal_velocity()(0);
  auto request_for = [&](double v) {
    DmpRequest r = with_a.DemonstrationRequest();
    r.goal_velocity(0) = v;  // the kick axis; y and z keep their demonstrated end velocities
    return r;
  };
  auto run = [&](const DmpModel& m, double v) { return RollOutDmp(m, request_for(v), kDt); };
  const double goal = with_a.demo_goal_position()(0), x0 = with_a.demo_start_position()(0);
  std::printf("[ measured ] goal velocity sweep (x axis), mm and mm/s:\n"
              "[ measured ]  g'   | with A: A     back-swing  min x   overshoot  RMS dev |"
              " without A: back-swing  min x   overshoot  RMS dev\n");
  double previous_back = -1, previous_min = 1e9;
  double sum_dev_a = 0, sum_dev_none = 0, max_over_a = 0, max_over_none = 0;
  for (double v_mm = 300; v_mm <= 2900 + 1e-9; v_mm += 200) {
    const double v = v_mm * 1e-3;
    const DmpTrajectory a = run(with_a, v), n = run(without_a, v);
    const double back_a = BackSwing(a), back_n = BackSwing(n);
    const double min_a = a.position.col(0).minCoeff(), min_n = n.position.col(0).minCoeff();
    const double over_a = std::max(0.0, a.position.col(0).maxCoeff() - goal);
    const double over_n = std::max(0.0, n.position.col(0).maxCoeff() - goal);
    const double dev_a = RmsError(a.position.col(0), demo.position.col(0));
    const double dev_n = RmsError(n.position.col(0), demo.position.col(0));
    std::printf("[ measured ] %5.0f | %6.3f %8.2f %9.2f %9.2f %9.2f | %12.2f %9.2f %9.2f %9.2f\n",
                v_mm, StartDmp(with_a, request_for(v)).scaling(0),
                back_a * 1e3, min_a * 1e3, over_a * 1e3, dev_a * 1e3, back_n * 1e3, min_n * 1e3,
                over_n * 1e3, dev_n * 1e3);
    // With A: the wind-up grows strictly with the goal velocity, the foot never passes the goal.
    EXPECT_GT(back_a, previous_back + 1e-3) << "g' = " << v_mm;
    EXPECT_LE(min_a, previous_min + 1e-9) << "g' = " << v_mm;  // min x never rises
    EXPECT_LT(over_a, 1e-4) << "g' = " << v_mm;
    previous_back = back_a;
    previous_min = min_a;
    // Without A the same request deforms the path more (except at the demonstrated velocity).
    if (std::abs(v - demo_velocity) > 0.05) {
      EXPECT_GT(dev_n, dev_a) << "g' = " << v_mm;
    }
    sum_dev_a += dev_a;
    sum_dev_none += dev_n;
    max_over_a = std::max(max_over_a, over_a);
    max_over_none = std::max(max_over_none, over_n);
  }
  std::printf("[ measured ] mean RMS deviation from the demonstrated x path: with A %.1f mm, "
              "without A %.1f mm; largest overshoot past the goal: %.1f mm vs %.1f mm\n",
              sum_dev_a / 14 * 1e3, sum_dev_none / 14 * 1e3, max_over_a * 1e3,
              max_over_none * 1e3);
  EXPECT_GT(sum_dev_none, 2 * sum_dev_a);
  // Goal velocity = start velocity: A = 0, no wind-up at all (x rises monotonically).
  const DmpTrajectory still = run(with_a, start_velocity);
  EXPECT_EQ(StartDmp(with_a, request_for(start_velocity)).scaling(0), 0.0);
  EXPECT_LT(BackSwing(still), 1e-6);
  EXPECT_GE(still.position.col(0).minCoeff(), x0 - 1e-6);
  std::printf("[ measured ] g' = y0' (A = 0): back-swing %.2g mm\n", BackSwing(still) * 1e3);
}

TEST(DmpTest, ChangesDuringExecutionCauseNoJumps) {
  const DmpModel model = DmpModel::Imitate(DmpParameters{}, ReferenceDemo());
  const DmpRequest request = model.DemonstrationRequest();
  const DmpTrajectory plain = RollOutDmp(model, request, kDt);
  const int steps = static_cast<int>(plain.position.rows()) - 1;
  double max_dy = 0, max_dv = 0;
  for (int k = 0; k < steps; ++k) {
    max_dy = std::max(max_dy, (plain.position.row(k + 1) - plain.position.row(k)).norm());
    max_dv = std::max(max_dv, (plain.velocity.row(k + 1) - plain.velocity.row(k)).norm());
  }
  // Random changes of the goal (+-50 mm per axis) and of the goal velocity (+-50 % per axis)
  // at random cycles; in every fourth run also of tau (x 0.8 .. 1.25). The jump a change
  // causes is what it adds to the cycle it happens in: the state stepped with the change
  // minus the same state stepped without it.
  std::mt19937 rng(99);
  std::uniform_int_distribution<int> when(1, steps - 1);
  std::uniform_real_distribution<double> shift(-0.05, 0.05), factor(0.5, 1.5), stretch(0.8, 1.25);
  double worst_dy = 0, worst_dv = 0, worst_tau_dy = 0, worst_tau_dv = 0, worst_end = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const int t_goal = when(rng), t_velocity = when(rng), t_duration = when(rng);
    const Eigen::Vector3d new_goal =
        request.goal_position + Eigen::Vector3d(shift(rng), shift(rng), shift(rng));
    const Eigen::Vector3d new_velocity = request.goal_velocity.cwiseProduct(
        Eigen::Vector3d(factor(rng), factor(rng), factor(rng)));
    const bool change_duration = trial % 4 == 3;
    const double new_tau = request.duration_s * stretch(rng);
    DmpState st = StartDmp(model, request);
    for (int k = 0; k < steps; ++k) {
      const bool goal = k == t_goal, velocity = k == t_velocity;
      const bool duration = change_duration && k == t_duration;
      if (!goal && !velocity && !duration) {
        StepDmp(model, kDt, &st);
        continue;
      }
      DmpState unchanged = st;
      StepDmp(model, kDt, &unchanged);
      const Eigen::VectorXd y_before = st.position(), v_before = st.velocity();
      if (goal) ChangeDmpGoal(model, new_goal, &st);
      if (velocity) ChangeDmpGoalVelocity(model, new_velocity, &st);
      if (duration) ChangeDmpDuration(model, new_tau, &st);
      // No jump at the instant of the change ...
      ASSERT_LT((st.position() - y_before).norm(), 1e-15) << "trial " << trial;
      ASSERT_LT((st.velocity() - v_before).norm(), 1e-12) << "trial " << trial;
      // ... and in the cycle after it the change moves the foot by less than the unchanged
      // run's largest step.
      StepDmp(model, kDt, &st);
      const double dy = (st.position() - unchanged.position()).norm();
      const double dv = (st.velocity() - unchanged.velocity()).norm();
      EXPECT_LE(dy, max_dy) << "trial " << trial << " step " << k;
      EXPECT_LE(dv, max_dv) << "trial " << trial << " step " << k;
      if (duration) {
        worst_tau_dy = std::max(worst_tau_dy, dy);
        worst_tau_dv = std::max(worst_tau_dv, dv);
      } else {
        worst_dy = std::max(worst_dy, dy);
        worst_dv = std::max(worst_dv, dv);
      }
    }
    if (!change_duration) worst_end = std::max(worst_end, (st.position() - new_goal).norm());
  }
  std::printf("[ measured ] unchanged run: largest step %.2f mm, %.1f mm/s per 10 ms; jump a goal "
              "or goal-velocity change adds to its cycle (200 runs): at most %.3f mm, %.1f mm/s; "
              "a tau change (50 runs): %.3f mm, %.1f mm/s; distance to the new goal at the end: up to "
              "%.1f mm\n",
              max_dy * 1e3, max_dv * 1e3, worst_dy * 1e3, worst_dv * 1e3, worst_tau_dy * 1e3,
              worst_tau_dv * 1e3, worst_end * 1e3);
}

TEST(DmpTest, EarlyGoalChangeStillReachesTheGoal) {
  // A change early in the movement leaves time to converge: the end is at the new goal.
  const DmpModel model = DmpModel::Imitate(DmpParameters{}, ReferenceDemo());
  const DmpRequest request = model.DemonstrationRequest();
  DmpState st = StartDmp(model, request);
  const Eigen::Vector3d goal = request.goal_position + Eigen::Vector3d(0.03, -0.02, 0.01);
  for (int k = 0; k < 96; ++k) {
    if (k == 20) ChangeDmpGoal(model, goal, &st);
    StepDmp(model, kDt, &st);
  }
  std::printf("[ measured ] goal shifted by (30, -20, 10) mm at 0.2 s: end %.3f mm from it\n",
              (st.position() - goal).norm() * 1e3);
  EXPECT_LT((st.position() - goal).norm(), 1e-3);
}

TEST(DmpTest, IntegrationMatchesAnAccurateReference) {
  const DmpModel model = DmpModel::Imitate(DmpParameters{}, ReferenceDemo());
  const DmpRequest request = model.DemonstrationRequest();
  const int n = static_cast<int>(std::lround(request.duration_s / kDt));
  const Eigen::MatrixXd ref = ReferenceRk4(model, request, 1e-4, 100, n + 1);
  auto error = [&](DmpIntegrator integrator, int substeps, bool exact_phase) {
    DmpParameters p = model.parameters();
    p.integrator = integrator;
    p.substeps = substeps;
    p.exact_phase = exact_phase;
    const DmpTrajectory tr = RollOutDmp(WithParameters(model, p), request, kDt);
    return (tr.position - ref).rowwise().norm().maxCoeff();
  };
  const double rk4 = error(DmpIntegrator::kRungeKutta4, 4, true);
  const double euler4 = error(DmpIntegrator::kEuler, 4, true);
  const double euler8 = error(DmpIntegrator::kEuler, 8, true);
  const double euler40 = error(DmpIntegrator::kEuler, 40, true);
  const double euler4_released = error(DmpIntegrator::kEuler, 4, false);
  std::printf("[ measured ] max deviation from RK4 at 0.1 ms over the kick: RK4 x4 (default) "
              "%.2g mm; Euler x4 %.3f mm (with the released Euler phase %.3f mm), x8 %.3f mm, "
              "x40 %.3f mm\n",
              rk4 * 1e3, euler4 * 1e3, euler4_released * 1e3, euler8 * 1e3, euler40 * 1e3);
  EXPECT_LT(rk4, 0.5e-3);
  // Euler is first order: halving the step halves the error, 40 sub-steps meet 0.5 mm.
  EXPECT_NEAR(euler4 / euler8, 2.0, 0.3);
  EXPECT_LT(euler40, 0.5e-3);
}

TEST(DmpTest, ResamplingReproducesAQuinticExactly) {
  Demonstration d;
  d.dt_s = 0.05;
  const int K = 21;
  d.position.resize(K, 1);
  d.velocity.resize(K, 1);
  d.acceleration.resize(K, 1);
  auto f = [](double t) { return 0.3 * t * t * t * t * t - t * t * t + 0.5 * t; };
  auto df = [](double t) { return 1.5 * t * t * t * t - 3 * t * t + 0.5; };
  auto ddf = [](double t) { return 6 * t * t * t - 6 * t; };
  for (int k = 0; k < K; ++k) {
    d.position(k, 0) = f(k * d.dt_s);
    d.velocity(k, 0) = df(k * d.dt_s);
    d.acceleration(k, 0) = ddf(k * d.dt_s);
  }
  const Demonstration r = ResampleDemonstration(d, 0.003);
  EXPECT_EQ(r.num_samples(), 334);  // 1.0 s / round(1.0 / 0.003) = 333 intervals
  for (int j = 0; j < r.num_samples(); ++j) {
    const double t = j * r.dt_s;
    EXPECT_NEAR(r.position(j, 0), f(t), 1e-12);
    EXPECT_NEAR(r.velocity(j, 0), df(t), 1e-10);
    EXPECT_NEAR(r.acceleration(j, 0), ddf(t), 1e-9);
  }
}

TEST(DmpTest, InvalidInputIsRejected) {
  DmpParameters p;
  p.num_kernels = 1;
  EXPECT_THROW(p.Validate(), std::invalid_argument);
  p = DmpParameters{};
  p.kernel_overlap = 1.0;
  EXPECT_THROW(p.Validate(), std::invalid_argument);
  Demonstration tiny;
  tiny.position = Eigen::MatrixXd::Zero(2, 3);
  EXPECT_THROW(DmpModel::Imitate(DmpParameters{}, tiny), std::invalid_argument);
  const DmpModel model = DmpModel::Imitate(DmpParameters{}, ReferenceDemo());
  DmpRequest r = model.DemonstrationRequest();
  r.goal_position = Eigen::VectorXd::Zero(2);
  EXPECT_THROW(StartDmp(model, r), std::invalid_argument);
  r = model.DemonstrationRequest();
  r.duration_s = 0;
  EXPECT_THROW(StartDmp(model, r), std::invalid_argument);
  DmpState st = StartDmp(model, model.DemonstrationRequest());
  EXPECT_THROW(ChangeDmpDuration(model, -1, &st), std::invalid_argument);
}

}  // namespace
}  // namespace kickbench::kickstack
