// The Shapiro-Francia test of normality: W' and its p-value by Royston's (1993)
// approximation (Royston, Statistics and Computing 3:117-119; R's nortest::sf.test).
//
//   m_i = Phi^-1((i - 3/8)/(n + 1/4)),  W' = corr(x_(), m)^2                 (x_() sorted)
//   1 - W' computed as (S - sxm)(S + sxm)/(ssx ssm), S = sqrt(ssx ssm), to keep its digits,
//   u = log n, v = log u,  mu = -1.2725 + 1.0521 (v - u),  sigma = 1.0308 - 0.26758 (v + 2/u),
//   z = (log(1 - W') - mu) / sigma,  p = Q(z)                         (valid for 5 <= n <= 5000)
//
// W' is the statistic Royston's H test uses for leptokurtic columns (royston.h).
// Thread-safe, pure. Units: W', z, p dimensionless; x any unit (scale-invariant).
#pragma once

#include <Eigen/Core>

namespace kickbench::stats {

// W' alone: defined for n >= 3 (Royston's H test needs it for n >= 4).
struct ShapiroFranciaStatistic {
  int n = 0;
  double w = 0.0;            // W' in (0, 1]
  double one_minus_w = 0.0;  // 1 - W' without cancellation, clamped at the smallest normal double
};

struct ShapiroFranciaResult {
  int n = 0;
  double w = 0.0;
  double one_minus_w = 0.0;
  double z = 0.0;          // p_value = Q(z)
  double p_value = 1.0;    // in [0, 1], never NaN
};

// W' of x (any order). Preconditions (else std::invalid_argument): 3 <= n <= 5000 (the
// range of the approximation and of R; no upper limit is needed for W' itself but larger
// samples are refused for consistency), finite values, not all equal.
ShapiroFranciaStatistic ShapiroFranciaW(const Eigen::Ref<const Eigen::VectorXd>& x);

// The full test: W' and Royston's (1993) p-value. Preconditions as above with 5 <= n <= 5000.
ShapiroFranciaResult ShapiroFrancia(const Eigen::Ref<const Eigen::VectorXd>& x);

}  // namespace kickbench::stats
