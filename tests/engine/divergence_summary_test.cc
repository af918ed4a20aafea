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

// One kick (`kick --trials 1`) has a distance but no spread: the summary carries no mean, SD
// or interval, and the table shows '-' where it printed an interval of (0.00, 0.00) (issue 20).
TEST(OneKickSummary, HasNoStatisticAndTheTableSaysSo) {
  KickCondition c;
  c.name = "one";
  std::vector<harness::TrialOutcome> outcomes(1);
  outcomes[0].condition = "one";
  outcomes[0].p_WBallStart = Eigen::Vector2d(0.16, 0.05);
  outcomes[0].p_WBallRest = Eigen::Vector2d(2.84, 0.10);
  outcomes[0].contact_time_s = 1.0;
  const nlohmann::json s = SummarizeCondition(c, outcomes);
  EXPECT_EQ(s["kicks"], 1);
  for (const char* key : {"avg_distance_m", "avg_angular_deviation_deg", "avg_ball_location_cm", "royston_h"}) {
    EXPECT_TRUE(!s.contains(key) || s[key].is_null()) << key << ": " << s[key];
  }
  const std::string table = ConditionTable({s});
  EXPECT_THAT(table, HasSubstr("one                  1     0         -         - (      -,       -)        -         -      -"));
  EXPECT_THAT(table, ::testing::Not(HasSubstr("0.00")));
}

}  // namespace
}  // namespace kickbench::engine
