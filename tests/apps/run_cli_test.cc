// `kickbench run SUITE.toml`: suite validation (one-line errors, nothing written), the
// paper's suites, identical trials to `kickbench kick`, and an interrupted run that resumes
// to byte-identical results.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <thread>

#include <nlohmann/json.hpp>

#include "stats/csv_table.h"
#include "stats/welch.h"
#include "tests/apps/cli_test_util.h"

extern char** environ;

namespace kickbench::apps {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using testing::ReadAll;
using testing::RunResult;

const char* kSuiteHead = R"([suite]
name = "small"
trials = 2
seed = 5
)";

// Two conditions of two kicks; the first carries the paper's two inconsistent reference
// values, the second is compared with the first.
const char* kSmallSuite = R"([suite]
name = "small"
trials = 2
seed = 5

[defaults]
leg = "left"

[[conditions]]
name = "first"
kick = "keyframe"
reference = { avg_distance_m = 5.3, avg_angular_deviation_deg = 5.62, avg_ball_location_cm = [-2.53, 496.93], royston_h = 3.08, royston_p = 0.000062 }

[[conditions]]
name = "second"
kick = "keyframe"
leg = "right"

[[comparisons]]
less = "second"
greater = "first"
)";

class RunCliTest : public testing::CliTest {
 protected:
  // The directories a run into `out` may create: none may exist after a rejected suite.
  void ExpectNothingWritten(const fs::path& out) {
    EXPECT_FALSE(fs::exists(out)) << out;
    EXPECT_FALSE(fs::exists(out.parent_path() / ("." + out.filename().string() + ".partial"))) << out;
  }
};

TEST_F(RunCliTest, RejectsBadSuitesWithOneLineAndWritesNothing) {
  struct Case {
    std::string text;
    std::vector<std::string> fragments;  // file, key, expected, received
  };
  const std::string condition = "[[conditions]]\nname = \"a\"\nkick = \"dmp\"\nleg = \"left\"\n";
  const std::vector<Case> cases = {
      {std::string(kSuiteHead) + "speed = 2\n" + condition,
       {"unknown key 'suite.speed'", "expected one of mirror_symmetric_robot, name, reference, seed, title, trials"}},
      {std::string(kSuiteHead) + condition + "[[conditions]]\nname = \"b\"\nkick = \"dmp\"\nleg = \"left\"\nmirror_of = \"a\"\n",
       {"key 'conditions[1].mirror_of'", "expected the name of an earlier condition of the other leg", "got string 'a'"}},
      {std::string(kSuiteHead) + condition + "[[conditions]]\nname = \"b\"\nkick = \"dmp\"\nleg = \"right\"\nmirror_of = \"c\"\n",
       {"key 'conditions[1].mirror_of'", "got string 'c'"}},
      {"[suite]\nname = \"small\"\ntrials = \"30\"\nseed = 5\n" + condition,
       {":3: key 'suite.trials'", "expected an integer in [1, 100000]", "got string '30'"}},
      {"[suite]\nname = \"small\"\ntrials = -3\nseed = 5\n" + condition,
       {":3: key 'suite.trials'", "expected an integer in [1, 100000]", "got integer -3"}},
      {std::string(kSuiteHead) + "[[conditions]]\nname = \"a\"\nkick = \"side\"\nleg = \"left\"\n",
       {"key 'conditions[0].kick'", "expected \"keyframe\", \"dmp\" or \"kmc\"", "got string 'side'"}},
      {std::string(kSuiteHead) + condition + "[conditions.perturbations]\nball_placement_mm = { gaussian = { sd = -1 } }\n",
       {"key 'conditions[0].perturbations.ball_placement_mm.gaussian.sd'", "expected a number >= 0", "got integer -1"}},
      {std::string(kSuiteHead) + "[[conditions]]\nname = \"a\"\nkick = \"dmp\"\n",
       {"key 'conditions[0].leg'", "expected \"left\" or \"right\"", "got nothing (missing)"}},
      {std::string(kSuiteHead), {"missing key 'conditions'"}},
      {std::string(kSuiteHead) + condition + "[conditions.engine]\nswing_pace = 1.2\n",
       {"unknown key 'conditions[0].engine.swing_pace'", "expected one of back_swing_duration_s", "swing_speed_fraction"}},
      {std::string(kSuiteHead) + condition + "[conditions.engine]\nzmp_feedback = 1\n",
       {"key 'conditions[0].engine.zmp_feedback'", "expected true or false", "got integer 1"}},
      {std::string(kSuiteHead) + condition + "[conditions.world]\nphysics_step_ms = 0.3\n",
       {"key 'conditions[0].world.physics_step_ms'", "dividing the 10 ms control period"}},
      {std::string(kSuiteHead) + condition + "keyframe_file = \"no_such_kick.toml\"\n",
       {"key 'conditions[0].keyframe_file'", "expected a readable file"}},
  };
  for (size_t i = 0; i < cases.size(); ++i) {
    const std::string suite = Write("bad" + std::to_string(i) + ".toml", cases[i].text);
    const fs::path out = dir_ / ("out" + std::to_string(i));
    std::vector<std::string> fragments = cases[i].fragments;
    fragments.push_back(suite);  // the file is named
    ExpectInputError("run '" + suite + "' --out '" + out.string() + "'", fragments);
    ExpectNothingWritten(out);
  }
}

