// The effects, replay and synth commands (issue 16): the library is listed, overlays reach the
// run's manifest and a changed overlay restarts a resumed suite, and bad overlays, logs and
// tracks are one-line exit-2 errors with nothing written.
#include <cmath>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "harness/effects.h"
#include "tests/apps/cli_test_util.h"

namespace kickbench::apps {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using testing::ReadAll;
using testing::RunResult;

class EffectsCli : public testing::CliTest {};

TEST_F(EffectsCli, ListShowsEveryEffectOfTheLibrary) {
  const RunResult text = Run("effects list");
  ASSERT_EQ(text.exit_code, 0) << text.err;
  const RunResult json = Run("effects list --json");
  ASSERT_EQ(json.exit_code, 0) << json.err;
  const nlohmann::json j = nlohmann::json::parse(json.out);
  ASSERT_EQ(j.size(), harness::EffectLibrary().size());
  for (const harness::EffectInfo& e : harness::EffectLibrary()) {
    EXPECT_THAT(text.out, HasSubstr("  " + e.name + ": ")) << e.name;
    for (const harness::EffectParamInfo& p : e.params) EXPECT_THAT(text.out, HasSubstr(p.name)) << e.name;
  }
  EXPECT_EQ(j[0]["name"], "command_delay");
  EXPECT_EQ(j[0]["acts_on"], "joints");
  EXPECT_EQ(j[0]["params"][0]["unit"], "cycles");
  const RunResult check = Run("effects check " + Write("fx.toml", "[effects.imu_bias]\nroll_rad = 0.01\n"));
  EXPECT_EQ(check.exit_code, 0) << check.err;
  EXPECT_THAT(check.out, HasSubstr("1 effect, valid"));
}

TEST_F(EffectsCli, BadOverlaysLogsAndTracksWriteNothing) {
  const std::string bad_joint = Write("bad_joint.toml", "[effects.backlash]\nwidth_rad = 0.01\njoints = [\"LKnee\"]\n");
  const std::string bad_value = Write("bad_value.toml", "[effects.ball_mass]\nmass_kg = -1\n");
  const fs::path out = dir_ / "out";
  for (const std::string& command :
       {"kick --trials 1 --effects " + bad_joint + " --out " + out.string(),
        "synth joints --effects " + bad_joint + " --out " + out.string(),
        "synth ball --effects " + bad_value + " --out " + out.string(),
        "sim --duration-s 0.1 --effects " + bad_joint,
        "motor record --effects " + bad_joint + " --motors LKneePitch --out " + out.string(),
        "effects check " + bad_joint}) {
    ExpectInputError(command, {"bad_"});
    EXPECT_FALSE(fs::exists(out)) << command;
  }
  ExpectInputError("effects check " + bad_joint, {"bad_joint.toml: effect 'backlash': key 'joints'", "'LKnee'"});
  ExpectInputError("effects check " + bad_value, {"bad_value.toml:2: key 'effects.ball_mass.mass_kg'"});
  const std::string log = Write("log.csv", "t_s,cmd_LKneePitch_rad,meas_LKneePitch_rad\n0,0,0\n0.01,0,abc\n");
  ExpectInputError("replay joints " + log + " --out " + out.string(), {"log.csv:3: column 'meas_LKneePitch_rad'"});
  const std::string track = Write("track.csv", "t_s,ball_x_m,ball_y_m\n0,0,0\n0.1,0.1,0\n0.05,0.2,0\n0.3,0.3,0\n0.4,0.4,0\n");
  ExpectInputError("replay ball " + track + " --out " + out.string(), {"track.csv:4: column 't_s'"});
  const std::string good_log = Write("good.csv", "t_s,cmd_LKneePitch_rad,meas_LKneePitch_rad\n0,0,0\n0.01,0,0\n");
  ExpectInputError("replay joints " + good_log + " --effects " + bad_joint + " --out " + out.string(), {"bad_joint.toml"});
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(EffectsCli, ReplayOfASynthLogAndTheTruthFile) {
  const std::string fx = Write("fx.toml", "[effects.command_delay]\nextra_cycles = 2\njoints = [\"LKneePitch\"]\n");
  const fs::path log = dir_ / "log.csv", truth = dir_ / "truth.json";
  const RunResult synth = Run("synth joints --joints LKneePitch --heights-deg 5 --effects " + fx + " --seed 2 --out " +
                              log.string() + " --truth " + truth.string());
  ASSERT_EQ(synth.exit_code, 0) << synth.err;
  const std::string data = ReadAll(log);
  EXPECT_EQ(data.rfind("# rig: suspended\nt_s,cmd_LKneePitch_rad,meas_LKneePitch_rad\n", 0), 0u);
  EXPECT_EQ(data.find("delay"), std::string::npos) << "the data must not name the effects";
  EXPECT_EQ(nlohmann::json::parse(ReadAll(truth))["effects"][0]["effect"], "command_delay");
  const auto rms = [&](const std::string& extra) {
    const RunResult replay = Run("replay joints " + log.string() + " --out " + (dir_ / "r").string() + " --json" + extra);
    EXPECT_EQ(replay.exit_code, 0) << replay.err;
    return nlohmann::json::parse(replay.out)["rms_rad"].get<double>();
  };
  // 20 ms late on every 5 deg step: far above the encoders' 0.03 deg; with the delay replayed, at it.
  EXPECT_GT(rms(""), 0.3 * M_PI / 180);
  EXPECT_LT(rms(" --effects " + fx), 0.03 * M_PI / 180);
  EXPECT_TRUE(fs::exists(dir_ / "r" / "replay.csv"));
  EXPECT_TRUE(fs::exists(dir_ / "r" / "residuals.csv"));
}

// The overlay is in the manifest: a resumed run with a changed overlay starts afresh.
TEST_F(EffectsCli, AChangedOverlayRestartsAResumedSuite) {
  const std::string fx = Write("fx.toml", "[effects.ball_mass]\nmass_kg = 0.06\n");
  const std::string suite = Write("suite.toml", "[suite]\nname = \"fx\"\ntrials = 1\nseed = 5\n[defaults]\nleg = \"left\"\n"
                                                "kick = \"dmp\"\neffects = \"fx.toml\"\n[[conditions]]\nname = \"a\"\n"
                                                "[[conditions]]\nname = \"b\"\nkick = \"keyframe\"\n");
  // Start the suite and kill it (SIGKILL) once its first condition is done.
  const std::string out = (dir_ / "out").string();
  const fs::path staging = dir_ / ".out.partial";
  ASSERT_TRUE(RunKilledWhen({"run", suite, "--threads", "1", "--out", out}, staging / "a" / ".complete"))
      << "the run ended before it could be interrupted";
  const nlohmann::json manifest = nlohmann::json::parse(ReadAll(staging / "manifest.json"));
  EXPECT_EQ(manifest["effects"]["a"]["effects"][0]["mass_kg"], 0.06);
  EXPECT_EQ(manifest["effects"]["a"]["file"], fx);

  Write("fx.toml", "[effects.ball_mass]\nmass_kg = 0.07\n");
  const RunResult changed = Run("run " + suite + " --threads 1 --out " + out);
  ASSERT_EQ(changed.exit_code, 0) << changed.err;
  EXPECT_THAT(changed.err, HasSubstr("discarding the unfinished run"));
  EXPECT_THAT(changed.err, ::testing::Not(HasSubstr("done in an earlier run, kept")));
  EXPECT_THAT(ReadAll(dir_ / "out" / "summary.json"), HasSubstr("0.07"));
}

}  // namespace
}  // namespace kickbench::apps
