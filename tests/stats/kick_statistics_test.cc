#include "stats/kick_statistics.h"

#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

namespace kickbench::stats {
namespace {

Eigen::Vector2d Polar(double length, double angle_deg) {
  const double a = angle_deg * std::numbers::pi / 180.0;
  return {length * std::cos(a), length * std::sin(a)};
}

TEST(KickStatistics, HandComputedExample) {
  // Three kicks from (1, 2) along +x: 4 m straight, 5 m at +10 deg, 3 m at -20 deg.
  Eigen::MatrixXd start(3, 2), rest(3, 2);
  const Eigen::Vector2d s(1.0, 2.0);
  const Eigen::Vector2d d[3] = {Polar(4, 0), Polar(5, 10), Polar(3, -20)};
  for (int i = 0; i < 3; ++i) {
    start.row(i) = s.transpose();
    rest.row(i) = (s + d[i]).transpose();
  }
  const KickStatistics k = ComputeKickStatistics(start, rest);
  EXPECT_EQ(k.n, 3);
  EXPECT_NEAR(k.distance_m.mean, 4.0, 1e-12);
  EXPECT_NEAR(k.distance_m.sd, 1.0, 1e-12);
  // t_{0.975, 2} = 4.3026527297494619 (R: qt(0.975, 2))
  EXPECT_NEAR(k.distance_m.ci_half_width, 4.3026527297494619 / std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(k.distance_m.ci_low, 4.0 - 4.3026527297494619 / std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(k.angular_deviation_deg.mean, 10.0, 1e-10);
  EXPECT_NEAR(k.signed_angle_deg.mean, -10.0 / 3.0, 1e-10);
  const double forward = (4.0 + 5.0 * std::cos(10 * std::numbers::pi / 180) +
                          3.0 * std::cos(20 * std::numbers::pi / 180)) / 3.0;
  const double lateral =
      (5.0 * std::sin(10 * std::numbers::pi / 180) - 3.0 * std::sin(20 * std::numbers::pi / 180)) /
      3.0;
  EXPECT_NEAR(k.forward_m.mean, forward, 1e-12);
  EXPECT_NEAR(k.lateral_m.mean, lateral, 1e-12);
  EXPECT_FALSE(k.royston.has_value());  // n = 3 < 4
  EXPECT_NE(k.royston_unavailable.find("n = 3"), std::string::npos);
  EXPECT_FALSE(k.normally_distributed);

  // Field origin: the location is the rest position itself.
  KickStatisticsOptions field;
  field.origin = LocationOrigin::kField;
  const KickStatistics kf = ComputeKickStatistics(start, rest, field);
  EXPECT_NEAR(kf.forward_m.mean, forward + 1.0, 1e-12);
  EXPECT_NEAR(kf.lateral_m.mean, lateral + 2.0, 1e-12);
}

TEST(KickStatistics, InvariantUnderRotatingTheFieldWithTheKickDirection) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> normal;
  const int n = 30;
  Eigen::MatrixXd start(n, 2), rest(n, 2);
  for (int i = 0; i < n; ++i) {
    start.row(i) << 0.01 * normal(rng), 0.01 * normal(rng);
    rest.row(i) = start.row(i) + Polar(4.3 + 0.3 * normal(rng), 8.0 * normal(rng)).transpose();
  }
  const KickStatistics base = ComputeKickStatistics(start, rest);
  const double theta = 0.7;
  Eigen::Matrix2d rotation;
  rotation << std::cos(theta), -std::sin(theta), std::sin(theta), std::cos(theta);
  KickStatisticsOptions options;
  options.kick_direction_W = 2.5 * rotation * Eigen::Vector2d::UnitX();  // need not be unit
  const Eigen::MatrixXd start_rotated = start * rotation.transpose();
  const Eigen::MatrixXd rest_rotated = rest * rotation.transpose();
  const KickStatistics turned = ComputeKickStatistics(start_rotated, rest_rotated, options);
  EXPECT_NEAR(turned.distance_m.mean, base.distance_m.mean, 1e-12);
  EXPECT_NEAR(turned.angular_deviation_deg.mean, base.angular_deviation_deg.mean, 1e-9);
  EXPECT_NEAR(turned.lateral_m.mean, base.lateral_m.mean, 1e-12);
  EXPECT_NEAR(turned.forward_m.mean, base.forward_m.mean, 1e-12);
  EXPECT_NEAR(turned.lateral_m.sd, base.lateral_m.sd, 1e-12);
  ASSERT_TRUE(base.royston && turned.royston);
  EXPECT_NEAR(turned.royston->h, base.royston->h, 1e-8 * base.royston->h);
  EXPECT_EQ(base.normally_distributed, base.royston->p_value >= 0.05);
  // The Royston result is the test of the (lateral, forward) locations.
  Eigen::MatrixXd locations(n, 2);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d d = (rest.row(i) - start.row(i)).transpose();
    locations.row(i) << d.y(), d.x();
  }
  EXPECT_NEAR(RoystonTest(locations).h, base.royston->h, 1e-10 * base.royston->h);
}

TEST(KickStatistics, AnglesAcrossTheBackAreMeasuredTheShortWay) {
  Eigen::MatrixXd start = Eigen::MatrixXd::Zero(2, 2), rest(2, 2);
  rest.row(0) = Polar(1.0, 179.0).transpose();
  rest.row(1) = Polar(1.0, -179.0).transpose();
  const KickStatistics k = ComputeKickStatistics(start, rest);
  EXPECT_NEAR(k.angular_deviation_deg.mean, 179.0, 1e-9);
  EXPECT_NEAR(k.signed_angle_deg.mean, 0.0, 1e-9);
}

TEST(KickStatistics, RejectsBadInput) {
  const Eigen::MatrixXd two = Eigen::MatrixXd::Ones(4, 2);
  EXPECT_THROW(ComputeKickStatistics(two, Eigen::MatrixXd::Ones(3, 2)), std::invalid_argument);
  EXPECT_THROW(ComputeKickStatistics(Eigen::MatrixXd::Ones(1, 2), Eigen::MatrixXd::Ones(1, 2)),
               std::invalid_argument);
  KickStatisticsOptions zero_direction;
  zero_direction.kick_direction_W.setZero();
  EXPECT_THROW(ComputeKickStatistics(two, two, zero_direction), std::invalid_argument);
  Eigen::MatrixXd with_inf = two;
  with_inf(2, 1) = INFINITY;
  EXPECT_THROW(ComputeKickStatistics(two, with_inf), std::invalid_argument);
}

TEST(KickStatistics, ConstantCoordinateMakesRoystonUnavailableNotAnError) {
  Eigen::MatrixXd start = Eigen::MatrixXd::Zero(10, 2), rest(10, 2);
  for (int i = 0; i < 10; ++i) rest.row(i) << 4.0 + 0.1 * i, 0.0;  // all straight ahead
  const KickStatistics k = ComputeKickStatistics(start, rest);
  EXPECT_FALSE(k.royston.has_value());
  EXPECT_NE(k.royston_unavailable.find("constant"), std::string::npos);
  EXPECT_NEAR(k.distance_m.mean, 4.45, 1e-12);
}

}  // namespace
}  // namespace kickbench::stats
