// The ZMP preview controller (paper section 3, "ZMP-based Balancing"): an LQR with preview of
// the future ZMP reference on the cart-table model, one per horizontal axis, with a state
// observer that fuses the measured CoM and ZMP. Kajita et al. 2003 / Katayama et al. 1985 in
// the form of the B-Human 2015 release (ZmpPreviewController3, after the Nao Devils 2011
// writeParamNG.m); docs/balance.md derives it and lists the choices.
//
// Model (per axis, all in the support-sole frame S, SI units: m, m/s, s):
//   state x = [c, c', p] (CoM position, CoM velocity, ZMP), input u = p' (ZMP rate),
//   x(k+1) = A0 x(k) + b0 u(k),  A0 = [[1, dt, 0], [w dt, 1, -w dt], [0, 0, 1]],
//   b0 = [0, 0, dt], w = g / z_h,  y = c0 x = p  (c0 = [0, 0, 1]).
// A0 is the explicit-Euler discretisation of c'' = (g / z_h)(c - p), p' = u.
// Augmented with the ZMP error integral e_sum(k+1) = e_sum(k) + p(k+1) - p_ref(k+1):
//   X = [e_sum, x],  A = [[1, c0 A0], [0, A0]],  B = [c0 b0; b0],  I = [1, 0, 0, 0]',
//   Q = diag(Qe, Qx c0' c0) (Qe on the error integral, Qx on the ZMP state only), R scalar.
// P from the DARE (kickstack/riccati.h, fixed-point iteration as released), then with
// M = R + B' P B and F = [c0 A0; A0]:
//   Gi = B' P I / M,  Gx = B' P F / M,  Ac = A - B B' P A / M,
//   Gd(1) = -Gi,  Gd(j) = B' X(j-1) / M with X(1) = -Ac' P I, X(j) = Ac' X(j-1)  (j = 2..N),
//   u(k) = -Gi e_sum(k) - Gx x(k) - sum_{j=1..N} Gd(j) p_ref(k+j).
// Observer (predictor form, measured y_m = [c, p], Cm = [[1,0,0],[0,0,1]]): Po from the dual
// DARE (A0', Cm', Ql, R0), L = A0 Po Cm' (R0 + Cm Po Cm')^-1, and each cycle
//   x(k+1) = A0 x(k) + L (y_m(k) - Cm x(k)) + b0 u(k),  e_sum += p(k+1) - p_ref(k+1).
// The controller's new c is the CoM target of the whole-body balancer.
//
// Units of the weights: every state and the input carry exactly one length factor and A0, b0
// contain none (w = g / z_h is 1/s^2 in any length unit), so the cost scales as a whole when
// lengths change unit and the released weights, tuned in mm, give identical gains in m:
// Qe, Qx, R, Ql, R0 are used with the same numbers (see docs/balance.md).
//
// Thread safety: PreviewGains is immutable and shared read-only between controllers and
// threads; a PreviewController (the mutable per-trial state) is used by one thread at a time.
#pragma once

#include <memory>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "kickstack/riccati.h"

namespace kickbench::kickstack {

// The release solved the observer's DARE from P0 = Ql to a change below 1e-9.
inline DareIterationOptions ReleasedObserverDareOptions() {
  DareIterationOptions options;
  options.relative_tolerance = 1e-9;
  return options;
}

// Released input weights R: the real robot's configuration and the simulator's.
inline constexpr double kPreviewRRealRobot = 0.7;
inline constexpr double kPreviewRSimulatedRobot = 0.1;

struct PreviewControllerParams {
  double dt_s = 0.01;             // control cycle
  double com_height_m = 0.262;    // z_h
  double gravity_mps2 = 9.80665;  // g
  int num_previews = 50;          // N: future references p_ref(k+1..k+N)
  double qe = 0.1;                // weight on the ZMP error integral
  double qx = 0.1;                // weight on the ZMP state
  double r = kPreviewRSimulatedRobot;  // weight on u = p'; this harness simulates the robot
  Eigen::Vector3d observer_ql_diag{0.01, 1e-5, 5e-5};  // process noise of [c, c', p]
  Eigen::Vector2d observer_r0_diag{0.1, 0.7};          // measurement noise of [c, p]
  // Fixed-point iteration: released budgets and tolerances (controller: P0 = I, 1e-10;
  // observer: P0 = Ql, 1e-9), plus a residual guard of 1e-9 (riccati.h).
  DareIterationOptions controller_dare{};
  DareIterationOptions observer_dare = ReleasedObserverDareOptions();

