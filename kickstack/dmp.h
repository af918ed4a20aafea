// Dynamic Movement Primitives for kick trajectories (paper section 4; Schaal et al. 2006,
// Ijspeert et al. 2013) in the moving-target form of Muelling et al. 2013 with the paper's
// goal-velocity scaling term A. docs/dmp.md explains the choices made here.
//
// Per dimension d (the dimensions are independent; the kick uses x, y, z of the kick sole in
// the kick-zero frame):
//   canonical system        tau s'  = -alpha_s s,         s(0) = 1, alpha_s = -ln(s_final)
//   transformation system   tau z'  = alpha_z (beta_z (g_p - y) + tau g_p' - z)
//                                     + tau^2 g_p'' + s f(s) A
//                           tau y'  = z
//   forcing term            f(s)    = sum_i psi_i(s) w_i / sum_i psi_i(s),
//                           psi_i(s) = exp(-h_i (s - c_i)^2)
//   moving target           g_p(t)  = sum_{j=0..5} b_j t^j, the quintic in TIME t with
//                           g_p(0) = y0, g_p'(0) = y0', g_p''(0) = 0,
//                           g_p(tau) = g, g_p'(tau) = g', g_p''(tau) = 0
//   scaling term            A       = tau (g'_new - y0') / (tau_demo (g'_demo - y0'_demo))
// A compares the velocity changes in normalised time (z = tau y'); for tau = tau_demo it is
// the paper's A = (g'_new - y0') / (g'_demo - y0'_demo). The tau factor keeps the DMP's
// temporal scaling exact: with tau = k tau_demo and all velocities divided by k, A = 1 and
// the path is the demonstrated one at normalised time t / tau (kReleased omits the factor).
// Kernel centres c_i are N instants evenly spaced over [0, tau] mapped to phase,
// c_i = exp(-alpha_s i / (N-1)); widths h_i = -ln(overlap) / (c_{i+1} - c_i)^2 (so that a
// kernel has the value `overlap` at its neighbour's centre), the last copies its neighbour's.
// Imitation: the target forcing of every demonstration sample (with A = 1),
//   f_t(t_k) = tau^2 y''_k - alpha_z (beta_z (g_p - y_k) + tau g_p' - tau y'_k) - tau^2 g_p'',
// is fitted by s_k f(s_k) either jointly by linear least squares (the default),
//   w = argmin sum_k (s_k sum_i phi_i(s_k) w_i - f_t(t_k))^2,  phi_i = psi_i / sum_j psi_j,
// or kernel by kernel by Schaal-style locally weighted regression with the regressor s,
//   w_i = sum_k s_k psi_i(s_k) f_t(t_k) / sum_k s_k^2 psi_i(s_k)   (as released).
// Before the fit the demonstration is resampled to imitation_dt_s by piecewise quintic Hermite
// interpolation of its positions, velocities and accelerations.
// Units: SI throughout (m, m/s, m/s^2, s); the DMP itself is unit-agnostic, but thresholds
// (velocity_scaling_min_change_m_s) assume metres.
//
// Model/Data split: DmpModel is the immutable learnt primitive (thread-safe, shareable);
// DmpState is one execution of it, advanced by the free functions below (one thread per
// state). A goal position,
// a goal velocity and the duration tau may be changed at any time during an execution; the
// position and velocity stay continuous (only the acceleration jumps).
#pragma once

#include <vector>

#include <Eigen/Core>

