// Standard normal tail probabilities and quantiles that stay finite far into the tails.
//
// Phi(z) is the standard normal cdf, Q(z) = 1 - Phi(z) = Phi(-z) its upper tail and
// phi(z) = exp(-z^2/2)/sqrt(2 pi) its density. The normality tests need Q(z) and
// Phi^-1(Q(z)/2) for deviates z that can be large (very non-normal data): computed naively
// Q(z) underflows to 0 for z > ~38 and Phi^-1(0) = -inf. These functions work with
// log Q(z) there, using the continued fraction of Mills' ratio
//   Q(z) = phi(z) / (z + 1/(z + 2/(z + 3/(z + ...))))                       (z > 0),
// and a Newton iteration on log Phi(x) = log p for the quantile of a log probability.
// Inside the range of doubles they defer to Boost.Math (erfc, erf_inv, normal quantile),
// so results equal R's pnorm/qnorm to ~1e-15 relative.
//
// All functions are pure and thread-safe. Arguments are dimensionless.
#pragma once

namespace kickbench::stats {

// Q(z) = P(Z > z) for a standard normal Z. Underflows gracefully to 0 for z > ~38.
double NormalUpperTail(double z);

// log Q(z), finite for every finite z (about -z^2/2 - log(z sqrt(2 pi)) for large z);
// -infinity for z = +infinity.
double LogNormalUpperTail(double z);

// Phi^-1(p) for 0 < p < 1 (Boost.Math's quantile). Throws std::invalid_argument otherwise.
double NormalQuantile(double p);

// Phi^-1(exp(log_p)) for log_p < 0: the lower-tail quantile of a probability given by its
// logarithm, finite for any finite log_p (e.g. log_p = -1e6 gives about -1414.2).
// Throws std::invalid_argument for log_p >= 0 or NaN.
double NormalQuantileFromLogLower(double log_p);

// (Phi^-1(Q(z)/2))^2: the chi-square(1) deviate that Royston's H test assigns to a column
// whose normalised W statistic is z (statistics.md step 4). Finite for every finite z,
// uses erf_inv for z <= 0 (no cancellation near Q = 1) and log space for large z.
double RoystonChiSquareDeviate(double z);

}  // namespace kickbench::stats
