#include "stats/shapiro_francia.h"

#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "stats/csv_table.h"
#include "tests/stats/test_util.h"

namespace kickbench::stats {
namespace {

using testing::RelativeError;
using testing::TestData;
using testing::WorstError;

// nortest::sf.test (Royston 1993) on the Shapiro-Wilk battery's samples with n >= 5.
TEST(ShapiroFrancia, AgreesWithRNortestSfTest) {
  std::ifstream in(TestData("shapiro_samples.txt"));
  ASSERT_TRUE(in);
  const CsvTable results = CsvTable::ReadFile(TestData("shapiro_r_results.csv"));
  const int w_column = results.ColumnIndex("sf_W");
  const int p_column = results.ColumnIndex("sf_p_value");
  WorstError worst_w, worst_p;
  int compared = 0;
  std::string line;
  for (int k = 0; k < results.num_rows(); ++k) {
    ASSERT_TRUE(std::getline(in, line));
    if (results.Cell(k, w_column) == "NA") continue;  // n < 5
    std::vector<double> values;
    std::stringstream cells(line);
    std::string cell;
    while (std::getline(cells, cell, ',')) values.push_back(std::stod(cell));
    const Eigen::Map<Eigen::VectorXd> x(values.data(), values.size());
    const ShapiroFranciaResult sf = ShapiroFrancia(x);
    const double r_w = results.Number(k, w_column);
    const double r_p = results.Number(k, p_column);
    const std::string label = "sample " + std::to_string(k + 1) + " (n = " +
                              std::to_string(values.size()) + ")";
    EXPECT_LE(RelativeError(sf.w, r_w), 1e-9) << label;
    EXPECT_LE(RelativeError(sf.p_value, r_p), 1e-8) << label << " p " << sf.p_value << " R " << r_p;
    worst_w.Add(sf.w, r_w, label);
    worst_p.Add(sf.p_value, r_p, label);
    ++compared;
  }
  EXPECT_GE(compared, 200);
  std::cout << "[ measured ] Shapiro-Francia vs nortest::sf.test over " << compared
            << " samples: worst relative error W " << worst_w.value << " (" << worst_w.where
            << "), p " << worst_p.value << " (" << worst_p.where << ")\n";
}

TEST(ShapiroFrancia, StatisticOnlyNeedsThreeValuesTheTestFive) {
  const Eigen::Vector4d x(0.1, 0.5, 0.7, 2.0);
  EXPECT_GT(ShapiroFranciaW(x).w, 0.5);
  EXPECT_THROW(ShapiroFrancia(x), std::invalid_argument);
  EXPECT_THROW(ShapiroFranciaW(Eigen::VectorXd::Constant(8, 1.0)), std::invalid_argument);
}

}  // namespace
}  // namespace kickbench::stats
