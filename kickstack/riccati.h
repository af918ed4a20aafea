// Discrete algebraic Riccati equation (DARE) of the infinite-horizon LQR problem
//
//   P = Q + A' P A - A' P B (R + B' P B)^-1 B' P A                               (DARE)
//
// for x(k+1) = A x(k) + B u(k) and the cost sum_k x' Q x + u' R u, with the optimal feedback
// u = -(R + B' P B)^-1 B' P A x. Two solvers by deliberately different algorithms, so that one
// checks the other (tests/kickstack/preview_controller_test.cc):
//
// - SolveDareByIteration: the fixed-point (value) iteration P <- F(P) of the B-Human 2015
//   release (ZmpPreviewController3::dare / dare2): P0 given (I for the preview controller, Q for
//   its observer), stop when ||P_new - P||_F / ||P_new||_F < tolerance (1e-10 / 1e-9). It
//   converges linearly, with rate ~rho(A - B K)^2; if the released budget (10000 iterations) is
//   not enough it keeps iterating up to a larger budget and finally falls back to the Schur
//   method, and says which of these happened (DareSolution::method).
// - SolveDareBySchur: Laub's (1979) method: the ordered complex Schur form of the symplectic
//   matrix Z = [[A + G A^-T Q, -G A^-T], [-A^-T Q, A^-T]], G = B R^-1 B'; the stable invariant
//   subspace [U1; U2] gives P = U2 U1^-1, the stabilising solution. Needs A invertible.
//
// Why P0 = I matters for the preview controller: its Q weights only the ZMP and the error
// integral, so the unstable CoM mode is unobservable in the cost ((A, Q^1/2) is not
// detectable). The stabilising solution exists all the same (Z has no eigenvalue on the unit
// circle) and the iteration reaches it from P0 = I; from P0 = 0 it converges to another
// solution of the DARE whose closed loop leaves the CoM mode unstable (eigenvalue e^{w dt}).
// For the same reason the structured doubling algorithm, which needs the dual equation to be
// solvable too, diverges on this problem and is not offered.
//
// Shapes: A (n x n), B (n x m), Q (n x n, symmetric >= 0), R (m x m, symmetric > 0), P (n x n).
// Preconditions: (A, B) stabilisable, no eigenvalue of Z on the unit circle. Dimension
// mismatches throw std::invalid_argument, a solver that cannot find the stabilising solution
// throws std::runtime_error. All functions are pure and thread-safe. No units: the caller's.
#pragma once

#include <string_view>

#include <Eigen/Core>

namespace kickbench::kickstack {

// Budget and stopping rule of the fixed-point iteration. Defaults: the released controller DARE.
struct DareIterationOptions {
  int max_iterations = 10000;          // the released budget
  double relative_tolerance = 1e-10;   // on ||P_new - P||_F / ||P_new||_F, as released
  // Not in the release: once the change is below relative_tolerance, also require
  // DareRelativeResidual <= this (else keep iterating); 0 disables the check.
  double required_relative_residual = 1e-9;
  // If the released budget is exhausted: keep iterating up to this many iterations in total
  // (0 or <= max_iterations: do not extend) ...
  int max_extended_iterations = 1000000;
  // ... and if that is not enough either, solve by SolveDareBySchur (else throw
  // std::runtime_error).
  bool fall_back_to_schur = true;
};

enum class DareMethod {
  kFixedPoint,          // converged within the released budget
  kFixedPointExtended,  // converged, but needed more than max_iterations
  kSchur,               // the iteration did not converge; solved by SolveDareBySchur
};
std::string_view ToString(DareMethod method);

struct DareSolution {
  Eigen::MatrixXd p;                 // (n x n), symmetric
  DareMethod method = DareMethod::kFixedPoint;
  int iterations = 0;                // fixed-point iterations performed
  double last_relative_change = 0.0; // ||P_new - P||_F / ||P_new||_F of the last iteration
  double relative_residual = 0.0;    // DareRelativeResidual of p
};

// The fixed-point iteration P_{i+1} = F(P_i) from p0 (n x n), as released (see above).
DareSolution SolveDareByIteration(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                                  const Eigen::MatrixXd& q, const Eigen::MatrixXd& r,
                                  const Eigen::MatrixXd& p0,
                                  const DareIterationOptions& options = {});

// Laub's Schur method with the stable eigenvalues reordered to the top (Givens swaps of the
// complex triangular factor). Throws std::runtime_error if A is singular or Z does not have
// exactly n eigenvalues inside the unit circle.
Eigen::MatrixXd SolveDareBySchur(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                                 const Eigen::MatrixXd& q, const Eigen::MatrixXd& r);

// The residual Q + A' P A - A' P B (R + B' P B)^-1 B' P A - P (n x n), and its Frobenius norm
// relative to ||P||_F.
Eigen::MatrixXd DareResidual(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                             const Eigen::MatrixXd& q, const Eigen::MatrixXd& r,
                             const Eigen::MatrixXd& p);
double DareRelativeResidual(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                            const Eigen::MatrixXd& q, const Eigen::MatrixXd& r,
                            const Eigen::MatrixXd& p);

}  // namespace kickbench::kickstack
