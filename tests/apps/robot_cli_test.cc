// The `robot info` and `sim` commands, run through the real binary.
#include <nlohmann/json.hpp>

#include "tests/apps/cli_test_util.h"

namespace kickbench::apps {
namespace {

using RobotCli = testing::CliTest;

TEST_F(RobotCli, ZeroPoseFigures) {
  const testing::RunResult r = Run("robot info --pose zero --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["total_mass_kg"].get<double>(), 5.305, 0.001 * 5.305);
  EXPECT_NEAR(j["com_in_torso_m"][0].get<double>(), 0.0212, 0.0005);
  EXPECT_NEAR(j["com_in_torso_m"][1].get<double>(), 0.0, 0.0005);
  EXPECT_NEAR(j["com_in_torso_m"][2].get<double>(), -0.0356, 0.0005);
  int soles = 0;
  for (const auto& f : j["frames"]) {
    if (f["name"] == "LSole" || f["name"] == "RSole") {
      // Foot height 45.19 mm (Aldebaran's documentation): soles 333.09 mm below the torso.
      EXPECT_NEAR(f["origin_in_torso_m"][2].get<double>(), -0.33309, 1e-9);
      ++soles;
    }
  }
  EXPECT_EQ(soles, 2);
  EXPECT_EQ(j["joints"].size(), 26u);
  EXPECT_EQ(j["links"].size(), 27u);
}

TEST_F(RobotCli, BadInputIsOneLineAndStatus2) {
  ExpectInputError("robot info --pose sit", {"no pose named 'sit'"});
  ExpectInputError("robot info --robot /nonexistent.toml", {"/nonexistent.toml", "cannot open"});
  ExpectInputError("sim --duration-s -1", {"--duration-s", "got -1"});
  ExpectInputError("sim --ball-start-m 1", {"--ball-start-m", "'1'"});
  ExpectInputError("nosuchcommand", {"nosuchcommand"});
}

TEST_F(RobotCli, SimStandsAndRollsTheBallAndWritesATrace) {
  const std::string trace = (dir_ / "trace.csv").string();
  const testing::RunResult r =
      Run("sim --duration-s 2 --ball-speed-m-s 1 --ball-direction-deg 45 --json --trace '" + trace + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j["fell"].get<bool>());
  EXPECT_NEAR(j["ball_deceleration_m_s2"].get<double>(), 0.3, 0.006);
  EXPECT_NEAR(j["ball_distance_m"].get<double>(), 1.0 * 2 - 0.15 * 4, 0.03);
  const std::string csv = testing::ReadAll(trace);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 202);  // header + 201 cycles
  EXPECT_EQ(csv.rfind("t_s,torso_x_m", 0), 0u);
}

}  // namespace
}  // namespace kickbench::apps
