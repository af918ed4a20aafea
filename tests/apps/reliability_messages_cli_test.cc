// Regression tests of issue 20's messages: numbers in their shortest form (not 309 digits of
// fixed point), megabyte cells and control characters cut short and escaped, a multi-line
// TOML string on one line, no Ceres logging on stderr, and `run --dry-run --json` as JSON.
#include <string>

#include <nlohmann/json.hpp>

#include "tests/apps/cli_test_util.h"

namespace kickbench::apps {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

class ReliabilityMessages : public testing::CliTest {
 protected:
  // One line, no byte a terminal acts on (ESC, other control characters), and short.
  void ExpectTame(const std::string& args, const std::vector<std::string>& fragments) {
    ExpectInputError(args, fragments);
    const testing::RunResult r = Run(args);
    for (const char c : r.err.substr(0, r.err.size() - 1)) {
      EXPECT_FALSE(static_cast<unsigned char>(c) < 0x20 || c == 0x7f) << args << ": control character in " << r.err;
    }
    EXPECT_LT(r.err.size(), 400u) << args;
  }
};

TEST_F(ReliabilityMessages, NumbersArePrintedInTheirShortestForm) {
  ExpectTame("kick --speed-fraction 1e300", {"--speed-fraction", "got 1e+300"});
  ExpectTame("sim --duration-s 1e300", {"--duration-s", "got 1e+300"});
  ExpectTame("sim --ball-speed-m-s 25.5", {"--ball-speed-m-s", "got 25.5"});
}

TEST_F(ReliabilityMessages, HugeCellsAndControlCharactersAreCutAndEscaped) {
  const std::string huge(1000000, '9');
  ExpectTame("stats royston " + Write("huge.csv", "x1,x2\n1,2\n3,9" + huge + "x\n2,1\n"),
             {"huge.csv:3", "column 'x2'", "'9999", "... (1000002 bytes)"});
  ExpectTame("stats royston " + Write("escape.csv", "x1,x2\n1,2\n3,\x1b[31mred\n2,1\n"),
             {"escape.csv:3", "got '\\x1b[31mred'"});
  ExpectTame("stats royston " + Write("name.csv", "x1,x" + huge + "\n1,2\n3,4\n2,1\n") + " --columns x1,y",
             {"name.csv", "missing column 'y'", "bytes)"});
  ExpectTame("motor fit " + Write("steps.csv", "joint,step_id,t_s,command_rad,measured_rad\nL\x07" + huge + ",0,0,0,0\n"),
             {"steps.csv:2", "column 'joint'", "'L\\x07999", "bytes)"});
  ExpectTame("replay ball " + Write("track.csv", "t_s,ball_x_m,ball_y_m\n0,0,\x1b]0;title\x07\n") + " --out " +
                 (dir_ / "o").string(),
             {"track.csv:2", "\\x1b]0;title\\x07"});
}

TEST_F(ReliabilityMessages, TomlStringsAndKeysWithLineBreaksStayOnOneLine) {
  const std::string tail = "title = \"t\"\ntrials = 2\nseed = 1\n[[conditions]]\nname = \"a\"\nkick = \"dmp\"\nleg = \"left\"\n";
  ExpectTame("run " + Write("multi.toml", "[suite]\nname = \"\"\"a\nb\"\"\"\n" + tail) + " --dry-run",
             {"multi.toml:2", "suite.name", "got string 'a\\nb'"});
  ExpectTame("run " + Write("key.toml", "[suite]\nname = \"s\"\n\"x\\ny\\u001b[2J\" = 1\n" + tail) + " --dry-run",
             {"key.toml:3", "unknown key 'suite.x\\ny\\x1b[2J'"});
  ExpectTame("run " + Write("long.toml", "[suite]\nname = \"" + std::string(100000, 'n') + "\"\n" + tail) + " --dry-run",
             {"long.toml:2", "suite.name", "... (100000 bytes)"});
}

TEST_F(ReliabilityMessages, CeresDoesNotLogOnStderr) {
  // Step responses no model fits (alternating +-1e308): Ceres' solver fails at every start and
  // used to log a screenful through glog; now the one line of the fit's own error.
  std::string steps = "joint,step_id,t_s,command_rad,measured_rad\n";
  for (int i = 0; i < 15; ++i) {
    steps += "LHipPitch,0," + std::to_string(i * 0.01) + ",1e308," + (i % 2 ? "-1e308" : "1e308") + "\n";
  }
  ExpectInputError("motor fit " + Write("steps.csv", steps), {"LHipPitch", "every start diverged"});
  EXPECT_THAT(Run("motor fit " + (dir_ / "steps.csv").string()).err, Not(HasSubstr("InitGoogleLogging")));
}

TEST_F(ReliabilityMessages, DryRunWithJsonPrintsTheplanAsJson) {
  const testing::RunResult r =
      Run("run " + std::string(KICKBENCH_SOURCE_DIR) + "/experiments/variants.toml --dry-run --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json plan = nlohmann::json::parse(r.out);  // throws (fails the test) if not JSON
  EXPECT_EQ(plan["suite"]["name"], "variants");
  EXPECT_EQ(plan["suite"]["trials"], 30);
  ASSERT_EQ(plan["conditions"].size(), 2u);
  EXPECT_EQ(plan["conditions"][1]["name"], "pace_1_25");
  EXPECT_EQ(plan["conditions"][1]["variant"]["engine"]["swing_speed_fraction"], 1.25);
  ASSERT_EQ(plan["comparisons"].size(), 1u);
  EXPECT_EQ(plan["comparisons"][0]["less"], "pace_1_25");
}

}  // namespace
}  // namespace kickbench::apps
