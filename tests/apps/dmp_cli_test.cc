// Command-line tests of `kickbench dmp figures`: the files it writes, the numbers in its JSON
// summary (the paper's Fig. 5 behaviour), and its input errors (exit status 2).
#include <filesystem>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/apps/cli_test_util.h"

namespace kickbench::apps {
namespace {

using testing::CliTest;
using testing::RunResult;
using ::testing::HasSubstr;

class DmpCli : public CliTest {};

TEST_F(DmpCli, FiguresWritesCsvScriptsAndASummary) {
  const std::string out = (dir_ / "figs").string();
  // 35 kernels and 10 ms steps keep the test fast; the defaults are the paper's settings.
  const RunResult r = Run("dmp figures --out '" + out + "' --kernels 35 --overlap 0.15 "
                          "--dt-ms 10 --json");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const auto summary = nlohmann::json::parse(r.out);
  EXPECT_EQ(summary["parameters"]["num_kernels"], 35);
  EXPECT_TRUE(summary["context"].contains("code_version"));
  const std::vector<std::string> names = {
      "fig0_imitation", "fig4a_goal_position", "fig4a_goal_position_path",
      "fig4b_temporal_scaling", "fig5a_goal_velocity_without_A", "fig5b_goal_velocity_with_A"};
  ASSERT_EQ(summary["figures"].size(), names.size());
  const bool gnuplot = r.err.find("not rendered") == std::string::npos;
  for (size_t i = 0; i < names.size(); ++i) {
    const auto& f = summary["figures"][i];
    EXPECT_EQ(f["name"], names[i]);
    EXPECT_TRUE(std::filesystem::exists(out + "/" + names[i] + ".csv")) << names[i];
    EXPECT_TRUE(std::filesystem::exists(out + "/" + names[i] + ".gp")) << names[i];
    EXPECT_EQ(std::filesystem::exists(out + "/" + names[i] + ".png"), gnuplot) << names[i];
  }
  EXPECT_TRUE(std::filesystem::exists(out + "/demonstration.csv"));
  EXPECT_TRUE(std::filesystem::exists(out + "/figures.json"));
  EXPECT_THAT(testing::ReadAll(out + "/fig5b_goal_velocity_with_A.csv"),
              HasSubstr("series,label,t_s,x_mm"));
  // The reproduction ends where the demonstration does.
  const auto& fig0 = summary["figures"][0]["curves"][0];
  EXPECT_NEAR(fig0["end_position_mm"][0].get<double>(), 46.2, 0.5);
  EXPECT_NEAR(fig0["end_velocity_mm_s"][0].get<double>(), 1992.7, 20);
  // Fig. 5b: with A the back-swing grows with the goal velocity and nothing passes the goal;
  // Fig. 5a: without A the foot overshoots the goal at low goal velocities.
  const auto& with_a = summary["figures"][5]["curves"];
  const auto& without_a = summary["figures"][4]["curves"];
  ASSERT_EQ(with_a.size(), 14u);
  for (size_t i = 1; i < with_a.size(); ++i) {
    EXPECT_GT(with_a[i]["back_swing_mm"].get<double>(), with_a[i - 1]["back_swing_mm"].get<double>());
  }
  for (const auto& c : with_a) EXPECT_LT(c["overshoot_mm"].get<double>(), 0.1);
  EXPECT_GT(without_a[0]["overshoot_mm"].get<double>(), 100.0);
}

TEST_F(DmpCli, BadInputIsAOneLineError) {
  const std::string out = "--out '" + (dir_ / "x").string() + "'";
  ExpectInputError("dmp figures " + out + " --kernels 1",
                   {"--kernels", "expected an integer >= 2", "got 1"});
  ExpectInputError("dmp figures " + out + " --overlap 1.5", {"--overlap", "got 1.5"});
  ExpectInputError("dmp figures " + out + " --keyframes /nonexistent/kick.toml",
                   {"/nonexistent/kick.toml", "cannot open file"});
  const std::string bad = Write("bad.toml", "name = \"k\"\nkick_zero_mm = [0, 100]\n");
  ExpectInputError("dmp figures " + out + " --keyframes '" + bad + "'",
                   {"kickbench: " + bad + ":2: key 'kick_zero_mm': expected an array of 3 numbers, got an array "
                    "[ 0, 100 ]\n"});
}

}  // namespace
}  // namespace kickbench::apps
