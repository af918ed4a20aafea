// A diverged trial in a condition's summary and table (issue 20): counted, described, and kept
// out of the statistics, never dropped.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "engine/results.h"

namespace kickbench::engine {
namespace {

using ::testing::HasSubstr;

TEST(DivergenceSummary, CountedDescribedAndKeptOutOfTheStatistics) {
  KickCondition c;
  c.name = "c";
  std::vector<harness::TrialOutcome> outcomes(4);
  for (int i = 0; i < 4; ++i) {
    outcomes[i].condition = "c";
    outcomes[i].index = i;
    outcomes[i].p_WBallStart = Eigen::Vector2d(0.16, 0.05);
    outcomes[i].p_WBallRest = Eigen::Vector2d(2.0 + 0.1 * i, 0.05 * i);
    outcomes[i].contact_time_s = 1.0;
  }
  outcomes[2].status = harness::TrialStatus::kDiverged;
  outcomes[2].p_WBallRest = Eigen::Vector2d(NAN, NAN);
  outcomes[2].divergence = "t = 0.530 s: joint LKneePitch angle nan (not finite)";
  const nlohmann::json s = SummarizeCondition(c, outcomes);
  EXPECT_EQ(s["kicks"], 3);
  EXPECT_EQ(s["diverged"], 1);
  EXPECT_EQ(s["divergences"][0]["trial"], 2);
  EXPECT_EQ(s["statuses"]["diverged"], 1);
  EXPECT_EQ(s["falls"], 0);
  EXPECT_TRUE(std::isfinite(s["avg_distance_m"].get<double>()));
  const std::string table = ConditionTable({s});
  EXPECT_THAT(table, HasSubstr("c: 1 diverged trial(s), not in the statistics; first: trial 2, t = 0.530 s: joint LKneePitch"));
  // Without divergences the summary has no such keys (earlier files stay byte-identical).
  outcomes[2].status = harness::TrialStatus::kOk;
  outcomes[2].p_WBallRest = Eigen::Vector2d(2.2, 0.1);
  EXPECT_FALSE(SummarizeCondition(c, outcomes).contains("diverged"));
}

}  // namespace
}  // namespace kickbench::engine
