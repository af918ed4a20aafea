// Consistency checks of published kick statistics (a paper's table row), so that a report
// comparing against them can flag entries that cannot be right rather than silently match
// them (shared/reference/statistics.md).
//
// Royston's H and p: p = P(chi^2_e >= H) with the equivalent degrees of freedom e between 1
// (fully correlated variables) and the number of variables q (independent ones). As the
// chi-square tail grows with e, a reported pair (H, p) is possible only when
//   P(chi^2_1 >= H) <= p <= P(chi^2_q >= H)
// (within the rounding of the printed p).
// Distance and location: for a cluster of kicks with mean forward location f and mean
// absolute angular deviation theta, the mean distance is close to f / cos(theta) (exact
// when all kicks share distance and angle); a reported mean distance far from it does not
// fit its own location.
#pragma once

namespace kickbench::stats {

struct RoystonConsistency {
  double p_low = 0.0;   // P(chi^2_1 >= H)
  double p_high = 0.0;  // P(chi^2_q >= H)
  bool consistent = true;
};

// `relative_tolerance` allows for the printed rounding of p (e.g. 0.05: 5 %). Needs H >= 0,
// 0 <= p <= 1, q >= 1; throws std::invalid_argument otherwise.
RoystonConsistency CheckReportedRoyston(double h, double p, int num_variables, double relative_tolerance = 0.05);

// f / cos(theta): the mean distance implied by a mean forward location `forward` (any unit)
// and a mean absolute angular deviation `angle_deg` (in [0, 90) degrees).
double ImpliedDistance(double forward, double angle_deg);

// |distance - ImpliedDistance(forward, angle_deg)| <= relative_tolerance * distance. The
// default 3 % separates the paper's rows cleanly: seven agree within 1.3 %, B-Human left is
// 6 % off.
bool DistanceFitsLocation(double distance, double forward, double angle_deg, double relative_tolerance = 0.03);

}  // namespace kickbench::stats
