// Cubic Bezier curves in R^3 and C1-continuous chains of them, the key-frame representation
// of B-Human's BIKE kick engine (Mueller, Laue, Roefer 2010) used by kickstack/keyframe_kick.h.
//
// One segment over the normalised parameter u in [0, 1] with control points P0..P3:
//   B(u)   = (1-u)^3 P0 + 3 (1-u)^2 u P1 + 3 (1-u) u^2 P2 + u^3 P3
//   B'(u)  = 3 [(1-u)^2 (P1-P0) + 2 (1-u) u (P2-P1) + u^2 (P3-P2)]
//   B''(u) = 6 [(1-u) (P2 - 2 P1 + P0) + u (P3 - 2 P2 + P1)]
// A segment that lasts d seconds is evaluated at time t in [0, d] with u = t / d, so the time
// derivatives are B'(u) / d and B''(u) / d^2.
//
// Chain (BezierChain): segment k starts where segment k-1 ends (P0_k = P3_{k-1}) and its first
// inner control point is placed so that the velocity is continuous across the join:
//   P1_k = P0_k + (d_k / d_{k-1}) (P3_{k-1} - P2_{k-1}),
// and the first segment's P1 = P0 + v0 d_0 / 3 for a given start velocity v0. Accelerations may
// jump at joins (the curve is C1, not C2). Units are whatever the caller uses (the kick uses m
// and s). Everything here is a value type; evaluation is const and thread-safe.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

namespace kickbench::kickstack {

// Position, velocity and acceleration of a curve at one instant.
struct CurvePoint {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();      // per second
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();  // per second^2
};

// One cubic Bezier segment lasting duration_s (> 0).
struct CubicBezier {
  std::array<Eigen::Vector3d, 4> p = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                      Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  double duration_s = 1.0;

  // Evaluates at time t_s, clamped to [0, duration_s].
  CurvePoint Evaluate(double t_s) const;
};

// What a chain is built from: per segment its duration, its second inner control point P2 and
// its end point P3 (the key frame).
struct BezierKeyFrame {
  double duration_s = 1.0;
  Eigen::Vector3d control_point = Eigen::Vector3d::Zero();  // P2
  Eigen::Vector3d end_point = Eigen::Vector3d::Zero();      // P3
};

// A C1 chain of cubic Bezier segments starting at t = 0.
class BezierChain {
 public:
  // Builds the chain from a start point and velocity and the key frames (at least one, each
  // with duration_s > 0; checked, std::invalid_argument otherwise).
  BezierChain(const Eigen::Vector3d& start_point, const Eigen::Vector3d& start_velocity,
              const std::vector<BezierKeyFrame>& key_frames);

  // Evaluates at time t_s; clamped to [0, duration_s()] (before the start: the start point at
  // rest is NOT assumed; the value at t = 0 is returned, including its velocity).
  CurvePoint Evaluate(double t_s) const;

  double duration_s() const { return duration_s_; }
  const std::vector<CubicBezier>& segments() const { return segments_; }
  // Start time of segment i (s), i in [0, segments().size()].
  double segment_start_s(int i) const { return start_times_s_.at(i); }

 private:
  std::vector<CubicBezier> segments_;
  std::vector<double> start_times_s_;  // (num_segments + 1), the last is the total duration
  double duration_s_ = 0.0;
};

}  // namespace kickbench::kickstack