namespace kickbench::kickstack {

// How the forcing term is scaled when the goal velocity differs from the demonstration's.
enum class VelocityScaling {
  // A = 1 on every axis: the plain Muelling DMP (the paper's Fig. 5a).
  kNone,
  // A on every axis, replaced by 1 when it is 0, NaN or infinite (B-Human Code Release 2015),
  // without the tau factor. On an axis whose requested goal velocity is close to its start
  // velocity A collapses to ~0 (B-Human's demonstration, z axis: A = -0.006), switching that
  // axis' learnt shape off (and flipping its sign).
  kReleased,
  // A only on the axes whose demonstrated velocity change |g'_demo - y0'_demo| is at least
  // velocity_scaling_min_change_m_s (the axis that carries the kick velocity); A = 1 on the
  // others. A = 0 is kept (the paper: no wind-up when the goal velocity equals the start
  // velocity). The default.
  kThresholded,
};

// How one control step is integrated.
enum class DmpIntegrator {
  // Explicit Euler sub-steps, as released (g_p and f at the sub-step's start). First order:
  // on the reference kick 4 sub-steps per 10 ms deviate up to 3.7 mm from the exact solution
  // (40 sub-steps: 0.37 mm).
  kEuler,
  // Classic fourth-order Runge-Kutta sub-steps (4 rate evaluations each): the default; 4
  // sub-steps per 10 ms are within 0.1 um of the exact solution on the reference kick.
  kRungeKutta4,
};

// How the weights are fitted to a demonstration (see the header comment).
enum class ImitationMethod {
  // Joint linear least squares of the normalised RBF model (the default; minimum-norm
  // solution): 0.12 mm RMS on the reference kick with 35 kernels, 0.011 mm with 100.
  kLeastSquares,
  // Schaal's locally weighted regression, kernel by kernel, as released: 1.96 mm RMS on the
  // reference kick with 35 kernels, 0.27 mm with 100.
  kLocallyWeighted,
};

struct DmpParameters {
  double alpha_z = 25.0;       // released value (the paper's text swaps alpha_z and beta_z)
  double beta_z = 6.25;        // alpha_z / 4: critical damping
  int num_kernels = 35;        // >= 2
  double kernel_overlap = 0.15;  // psi_i at the neighbouring centre, in (0, 1)
  double final_phase = 0.1;    // s(tau), in (0, 1)
  int substeps = 4;            // integration sub-steps per StepDmp call (2.5 ms at 10 ms)
  DmpIntegrator integrator = DmpIntegrator::kRungeKutta4;
  ImitationMethod imitation = ImitationMethod::kLeastSquares;
  // The demonstration is resampled to (about) this interval before the fit when it is
  // sampled more coarsely (s); 0: fit the samples as given. 10 ms samples leave the fast
  // swing of a kick under-determined (end position off by 1.5 mm).
  double imitation_dt_s = 0.001;
  // true: the phase advances by its exact solution s <- s exp(-alpha_s h / tau) per sub-step
  // (s(tau) = s_final exactly, as assumed by the imitation); false: explicit Euler as released
  // (s(tau) = 0.0993 instead of 0.1 with 384 sub-steps).
  bool exact_phase = true;
  VelocityScaling velocity_scaling = VelocityScaling::kThresholded;
  double velocity_scaling_min_change_m_s = 0.5;  // kThresholded only, > 0

  // Throws std::invalid_argument naming the first invalid field.
  void Validate() const;
};

// A demonstration sampled at a constant interval. Row k is the sample at t_k = k dt_s; the
// demonstration lasts tau_demo = (num_samples - 1) dt_s.
struct Demonstration {
  double dt_s = 0.01;
  Eigen::MatrixXd position;      // (num_samples x num_dims), m
  Eigen::MatrixXd velocity;      // same shape, m/s; empty: central differences of position
  Eigen::MatrixXd acceleration;  // same shape, m/s^2; empty: central differences of velocity

  int num_samples() const { return static_cast<int>(position.rows()); }
  int num_dims() const { return static_cast<int>(position.cols()); }
  double duration_s() const { return (num_samples() - 1) * dt_s; }
};

// The demonstration resampled to the interval tau / round(tau / dt_s) (about dt_s) by
// piecewise quintic Hermite interpolation of position, velocity and acceleration (missing
// velocities and accelerations are first computed by central differences). The result always
// carries velocities and accelerations.
Demonstration ResampleDemonstration(const Demonstration& demo, double dt_s);

// Position, velocity and acceleration of the moving target at one instant, (num_dims) each.
struct TargetPoint {
  Eigen::VectorXd position, velocity, acceleration;
};

// The moving target g_p: one quintic per dimension in time over [t0, tau] (a DMP uses t0 = 0;
// see above). After tau it continues at the goal velocity:
// g_p(t) = g + g' (t - tau), g_p'' = 0. Before t0 the polynomial is extrapolated.
class QuinticTarget {
 public:
  QuinticTarget() = default;
  // Solves the 6x6 boundary-value system per dimension for the conditions (y0, yd0, ydd0) at
  // t0_s and (goal, goal_velocity, 0) at tau_s. All vectors (num_dims); tau_s > t0_s.
  QuinticTarget(const Eigen::VectorXd& y0, const Eigen::VectorXd& yd0, const Eigen::VectorXd& ydd0,
                const Eigen::VectorXd& goal, const Eigen::VectorXd& goal_velocity, double tau_s,
                double t0_s = 0.0);
  TargetPoint Evaluate(double t_s) const;
  // Coefficients b_j of (t - t0)^j, (6 x num_dims).
  const Eigen::MatrixXd& coefficients() const { return b_; }
  double tau_s() const { return tau_s_; }
  double t0_s() const { return t0_s_; }