  static PreviewControllerParams RealRobot();       // R = 0.7
  static PreviewControllerParams SimulatedRobot();  // R = 0.1 (the default)
  // Throws std::invalid_argument naming the first bad field.
  void Validate() const;
};

// The model matrices of one axis (see the header comment).
struct CartTableSystem {
  Eigen::Matrix3d a0;            // (3 x 3)
  Eigen::Vector3d b0;            // (3)
  Eigen::RowVector3d c0;         // (1 x 3), the ZMP row
  Eigen::Matrix<double, 2, 3> cm;  // measured rows [c, p]
  Eigen::Matrix4d a;             // augmented (4 x 4)
  Eigen::Vector4d b;             // augmented (4)
  Eigen::Vector4d i;             // [1, 0, 0, 0]
  Eigen::Matrix<double, 4, 3> f;  // [c0 A0; A0]
  Eigen::Matrix4d q;             // diag(Qe, Qx c0' c0)
};
CartTableSystem MakeCartTableSystem(const PreviewControllerParams& params);

// Gains of one axis; immutable once computed.
struct PreviewGains {
  PreviewControllerParams params;
  CartTableSystem system;
  Eigen::Matrix4d p;                   // controller DARE solution
  double gi = 0.0;                     // integral gain
  Eigen::RowVector3d gx;               // state gain
  Eigen::VectorXd gd;                  // (num_previews): gd(j-1) multiplies p_ref(k+j)
  Eigen::Matrix3d observer_p;          // observer DARE solution
  Eigen::Matrix<double, 3, 2> l;       // observer gain
  DareSolution controller_dare;        // how P was found (iterations, residual)
  DareSolution observer_dare;
};

// Solves both DAREs (fixed-point iteration, SolveDareByIteration) and derives the gains.
// Throws std::invalid_argument for invalid params. Cost: ~10^3..10^5 small matrix products.
PreviewGains ComputePreviewGains(const PreviewControllerParams& params);

// The gains from given Riccati solutions p (4 x 4) and observer_p (3 x 3): the part of
// ComputePreviewGains after the DAREs, so that independently solved P can be compared gain
// by gain. controller_dare / observer_dare are left default.
PreviewGains PreviewGainsFromRiccati(const PreviewControllerParams& params,
                                     const Eigen::Matrix4d& p, const Eigen::Matrix3d& observer_p);

// The controller's output of one cycle: its new model state x(k+1) and the input u(k).
struct CartTableTarget {
  double com_m = 0.0;
  double com_velocity_mps = 0.0;
  double zmp_m = 0.0;
  double zmp_rate_mps = 0.0;  // u(k) = p'
};

// One axis. Reset before the first Step (the state starts at zero otherwise).
class PreviewController {
 public:
  explicit PreviewController(std::shared_ptr<const PreviewGains> gains);

  // x = [c, c', p] (m, m/s, m); clears the error integral (as released).
  void Reset(const Eigen::Vector3d& x);
  void Reset(double com_m, double com_velocity_mps, double zmp_m);
  // x as above, with the error integral that makes the first input zero for this preview
  // (num_previews, as for Step): e_sum = -(Gx x + sum_j Gd(j) p_ref(k+j)) / Gi. At rest on a
  // constant reference p this is the controller's equilibrium. Reset's e_sum = 0 is one only
  // for p = 0: the 50 truncated preview gains do not sum to -(Gx_c + Gx_p) (they decay slowly,
  // Gd(50) / Gd(1) = 0.29 at R = 0.1), so the integral must hold the difference, and a
  // controller reset at rest at p = 25 mm with e_sum = 0 first pushes the ZMP ~2 mm away.
  void ResetBumpless(const Eigen::Vector3d& x, std::span<const double> zmp_preview_m);

  // One control cycle with observer feedback from the measured CoM and ZMP (m, frame S) of
  // the present cycle. zmp_preview_m: (num_previews), zmp_preview_m[j-1] = p_ref(k+j), i.e.
  // [0] is the reference for the NEXT cycle. Throws std::invalid_argument on a wrong size.
  CartTableTarget Step(double measured_com_m, double measured_zmp_m,
                       std::span<const double> zmp_preview_m);
  // The same without measurement (open loop: the model alone).
  CartTableTarget StepWithoutFeedback(std::span<const double> zmp_preview_m);

  const Eigen::Vector3d& state() const { return x_; }  // [c, c', p]
  double error_integral() const { return error_integral_; }  // m (sum over cycles)
  const PreviewGains& gains() const { return *gains_; }
  int num_previews() const { return static_cast<int>(gains_->gd.size()); }

 private:
  CartTableTarget Advance(const Eigen::Vector2d& innovation, std::span<const double> preview);

  std::shared_ptr<const PreviewGains> gains_;
  Eigen::Vector3d x_ = Eigen::Vector3d::Zero();
  double error_integral_ = 0.0;
};

struct CartTableTarget2d {
  Eigen::Vector2d com_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d com_velocity_mps = Eigen::Vector2d::Zero();
  Eigen::Vector2d zmp_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d zmp_rate_mps = Eigen::Vector2d::Zero();
};

// Two independent axes (x, y of the support-sole frame), as the kick engine uses them.
class PreviewController2d {
 public:
  // The same gains on both axes (the release), or one set per axis.
  explicit PreviewController2d(std::shared_ptr<const PreviewGains> gains);
  PreviewController2d(std::shared_ptr<const PreviewGains> gains_x,
                      std::shared_ptr<const PreviewGains> gains_y);

  void Reset(const Eigen::Vector2d& com_m, const Eigen::Vector2d& com_velocity_mps,
             const Eigen::Vector2d& zmp_m);
  void ResetBumpless(const Eigen::Vector2d& com_m, const Eigen::Vector2d& com_velocity_mps,
                     const Eigen::Vector2d& zmp_m,
                     std::span<const Eigen::Vector2d> zmp_preview_m);
  // zmp_preview_m: (num_previews) future references, [0] for the next cycle.
  CartTableTarget2d Step(const Eigen::Vector2d& measured_com_m,
                         const Eigen::Vector2d& measured_zmp_m,
                         std::span<const Eigen::Vector2d> zmp_preview_m);
  CartTableTarget2d StepWithoutFeedback(std::span<const Eigen::Vector2d> zmp_preview_m);

  const PreviewController& x() const { return x_; }
  const PreviewController& y() const { return y_; }

 private:
  void SplitPreview(std::span<const Eigen::Vector2d> preview);

  PreviewController x_;
  PreviewController y_;
  std::vector<double> preview_x_;  // scratch, so that Step does not allocate
  std::vector<double> preview_y_;
};

}  // namespace kickbench::kickstack