TEST_F(RunCliTest, ThePapersSuitesAreValid) {
  for (const char* name : {"table3", "table4"}) {
    const RunResult r = Run(std::string("run " KICKBENCH_SOURCE_DIR "/experiments/") + name + ".toml --dry-run");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_THAT(r.out, HasSubstr(std::string("suite ") + name));
    EXPECT_THAT(r.out, HasSubstr("30 kicks per condition, seed 1"));
  }
  const RunResult v = Run("run " KICKBENCH_SOURCE_DIR "/experiments/variants.toml --dry-run");
  EXPECT_EQ(v.exit_code, 0) << v.err;
  EXPECT_THAT(v.out, HasSubstr("\"engine\":{\"swing_speed_fraction\":1.25}"));
  const RunResult r = Run("run " KICKBENCH_SOURCE_DIR "/experiments/symmetry.toml --dry-run");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("on the mirror-symmetric robot"));
  EXPECT_THAT(r.out, HasSubstr("the mirror image of dmp_left's trials"));
}

// The world options of `kick` are checked before anything runs: one line, exit 2, no output.
TEST_F(RunCliTest, KickRejectsBadWorldOptions) {
  for (const std::string& option : {std::string("--physics-step-ms 0.3"), std::string("--physics-step-ms 0"),
                                    std::string("--solver-iterations 0"), std::string("--actuation servo"),
                                    std::string("--solver lemke"), std::string("--ball-contact soft"),
                                    std::string("--threads 65537"), std::string("--threads -1"),
                                    std::string("--engine swing_pace=1"), std::string("--engine zmp_feedback=2"),
                                    std::string("--keyframe-file /no/such/kick.toml")}) {
    const fs::path out = dir_ / "bad_world";
    const RunResult r = Run("kick --trials 1 " + option + " --out '" + out.string() + "'");
    EXPECT_EQ(r.exit_code, 2) << option;
    EXPECT_THAT(r.err, HasSubstr("option --" + option.substr(2, option.find(' ') - 2))) << option;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(out)) << option;
  }
}

// A suite that states the built-in perturbations runs exactly the trials of `kickbench kick`.
TEST_F(RunCliTest, MatchesTheKickCommand) {
  const std::string suite = Write("one.toml", std::string(kSuiteHead) + R"(
[defaults.perturbations]
ball_placement_mm = { gaussian = { sd = 5.0 } }
ball_perception_mm = { gaussian = { sd = 5.0 } }
initial_joint_deg = { gaussian = { sd = 0.5 } }
actuator_gain = { gaussian = { sd = 0.05 } }
actuator_torque = { gaussian = { sd = 0.05 } }
rolling_deceleration = { gaussian = { sd = 0.10 } }
worn_joint_probability = 0.0
sensor_noise = true
[[conditions]]
name = "keyframe_left"
kick = "keyframe"
leg = "left"
)");
  ASSERT_EQ(Run("run '" + suite + "' --threads 2 --out '" + (dir_ / "suite").string() + "'").exit_code, 0);
  ASSERT_EQ(Run("kick --kick keyframe --leg left --trials 2 --seed 5 --threads 2 --out '" +
                (dir_ / "kick").string() + "'").exit_code, 0);
  const std::string a = ReadAll(dir_ / "suite" / "trials.csv");
  EXPECT_EQ(a.find("keyframe_left,0,"), a.find('\n') + 1);
  EXPECT_EQ(a, ReadAll(dir_ / "kick" / "trials.csv"));
}

