// Regression tests of issue 20's crashes and broken exit statuses: each now a one-line exit 2.
//   - a TOML key nested 35,000 levels deep (stack overflow in the parser);
//   - an output directory through a file (was exit 3, "internal error");
//   - Welch's test on finite values whose squares overflow (was exit 3, "-nan" degrees of freedom).
#include <string>

#include "tests/apps/cli_test_util.h"

namespace kickbench::apps {
namespace {

class ReliabilityCli : public testing::CliTest {};

TEST_F(ReliabilityCli, DeeplyNestedTomlKeysAreRefusedNotACrash) {
  std::string header = "[a", key = "a";
  for (int i = 0; i < 35000; ++i) {
    header += ".a";
    key += ".a";
  }
  ExpectInputError("run " + Write("header.toml", header + "]\n") + " --dry-run", {"header.toml:1", "nesting deeper"});
  ExpectInputError("run " + Write("key.toml", key + " = 1\n") + " --dry-run", {"key.toml:1", "nesting deeper"});
  std::string arrays = "x = " + std::string(20000, '[') + std::string(20000, ']') + "\n";
  ExpectInputError("run " + Write("arrays.toml", arrays) + " --dry-run", {"arrays.toml:1", "nesting deeper"});
}

TEST_F(ReliabilityCli, AnOutputPathThroughAFileIsAnInputError) {
  const std::string file = Write("plain_file", "x");
  ExpectInputError("dmp figures --out " + file + "/figures", {"plain_file"});
}

TEST_F(ReliabilityCli, WelchOnValuesWhoseSquaresOverflowIsAnInputError) {
  ExpectInputError("stats welch " + Write("x.csv", "v\n1e308\n-1e308\n1e308\n") + " " +
                       Write("y.csv", "v\n2\n2.5\n3\n") + " --column v",
                   {"too large for a variance"});
}

}  // namespace
}  // namespace kickbench::apps

namespace kickbench::apps {
namespace {

// Options that were accepted and should not have been (issue 20): non-finite or absurd ball
// positions, directions and decelerations, and seeds an unsigned option would wrap.
TEST_F(ReliabilityCli, AbsurdOptionValuesAreRefused) {
  ExpectInputError("sim --ball-direction-deg nan", {"--ball-direction-deg", "finite"});
  ExpectInputError("sim --ball-start-m 1e308,0", {"--ball-start-m", "100 m"});
  ExpectInputError("sim --ball-start-m inf,0", {"--ball-start-m", "inf,0"});
  ExpectInputError("sim --ball-deceleration-m-s2 inf", {"--ball-deceleration-m-s2"});
  ExpectInputError("kick --kick dmp --leg left --ball-offset-mm 1e308,0", {"--ball-offset-mm", "500 mm"});
  ExpectInputError("sim --seed -1", {"--seed", "expected a seed in [0, 18446744073709551615], got '-1'"});
  ExpectInputError("kick --kick dmp --leg left --seed 18446744073709551616", {"--seed", "18446744073709551616"});
}

// An option's value is echoed escaped (text/echo.h): a line break or a terminal escape in it
// keeps the error one line and prints nothing a terminal would act on.
TEST_F(ReliabilityCli, OptionValuesAreEchoedEscapedOnOneLine) {
  ExpectInputError("kick --leg \"$(printf 'le\\nft\\033[2J')\"", {"--leg: expected left or right", "got 'le\\nft\\x1b[2J'"});
  ExpectInputError("kick --kick \"$(printf 'dmp\\r')\"", {"--kick: expected keyframe, dmp or kmc", "got 'dmp\\r'"});
  ExpectInputError("sim --ball-start-m \"$(printf '1;\\n2')\"", {"--ball-start-m", "got '1;\\n2'"});
  ExpectInputError("kick --actuation \"$(printf 'dc\\tmotor')\"", {"--actuation", "'dc\\tmotor'"});
}

}  // namespace
}  // namespace kickbench::apps

namespace kickbench::apps {
namespace {

TEST_F(ReliabilityCli, InputsThatWereAcceptedSilentlyAreRefused) {
  ExpectInputError("stats royston " + Write("r.csv", "a,b\n1,2\n2,3\n3,5\n4,4\n5,1\n") + " --columns a,a",
                   {"r.csv", "distinct columns", "'a' twice"});
  ExpectInputError("run " + Write("s.toml", "[suite]\nname = \"s\"\ntrials = 2\nseed = 1\n[[conditions]]\nname = \"a\"\n"
                                            "kick = \"dmp\"\nleg = \"left\"\n[[comparisons]]\nless = \"a\"\ngreater = \"a\"\n") +
                       " --dry-run",
                   {"s.toml", "comparisons[0].greater", "another condition than less"});
  ExpectInputError("run " + Write("ok.toml", "[suite]\nname = \"s\"\ntrials = 2\nseed = 1\n[[conditions]]\nname = \"a\"\n"
                                             "kick = \"dmp\"\nleg = \"left\"\n") +
                       " --dry-run --robot " + (dir_ / "missing.toml").string(),
                   {"missing.toml"});
}

}  // namespace
}  // namespace kickbench::apps
