// The discrepancy workflow on kick outcomes (engine/discrepancy.h): the expensive path (kicks
// simulated inside the fits, the linear screen, Hotelling's test), kept small here: one
// condition of 8 measured kicks with a hidden rolling deceleration. The joint-log and ball-track
// paths are in tests/battery and tests/apps/discrepancy_cli_test.cc.
#include "engine/discrepancy.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <mutex>
#include <set>
#include <unistd.h>

#include "engine/files.h"
#include "engine/synth.h"
#include "engine/wire.h"
#include "tests/robot_model/test_util.h"

namespace kickbench::engine {
namespace {

namespace fs = std::filesystem;

TEST(Discrepancy, AHiddenRollingDecelerationInKickOutcomesIsFoundAndFitted) {
  const robot_model::RobotModel& model = robot_model::testing::DefaultModel();
  const fs::path dir = fs::temp_directory_path() / ("kickbench_discrepancy_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string suite_text = "[suite]\nname = \"k\"\ntrials = 6\nseed = 1\n"
                                 "[[conditions]]\nname = \"dmp_left\"\nkick = \"dmp\"\nleg = \"left\"\n";
  WriteFileAtomically((dir / "suite.toml").string(), suite_text);
  const Suite suite = LoadSuite((dir / "suite.toml").string());
  const ThreadExecutor executor(0);
  // A carpet that brakes the ball 0.8 m/s^2 instead of the model's 0.3: kicks fall far short.
  const std::vector<MeasuredKick> kicks =
      SynthKicks(model, suite, {{"rolling_deceleration", {0.8}, {}}}, "truth", 91, executor);
  WriteFileAtomically((dir / "kicks.csv").string(), MeasuredKicksCsv(kicks));
  const std::string plan_text = R"([workflow]
candidates = ["rolling_deceleration", "foot_ball_restitution"]
fit_kicks = 3
check_kicks = 6
refine = 2
[[datasets]]
kind = "kicks"
file = "kicks.csv"
suite = "suite.toml"
)";
  const DiscrepancyPlan plan = ParseDiscrepancyPlan(plan_text, "MEASURED.toml", dir.string(), model);
  const DiscrepancyResult r = RunDiscrepancy(model, plan, executor);
  ASSERT_FALSE(r.find.empty());
  EXPECT_EQ(r.find[0].test, "Hotelling two-sample T^2");
  EXPECT_TRUE(r.find[0].rejected) << r.find[0].p_holm;
  EXPECT_GT(r.find[0].gap, 0.5);  // m: the rest locations are far apart
  ASSERT_EQ(r.candidates.size(), 2u);
  // Both candidates can shorten the kick; the deceleration's fit is near the truth.
  for (const CandidateFit& f : r.candidates) {
    EXPECT_FALSE(f.screened_out) << f.effect;
    if (f.effect == "rolling_deceleration") {
      EXPECT_NEAR(f.values[0], 0.8, 0.25);
      EXPECT_LE(f.ci[0][0], f.values[0]);
      EXPECT_GE(f.ci[0][1], f.values[0]);
    }
  }
  EXPECT_NE(r.verdict, Verdict::kNoMissingEffect);
  EXPECT_FALSE(r.overlay.empty());
  EXPECT_GT(r.simulated_kicks, 6);
  fs::remove_all(dir);
}

// An executor that runs no physics: it records what it is asked to run and answers with made-up
// rest points (a kick's length growing with its index), so that the whole workflow runs in a
// moment and every simulated condition it builds can be checked.
class RecordingExecutor : public Executor {
 public:
  struct Asked {
    harness::TrialSpec spec;
    harness::ControllerFactory factory;
  };
  std::vector<harness::TrialOutcome> Run(const robot_model::RobotModel&, const std::vector<harness::TrialSpec>& specs,
                                         const harness::ControllerFactory& factory, const Progress&) const override {
    std::vector<harness::TrialOutcome> out;
    const std::lock_guard<std::mutex> lock(mutex_);
    for (const harness::TrialSpec& s : specs) {
      asked_.push_back({s, factory});
      harness::TrialOutcome o;
      o.condition = s.condition;
      o.index = s.index;
      o.seed = s.seed;
      o.p_WBallStart = s.p_WBall;
      o.p_WBallRest = s.p_WBall + Eigen::Vector2d(2.0 + 0.05 * s.index, 0.01 * s.index);
      out.push_back(o);
    }
    return out;
  }
  std::vector<Asked> asked() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return asked_;
  }