 private:
  Eigen::MatrixXd b_;  // (6 x num_dims)
  Eigen::VectorXd goal_, goal_velocity_;
  double tau_s_ = 1.0;
  double t0_s_ = 0.0;
};

// The start and goal of one execution, (num_dims) vectors in the demonstration's units.
struct DmpRequest {
  Eigen::VectorXd start_position, start_velocity;
  Eigen::VectorXd goal_position, goal_velocity;
  double duration_s = 1.0;  // tau
};

// A learnt DMP: the constants, the kernels, the weights and the demonstration's boundary
// values (which A and DemonstrationRequest() need). Immutable and thread-safe.
class DmpModel {
 public:
  // Fits the weights to a demonstration (see the header comment). Throws
  // std::invalid_argument for invalid parameters or a demonstration with < 3 samples,
  // non-finite values or mismatched shapes.
  static DmpModel Imitate(const DmpParameters& parameters, const Demonstration& demo);

  // A model with given weights (num_kernels x num_dims) and the boundary values of the
  // demonstration they were learnt from (for A; (num_dims) each).
  DmpModel(const DmpParameters& parameters, const Eigen::MatrixXd& weights,
           const Eigen::VectorXd& demo_start_position, const Eigen::VectorXd& demo_start_velocity,
           const Eigen::VectorXd& demo_goal_position, const Eigen::VectorXd& demo_goal_velocity,
           double demo_duration_s);

  const DmpParameters& parameters() const { return parameters_; }
  int num_dims() const { return static_cast<int>(weights_.cols()); }
  int num_kernels() const { return static_cast<int>(weights_.rows()); }
  double alpha_s() const { return alpha_s_; }
  const Eigen::VectorXd& centers() const { return centers_; }  // c_i, (num_kernels)
  const Eigen::VectorXd& widths() const { return widths_; }    // h_i, (num_kernels)
  const Eigen::MatrixXd& weights() const { return weights_; }  // (num_kernels x num_dims)

  // f(s), (num_dims); 0 where every kernel has underflowed.
  Eigen::VectorXd Forcing(double s) const;
  // A per dimension for a run of duration tau_s from start_velocity to goal_velocity
  // (num_dims each), following parameters().velocity_scaling.
  Eigen::VectorXd ScalingTerm(const Eigen::VectorXd& start_velocity,
                              const Eigen::VectorXd& goal_velocity, double tau_s) const;
  // Which dimensions A applies to (kThresholded: demonstrated velocity change above the
  // threshold; kReleased: all; kNone: none).
  const std::vector<bool>& velocity_scaled() const { return velocity_scaled_; }

  // The request that reproduces the demonstration.
  DmpRequest DemonstrationRequest() const;
  const Eigen::VectorXd& demo_start_position() const { return demo_y0_; }
  const Eigen::VectorXd& demo_start_velocity() const { return demo_yd0_; }
  const Eigen::VectorXd& demo_goal_position() const { return demo_g_; }
  const Eigen::VectorXd& demo_goal_velocity() const { return demo_gd_; }
  double demo_duration_s() const { return demo_tau_s_; }

