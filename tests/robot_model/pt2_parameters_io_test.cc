// Tests of the TOML reader and writer of PT2 parameter tables.
#include "robot_model/pt2_parameters_io.h"

#include <sstream>
#include <stdexcept>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace kickbench::robot_model {
namespace {

std::string ParseError(const std::string& text) {
  try {
    ParsePt2Toml(text, "nao.toml");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(Pt2ParametersIo, ReleasedSetRoundTripsExactly) {
  const LegPt2Parameters released = ReleasedLegPt2Parameters();
  Pt2Discretisation disc;
  disc.substeps = 3;
  disc.velocity_limit = VelocityLimit::kPositiveOnly;
  std::ostringstream out;
  const std::vector<std::string> comments = {"kickbench test"};
  WritePt2Toml(out, FromLegPt2Parameters(released, disc), comments);
  const std::string text = out.str();
  EXPECT_THAT(text, testing::StartsWith("# kickbench test\n[pt2]\nperiod_s = 0.01\nsubsteps = 3\n"
                                        "velocity_limit = \"positive_only\"\n\n"
                                        "[pt2.LHipYawPitch]\ntime_constant_s = 0.027061\n"));
  EXPECT_THAT(text, testing::HasSubstr("[pt2.RHipPitch]\ntime_constant_s = 0.019\n"
                                       "damping = 0.884693\nmax_velocity_rad_s = 7.182242\n"
                                       "gain = 1.0\n"));
  const Pt2ParameterSet back = ParsePt2Toml(text, "round.toml");
  EXPECT_EQ(back.discretisation.substeps, 3);
  EXPECT_EQ(back.discretisation.velocity_limit, VelocityLimit::kPositiveOnly);
  EXPECT_EQ(back.discretisation.period_s, 0.01);
  const LegPt2Parameters legs = ToLegPt2Parameters(back, "round.toml");
  for (int j = 0; j < kNumLegJoints; ++j) {
    EXPECT_EQ(legs.joints[j].time_constant_s, released.joints[j].time_constant_s);
    EXPECT_EQ(legs.joints[j].damping, released.joints[j].damping);
    EXPECT_EQ(legs.joints[j].max_velocity_rad_s, released.joints[j].max_velocity_rad_s);
    EXPECT_EQ(legs.joints[j].gain, released.joints[j].gain);
  }
}

TEST(Pt2ParametersIo, ReadsTheTablesOfASidecarAndIgnoresTheRest) {
  const std::string text = R"(
[robot]
name = "nao_v5"
[[sensors]]
kind = "imu"
[pt2.LHipPitch]
time_constant_s = 0.03
damping = 1
max_velocity_rad_s = 6.5
gain = 1.0
)";
  const Pt2ParameterSet set = ParsePt2Toml(text, "sidecar.toml");
  ASSERT_EQ(set.joints.size(), 1u);
  EXPECT_EQ(set.joints.at("LHipPitch").damping, 1.0);  // integers are accepted as numbers
  EXPECT_EQ(set.discretisation.substeps, 1);           // defaults for the scheme
  EXPECT_EQ(set.discretisation.velocity_limit, VelocityLimit::kSymmetric);
  try {
    ToLegPt2Parameters(set, "sidecar.toml");
    FAIL() << "expected an exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "sidecar.toml: expected a table [pt2.LHipYawPitch] (all 12 leg joints), got none");
  }
}

TEST(Pt2ParametersIo, ErrorsNameFileLineKeyAndProblem) {
  const std::string joint =
      "[pt2.LHipRoll]\ntime_constant_s = 0.019\ndamping = 0.9\nmax_velocity_rad_s = 5.2\n"
      "gain = 1.0\n";
  EXPECT_EQ(ParseError("[robot]\nname = \"x\"\n"),
            "nao.toml:1: key 'pt2': expected a [pt2] table with one [pt2.<joint>] table per joint, "
            "got nothing (missing)");
  EXPECT_EQ(ParseError("pt2 = 3\n"),
            "nao.toml:1: key 'pt2': expected a [pt2] table with one [pt2.<joint>] table per joint, "
            "got integer 3");
  EXPECT_EQ(ParseError("[pt2]\nsubsteps = 2\n"),
            "nao.toml:1: key 'pt2': expected at least one [pt2.<joint>] table, got none");
  EXPECT_EQ(ParseError(joint + "colour = 3\n"),
            "nao.toml:6: unknown key 'pt2.LHipRoll.colour' (expected one of damping, gain, "
            "max_velocity_rad_s, time_constant_s)");
  EXPECT_EQ(ParseError("[pt2.LHipRoll]\ntime_constant_s = 0.019\ndamping = 0.9\ngain = 1.0\n"),
            "nao.toml:1: missing key 'pt2.LHipRoll.max_velocity_rad_s'");
  EXPECT_EQ(ParseError("[pt2.LHipRoll]\ntime_constant_s = -0.019\ndamping = 0.9\n"
                       "max_velocity_rad_s = 5.2\ngain = 1.0\n"),
            "nao.toml:2: key 'pt2.LHipRoll.time_constant_s': expected a number > 0, got floating-point "
            "-0.019");
  EXPECT_EQ(ParseError("[pt2.LHipRoll]\ntime_constant_s = 0\n"),
            "nao.toml:2: key 'pt2.LHipRoll.time_constant_s': expected a number > 0, got integer 0");
  EXPECT_EQ(ParseError("[pt2.LHipRoll]\ntime_constant_s = inf\n"),
            "nao.toml:2: key 'pt2.LHipRoll.time_constant_s': expected a finite number, got "
            "floating-point inf");
  EXPECT_EQ(ParseError("[pt2.LHipRoll]\ntime_constant_s = \"fast\"\n"),
            "nao.toml:2: key 'pt2.LHipRoll.time_constant_s': expected a number, got string 'fast'");
  EXPECT_EQ(ParseError("[pt2]\nvelocity_limit = \"both\"\n" + joint),
            "nao.toml:2: key 'pt2.velocity_limit': expected \"symmetric\" or \"positive_only\", got string "
            "'both'");
  EXPECT_EQ(ParseError("[pt2]\nsubsteps = 0\n" + joint),
            "nao.toml:2: key 'pt2.substeps': expected an integer in [1, 10000], got integer 0");
  EXPECT_EQ(ParseError("[pt2]\nperiod_s = -1\n" + joint),
            "nao.toml:2: key 'pt2.period_s': expected a number > 0, got integer -1");
  EXPECT_EQ(ParseError("[pt2]\nsubstep = 2\n" + joint),
            "nao.toml:2: key 'pt2.substep': expected a [pt2.<joint>] table or one of period_s, substeps, "
            "velocity_limit, got integer 2");
  EXPECT_THAT(ParseError("[pt2.LHipRoll\n"), testing::StartsWith("nao.toml:1: invalid TOML: "));
  EXPECT_THROW(ReadPt2Toml("/nonexistent/nao.toml"), std::invalid_argument);
}

}  // namespace
}  // namespace kickbench::robot_model
