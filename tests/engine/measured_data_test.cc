// Measured data formats (engine/measured_data.h): each kind reads back what its writer wrote,
// and bad files are one-line errors naming the file, the line and the column.
#include "engine/measured_data.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "tests/robot_model/test_util.h"

namespace kickbench::engine {
namespace {

using ::testing::HasSubstr;
using robot_model::testing::DefaultModel;

template <typename F>
std::string Error(F f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    return m;
  }
  return "no error";
}

TEST(MeasuredData, KickOutcomesWithAndWithoutOptionalColumns) {
  const auto short_form = ParseMeasuredKicks("condition,ball_rest_x_m,ball_rest_y_m\na,1.5,0.1\nb,2,-0.2\n", "k.csv");
  ASSERT_EQ(short_form.size(), 2u);
  EXPECT_EQ(short_form[1].condition, "b");
  EXPECT_EQ(short_form[1].p_Rest, Eigen::Vector2d(2, -0.2));
  EXPECT_FALSE(short_form[0].has_fell);
  EXPECT_FALSE(short_form[0].has_start);
  const auto full = ParseMeasuredKicks(
      "condition,ball_rest_x_m,ball_rest_y_m,fell,ball_start_x_m,ball_start_y_m\na,1.5,0.1,true,0.16,0.05\n", "k.csv");
  EXPECT_TRUE(full[0].fell);
  EXPECT_EQ(full[0].p_Start, Eigen::Vector2d(0.16, 0.05));
  const auto back = ParseMeasuredKicks(MeasuredKicksCsv(full), "again.csv");
  EXPECT_EQ(back[0].p_Rest, full[0].p_Rest);
  EXPECT_EQ(back[0].fell, true);

  EXPECT_THAT(Error([] { ParseMeasuredKicks("condition,ball_rest_x_m\na,1\n", "k.csv"); }),
              HasSubstr("k.csv: missing column 'ball_rest_y_m'"));
  EXPECT_THAT(Error([] { ParseMeasuredKicks("condition,ball_rest_x_m,ball_rest_y_m\na,1,x\n", "k.csv"); }),
              HasSubstr("k.csv:2: column 'ball_rest_y_m'"));
  EXPECT_THAT(Error([] { ParseMeasuredKicks("condition,ball_rest_x_m,ball_rest_y_m,fell\na,1,0,maybe\n", "k.csv"); }),
              HasSubstr("k.csv:2: column 'fell': expected 0, 1, false or true, got 'maybe'"));
  EXPECT_THAT(Error([] { ParseMeasuredKicks("condition,ball_rest_x_m,ball_rest_y_m,speed\na,1,0,3\n", "k.csv"); }),
              HasSubstr("k.csv: column 'speed': expected one of condition,"));
  EXPECT_THAT(Error([] { ParseMeasuredKicks("condition,ball_rest_x_m,ball_rest_y_m\n", "k.csv"); }),
              HasSubstr("k.csv: no data rows after the header"));
}

TEST(MeasuredData, JointLogsNameTheirRigJointsAndRate) {
  const std::string text =
      "# rig: standing\n# robot: our NAO 7\n"
      "t_s,cmd_LKneePitch_rad,meas_LKneePitch_rad\n0.00,0.5,0.49\n0.01,0.6,0.5\n0.02,0.6,0.55\n";
  const JointLog log = ParseJointLog(text, "j.csv", DefaultModel());
  EXPECT_EQ(log.rig, Rig::kStanding);
  EXPECT_EQ(log.joints, std::vector<std::string>{"LKneePitch"});
  EXPECT_EQ(log.t.size(), 3);
  EXPECT_EQ(log.cmd(1, 0), 0.6);
  EXPECT_EQ(log.meas(2, 0), 0.55);
  const JointLog back = ParseJointLog(JointLogCsv(log), "again.csv", DefaultModel());
  EXPECT_EQ(back.rig, Rig::kStanding);
  EXPECT_EQ(back.meas, log.meas);

  const auto error = [](const std::string& t) { return Error([&] { ParseJointLog(t, "j.csv", DefaultModel()); }); };
  EXPECT_THAT(error("t_s,cmd_LKnee_rad,meas_LKnee_rad\n0,0,0\n0.01,0,0\n"),
              HasSubstr("j.csv: column 'cmd_LKnee_rad': expected a joint of the model, got 'LKnee'"));
  EXPECT_THAT(error("t_s,cmd_LKneePitch_rad\n0,0\n0.01,0\n"), HasSubstr("meas_LKneePitch_rad"));
  EXPECT_THAT(error("t_s,cmd_LKneePitch_deg,meas_LKneePitch_deg\n0,0,0\n0.01,0,0\n"),
              HasSubstr("expected t_s, cmd_<Joint>_rad or meas_<Joint>_rad"));
  EXPECT_THAT(error("t_s,cmd_LKneePitch_rad,meas_LKneePitch_rad\n0,0,0\n0.02,0,0\n"),
              HasSubstr("j.csv:3: column 't_s': expected rows at the control period 0.01 s, got an interval of 0.02 s"));
  EXPECT_THAT(error("t_s,cmd_LKneePitch_rad,meas_LKneePitch_rad\n0,0,0\n0,0,0\n"),
              HasSubstr("j.csv:3: column 't_s': expected a time after the previous row's"));
  EXPECT_THAT(error("# rig: floating\nt_s,cmd_LKneePitch_rad,meas_LKneePitch_rad\n0,0,0\n0.01,0,0\n"),
              HasSubstr("j.csv:1: comment 'rig': expected suspended or standing, got 'floating'"));
  EXPECT_THAT(error("# rig: standing\nt_s,cmd_LKneePitch_rad,meas_LKneePitch_rad\n0,0,0\n0.01,0,nan\n"),
              HasSubstr("j.csv:4: column 'meas_LKneePitch_rad'"));
}

TEST(MeasuredData, BallTracks) {
  std::string text = "t_s,ball_x_m,ball_y_m\n";
  for (int i = 0; i < 6; ++i) text += std::to_string(i / 30.0) + "," + std::to_string(0.2 + 0.05 * i) + ",0\n";
  const BallTrack track = ParseBallTrack(text, "b.csv");
  EXPECT_EQ(track.t.size(), 6);
  EXPECT_NEAR(track.p(5, 0), 0.45, 1e-9);
  EXPECT_NEAR(ParseBallTrack(BallTrackCsv(track), "again.csv").p(5, 0), 0.45, 1e-4);
  EXPECT_THAT(Error([] { ParseBallTrack("t_s,ball_x_m,ball_y_m\n0,0,0\n", "b.csv"); }),
              HasSubstr("b.csv: expected at least 5 rows, got 1"));
  EXPECT_THAT(Error([] { ParseBallTrack("t_s,ball_x_m\n0,0\n", "b.csv"); }), HasSubstr("missing column 'ball_y_m'"));
}

}  // namespace
}  // namespace kickbench::engine
