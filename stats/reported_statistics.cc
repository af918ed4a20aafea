#include "stats/reported_statistics.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include <boost/math/distributions/chi_squared.hpp>

namespace kickbench::stats {

RoystonConsistency CheckReportedRoyston(double h, double p, int num_variables, double relative_tolerance) {
  if (!(h >= 0) || !(p >= 0 && p <= 1) || num_variables < 1 || !(relative_tolerance >= 0)) {
    throw std::invalid_argument("CheckReportedRoyston: expected H >= 0, p in [0, 1], q >= 1, got H = " +
                                std::to_string(h) + ", p = " + std::to_string(p) +
                                ", q = " + std::to_string(num_variables));
  }
  namespace bm = boost::math;
  RoystonConsistency c;
  c.p_low = bm::cdf(bm::complement(bm::chi_squared(1.0), h));
  c.p_high = bm::cdf(bm::complement(bm::chi_squared(static_cast<double>(num_variables)), h));
  c.consistent = p >= c.p_low * (1 - relative_tolerance) && p <= c.p_high * (1 + relative_tolerance);
  return c;
}

double ImpliedDistance(double forward, double angle_deg) {
  if (!(angle_deg >= 0 && angle_deg < 90)) {
    throw std::invalid_argument("ImpliedDistance: expected an angle in [0, 90) deg, got " + std::to_string(angle_deg));
  }
  return forward / std::cos(angle_deg * M_PI / 180);
}

bool DistanceFitsLocation(double distance, double forward, double angle_deg, double relative_tolerance) {
  return std::fabs(distance - ImpliedDistance(forward, angle_deg)) <= relative_tolerance * std::fabs(distance);
}

}  // namespace kickbench::stats
