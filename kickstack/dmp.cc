#include "kickstack/dmp.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>

#include <Eigen/Dense>

namespace kickbench::kickstack {
namespace {

[[noreturn]] void Fail(const std::string& message) { throw std::invalid_argument(message); }

std::string Num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

void CheckSize(const Eigen::VectorXd& v, int n, const char* what) {
  if (v.size() != n) {
    Fail(std::string("DMP: ") + what + " expected " + std::to_string(n) + " dimensions, got " +
         std::to_string(v.size()));
  }
  if (!v.allFinite()) Fail(std::string("DMP: ") + what + " expected finite values");
}

// Central differences (second-order one-sided at the ends) along the rows of m.
Eigen::MatrixXd Differentiate(const Eigen::MatrixXd& m, double dt) {
  const Eigen::Index n = m.rows();
  Eigen::MatrixXd d(n, m.cols());
  for (Eigen::Index k = 1; k + 1 < n; ++k) d.row(k) = (m.row(k + 1) - m.row(k - 1)) / (2 * dt);
  d.row(0) = (-3 * m.row(0) + 4 * m.row(1) - m.row(2)) / (2 * dt);
  d.row(n - 1) = (3 * m.row(n - 1) - 4 * m.row(n - 2) + m.row(n - 3)) / (2 * dt);
  return d;
}

}  // namespace

void DmpParameters::Validate() const {
  if (!(alpha_z > 0)) Fail("DMP parameters: alpha_z expected > 0, got " + Num(alpha_z));
  if (!(beta_z > 0)) Fail("DMP parameters: beta_z expected > 0, got " + Num(beta_z));
  if (num_kernels < 2) {
    Fail("DMP parameters: num_kernels expected >= 2, got " + std::to_string(num_kernels));
  }
  if (!(kernel_overlap > 0 && kernel_overlap < 1)) {
    Fail("DMP parameters: kernel_overlap expected in (0, 1), got " + Num(kernel_overlap));
  }
  if (!(final_phase > 0 && final_phase < 1)) {
    Fail("DMP parameters: final_phase expected in (0, 1), got " + Num(final_phase));
  }
  if (!(imitation_dt_s >= 0)) {
    Fail("DMP parameters: imitation_dt_s expected >= 0, got " + Num(imitation_dt_s));
  }
  if (substeps < 1) Fail("DMP parameters: substeps expected >= 1, got " + std::to_string(substeps));
  if (velocity_scaling == VelocityScaling::kThresholded && !(velocity_scaling_min_change_m_s > 0)) {
    Fail("DMP parameters: velocity_scaling_min_change_m_s expected > 0, got " +
         Num(velocity_scaling_min_change_m_s));
  }
}

// ---------------------------------------------------------------------------------------------
QuinticTarget::QuinticTarget(const Eigen::VectorXd& y0, const Eigen::VectorXd& yd0,
                             const Eigen::VectorXd& ydd0, const Eigen::VectorXd& goal,
                             const Eigen::VectorXd& goal_velocity, double tau_s, double t0_s)
    : goal_(goal), goal_velocity_(goal_velocity), tau_s_(tau_s), t0_s_(t0_s) {
  if (!(tau_s > t0_s)) {
    Fail("DMP: target end time expected > its start time " + Num(t0_s) + " s, got " + Num(tau_s));
  }
  const double T = tau_s - t0_s, T2 = T * T, T3 = T2 * T, T4 = T3 * T, T5 = T4 * T;
  Eigen::Matrix<double, 6, 6> M;
  M << 1, 0, 0, 0, 0, 0,            //
      0, 1, 0, 0, 0, 0,             //
      0, 0, 2, 0, 0, 0,             //
      1, T, T2, T3, T4, T5,         //
      0, 1, 2 * T, 3 * T2, 4 * T3, 5 * T4,  //
      0, 0, 2, 6 * T, 12 * T2, 20 * T3;
  const Eigen::Index n = y0.size();
  Eigen::MatrixXd rhs(6, n);
  rhs.row(0) = y0.transpose();
  rhs.row(1) = yd0.transpose();
  rhs.row(2) = ydd0.transpose();
  rhs.row(3) = goal.transpose();
  rhs.row(4) = goal_velocity.transpose();
  rhs.row(5).setZero();
  b_ = M.partialPivLu().solve(rhs);
}

TargetPoint QuinticTarget::Evaluate(double t_s) const {
  TargetPoint p;
  const Eigen::Index n = b_.cols();
  if (t_s >= tau_s_) {
    p.position = goal_ + goal_velocity_ * (t_s - tau_s_);
    p.velocity = goal_velocity_;
    p.acceleration = Eigen::VectorXd::Zero(n);
    return p;
  }
  const double t = t_s - t0_s_, t2 = t * t, t3 = t2 * t, t4 = t3 * t, t5 = t4 * t;
  Eigen::Matrix<double, 6, 1> c0, c1, c2;
  c0 << 1, t, t2, t3, t4, t5;
  c1 << 0, 1, 2 * t, 3 * t2, 4 * t3, 5 * t4;
  c2 << 0, 0, 2, 6 * t, 12 * t2, 20 * t3;
  p.position = b_.transpose() * c0;
  p.velocity = b_.transpose() * c1;
  p.acceleration = b_.transpose() * c2;
  return p;
}

// ---------------------------------------------------------------------------------------------
DmpModel::DmpModel(const DmpParameters& parameters, const Eigen::MatrixXd& weights,
                   const Eigen::VectorXd& demo_start_position,
                   const Eigen::VectorXd& demo_start_velocity,
                   const Eigen::VectorXd& demo_goal_position,
                   const Eigen::VectorXd& demo_goal_velocity, double demo_duration_s)
    : parameters_(parameters),
      weights_(weights),
      demo_y0_(demo_start_position),
      demo_yd0_(demo_start_velocity),
      demo_g_(demo_goal_position),
      demo_gd_(demo_goal_velocity),
      demo_tau_s_(demo_duration_s) {
  parameters_.Validate();
  const int n = static_cast<int>(weights.cols());
  if (n < 1) Fail("DMP: expected at least one dimension");
  if (weights.rows() != parameters.num_kernels) {
    Fail("DMP: weights expected " + std::to_string(parameters.num_kernels) + " rows, got " +
         std::to_string(weights.rows()));
  }
  if (!weights.allFinite()) Fail("DMP: weights expected finite values");
  CheckSize(demo_y0_, n, "demonstration start position");
  CheckSize(demo_yd0_, n, "demonstration start velocity");
  CheckSize(demo_g_, n, "demonstration goal position");
  CheckSize(demo_gd_, n, "demonstration goal velocity");
  if (!(demo_duration_s > 0)) Fail("DMP: demonstration duration expected > 0 s");

  alpha_s_ = -std::log(parameters_.final_phase);
  const int N = parameters_.num_kernels;
  centers_.resize(N);
  widths_.resize(N);
  for (int i = 0; i < N; ++i) centers_(i) = std::exp(-alpha_s_ * i / (N - 1.0));
  for (int i = 0; i + 1 < N; ++i) {
    const double dc = centers_(i + 1) - centers_(i);
    widths_(i) = -std::log(parameters_.kernel_overlap) / (dc * dc);
  }
  widths_(N - 1) = widths_(N - 2);

  velocity_scaled_.assign(n, false);
  for (int d = 0; d < n; ++d) {
    switch (parameters_.velocity_scaling) {
      case VelocityScaling::kNone: break;
      case VelocityScaling::kReleased: velocity_scaled_[d] = true; break;
      case VelocityScaling::kThresholded:
        velocity_scaled_[d] = std::abs(demo_gd_(d) - demo_yd0_(d)) >=
                              parameters_.velocity_scaling_min_change_m_s;
        break;
    }
  }
}

namespace {

// Checks a demonstration and returns it with velocities and accelerations filled in.
Demonstration CompleteDemonstration(const Demonstration& demo) {
  const int K = demo.num_samples();
  const int n = demo.num_dims();
  if (K < 3) Fail("DMP demonstration: expected at least 3 samples, got " + std::to_string(K));
  if (n < 1) Fail("DMP demonstration: expected at least one dimension");
  if (!(demo.dt_s > 0)) Fail("DMP demonstration: dt expected > 0 s, got " + Num(demo.dt_s));
  if (!demo.position.allFinite()) Fail("DMP demonstration: positions expected finite values");
  auto shape_ok = [&](const Eigen::MatrixXd& m) { return m.rows() == K && m.cols() == n; };
  const std::string shape = "(" + std::to_string(K) + " x " + std::to_string(n) + ")";
  if (demo.velocity.size() != 0 && !shape_ok(demo.velocity)) {
    Fail("DMP demonstration: velocity expected the shape of position " + shape);
  }
  if (demo.acceleration.size() != 0 && !shape_ok(demo.acceleration)) {
    Fail("DMP demonstration: acceleration expected the shape of position " + shape);
  }
  Demonstration out = demo;
  if (out.velocity.size() == 0) out.velocity = Differentiate(out.position, out.dt_s);
  if (out.acceleration.size() == 0) out.acceleration = Differentiate(out.velocity, out.dt_s);
  if (!out.velocity.allFinite() || !out.acceleration.allFinite()) {
    Fail("DMP demonstration: velocities and accelerations expected finite values");
  }
  return out;
}

}  // namespace

Demonstration ResampleDemonstration(const Demonstration& demo_in, double dt_s) {
  if (!(dt_s > 0)) Fail("DMP demonstration: resampling interval expected > 0 s, got " + Num(dt_s));
  const Demonstration demo = CompleteDemonstration(demo_in);
  const double tau = demo.duration_s();
  const long M = std::max(2L, std::lround(tau / dt_s));
  const double h_out = tau / M, h = demo.dt_s;
  const int K = demo.num_samples();
  Demonstration out;
  out.dt_s = h_out;
  out.position.resize(M + 1, demo.num_dims());
  out.velocity.resizeLike(out.position);
  out.acceleration.resizeLike(out.position);
  for (long j = 0; j <= M; ++j) {
    const double t = j * h_out;
    const int k = std::min(K - 2, static_cast<int>(std::floor(t / h)));
    const double u = std::clamp(t / h - k, 0.0, 1.0);
    const double u2 = u * u, u3 = u2 * u, u4 = u3 * u, u5 = u4 * u;
    // Quintic Hermite basis (value, first and second derivative in u) for
    // p0, h v0, h^2 a0, h^2 a1, h v1, p1.
    const double H[6] = {1 - 10 * u3 + 15 * u4 - 6 * u5,   u - 6 * u3 + 8 * u4 - 3 * u5,
                         0.5 * u2 - 1.5 * u3 + 1.5 * u4 - 0.5 * u5,
                         0.5 * u3 - u4 + 0.5 * u5,          -4 * u3 + 7 * u4 - 3 * u5,
                         10 * u3 - 15 * u4 + 6 * u5};
    const double D[6] = {-30 * u2 + 60 * u3 - 30 * u4,  1 - 18 * u2 + 32 * u3 - 15 * u4,
                         u - 4.5 * u2 + 6 * u3 - 2.5 * u4, 1.5 * u2 - 4 * u3 + 2.5 * u4,
                         -12 * u2 + 28 * u3 - 15 * u4,  30 * u2 - 60 * u3 + 30 * u4};
    const double E[6] = {-60 * u + 180 * u2 - 120 * u3, -36 * u + 96 * u2 - 60 * u3,
                         1 - 9 * u + 18 * u2 - 10 * u3, 3 * u - 12 * u2 + 10 * u3,
                         -24 * u + 84 * u2 - 60 * u3,   60 * u - 180 * u2 + 120 * u3};
    const Eigen::RowVectorXd terms[6] = {demo.position.row(k),
                                         h * demo.velocity.row(k),
                                         h * h * demo.acceleration.row(k),
                                         h * h * demo.acceleration.row(k + 1),
                                         h * demo.velocity.row(k + 1),
                                         demo.position.row(k + 1)};
    out.position.row(j).setZero();
    out.velocity.row(j).setZero();
    out.acceleration.row(j).setZero();
    for (int b = 0; b < 6; ++b) {
      out.position.row(j) += H[b] * terms[b];
      out.velocity.row(j) += D[b] / h * terms[b];
      out.acceleration.row(j) += E[b] / (h * h) * terms[b];
    }
  }
  return out;
}

DmpModel DmpModel::Imitate(const DmpParameters& parameters, const Demonstration& demo_in) {
  parameters.Validate();
  Demonstration demo = CompleteDemonstration(demo_in);
  if (parameters.imitation_dt_s > 0 && demo.dt_s > parameters.imitation_dt_s * (1 + 1e-9)) {
    demo = ResampleDemonstration(demo, parameters.imitation_dt_s);
  }
  const int K = demo.num_samples();
  const int n = demo.num_dims();
  const Eigen::MatrixXd& Y = demo.position;
  const Eigen::MatrixXd& V = demo.velocity;
  const Eigen::MatrixXd& Acc = demo.acceleration;

  const double tau = demo.duration_s();
  const Eigen::VectorXd y0 = Y.row(0).transpose(), yd0 = V.row(0).transpose();
  const Eigen::VectorXd g = Y.row(K - 1).transpose(), gd = V.row(K - 1).transpose();
  // A model with zero weights provides the kernels and the checks.
  DmpModel model(parameters, Eigen::MatrixXd::Zero(parameters.num_kernels, n), y0, yd0, g, gd,
                 tau);
  const QuinticTarget target(y0, yd0, Eigen::VectorXd::Zero(n), g, gd, tau);
  const double az = parameters.alpha_z, bz = parameters.beta_z;

  // Target forcing values and the phase (exact solution) of every sample.
  Eigen::VectorXd s(K);
  Eigen::MatrixXd ft(K, n);
  for (int k = 0; k < K; ++k) {
    const double t = k * demo.dt_s;
    s(k) = std::exp(-model.alpha_s_ * t / tau);
    const TargetPoint p = target.Evaluate(t);
    ft.row(k) = (tau * tau * Acc.row(k).transpose() -
                 az * (bz * (p.position - Y.row(k).transpose()) + tau * p.velocity -
                       tau * V.row(k).transpose()) -
                 tau * tau * p.acceleration)
                    .transpose();
  }
  const int N = parameters.num_kernels;
  // psi(k, i) = psi_i(s_k)
  Eigen::MatrixXd psi(K, N);
  for (int i = 0; i < N; ++i) {
    psi.col(i) = (-model.widths_(i) * (s.array() - model.centers_(i)).square()).exp().matrix();
  }
  if (parameters.imitation == ImitationMethod::kLocallyWeighted) {
    for (int i = 0; i < N; ++i) {
      const double denominator = (psi.col(i).array() * s.array().square()).sum();
      if (denominator <= 1e-300) continue;  // a kernel no sample reaches keeps w = 0
      for (int d = 0; d < n; ++d) {
        model.weights_(i, d) =
            (psi.col(i).array() * s.array() * ft.col(d).array()).sum() / denominator;
      }
    }
  } else {
    // Design matrix Phi(k, i) = s_k psi_i(s_k) / sum_j psi_j(s_k); minimum-norm least squares.
    Eigen::MatrixXd Phi(K, N);
    for (int k = 0; k < K; ++k) {
      const double sum = psi.row(k).sum();
      Phi.row(k) = sum > 1e-300 ? Eigen::RowVectorXd(s(k) * psi.row(k) / sum)
                                : Eigen::RowVectorXd::Zero(N);
    }
    model.weights_ = Phi.completeOrthogonalDecomposition().solve(ft);
  }
  if (!model.weights_.allFinite()) Fail("DMP imitation: the fit produced non-finite weights");
  return model;
}

Eigen::VectorXd DmpModel::Forcing(double s) const {
  const Eigen::ArrayXd psi = (-widths_.array() * (s - centers_.array()).square()).exp();
  const double sum = psi.sum();
  if (!(sum > 1e-300)) return Eigen::VectorXd::Zero(num_dims());
  return weights_.transpose() * psi.matrix() / sum;
}

Eigen::VectorXd DmpModel::ScalingTerm(const Eigen::VectorXd& start_velocity,
                                      const Eigen::VectorXd& goal_velocity, double tau_s) const {
  const int n = num_dims();
  Eigen::VectorXd A = Eigen::VectorXd::Ones(n);
  for (int d = 0; d < n; ++d) {
    if (!velocity_scaled_[d]) continue;
    const double a = (goal_velocity(d) - start_velocity(d)) / (demo_gd_(d) - demo_yd0_(d));
    if (parameters_.velocity_scaling == VelocityScaling::kReleased) {
      A(d) = (a == 0.0 || !std::isfinite(a)) ? 1.0 : a;
    } else {
      // The threshold keeps the denominator away from zero; velocities in normalised time.
      A(d) = a * tau_s / demo_tau_s_;
    }
  }
  return A;
}

DmpRequest DmpModel::DemonstrationRequest() const {
  return DmpRequest{demo_y0_, demo_yd0_, demo_g_, demo_gd_, demo_tau_s_};
}

// ---------------------------------------------------------------------------------------------
namespace {

// Re-solves the target (from (y0, y0', 0) at t = 0) and A for the request in `st`.
void UpdateDerived(const DmpModel& model, DmpState* st) {
  const int n = model.num_dims();
  st->target = QuinticTarget(st->start_position, st->start_velocity, Eigen::VectorXd::Zero(n),
                             st->goal_position, st->goal_velocity, st->tau_s);
  st->scaling = model.ScalingTerm(st->start_velocity, st->goal_velocity, st->tau_s);
}

void UpdateAcceleration(const DmpModel& model, DmpState* st) {
  st->acceleration = EvaluateDmpRates(model, *st, st->t_s, st->y, st->z, st->s).zd / st->tau_s;
}

}  // namespace

DmpState StartDmp(const DmpModel& model, const DmpRequest& request) {
  const int n = model.num_dims();
  CheckSize(request.start_position, n, "start position");
  CheckSize(request.start_velocity, n, "start velocity");
  CheckSize(request.goal_position, n, "goal position");
  CheckSize(request.goal_velocity, n, "goal velocity");
  if (!(request.duration_s > 0) || !std::isfinite(request.duration_s)) {
    Fail("DMP: duration tau expected > 0 s, got " + Num(request.duration_s));
  }
  DmpState st;
  st.tau_s = request.duration_s;
  st.start_position = request.start_position;
  st.start_velocity = request.start_velocity;
  st.goal_position = request.goal_position;
  st.goal_velocity = request.goal_velocity;
  st.y = request.start_position;
  st.z = st.tau_s * request.start_velocity;
  st.s = 1.0;
  st.t_s = 0.0;
  UpdateDerived(model, &st);
  UpdateAcceleration(model, &st);
  return st;
}

void ChangeDmpGoal(const DmpModel& model, const Eigen::VectorXd& goal_position, DmpState* state) {
  CheckSize(goal_position, model.num_dims(), "goal position");
  state->goal_position = goal_position;
  UpdateDerived(model, state);
  UpdateAcceleration(model, state);
}

void ChangeDmpGoalVelocity(const DmpModel& model, const Eigen::VectorXd& goal_velocity,
                           DmpState* state) {
  CheckSize(goal_velocity, model.num_dims(), "goal velocity");
  state->goal_velocity = goal_velocity;
  UpdateDerived(model, state);
  UpdateAcceleration(model, state);
}

void ChangeDmpDuration(const DmpModel& model, double tau_s, DmpState* state) {
  if (!(tau_s > 0) || !std::isfinite(tau_s)) {
    Fail("DMP: duration tau expected > 0 s, got " + Num(tau_s));
  }
  const double k = tau_s / state->tau_s;
  state->z *= k;    // keeps y' = z / tau
  state->t_s *= k;  // keeps the progress t / tau, which the phase s also keeps
  state->tau_s = tau_s;
  UpdateDerived(model, state);
  UpdateAcceleration(model, state);
}

namespace {

// The rates for a given forcing value f(s) (num_dims).
DmpRates Rates(const DmpModel& model, const DmpState& state, double t_s, const Eigen::VectorXd& y,
               const Eigen::VectorXd& z, double s, const Eigen::VectorXd& f) {
  const DmpParameters& p = model.parameters();
  const double tau = state.tau_s;
  const TargetPoint g = state.target.Evaluate(t_s);
  DmpRates r;
  r.yd = z / tau;
  r.zd = (p.alpha_z * (p.beta_z * (g.position - y) + tau * g.velocity - z) +
          tau * tau * g.acceleration + s * f.cwiseProduct(state.scaling)) /
         tau;
  r.sd = -model.alpha_s() * s / tau;
  return r;
}

// f(s) with a one-entry cache: the RK4 stages of a sub-step share phase values (k2 and k3;
// k4 and the next sub-step's k1), so 2 of every 4 evaluations are hits.
class ForcingCache {
 public:
  explicit ForcingCache(const DmpModel& model) : model_(model) {}
  const Eigen::VectorXd& operator()(double s) {
    if (s != s_) {
      f_ = model_.Forcing(s);
      s_ = s;
    }
    return f_;
  }

