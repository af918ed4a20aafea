#include "stats/shapiro_wilk.h"

#include <cmath>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "stats/csv_table.h"
#include "tests/stats/test_util.h"

namespace kickbench::stats {
namespace {

using testing::RelativeError;
using testing::TestData;
using testing::WorstError;

std::vector<Eigen::VectorXd> ReadSamples(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in) << path;
  std::vector<Eigen::VectorXd> samples;
  std::string line;
  while (std::getline(in, line)) {
    std::vector<double> values;
    std::stringstream cells(line);
    std::string cell;
    while (std::getline(cells, cell, ',')) values.push_back(std::stod(cell));
    samples.push_back(Eigen::Map<Eigen::VectorXd>(values.data(), values.size()));
  }
  return samples;
}

// R's shapiro.test on >= 200 samples (tests/stats/data/make_shapiro_fixtures.R): n from 3 to
// 5000, normal and non-normal (heavy tails, skew, ties, bimodal, p down to ~1e-90).
TEST(ShapiroWilk, AgreesWithRShapiroTestOnTheFixtureBattery) {
  const std::vector<Eigen::VectorXd> samples = ReadSamples(TestData("shapiro_samples.txt"));
  const CsvTable results = CsvTable::ReadFile(TestData("shapiro_r_results.csv"));
  ASSERT_EQ(static_cast<int>(samples.size()), results.num_rows());
  ASSERT_GE(results.num_rows(), 200);
  const Eigen::VectorXd n = results.NumericColumn("n");
  const Eigen::VectorXd r_w = results.NumericColumn("W");
  const Eigen::VectorXd r_p = results.NumericColumn("p_value");
  const int distribution = results.ColumnIndex("distribution");
  WorstError worst_w, worst_p;
  int min_n = 1 << 30, max_n = 0;
  double min_p = 1.0;
  for (int k = 0; k < results.num_rows(); ++k) {
    ASSERT_EQ(samples[k].size(), static_cast<int>(n(k)));
    const std::string label = "sample " + std::to_string(k + 1) + " (n = " +
                              std::to_string(samples[k].size()) + ", " +
                              results.Cell(k, distribution) + ")";
    const ShapiroWilkResult sw = ShapiroWilk(samples[k]);
    EXPECT_LE(RelativeError(sw.w, r_w(k)), 1e-9) << label << " W " << sw.w << " R " << r_w(k);
    EXPECT_LE(RelativeError(sw.p_value, r_p(k)), 1e-9)
        << label << " p " << sw.p_value << " R " << r_p(k);
    worst_w.Add(sw.w, r_w(k), label);
    worst_p.Add(sw.p_value, r_p(k), label);
    min_n = std::min<int>(min_n, samples[k].size());
    max_n = std::max<int>(max_n, samples[k].size());
    min_p = std::min(min_p, r_p(k));
  }
  EXPECT_EQ(min_n, 3);
  EXPECT_EQ(max_n, 5000);
  EXPECT_LT(min_p, 1e-50);  // the battery reaches far into the tail
  std::cout << "[ measured ] Shapiro-Wilk vs R over " << results.num_rows()
            << " samples: worst relative error W " << worst_w.value << " (" << worst_w.where
            << "), p " << worst_p.value << " (" << worst_p.where << ")\n";
  ::testing::Test::RecordProperty("worst_rel_error_w", std::to_string(worst_w.value));
  ::testing::Test::RecordProperty("worst_rel_error_p", std::to_string(worst_p.value));
}

TEST(ShapiroWilk, CoefficientsAreNormalisedAntisymmetricWeights) {
  for (const int n : {3, 4, 5, 6, 7, 11, 12, 20, 50, 51, 1000, 5000}) {
    const Eigen::VectorXd a = ShapiroWilkCoefficients(n);
    ASSERT_EQ(a.size(), n / 2);
    EXPECT_NEAR(2.0 * a.squaredNorm(), 1.0, 1e-12) << n;  // a'a = 1 over the full vector
    for (int i = 1; i < a.size(); ++i) EXPECT_GT(a(i - 1), a(i)) << n;
    EXPECT_GT(a(a.size() - 1), 0.0);
  }
  // Shapiro and Wilk's (1965) exact table: n = 10, a_10 = 0.5739; n = 20, a_20 = 0.4734.
  // Royston's approximation agrees to about 1e-3.
  EXPECT_NEAR(ShapiroWilkCoefficients(10)(0), 0.5739, 1e-3);
  EXPECT_NEAR(ShapiroWilkCoefficients(20)(0), 0.4734, 1e-3);
  EXPECT_NEAR(ShapiroWilkCoefficients(3)(0), std::sqrt(0.5), 1e-16);
}

TEST(ShapiroWilk, IsInvariantUnderShiftScaleAndOrder) {
  std::mt19937_64 rng(42);
  std::normal_distribution<double> normal;
  Eigen::VectorXd x(40);
  for (auto& v : x) v = normal(rng);
  const ShapiroWilkResult base = ShapiroWilk(x);
  const Eigen::VectorXd transformed = (1e4 + 3.0 * x.reverse().array()).matrix();
  const ShapiroWilkResult moved = ShapiroWilk(transformed);
  EXPECT_NEAR(moved.w, base.w, 1e-12);
  EXPECT_NEAR(moved.p_value, base.p_value, 1e-10 * base.p_value);
}

TEST(ShapiroWilk, ExactPValueForThreeValues) {
  // Equally spaced: W = 1, p = 1. Two equal and one apart: the minimum W = 3/4, p = 0.
  const ShapiroWilkResult even = ShapiroWilk(Eigen::Vector3d(1.0, 2.0, 3.0));
  EXPECT_NEAR(even.w, 1.0, 1e-15);
  EXPECT_NEAR(even.p_value, 1.0, 1e-7);
  const ShapiroWilkResult lopsided = ShapiroWilk(Eigen::Vector3d(0.0, 0.0, 1.0));
  EXPECT_NEAR(lopsided.w, 0.75, 1e-15);
  EXPECT_NEAR(lopsided.p_value, 0.0, 1e-7);
  EXPECT_GE(lopsided.p_value, 0.0);
  EXPECT_TRUE(std::isfinite(lopsided.z));
  EXPECT_TRUE(std::isfinite(even.z));
}

TEST(ShapiroWilk, VeryNonNormalDataGivesTinyFiniteP) {
  // One huge outlier among 4999 small values.
  Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(5000, 0.0, 1.0);
  x(4999) = 1e12;
  const ShapiroWilkResult sw = ShapiroWilk(x);
  EXPECT_TRUE(std::isfinite(sw.w));
  EXPECT_TRUE(std::isfinite(sw.z));
  EXPECT_GE(sw.p_value, 0.0);
  EXPECT_LT(sw.p_value, 1e-80);
  EXPECT_GT(sw.z, 15.0);
}

TEST(ShapiroWilk, RejectsInvalidInput) {
  using ::testing::HasSubstr;
  try {
    ShapiroWilk(Eigen::Vector2d(1.0, 2.0));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("3 <= n <= 5000"));
  }
  try {
    ShapiroWilk(Eigen::VectorXd::Constant(10, 4.2));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("identical"));
  }
  EXPECT_THROW(ShapiroWilk(Eigen::VectorXd::LinSpaced(5001, 0.0, 1.0)), std::invalid_argument);
  Eigen::VectorXd with_nan = Eigen::VectorXd::LinSpaced(10, 0.0, 1.0);
  with_nan(3) = std::nan("");
  EXPECT_THROW(ShapiroWilk(with_nan), std::invalid_argument);
}

}  // namespace
}  // namespace kickbench::stats