 private:
  mutable std::mutex mutex_;
  mutable std::vector<Asked> asked_;
};

// What an MPI rank runs (DiscrepancyTrialSource): every simulated kick condition of the workflow
// rebuilt from its name alone, with the same trial seed and the same outcome as rank 0's.
TEST(Discrepancy, ARemoteRankRebuildsEverySimulatedKickFromItsName) {
  const robot_model::RobotModel& model = robot_model::testing::DefaultModel();
  const fs::path dir = fs::temp_directory_path() / ("kickbench_discrepancy_src_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  WriteFileAtomically((dir / "suite.toml").string(),
                      "[suite]\nname = \"k\"\ntrials = 4\nseed = 1\n"
                      "[[conditions]]\nname = \"kf_left\"\nkick = \"keyframe\"\nleg = \"left\"\n");
  std::vector<MeasuredKick> kicks(4);
  for (int i = 0; i < 4; ++i) {
    kicks[i].condition = "kf_left";
    kicks[i].p_Rest = Eigen::Vector2d(1.2 + 0.03 * i, 0.05 - 0.02 * i);
  }
  WriteFileAtomically((dir / "kicks.csv").string(), MeasuredKicksCsv(kicks));
  WriteFileAtomically((dir / "MEASURED.toml").string(), R"([workflow]
candidates = ["rolling_deceleration", "field_slope"]
fit_kicks = 2
check_kicks = 3
refine = 2
[[datasets]]
kind = "kicks"
file = "kicks.csv"
suite = "suite.toml"
)");
  const DiscrepancyPlan plan = LoadDiscrepancyPlan((dir / "MEASURED.toml").string(), model);
  const RecordingExecutor executor;
  RunDiscrepancy(model, plan, executor);
  const std::vector<RecordingExecutor::Asked> asked = executor.asked();
  ASSERT_GT(asked.size(), 20u);

  const std::unique_ptr<TrialSource> source =
      DiscrepancyTrialSource(plan, model, robot_model::DefaultSidecarPath());
  EXPECT_EQ(source->Fingerprint(), DiscrepancyTrialSource(plan, model, robot_model::DefaultSidecarPath())->Fingerprint());
  source->Prepare();
  std::set<std::string> names;
  const RecordingExecutor::Asked* with_effect = nullptr;
  for (const RecordingExecutor::Asked& a : asked) {
    names.insert(a.spec.condition);
    const TrialRecipe r = source->Trial(a.spec.condition, a.spec.index);
    EXPECT_EQ(r.spec.condition, a.spec.condition);
    EXPECT_EQ(r.spec.seed, a.spec.seed) << a.spec.condition;
    // The trial seeds are the measured condition's, whatever the overlay (common random numbers).
    const size_t s = a.spec.condition.find("@d0/s");
    ASSERT_NE(s, std::string::npos) << a.spec.condition;
    const uint64_t seed = std::stoull(a.spec.condition.substr(s + 5, a.spec.condition.find('/', s + 5) - s - 5), nullptr, 16);
    EXPECT_EQ(a.spec.seed, harness::TrialSeed(seed, "kf_left", a.spec.index)) << a.spec.condition;
    EXPECT_EQ(r.spec.p_WBall, a.spec.p_WBall);
    EXPECT_EQ(r.spec.world.ball.rolling_deceleration, a.spec.world.ball.rolling_deceleration) << a.spec.condition;
    if (a.spec.condition.find("/rolling_deceleration=") != std::string::npos && a.spec.index == 0) with_effect = &a;
  }
  EXPECT_GT(names.size(), 5u);  // the base model, the screen's probes, the fits' evaluations
  ASSERT_NE(with_effect, nullptr);
  // One of them run for real both ways: the same outcome, bit for bit.
  const TrialRecipe r = source->Trial(with_effect->spec.condition, 0);
  WireWriter here, there;
  EncodeOutcome(harness::RunTrial(model, with_effect->spec, with_effect->factory), &here);
  EncodeOutcome(harness::RunTrial(*r.model, r.spec, r.factory), &there);
  EXPECT_EQ(here.bytes(), there.bytes());
  EXPECT_THROW(source->Trial("kf_left", 0), std::invalid_argument);
  EXPECT_THROW(source->Trial("kf_left@d7/s1", 0), std::invalid_argument);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace kickbench::engine
