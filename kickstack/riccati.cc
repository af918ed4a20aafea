#include "kickstack/riccati.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>

namespace kickbench::kickstack {
namespace {

void CheckDimensions(const char* who, const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                     const Eigen::MatrixXd& q, const Eigen::MatrixXd& r) {
  const auto n = a.rows();
  const auto m = b.cols();
  if (n == 0 || a.cols() != n || b.rows() != n || m == 0 || q.rows() != n || q.cols() != n ||
      r.rows() != m || r.cols() != m) {
    std::ostringstream msg;
    msg << who << ": expected A (n x n), B (n x m), Q (n x n), R (m x m), got A (" << a.rows()
        << " x " << a.cols() << "), B (" << b.rows() << " x " << b.cols() << "), Q ("
        << q.rows() << " x " << q.cols() << "), R (" << r.rows() << " x " << r.cols() << ")";
    throw std::invalid_argument(msg.str());
  }
}

// One step of the iteration, F(P) = Q + A' P A - A' P B (R + B' P B)^-1 B' P A, written as the
// release writes it (A'P computed once).
Eigen::MatrixXd RiccatiMap(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                           const Eigen::MatrixXd& q, const Eigen::MatrixXd& r,
                           const Eigen::MatrixXd& p) {
  const Eigen::MatrixXd atp = a.transpose() * p;
  const Eigen::MatrixXd atpb = atp * b;
  const Eigen::MatrixXd m = r + b.transpose() * p * b;
  return q + atp * a - atpb * m.ldlt().solve(b.transpose() * p * a);
}

Eigen::MatrixXd Symmetrised(const Eigen::MatrixXd& p) { return 0.5 * (p + p.transpose()); }

// Swaps the adjacent diagonal entries k, k+1 of the upper triangular t (t = u^H z u stays true).
void SwapAdjacent(Eigen::MatrixXcd& t, Eigen::MatrixXcd& u, Eigen::Index k) {
  using C = std::complex<double>;
  const C a = t(k, k);
  const C b = t(k + 1, k + 1);
  // First column of the rotation: the eigenvector of the 2x2 block for eigenvalue b.
  Eigen::Vector2cd v(t(k, k + 1), b - a);
  const double norm = v.norm();
  if (norm == 0.0) return;  // equal eigenvalues and no coupling: already "swapped"
  v /= norm;
  Eigen::Matrix2cd g;
  g << v(0), -std::conj(v(1)), v(1), std::conj(v(0));
  t.middleRows(k, 2) = (g.adjoint() * t.middleRows(k, 2)).eval();
  t.middleCols(k, 2) = (t.middleCols(k, 2) * g).eval();
  u.middleCols(k, 2) = (u.middleCols(k, 2) * g).eval();
  t(k + 1, k) = 0.0;
}

}  // namespace

std::string_view ToString(DareMethod method) {
  switch (method) {
    case DareMethod::kFixedPoint: return "fixed-point";
    case DareMethod::kFixedPointExtended: return "fixed-point (extended budget)";
    case DareMethod::kSchur: return "Schur (iteration did not converge)";
  }
  return "unknown";
}

Eigen::MatrixXd DareResidual(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                             const Eigen::MatrixXd& q, const Eigen::MatrixXd& r,
                             const Eigen::MatrixXd& p) {
  CheckDimensions("DareResidual", a, b, q, r);
  // Written out independently of RiccatiMap (no shared intermediate).
  const Eigen::MatrixXd pb = p * b;
  const Eigen::MatrixXd m = r + b.transpose() * pb;
  const Eigen::MatrixXd k = m.partialPivLu().solve(pb.transpose() * a);
  return q + a.transpose() * p * a - a.transpose() * pb * k - p;
}

double DareRelativeResidual(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                            const Eigen::MatrixXd& q, const Eigen::MatrixXd& r,
                            const Eigen::MatrixXd& p) {
  return DareResidual(a, b, q, r, p).norm() / p.norm();
}

DareSolution SolveDareByIteration(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                                  const Eigen::MatrixXd& q, const Eigen::MatrixXd& r,
                                  const Eigen::MatrixXd& p0,
                                  const DareIterationOptions& options) {
  CheckDimensions("SolveDareByIteration", a, b, q, r);
  if (p0.rows() != a.rows() || p0.cols() != a.rows()) {
    throw std::invalid_argument("SolveDareByIteration: P0 must be n x n, got " +
                                std::to_string(p0.rows()) + " x " + std::to_string(p0.cols()));
  }
  if (options.max_iterations <= 0 || !(options.relative_tolerance > 0.0)) {
    throw std::invalid_argument(
        "SolveDareByIteration: max_iterations and relative_tolerance must be > 0");
  }
  const int budget = std::max(options.max_iterations, options.max_extended_iterations);
  DareSolution solution;
  Eigen::MatrixXd p = p0;
  bool converged = false;
  for (int i = 1; i <= budget; ++i) {
    Eigen::MatrixXd p_new = RiccatiMap(a, b, q, r, p);
    if (!p_new.allFinite()) break;
    solution.last_relative_change = (p_new - p).norm() / p_new.norm();
    solution.iterations = i;
    p = std::move(p_new);
    if (solution.last_relative_change < options.relative_tolerance &&
        (options.required_relative_residual <= 0.0 ||
         DareRelativeResidual(a, b, q, r, Symmetrised(p)) <=
             options.required_relative_residual)) {
      converged = true;
      break;
    }
  }
  if (converged) {
    solution.p = Symmetrised(p);
    solution.method = solution.iterations <= options.max_iterations
                          ? DareMethod::kFixedPoint
                          : DareMethod::kFixedPointExtended;
  } else if (options.fall_back_to_schur) {
    solution.p = SolveDareBySchur(a, b, q, r);
    solution.method = DareMethod::kSchur;
  } else {
    std::ostringstream msg;
    msg << "SolveDareByIteration: no convergence after " << solution.iterations
        << " iterations (last relative change " << solution.last_relative_change
        << ", tolerance " << options.relative_tolerance << ")";
    throw std::runtime_error(msg.str());
  }
  solution.relative_residual = DareRelativeResidual(a, b, q, r, solution.p);
  return solution;
}

Eigen::MatrixXd SolveDareBySchur(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                                 const Eigen::MatrixXd& q, const Eigen::MatrixXd& r) {
  CheckDimensions("SolveDareBySchur", a, b, q, r);
  const auto n = a.rows();
  const Eigen::PartialPivLU<Eigen::MatrixXd> a_lu(a);
  if (!(std::abs(a_lu.determinant()) > 1e-300)) {
    throw std::runtime_error("SolveDareBySchur: A is singular");
  }
  const Eigen::MatrixXd a_inv_t = a_lu.inverse().transpose();
  const Eigen::MatrixXd g = b * r.ldlt().solve(b.transpose());
  Eigen::MatrixXd z(2 * n, 2 * n);
  z.topLeftCorner(n, n) = a + g * a_inv_t * q;
  z.topRightCorner(n, n) = -g * a_inv_t;
  z.bottomLeftCorner(n, n) = -a_inv_t * q;
  z.bottomRightCorner(n, n) = a_inv_t;

  Eigen::ComplexSchur<Eigen::MatrixXcd> schur(z.cast<std::complex<double>>());
  if (schur.info() != Eigen::Success) {
    throw std::runtime_error("SolveDareBySchur: complex Schur decomposition failed");
  }
  Eigen::MatrixXcd t = schur.matrixT();
  Eigen::MatrixXcd u = schur.matrixU();
  // Bubble every eigenvalue inside the unit circle to the leading block, in order.
  Eigen::Index num_stable = 0;
  for (Eigen::Index i = 0; i < 2 * n; ++i) {
    if (std::abs(t(i, i)) < 1.0) {
      for (Eigen::Index k = i; k > num_stable; --k) SwapAdjacent(t, u, k - 1);
      ++num_stable;
    }
  }
  if (num_stable != n) {
    throw std::runtime_error("SolveDareBySchur: expected " + std::to_string(n) +
                             " stable eigenvalues of the symplectic matrix, found " +
                             std::to_string(num_stable));
  }
  const Eigen::MatrixXcd u1 = u.topLeftCorner(n, n);
  const Eigen::MatrixXcd u2 = u.bottomLeftCorner(n, n);
  // P = U2 U1^-1, i.e. U1' P' = U2'.
  const Eigen::MatrixXcd p = u1.transpose().partialPivLu().solve(u2.transpose()).transpose();
  return Symmetrised(p.real());
}

}  // namespace kickbench::kickstack
