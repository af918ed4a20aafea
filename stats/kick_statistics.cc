#include "stats/kick_statistics.h"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace kickbench::stats {

KickStatistics ComputeKickStatistics(const Eigen::Ref<const Eigen::MatrixXd>& p_WStart,
                                     const Eigen::Ref<const Eigen::MatrixXd>& p_WRest,
                                     const KickStatisticsOptions& options) {
  if (p_WStart.cols() != 2 || p_WRest.cols() != 2 || p_WStart.rows() != p_WRest.rows()) {
    throw std::invalid_argument(
        "kick statistics: start and rest positions must both be (n x 2), got (" +
        std::to_string(p_WStart.rows()) + " x " + std::to_string(p_WStart.cols()) + ") and (" +
        std::to_string(p_WRest.rows()) + " x " + std::to_string(p_WRest.cols()) + ")");
  }
  const int n = static_cast<int>(p_WRest.rows());
  if (n < 2) {
    throw std::invalid_argument("kick statistics need at least 2 kicks, got " +
                                std::to_string(n));
  }
  if (!p_WStart.allFinite() || !p_WRest.allFinite()) {
    throw std::invalid_argument("kick statistics: a start or rest position is not finite");
  }
  const double direction_norm = options.kick_direction_W.norm();
  if (!(direction_norm > 0.0) || !std::isfinite(direction_norm)) {
    throw std::invalid_argument("kick statistics: the kick direction must be a non-zero vector");
  }
  if (!(options.alpha > 0.0 && options.alpha < 1.0)) {
    throw std::invalid_argument("kick statistics: alpha must be in (0, 1), got " +
                                std::to_string(options.alpha));
  }
  const Eigen::Vector2d f_W = options.kick_direction_W / direction_norm;
  const Eigen::Vector2d l_W(-f_W.y(), f_W.x());

  Eigen::VectorXd distance(n), unsigned_angle(n), signed_angle(n), lateral(n), forward(n);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d d_W = (p_WRest.row(i) - p_WStart.row(i)).transpose();
    distance(i) = d_W.norm();
    // atan2(0, 0) = 0: a ball that did not move counts as on target.
    const double angle_rad = std::atan2(f_W.x() * d_W.y() - f_W.y() * d_W.x(), f_W.dot(d_W));
    signed_angle(i) = angle_rad * 180.0 / std::numbers::pi;
    unsigned_angle(i) = std::abs(signed_angle(i));
    const Eigen::Vector2d q_W =
        options.origin == LocationOrigin::kBallStart ? d_W : Eigen::Vector2d(p_WRest.row(i));
    lateral(i) = l_W.dot(q_W);
    forward(i) = f_W.dot(q_W);
  }

  KickStatistics stats;
  stats.n = n;
  stats.distance_m = Summarize(distance, options.confidence);
  stats.angular_deviation_deg = Summarize(unsigned_angle, options.confidence);
  stats.signed_angle_deg = Summarize(signed_angle, options.confidence);
  stats.lateral_m = Summarize(lateral, options.confidence);
  stats.forward_m = Summarize(forward, options.confidence);

  Eigen::MatrixXd locations(n, 2);
  locations.col(0) = lateral;
  locations.col(1) = forward;
  RoystonOptions royston_options;
  royston_options.variant = options.royston_variant;
  royston_options.column_names = {"lateral", "forward"};
  try {
    stats.royston = RoystonTest(locations, royston_options);
    stats.normally_distributed = stats.royston->p_value >= options.alpha;
  } catch (const std::invalid_argument& e) {
    stats.royston_unavailable = e.what();
  }
  return stats;
}

}  // namespace kickbench::stats
