// Tests of the step-response CSV reader and writer.
#include "robot_model/step_response_io.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace kickbench::robot_model {
namespace {

// A well-formed file with two step responses of `n` samples each.
std::string GoodFile(int n = 10) {
  std::ostringstream s;
  s << "# recorded by a test\n";
  s << "joint,step_id,t_s,command_rad,measured_rad\n";
  for (int id = 0; id < 2; ++id) {
    for (int k = 0; k < n; ++k) {
      s << "LHipPitch," << id << "," << k * 0.01 << "," << (id == 0 ? 0.3 : -0.3) << ","
        << (k < 3 ? 0.0 : 0.01 * (k - 2) * (id == 0 ? 1 : -1)) << "\n";
    }
  }
  return s.str();
}

// The message of the std::invalid_argument that parsing `text` throws ("" if none).
std::string ParseError(const std::string& text) {
  try {
    ParseStepResponses(text, "steps.csv");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

// Replaces the first occurrence of `from` in `text` by `to`.
std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

TEST(StepResponseIo, ParsesAWellFormedFile) {
  const std::vector<StepResponse> r = ParseStepResponses(GoodFile(), "steps.csv");
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].joint, "LHipPitch");
  EXPECT_EQ(r[0].step_id, 0);
  EXPECT_EQ(r[1].step_id, 1);
  EXPECT_EQ(r[0].first_line, 3);
  EXPECT_EQ(r[1].first_line, 13);
  ASSERT_EQ(r[0].t_s.size(), 10u);
  EXPECT_DOUBLE_EQ(r[0].t_s[9], 0.09);
  EXPECT_DOUBLE_EQ(r[1].command_rad[0], -0.3);
  EXPECT_DOUBLE_EQ(r[1].measured_rad[9], -0.07);
}

TEST(StepResponseIo, AcceptsAnyColumnOrderCrLfAndInterleavedRows) {
  const std::string text =
      "measured_rad, t_s ,joint,command_rad,step_id\r\n"
      "0.0,0.0,A,1,0\r\n0.5,0.0,B,1,0\r\n0.1,0.01,A,1,0\r\n0.6,0.01,B,1,0\r\n";
  StepResponseReadOptions options;
  options.min_samples = 2;
  const std::vector<StepResponse> r = ParseStepResponses(text, "x.csv", options);
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].joint, "A");
  EXPECT_EQ(r[1].joint, "B");
  EXPECT_DOUBLE_EQ(r[1].measured_rad[1], 0.6);
  EXPECT_DOUBLE_EQ(r[0].t_s[1], 0.01);
}

TEST(StepResponseIo, WriteThenReadRoundTripsExactly) {
  std::vector<StepResponse> in = ParseStepResponses(GoodFile(12), "steps.csv");
  in[0].measured_rad[5] = std::nextafter(0.1, 1.0);  // needs all 17 digits
  std::ostringstream out;
  const std::vector<std::string> context = {"kickbench test", "seed 1"};
  WriteStepResponses(out, in, context);
  EXPECT_THAT(out.str(), testing::StartsWith("# kickbench test\n# seed 1\njoint,step_id,t_s,"));
  const std::vector<StepResponse> back = ParseStepResponses(out.str(), "round.csv");
  ASSERT_EQ(back.size(), in.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    EXPECT_EQ(back[i].joint, in[i].joint);
    EXPECT_EQ(back[i].step_id, in[i].step_id);
    EXPECT_EQ(back[i].t_s, in[i].t_s);
    EXPECT_EQ(back[i].command_rad, in[i].command_rad);
    EXPECT_EQ(back[i].measured_rad, in[i].measured_rad);
  }
}

TEST(StepResponseIo, MalformedFilesGiveOneLineErrorsNamingFileLineAndProblem) {
  const std::string good = GoodFile();
  struct Case {
    std::string text;
    std::string message;
  };
  const std::vector<Case> cases = {
      {Replace(good, "joint,step_id,t_s,command_rad,measured_rad",
               "joint,step_id,t_s,command_rad"),
       "step responses steps.csv:2: header is missing column 'measured_rad' (expected "
       "joint,step_id,t_s,command_rad,measured_rad)"},
      {Replace(good, "measured_rad", "measured_deg"),
       "step responses steps.csv:2: header: unknown column 'measured_deg' (expected "
       "joint,step_id,t_s,command_rad,measured_rad)"},
      {Replace(good, "t_s,command_rad", "t_s,t_s"),
       "step responses steps.csv:2: header: column 't_s' appears twice"},
      {Replace(good, "LHipPitch,0,0.02,0.3,0", "LHipPitch,0,0.02,0.3,nan"),
       "step responses steps.csv:5: column 'measured_rad': expected a finite number, got 'nan'"},
      {Replace(good, "LHipPitch,0,0.02,0.3,0", "LHipPitch,0,0.02,abc,0"),
       "step responses steps.csv:5: column 'command_rad': expected a number, got 'abc'"},
      {Replace(good, "LHipPitch,0,0.02,0.3,0", "LHipPitch,0,0.02,0.3,"),
       "step responses steps.csv:5: column 'measured_rad': expected a number, got ''"},
      {Replace(good, "LHipPitch,0,0.02,0.3,0", "LHipPitch,0,0.02,0.3"),
       "step responses steps.csv:5: expected 5 fields "
       "(joint,step_id,t_s,command_rad,measured_rad), got 4"},
      {Replace(good, "LHipPitch,0,0.02,", "LHipPitch,0,0.025,"),
       "step responses steps.csv:5: step response LHipPitch/0: expected samples 0.01 s apart "
       "(+-20 %), got 0.025 after 0.01"},
      {Replace(good, "LHipPitch,0,0.02,", "LHipPitch,0,0.01,"),
       "step responses steps.csv:5: step response LHipPitch/0: t_s must increase, got 0.01 "
       "after 0.01"},
      {Replace(good, "LHipPitch,0,0,", "LHipPitch,0,0.5,"),
       "step responses steps.csv:3: step response LHipPitch/0: expected the first sample at "
       "t_s = 0, got 0.5"},
      {Replace(good, "LHipPitch,1,", "LHipPitch,-1,"),
       "step responses steps.csv:13: column 'step_id': expected an integer >= 0, got '-1'"},
      {Replace(good, "LHipPitch,1,", "LHipPitch,1.5,"),
       "step responses steps.csv:13: column 'step_id': expected an integer >= 0, got '1.5'"},
      {Replace(good, "LHipPitch,1,", "L Hip,1,"),
       "step responses steps.csv:13: column 'joint': expected a joint name of letters, digits "
       "and '_', got 'L Hip'"},
      {GoodFile(9),
       "step responses steps.csv:3: step response LHipPitch/0 has 9 samples, expected at "
       "least 10"},
      {"# only a comment\n\n",
       "step responses steps.csv: expected a header row "
       "'joint,step_id,t_s,command_rad,measured_rad', got no data"},
      {"joint,step_id,t_s,command_rad,measured_rad\n",
       "step responses steps.csv: expected at least one step response, got only a header"},
  };
  for (const Case& c : cases) {
    const std::string message = ParseError(c.text);
    EXPECT_EQ(message, c.message);
    EXPECT_EQ(message.find('\n'), std::string::npos);
  }
}

TEST(StepResponseIo, MissingFileIsAnInputError) {
  try {
    ReadStepResponses("/nonexistent/steps.csv");
    FAIL() << "expected an exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "step responses /nonexistent/steps.csv: expected a readable file, could not open it");
  }
}

}  // namespace
}  // namespace kickbench::robot_model
