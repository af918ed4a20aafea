// Tests on residual series and families of tests: what the discrepancy workflow
// (engine/discrepancy.h) uses to say "simulation and measurement disagree here".
//   LjungBox:        whiteness of a series (Ljung & Box 1978), Q = n (n + 2) sum_k r_k^2 / (n - k)
//                    over lags 1..h, chi-square with h degrees of freedom (R: Box.test).
//   HolmAdjust:      Holm's (1979) step-down adjusted p-values, which keep the family-wise error
//                    rate of any number of tests (R: p.adjust(p, "holm")).
//   ScaledChiSquare: a chi^2 scaled to given moments (Satterthwaite 1946): the null
//                    distribution of a sum of squares whose terms are neither independent nor of
//                    known variance, matched to its mean and variance from simulations.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace kickbench::stats {

struct LjungBoxResult {
  double q = 0.0;
  int lags = 0;
  double p = 1.0;
};
// `lags` >= 1 and < x.size(); the series' own mean is removed.
LjungBoxResult LjungBox(const Eigen::Ref<const Eigen::VectorXd>& x, int lags);

std::vector<double> HolmAdjust(const std::vector<double>& p);

struct ScaledChiSquare {
  double scale = 1.0, dof = 1.0;  // X = scale * chi^2(dof)
  // mean > 0, variance > 0: scale = var / (2 mean), dof = 2 mean^2 / var.
  static ScaledChiSquare FromMoments(double mean, double variance);
  double UpperTail(double x) const;   // P(X >= x)
  double Quantile(double p) const;    // x with P(X <= x) = p
  double Mean() const { return scale * dof; }
};

// Upper tail of chi^2(dof) at x (x <= 0: 1).
double ChiSquareUpperTail(double x, double dof);
// The p-quantile of chi^2(dof).
double ChiSquareQuantile(double p, double dof);

}  // namespace kickbench::stats
