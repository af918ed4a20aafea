// Command-line tests of `kickbench motor fit`: the built binary is run on generated step
// responses (table, JSON, the TOML it writes) and on malformed input (exit status 2).
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "robot_model/motor_identification.h"
#include "tests/apps/cli_test_util.h"
#include "robot_model/pt2_parameters_io.h"
#include "robot_model/step_response_io.h"

namespace kickbench::apps {
namespace {

namespace fs = std::filesystem;
namespace rm = kickbench::robot_model;
using ::testing::HasSubstr;

using testing::ReadAll;
using testing::RunResult;

class MotorCli : public testing::CliTest {
 protected:
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }

  // Noise-free step responses of two joints with known parameters.
  std::string WriteSteps(const std::string& name) {
    std::vector<rm::StepResponse> responses;
    const std::vector<double> heights = {0.1, 0.4, 0.8, -0.1, -0.4, -0.8};
    int id = 0;
    for (const double h : heights) {
      responses.push_back(
          rm::SimulatePt2StepResponse(kHipPitch, {}, "LHipPitch", id++, 0.2, 0.2 + h, 30, 3));
      responses.push_back(
          rm::SimulatePt2StepResponse(kKnee, {}, "LKneePitch", id++, 1.0, 1.0 + h, 30, 3));
    }
    rm::WriteStepResponsesFile(Path(name), responses);
    return Path(name);
  }

  const rm::Pt2Parameters kHipPitch{0.03125, 0.637515, 6.601306, 1.0};
  const rm::Pt2Parameters kKnee{0.020888, 0.785481, 7.251227, 1.0};
};

TEST_F(MotorCli, FitPrintsATableAndWritesTheSidecarTables) {
  const std::string steps = WriteSteps("steps.csv");
  const std::string toml = Path("fit.toml");
  const RunResult r = Run("motor fit '" + steps + "' --out '" + toml + "'");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_THAT(r.out, HasSubstr("12 step responses, 2 joint(s)"));
  EXPECT_THAT(r.out, HasSubstr("LHipPitch"));
  EXPECT_THAT(r.out, HasSubstr("31.2500 +- "));
  const rm::Pt2ParameterSet set = rm::ReadPt2Toml(toml);
  ASSERT_EQ(set.joints.size(), 2u);
  EXPECT_NEAR(set.joints.at("LHipPitch").time_constant_s, kHipPitch.time_constant_s, 1e-9);
  EXPECT_NEAR(set.joints.at("LKneePitch").max_velocity_rad_s, kKnee.max_velocity_rad_s, 1e-7);
  EXPECT_EQ(set.joints.at("LKneePitch").gain, 1.0);
  EXPECT_THAT(ReadAll(toml), HasSubstr("# kickbench motor fit"));
}

TEST_F(MotorCli, FitJsonHasParametersUncertaintiesAndContext) {
  const std::string steps = WriteSteps("steps.csv");
  const RunResult r = Run("motor fit '" + steps + "' --json --substeps 1 --skip 3 --decay 0.85");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const nlohmann::json doc = nlohmann::json::parse(r.out);
  EXPECT_EQ(doc["context"]["program"], "kickbench motor fit");
  EXPECT_EQ(doc["model"]["velocity_limit"], "symmetric");
  ASSERT_EQ(doc["joints"].size(), 2u);
  const nlohmann::json& hip = doc["joints"][0];
  EXPECT_EQ(hip["joint"], "LHipPitch");
  EXPECT_NEAR(hip["damping"].get<double>(), kHipPitch.damping, 1e-8);
  EXPECT_TRUE(hip["velocity_limit_active"].get<bool>());
  EXPECT_TRUE(hip["time_constant_s_sd"].is_number());
  EXPECT_EQ(hip["covariance"].size(), 4u);
}

TEST_F(MotorCli, MalformedInputExitsWithStatusTwoAndOneLine) {
  const std::string good = ReadAll(WriteSteps("steps.csv"));
  ExpectInputError("motor fit '" + Write("missing.csv", "joint,step_id,t_s,command_rad\nA,0,0,1\n") +
                       "'",
                   {"missing.csv:1", "missing column 'measured_rad'"});
  std::string with_nan = good;
  with_nan.replace(with_nan.find("\nLHipPitch,0,0.01,"), 1, "\nLHipPitch,0,0.01,0.3,nan\n#");
  ExpectInputError("motor fit '" + Write("nan.csv", with_nan) + "'",
                   {"nan.csv:3", "column 'measured_rad'", "finite", "'nan'"});
  ExpectInputError("motor fit '" + Path("absent.csv") + "'", {"absent.csv", "could not open"});
  const std::string steps = Path("steps.csv");
  ExpectInputError("motor fit '" + steps + "' --decay 1.5", {"--decay", "(0, 1]", "1.5"});
  ExpectInputError("motor fit '" + steps + "' --velocity-limit both",
                   {"--velocity-limit", "'both'"});
  ExpectInputError("motor fit '" + steps + "' --skip 40", {"LHipPitch/0", "at least 43"});
  ExpectInputError("motor", {});
}

}  // namespace
}  // namespace kickbench::apps
