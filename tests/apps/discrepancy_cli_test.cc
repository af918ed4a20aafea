// `kickbench discrepancy` (issue 17): bad plans are one-line exit-2 errors naming the file and
// key, nothing written; a small joint-log plan runs through the four steps and writes the report,
// the JSON and an overlay that `effects check` accepts.
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "tests/apps/cli_test_util.h"

namespace kickbench::apps {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using testing::ReadAll;
using testing::RunResult;

class DiscrepancyCli : public testing::CliTest {};

TEST_F(DiscrepancyCli, BadPlansAreOneLineErrorsAndWriteNothing) {
  const std::string out = (dir_ / "out").string();
  ExpectInputError("discrepancy " + (dir_ / "missing.toml").string() + " --out " + out, {"missing.toml"});
  const std::string unknown_kind = Write("a.toml", "[[datasets]]\nkind = \"video\"\nfile = \"x.csv\"\n");
  ExpectInputError("discrepancy " + unknown_kind + " --out " + out, {"a.toml", "datasets[0].kind", "video"});
  const std::string no_file = Write("b.toml", "[[datasets]]\nkind = \"joints\"\nfile = \"nope.csv\"\n");
  ExpectInputError("discrepancy " + no_file + " --out " + out, {"nope.csv"});
  Write("t.csv", "t_s,ball_x_m,ball_y_m\n0,0.2,0\n0.1,0.4,0\n0.2,0.6,0\n0.3,0.8,0\n0.4,1.0,0\n0.5,1.2,0\n");
  const std::string only_holdout = Write("c.toml", "[[datasets]]\nkind = \"ball\"\nfile = \"t.csv\"\nrole = \"holdout\"\n");
  ExpectInputError("discrepancy " + only_holdout + " --out " + out, {"c.toml", "datasets", "fit"});
  const std::string bad_candidate =
      Write("d.toml", "[workflow]\ncandidates = [\"gremlins\"]\n[[datasets]]\nkind = \"ball\"\nfile = \"t.csv\"\n");
  ExpectInputError("discrepancy " + bad_candidate + " --out " + out, {"d.toml", "workflow.candidates", "gremlins"});
  const std::string suite_for_log =
      Write("e.toml", "[[datasets]]\nkind = \"ball\"\nfile = \"t.csv\"\nsuite = \"s.toml\"\n");
  ExpectInputError("discrepancy " + suite_for_log + " --out " + out, {"e.toml", "suite", "no suite"});
  // Kicks are simulated on the plan's robot: a suite on the mirror-symmetric copy is refused.
  Write("kicks.csv", "condition,ball_rest_x_m,ball_rest_y_m\nleft,2.1,0.1\nleft,2.3,0.0\n");
  Write("mirror.toml", "[suite]\nname = \"m\"\ntrials = 2\nseed = 1\nmirror_symmetric_robot = true\n"
                       "[[conditions]]\nname = \"left\"\nkick = \"dmp\"\nleg = \"left\"\n");
  const std::string mirror_suite =
      Write("f.toml", "[[datasets]]\nkind = \"kicks\"\nfile = \"kicks.csv\"\nsuite = \"mirror.toml\"\n");
  ExpectInputError("discrepancy " + mirror_suite + " --out " + out, {"f.toml", "suite", "mirror_symmetric_robot"});
  EXPECT_FALSE(fs::exists(out));
}

// A joint log with a hidden command lag: found, named, added, shown to shrink on a held-out log.
TEST_F(DiscrepancyCli, AHiddenCommandLagIsFoundNamedAddedAndShrinks) {
  const std::string fx = Write("fx.toml", "[effects.command_lag]\ntime_constant_s = 0.02\n");
  for (const auto& [name, seed, heights] : {std::tuple{"fit.csv", "3", "5,10"}, std::tuple{"hold.csv", "4", "7"}}) {
    const RunResult s = Run(std::string("synth joints --joints LKneePitch --out ") + (dir_ / name).string() +
                            " --effects " + fx + " --seed " + seed + " --heights-deg " + heights);
    ASSERT_EQ(s.exit_code, 0) << s.err;
  }
  const std::string plan = Write("MEASURED.toml", R"([workflow]
null_samples = 10
candidates = ["command_delay", "command_lag", "velocity_limit"]
[[datasets]]
kind = "joints"
file = "fit.csv"
[[datasets]]
kind = "joints"
file = "hold.csv"
role = "holdout"
)");
  const std::string out = (dir_ / "out").string();
  const RunResult r = Run("discrepancy " + plan + " --out " + out + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* step : {"1. find:", "2. name: named command_lag", "3. add: overlay.toml with command_lag", "4. show: hold"}) {
    EXPECT_THAT(r.out, HasSubstr(step));
  }
  const nlohmann::json j = nlohmann::json::parse(ReadAll(fs::path(out) / "discrepancy.json"));
  EXPECT_EQ(j["verdict"], "named");
  EXPECT_EQ(j["named"], "command_lag");
  const double tau = j["overlay"][0]["time_constant_s"].get<double>();
  EXPECT_NEAR(tau, 0.02, 0.002);
  EXPECT_GT(j["shrink"][0]["shrink"].get<double>(), 0.5);
  EXPECT_TRUE(fs::exists(fs::path(out) / "report.md"));
  const RunResult check = Run("effects check " + out + "/overlay.toml");
  EXPECT_EQ(check.exit_code, 0) << check.err;
}

}  // namespace
}  // namespace kickbench::apps