TEST_F(RunCliTest, InterruptedRunResumesToIdenticalResults) {
  const std::string suite = Write("small.toml", kSmallSuite);
  const fs::path whole = dir_ / "whole", resumed = dir_ / "resumed";
  const RunResult first = Run("run '" + suite + "' --threads 2 --out '" + whole.string() + "'");
  ASSERT_EQ(first.exit_code, 0) << first.err;

  // Start the same suite, kill it (SIGKILL: no cleanup) once its first condition is done.
  const std::string out = resumed.string();
  const fs::path staging = dir_ / ".resumed.partial";
  ASSERT_TRUE(RunKilledWhen({"run", suite, "--threads", "2", "--out", out}, staging / "first" / ".complete"))
      << "the run ended before it could be interrupted";
  EXPECT_FALSE(fs::exists(resumed)) << "an unfinished run must not look complete";
  ASSERT_TRUE(fs::exists(staging / "first" / "trials.csv"));

  const RunResult again = Run("run '" + suite + "' --threads 1 --out '" + out + "'");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_THAT(again.err, HasSubstr("first: done in an earlier run, kept"));
  EXPECT_FALSE(fs::exists(staging));
  for (const fs::path& f : {fs::path("trials.csv"), fs::path("table.md"), fs::path("first/trials.csv"),
                           fs::path("second/trials.csv")}) {
    const std::string a = ReadAll(whole / f);
    EXPECT_FALSE(a.empty()) << f;
    EXPECT_EQ(a, ReadAll(resumed / f)) << f;
  }
  EXPECT_FALSE(fs::exists(resumed / "first" / ".complete"));

  // What the suite's files say: both conditions, the reference's two inconsistencies, the
  // comparison.
  const std::string table = ReadAll(whole / "table.md");
  EXPECT_THAT(table, HasSubstr("does not fit its own average location"));
  EXPECT_THAT(table, HasSubstr("cannot both hold"));
  EXPECT_THAT(table, HasSubstr("mean distance: second < first"));
  EXPECT_THAT(table, HasSubstr("![second](second/rest_positions.png)"));
  EXPECT_TRUE(fs::exists(whole / "second" / "rest_positions.png"));
  const auto summary = nlohmann::json::parse(ReadAll(whole / "summary.json"));
  EXPECT_EQ(summary["conditions"].size(), 2u);
  EXPECT_EQ(summary["context"]["suite"]["name"], "small");
  ASSERT_EQ(summary["comparisons"].size(), 1u);
  // The comparison is the one-sided Welch test of the two conditions' distances in trials.csv.
  const stats::CsvTable trials = stats::CsvTable::Parse(ReadAll(whole / "trials.csv"), "trials.csv");
  const Eigen::VectorXd d = trials.NumericColumn("distance_m");
  const int condition = trials.ColumnIndex("condition");
  std::vector<double> d_first, d_second;
  for (int i = 0; i < d.size(); ++i) (trials.Cell(i, condition) == "first" ? d_first : d_second).push_back(d[i]);
  const stats::WelchResult w = stats::WelchTTest(Eigen::Map<Eigen::VectorXd>(d_second.data(), d_second.size()),
                                                 Eigen::Map<Eigen::VectorXd>(d_first.data(), d_first.size()),
                                                 stats::Alternative::kLess);
  EXPECT_NEAR(summary["comparisons"][0]["t"].get<double>(), w.t, 1e-4 * std::abs(w.t) + 1e-6);
  EXPECT_NEAR(summary["comparisons"][0]["p_value"].get<double>(), w.p_value, 1e-4 * w.p_value + 1e-12);
}

// Left-overs of a run of another suite (or binary) are discarded, not mixed in.
TEST_F(RunCliTest, ChangedSuiteStartsAfresh) {
  const std::string suite = Write("one.toml", std::string(kSuiteHead).replace(
      std::string(kSuiteHead).find("trials = 2"), 10, "trials = 1") +
      "[[conditions]]\nname = \"a\"\nkick = \"keyframe\"\nleg = \"left\"\n");
  const fs::path staging = dir_ / ".out.partial";
  fs::create_directories(staging / "a");
  Write(".out.partial/manifest.json", "{\"suite_hash\": \"0000000000000000\"}\n");
  Write(".out.partial/a/trials.csv", "stale\n");
  Write(".out.partial/a/.complete", "");
  const RunResult r = Run("run '" + suite + "' --out '" + (dir_ / "out").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("discarding the unfinished run"));
  EXPECT_THAT(ReadAll(dir_ / "out" / "trials.csv"), HasSubstr("a,0,"));
  EXPECT_THAT(ReadAll(dir_ / "out" / "a" / "trials.csv"), ::testing::Not(HasSubstr("stale")));
}

}  // namespace
}  // namespace kickbench::apps
