#include "kickstack/bezier.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "text/echo.h"

namespace kickbench::kickstack {

CurvePoint CubicBezier::Evaluate(double t_s) const {
  const double d = duration_s;
  const double u = std::clamp(t_s / d, 0.0, 1.0);
  const double v = 1.0 - u;
  CurvePoint c;
  c.position = v * v * v * p[0] + 3.0 * v * v * u * p[1] + 3.0 * v * u * u * p[2] + u * u * u * p[3];
  c.velocity =
      3.0 * (v * v * (p[1] - p[0]) + 2.0 * v * u * (p[2] - p[1]) + u * u * (p[3] - p[2])) / d;
  c.acceleration = 6.0 * (v * (p[2] - 2.0 * p[1] + p[0]) + u * (p[3] - 2.0 * p[2] + p[1])) / (d * d);
  return c;
}

BezierChain::BezierChain(const Eigen::Vector3d& start_point, const Eigen::Vector3d& start_velocity,
                         const std::vector<BezierKeyFrame>& key_frames) {
  if (key_frames.empty()) throw std::invalid_argument("Bezier chain: needs at least one key frame");
  start_times_s_.push_back(0.0);
  for (size_t k = 0; k < key_frames.size(); ++k) {
    const BezierKeyFrame& f = key_frames[k];
    if (!(f.duration_s > 0.0)) {
      throw std::invalid_argument("Bezier chain: key frame " + std::to_string(k) +
                                  " expected a duration > 0, got " + text::Number(f.duration_s));
    }
    CubicBezier s;
    s.duration_s = f.duration_s;
    if (k == 0) {
      s.p[0] = start_point;
      s.p[1] = start_point + start_velocity * f.duration_s / 3.0;
    } else {
      const CubicBezier& prev = segments_.back();
      s.p[0] = prev.p[3];
      // Same end velocity 3 (P3 - P2) / d_prev as the start velocity 3 (P1 - P0) / d.
      s.p[1] = s.p[0] + (f.duration_s / prev.duration_s) * (prev.p[3] - prev.p[2]);
    }
    s.p[2] = f.control_point;
    s.p[3] = f.end_point;
    segments_.push_back(s);
    duration_s_ += f.duration_s;
    start_times_s_.push_back(duration_s_);
  }
}

CurvePoint BezierChain::Evaluate(double t_s) const {
  t_s = std::clamp(t_s, 0.0, duration_s_);
  // The segment containing t_s: the last one whose start is <= t_s (the end belongs to the last).
  const auto it = std::upper_bound(start_times_s_.begin() + 1, start_times_s_.end() - 1, t_s);
  const size_t i = static_cast<size_t>(it - start_times_s_.begin()) - 1;
  return segments_[i].Evaluate(t_s - start_times_s_[i]);
}

}  // namespace kickbench::kickstack
