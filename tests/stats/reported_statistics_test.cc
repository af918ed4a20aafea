// The consistency checks find exactly the two entries of the paper's Tables 3 and 4 that
// shared/reference/statistics.md names as inconsistent, and none of the others.
#include "stats/reported_statistics.h"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

namespace kickbench::stats {
namespace {

struct PaperRow {
  const char* name;
  double distance_m, angle_deg, forward_cm, h, p;
};

// The paper's Tables 3 and 4 (Boeckmann & Laue).
const PaperRow kRows[] = {
    {"B-Human left", 5.3, 5.62, 496.93, 4.48, 0.106},   {"Imitated left", 4.3, 8.06, 430.03, 0.407, 0.812},
    {"B-Human right", 4.61, 9.69, 453.53, 1.62, 0.43},  {"Imitated right", 3.6, 7.48, 361.56, 3.08, 0.000062},
    {"Left ball", 1.31, 5.91, 130.93, 6.17, 0.04},      {"Forward ball", 3.29, 4.98, 328.0, 1.15, 0.56},
    {"3/4 speed", 2.4, 5.83, 239.16, 3.65, 0.144},      {"1/2 speed", 1.83, 4.73, 182.90, 3.43, 0.142},
};

TEST(ReportedStatisticsTest, RoystonFlagsOnlyImitatedRight) {
  for (const PaperRow& r : kRows) {
    const RoystonConsistency c = CheckReportedRoyston(r.h, r.p, 2);
    EXPECT_EQ(c.consistent, std::string(r.name) != "Imitated right") << r.name;
  }
  // The reference's figures: H = 3.08 allows p = 0.079..0.214.
  const RoystonConsistency c = CheckReportedRoyston(3.08, 0.000062, 2);
  EXPECT_NEAR(c.p_low, 0.0792, 5e-4);
  EXPECT_NEAR(c.p_high, 0.214, 5e-4);
}

TEST(ReportedStatisticsTest, DistanceFlagsOnlyBHumanLeft) {
  for (const PaperRow& r : kRows) {
    const bool fits = DistanceFitsLocation(r.distance_m * 100, r.forward_cm, r.angle_deg);
    EXPECT_EQ(fits, std::string(r.name) != "B-Human left") << r.name;
  }
  EXPECT_NEAR(ImpliedDistance(496.93, 5.62) / 100, 4.99, 0.01);
}

TEST(ReportedStatisticsTest, RejectsBadInput) {
  EXPECT_THROW(CheckReportedRoyston(-1, 0.5, 2), std::invalid_argument);
  EXPECT_THROW(CheckReportedRoyston(1, 1.5, 2), std::invalid_argument);
  EXPECT_THROW(ImpliedDistance(1, 90), std::invalid_argument);
}

}  // namespace
}  // namespace kickbench::stats