 private:
  const DmpModel& model_;
  double s_ = std::numeric_limits<double>::quiet_NaN();
  Eigen::VectorXd f_;
};

}  // namespace

DmpRates EvaluateDmpRates(const DmpModel& model, const DmpState& state, double t_s,
                          const Eigen::VectorXd& y, const Eigen::VectorXd& z, double s) {
  return Rates(model, state, t_s, y, z, s, model.Forcing(s));
}

void StepDmp(const DmpModel& model, double dt_s, DmpState* st) {
  const DmpParameters& p = model.parameters();
  const double h = dt_s / p.substeps;
  const double decay = std::exp(-model.alpha_s() * h / st->tau_s);
  const double half_decay = std::exp(-model.alpha_s() * 0.5 * h / st->tau_s);
  ForcingCache f(model);
  for (int k = 0; k < p.substeps; ++k) {
    const double t = st->t_s;
    if (p.integrator == DmpIntegrator::kEuler) {
      const DmpRates r = Rates(model, *st, t, st->y, st->z, st->s, f(st->s));
      st->y += h * r.yd;
      st->z += h * r.zd;
      st->s = p.exact_phase ? st->s * decay : st->s + h * r.sd;
    } else {
      // Classic RK4 on (y, z, s); with exact_phase the stages use the exact phase.
      const double s0 = st->s;
      const DmpRates k1 = Rates(model, *st, t, st->y, st->z, s0, f(s0));
      const double s2 = p.exact_phase ? s0 * half_decay : s0 + 0.5 * h * k1.sd;
      const DmpRates k2 = Rates(model, *st, t + 0.5 * h, st->y + 0.5 * h * k1.yd,
                                st->z + 0.5 * h * k1.zd, s2, f(s2));
      const double s3 = p.exact_phase ? s2 : s0 + 0.5 * h * k2.sd;
      const DmpRates k3 = Rates(model, *st, t + 0.5 * h, st->y + 0.5 * h * k2.yd,
                                st->z + 0.5 * h * k2.zd, s3, f(s3));
      const double s4 = p.exact_phase ? s0 * decay : s0 + h * k3.sd;
      const DmpRates k4 =
          Rates(model, *st, t + h, st->y + h * k3.yd, st->z + h * k3.zd, s4, f(s4));
      st->y += h / 6.0 * (k1.yd + 2 * k2.yd + 2 * k3.yd + k4.yd);
      st->z += h / 6.0 * (k1.zd + 2 * k2.zd + 2 * k3.zd + k4.zd);
      st->s = p.exact_phase ? s4 : s0 + h / 6.0 * (k1.sd + 2 * k2.sd + 2 * k3.sd + k4.sd);
    }
    st->t_s = t + h;
  }
  st->acceleration = Rates(model, *st, st->t_s, st->y, st->z, st->s, f(st->s)).zd / st->tau_s;
}

DmpTrajectory RollOutDmp(const DmpModel& model, DmpState state, double dt_s, int num_steps) {
  const int n = model.num_dims();
  DmpTrajectory tr;
  tr.t_s.resize(num_steps + 1);
  tr.position.resize(num_steps + 1, n);
  tr.velocity.resize(num_steps + 1, n);
  tr.acceleration.resize(num_steps + 1, n);
  for (int k = 0; k <= num_steps; ++k) {
    if (k > 0) StepDmp(model, dt_s, &state);
    tr.t_s[k] = state.t_s;
    tr.position.row(k) = state.y.transpose();
    tr.velocity.row(k) = state.velocity().transpose();
    tr.acceleration.row(k) = state.acceleration.transpose();
  }
  return tr;
}

DmpTrajectory RollOutDmp(const DmpModel& model, const DmpRequest& request, double dt_s) {
  if (!(dt_s > 0)) Fail("DMP: step dt expected > 0 s, got " + Num(dt_s));
  const int steps = static_cast<int>(std::lround(request.duration_s / dt_s));
  return RollOutDmp(model, StartDmp(model, request), dt_s, steps);
}

}  // namespace kickbench::kickstack