 private:
  DmpParameters parameters_;
  double alpha_s_ = 0.0;
  Eigen::VectorXd centers_, widths_;
  Eigen::MatrixXd weights_;
  Eigen::VectorXd demo_y0_, demo_yd0_, demo_g_, demo_gd_;
  double demo_tau_s_ = 1.0;
  std::vector<bool> velocity_scaled_;
};

// One execution of a DmpModel (the Data half). Fields are public for inspection; change
// them only through the functions below, which keep the derived members consistent.
struct DmpState {
  // Integrated state.
  Eigen::VectorXd y;  // position, (num_dims)
  Eigen::VectorXd z;  // tau y', (num_dims)
  double s = 1.0;     // phase
  double t_s = 0.0;   // time since the start (rescaled with tau by ChangeDmpDuration)
  // The request in force.
  double tau_s = 1.0;
  Eigen::VectorXd start_position, start_velocity, goal_position, goal_velocity;
  // Derived from the request.
  Eigen::VectorXd scaling;  // A, (num_dims)
  QuinticTarget target;
  // y'' at the current state, (num_dims) (the rate of the last StepDmp's end state).
  Eigen::VectorXd acceleration;

  Eigen::VectorXd position() const { return y; }
  Eigen::VectorXd velocity() const { return z / tau_s; }
  // true once t >= tau (the DMP may be stepped further: the target then moves on at g').
  bool finished() const { return t_s >= tau_s - 1e-9; }
};

// Starts an execution: y = y0, z = tau y0' (the released reset() set z from a position; this
// is the prototype's, correct form), s = 1, t = 0. Throws std::invalid_argument on a size
// mismatch or tau <= 0.
DmpState StartDmp(const DmpModel& model, const DmpRequest& request);

// Changes of the request during an execution. The target quintic keeps its start conditions
// (y0, y0', 0 at t = 0) and is re-solved for the new end conditions, as released: g_p jumps
// to where it would be had the new request been made at the start, so y and y' stay
// continuous and y'' jumps (by at most ~15 m/s^2 for a 50 mm goal shift on the reference
// kick). A is recomputed. (Re-planning from the target's current state instead was tried and
// rejected: a late change then has to be absorbed in the little time left, docs/dmp.md.)
void ChangeDmpGoal(const DmpModel& model, const Eigen::VectorXd& goal_position, DmpState* state);
void ChangeDmpGoalVelocity(const DmpModel& model, const Eigen::VectorXd& goal_velocity,
                           DmpState* state);
// Changes tau (> 0): the rest of the movement is stretched. The progress t / tau is kept (t is
// rescaled, consistent with the phase s, which continues from its value at the new rate
// alpha_s / tau) and z is rescaled so that the velocity y' = z / tau stays continuous. (Keeping
// t and s unrescaled put the target and the phase out of step: a 25 % change then added up to
// 0.9 m/s to the velocity within one 10 ms cycle; rescaled, 0.19 m/s.)
void ChangeDmpDuration(const DmpModel& model, double tau_s, DmpState* state);

// The time derivatives (y', z', s') of the DMP at time t for the given state values, with the
// request of `state`. Exposed for reference integrators and tests.
struct DmpRates {
  Eigen::VectorXd yd, zd;
  double sd = 0.0;
};
DmpRates EvaluateDmpRates(const DmpModel& model, const DmpState& state, double t_s,
                          const Eigen::VectorXd& y, const Eigen::VectorXd& z, double s);

// Advances the execution by dt_s (one control cycle) in parameters().substeps sub-steps.
void StepDmp(const DmpModel& model, double dt_s, DmpState* state);

// A sampled execution: row k at t_k = k dt (row 0 is the start state).
struct DmpTrajectory {
  std::vector<double> t_s;      // (num_steps + 1)
  Eigen::MatrixXd position;     // (num_steps + 1) x num_dims
  Eigen::MatrixXd velocity;     // (num_steps + 1) x num_dims
  Eigen::MatrixXd acceleration; // (num_steps + 1) x num_dims
};
// Runs `state` for num_steps steps of dt_s and records every step.
DmpTrajectory RollOutDmp(const DmpModel& model, DmpState state, double dt_s, int num_steps);
// Runs from `request` until t = tau (round(tau / dt_s) steps).
DmpTrajectory RollOutDmp(const DmpModel& model, const DmpRequest& request, double dt_s);

}  // namespace kickbench::kickstack
