// The paper's per-condition kick statistics from ball start and rest positions (Boeckmann &
// Laue, Sec. 6, Tables 3 and 4), with dispersion and 95 % confidence intervals.
//
// Frames: W is the field frame (x, y in metres on the ground plane). The kick frame K of a
// condition has its forward axis f_W along the intended kick direction (a unit vector in W)
// and its lateral axis l_W = f_W rotated by +90 degrees (to the left of the kick, so +y
// for a kick along +x). For kick i with displacement d_i = p_WRest_i - p_WStart_i:
//   distance_i        = |d_i|                                                    [m]
//   angular deviation = |atan2(f x d_i, f . d_i)|, the unsigned angle between d_i and f [deg]
//                       (signed_angle: the same without |.|, positive to the left; 0 when
//                       the ball did not move)
//   location_i        = (l . q_i, f . q_i), q_i = p_WRest_i - p_WStart_i   [origin kBallStart]
//                                      or q_i = p_WRest_i                  [origin kField]
// reported as means with sample standard deviations and Student-t confidence intervals
// (descriptive.h). The paper's "Avg. ball location (cm)" is (mean lateral, mean forward)
// in cm. Royston's H test (royston.h) runs on the (n x 2) locations; the paper calls a
// condition normally distributed when its p >= 0.05.
//
// SI units throughout (m, and degrees for angles where named *_deg). Thread-safe, pure.
#pragma once

#include <optional>
#include <string>

#include <Eigen/Core>

#include "stats/descriptive.h"
#include "stats/royston.h"

namespace kickbench::stats {

enum class LocationOrigin {
  kBallStart,  // rest position relative to each kick's ball start (default)
  kField,      // rest position relative to the origin of W
};

struct KickStatisticsOptions {
  Eigen::Vector2d kick_direction_W{1.0, 0.0};  // intended kick direction in W (normalised)
  LocationOrigin origin = LocationOrigin::kBallStart;
  RoystonVariant royston_variant = RoystonVariant::kMvn;
  double confidence = 0.95;  // level of the confidence intervals
  double alpha = 0.05;       // significance level of "normally distributed"
};

struct KickStatistics {
  int n = 0;
  SampleSummary distance_m;
  SampleSummary angular_deviation_deg;  // unsigned
  SampleSummary signed_angle_deg;       // signed, positive to the left of the kick direction
  SampleSummary lateral_m;              // location along l_W
  SampleSummary forward_m;              // location along f_W
  // Royston's test of the (lateral, forward) locations; empty when it cannot be computed
  // (n < 4 or n > 2000, a constant coordinate), with the reason in royston_unavailable.
  std::optional<RoystonResult> royston;
  std::string royston_unavailable;
  bool normally_distributed = false;    // royston && royston->p_value >= alpha
};

// Statistics of n kicks: p_WStart and p_WRest are (n x 2) in metres, row i = kick i.
// Preconditions (else std::invalid_argument): equal shapes with 2 columns, n >= 2, finite
// values, a non-zero finite kick direction, 0 < alpha < 1.
KickStatistics ComputeKickStatistics(const Eigen::Ref<const Eigen::MatrixXd>& p_WStart,
                                     const Eigen::Ref<const Eigen::MatrixXd>& p_WRest,
                                     const KickStatisticsOptions& options = {});

}  // namespace kickbench::stats
