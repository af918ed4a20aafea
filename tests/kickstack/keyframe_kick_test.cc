// Tests of kickstack/keyframe_kick.h and kickstack/bezier.h: the shipped reference kick has the
// demonstrated kick's character, the curves are C1, malformed files give one-line errors.
#include "kickstack/keyframe_kick.h"

#include <unistd.h>

#include <cmath>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

namespace kickbench::kickstack {
namespace {

TEST(BezierTest, DerivativesMatchFiniteDifferences) {
  CubicBezier b;
  b.p = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 2, 0), Eigen::Vector3d(2, -1, 1),
         Eigen::Vector3d(3, 0, 2)};
  b.duration_s = 0.4;
  const double h = 1e-5;
  for (double t : {0.01, 0.1, 0.2, 0.33, 0.39}) {
    const CurvePoint c = b.Evaluate(t), lo = b.Evaluate(t - h), hi = b.Evaluate(t + h);
    EXPECT_LT((c.velocity - (hi.position - lo.position) / (2 * h)).norm(), 1e-6);
    EXPECT_LT((c.acceleration - (hi.velocity - lo.velocity) / (2 * h)).norm(), 1e-4);
  }
  EXPECT_LT((b.Evaluate(0).position - b.p[0]).norm(), 1e-15);
  EXPECT_LT((b.Evaluate(0.4).position - b.p[3]).norm(), 1e-15);
}

TEST(BezierTest, ChainIsContinuousInPositionAndVelocity) {
  const Eigen::Vector3d v0(0.5, 0, -0.2);
  const BezierChain chain(Eigen::Vector3d::Zero(), v0,
                          {{0.3, Eigen::Vector3d(0.1, 0, 0), Eigen::Vector3d(0.2, 0.1, 0)},
                           {0.1, Eigen::Vector3d(0.0, 0.3, 0.1), Eigen::Vector3d(-0.1, 0.2, 0.1)},
                           {0.5, Eigen::Vector3d(0.4, 0, 0), Eigen::Vector3d(0.5, 0, 0)}});
  EXPECT_NEAR(chain.duration_s(), 0.9, 1e-15);
  EXPECT_LT((chain.Evaluate(0).velocity - v0).norm(), 1e-12);
  for (int i = 1; i < 3; ++i) {
    const double t = chain.segment_start_s(i);
    const CurvePoint a = chain.Evaluate(t - 1e-12), b = chain.Evaluate(t + 1e-12);
    EXPECT_LT((a.position - b.position).norm(), 1e-9) << "join " << i;
    EXPECT_LT((a.velocity - b.velocity).norm(), 1e-8) << "join " << i;
  }
  EXPECT_THROW(BezierChain(Eigen::Vector3d::Zero(), v0, {}), std::invalid_argument);
}

TEST(KeyframeKickTest, ReferenceKickHasTheDemonstratedCharacter) {
  const KeyframeKick kick = LoadKeyframeKick(DefaultKeyframeKickPath());
  EXPECT_EQ(kick.name, "reference_kick");
  EXPECT_NEAR(kick.duration_s(), 0.96, 1e-12);
  EXPECT_LT((kick.kick_zero_m - Eigen::Vector3d(0, 0.1, 0)).norm(), 1e-12);
  const Demonstration demo = SampleKickFootTrajectory(kick);
  ASSERT_EQ(demo.num_samples(), 97);
  EXPECT_DOUBLE_EQ(demo.dt_s, 0.01);
  const BezierChain curve = kick.KickFootCurve();
  double max_x_early = 0, max_abs_y = 0, x_min = 1e9, t_x_min = 0, z_max = -1e9, t_z_max = 0;
  for (double t = 0; t <= 0.96 + 1e-12; t += 1e-4) {
    const CurvePoint c = curve.Evaluate(t);
    if (t <= 0.71) max_x_early = std::max(max_x_early, std::abs(c.position.x()));
    max_abs_y = std::max(max_abs_y, std::abs(c.position.y()));
    if (c.position.x() < x_min) x_min = c.position.x(), t_x_min = t;
    if (c.position.z() > z_max) z_max = c.position.z(), t_z_max = t;
  }
  const CurvePoint end = curve.Evaluate(0.96);
  std::printf("[ measured ] reference kick: |x| <= %.2f mm until 0.71 s; x min %.2f mm at %.3f s;"
              " z max %.2f mm at %.3f s; end (%.2f, %.2f, %.2f) mm, (%.1f, %.1f, %.1f) mm/s, "
              "acceleration %.2g m/s^2\n",
              max_x_early * 1e3, x_min * 1e3, t_x_min, z_max * 1e3, t_z_max,
              end.position.x() * 1e3, end.position.y() * 1e3, end.position.z() * 1e3,
              end.velocity.x() * 1e3, end.velocity.y() * 1e3, end.velocity.z() * 1e3,
              end.acceleration.norm());
  EXPECT_LE(max_x_early, 5e-3);
  EXPECT_EQ(max_abs_y, 0.0);
  EXPECT_NEAR(x_min, -71.2e-3, 1e-3);
  EXPECT_NEAR(t_x_min, 0.85, 0.01);
  EXPECT_NEAR(z_max, 82.7e-3, 1e-3);
  EXPECT_NEAR(t_z_max, 0.88, 0.01);
  EXPECT_NEAR(end.position.x(), 46.2e-3, 0.5e-3);
  EXPECT_NEAR(end.position.z(), 37.0e-3, 0.5e-3);
  EXPECT_NEAR(end.velocity.x(), 1.993, 0.02);
  EXPECT_NEAR(end.velocity.z(), -0.297, 0.01);
  EXPECT_LT(end.acceleration.norm(), 1e-6);  // the foot then goes on at constant velocity
  // The 10 ms samples are the curve's.
  EXPECT_LT((demo.position.row(85).transpose() - curve.Evaluate(0.85).position).norm(), 1e-15);
  EXPECT_LT((demo.velocity.row(96).transpose() - end.velocity).norm(), 1e-12);
}

TEST(KeyframeKickTest, DurationMustBeAWholeNumberOfSteps) {
  const KeyframeKick kick = LoadKeyframeKick(DefaultKeyframeKickPath());
  EXPECT_EQ(SampleKickFootTrajectory(kick, 0.001).num_samples(), 961);
  EXPECT_THROW(SampleKickFootTrajectory(kick, 0.007), std::invalid_argument);
}

// --- malformed files ---------------------------------------------------------------------
const char* kValid = R"(name = "k"
kick_zero_mm = [0.0, 100.0, 0.0]
[kick_foot]
start_position_mm = [0.0, 0.0, 0.0]
start_velocity_mm_s = [0.0, 0.0, 0.0]
[[phase]]
name = "a"
duration_s = 0.5
[phase.kick_foot]
control_point_mm = [0.0, 0.0, 10.0]
end_position_mm = [0.0, 0.0, 20.0]
[[phase]]
name = "b"
duration_s = 0.46
[phase.kick_foot]
control_point_mm = [10.0, 0.0, 20.0]
end_position_mm = [40, 0, 30]
)";

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

// The message of parsing `text` as "bad.toml"; fails the test if it parses.
std::string ErrorOf(const std::string& text) {
  try {
    ParseKeyframeKick(text, "bad.toml");
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.find('\n'), std::string::npos) << "not one line: " << m;
    EXPECT_EQ(m.rfind("bad.toml", 0), 0u) << "does not start with the file: " << m;
    return m;
  }
  ADD_FAILURE() << "parsed without error:\n" << text;
  return "";
}

TEST(KeyframeKickTest, ValidFileParses) {
  const KeyframeKick k = ParseKeyframeKick(kValid, "ok.toml");
  ASSERT_EQ(k.phases.size(), 2u);
  EXPECT_EQ(k.phases[1].name, "b");
  EXPECT_NEAR(k.phases[1].kick_foot_end_m.x(), 0.040, 1e-15);  // integers accepted, mm -> m
  EXPECT_NEAR(k.duration_s(), 0.96, 1e-15);
}

// Messages are TomlTableReader's (robot_model/toml_reader.h): "FILE:LINE: key 'DOTTED':
// expected WHAT, got WHAT", with the line of the value (of the table for a missing key).
// Each case replaces the first `from` in kValid by `to`.
struct BadEdit {
  const char* from;
  const char* to;
  const char* message;
};
const BadEdit kBadEdits[] = {
    {"duration_s = 0.5", "duration_s = = 0.5",
     "bad.toml:8: invalid TOML: Error while parsing value: could not determine value type"},
    // Missing keys.
    {"duration_s = 0.5\n", "", "bad.toml:6: missing key 'phase[0].duration_s'"},
    {"start_velocity_mm_s", "start_speed_mm_s", "bad.toml:3: missing key 'kick_foot.start_velocity_mm_s'"},
    {"name = \"k\"\n", "", "bad.toml:1: missing key 'name'"},
    // Unknown keys: at the top, in a phase, in a phase's sub-table.
    {"name = \"k\"\n", "name = \"k\"\ncolour = 1\n",
     "bad.toml:2: unknown key 'colour' (expected one of kick_foot, kick_zero_mm, name, phase)"},
    {"duration_s = 0.46", "duration_s = 0.46\nspeed = 3",
     "bad.toml:15: unknown key 'phase[1].speed' (expected one of duration_s, kick_foot, name)"},
    {"end_position_mm = [40, 0, 30]", "end_position_mm = [40, 0, 30]\nspeed_mm_s = 1",
     "bad.toml:18: unknown key 'phase[1].kick_foot.speed_mm_s' (expected one of control_point_mm, end_position_mm)"},
    // Wrong types.
    {"duration_s = 0.46", "duration_s = \"long\"",
     "bad.toml:14: key 'phase[1].duration_s': expected a number, got string 'long'"},
    {"name = \"k\"", "name = 3", "bad.toml:1: key 'name': expected a string, got integer 3"},
    {"kick_zero_mm = [0.0, 100.0, 0.0]", "kick_zero_mm = 100.0",
     "bad.toml:2: key 'kick_zero_mm': expected an array of 3 numbers, got floating-point 100.0"},
    {"end_position_mm = [40, 0, 30]", "end_position_mm = [40, 0]",
     "bad.toml:17: key 'phase[1].kick_foot.end_position_mm': expected an array of 3 numbers, got an array [ 40, 0 ]"},
    {"end_position_mm = [40, 0, 30]", "end_position_mm = [40, 0, \"z\"]",
     "bad.toml:17: key 'phase[1].kick_foot.end_position_mm': expected an array of 3 numbers, got an array "
     "[ 40, 0, 'z' ]"},
    {"[phase.kick_foot]\ncontrol_point_mm = [0.0, 0.0, 10.0]", "kick_foot = 3\ncontrol_point_mm = [0.0, 0.0, 10.0]",
     "bad.toml:9: key 'phase[0].kick_foot': expected a table, got integer 3"},
    // Values out of range.
    {"duration_s = 0.46", "duration_s = -0.5",
     "bad.toml:14: key 'phase[1].duration_s': expected a number > 0, got floating-point -0.5"},
    {"duration_s = 0.46", "duration_s = 0",
     "bad.toml:14: key 'phase[1].duration_s': expected a number > 0, got integer 0"},
    // Found by fuzzing: a 12,020 s phase (sampling it at 100 Hz took minutes).
    {"duration_s = 0.46", "duration_s = 12020",
     "bad.toml:14: key 'phase[1].duration_s': expected a duration of at most 10 s (one kick phase), got integer "
     "12020"},
    {"duration_s = 0.46", "duration_s = inf",
     "bad.toml:14: key 'phase[1].duration_s': expected a finite number, got floating-point inf"},
    {"duration_s = 0.46", "duration_s = 9007199254740993",
     "bad.toml:14: key 'phase[1].duration_s': expected a number (an integer within +-2^53), got integer "
     "9007199254740993"},
    {"end_position_mm = [40, 0, 30]", "end_position_mm = [40, nan, 30]",
     "bad.toml:17: key 'phase[1].kick_foot.end_position_mm': expected an array of 3 numbers, got an array "
     "[ 40, nan, 30 ]"},
    {"name = \"k\"", "name = \"\"", "bad.toml:1: key 'name': expected a non-empty string, got string ''"},
    {"name = \"b\"", "name = \"a\"",
     "bad.toml:13: key 'phase[1].name': expected a name not used by an earlier phase, got string 'a'"},
};

// Phases of at most 10 s each, but more than 60 s in all: refused as a whole.
TEST(KeyframeKickTest, AKickOfMoreThanAMinuteIsRefused) {
  std::string text = Replace(kValid, "duration_s = 0.46", "duration_s = 9");
  for (const char* name : {"c", "d", "e", "f", "g", "h"}) {
    text += std::string("[[phase]]\nname = \"") + name +
            "\"\nduration_s = 9\n[phase.kick_foot]\ncontrol_point_mm = [0, 0, 0]\nend_position_mm = [0, 0, 0]\n";
  }
  EXPECT_EQ(ErrorOf(text), "bad.toml:6: key 'phase': expected phases of at most 60 s in all, got 63.5 s");
}

TEST(KeyframeKickTest, MalformedFilesGiveOneLineErrors) {
  for (const BadEdit& e : kBadEdits) EXPECT_EQ(ErrorOf(Replace(kValid, e.from, e.to)), e.message) << e.to;
  // Without phases, or with `phase` not an array of at least one table: the file up to
  // [kick_foot] (`head`), then the [kick_foot] table (`foot`).
  const std::string valid = kValid;
  const std::string head = valid.substr(0, valid.find("[kick_foot]"));
  const std::string foot = valid.substr(head.size(), valid.find("[[phase]]") - head.size());
  EXPECT_EQ(ErrorOf(head + foot), "bad.toml:1: missing key 'phase'");
  EXPECT_EQ(ErrorOf(head + "phase = 2\n" + foot),
            "bad.toml:3: key 'phase': expected an array of tables ([[phase]]), got integer 2");
  EXPECT_EQ(ErrorOf(head + "phase = []\n" + foot),
            "bad.toml:3: key 'phase': expected an array of tables ([[phase]]), got an array []");
}

TEST(KeyframeKickTest, UnreadableFileIsReported) {
  try {
    LoadKeyframeKick("/nonexistent/kick.toml");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "key-frame kick /nonexistent/kick.toml: cannot open file");
  }
  // A real file: the message names its path.
  const auto path = std::filesystem::temp_directory_path() /
                    ("kickbench_kick_" + std::to_string(::getpid()) + ".toml");
  std::ofstream(path) << Replace(kValid, "duration_s = 0.5", "duration_s = 0");
  try {
    LoadKeyframeKick(path);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(e.what(), path.string() + ":8: key 'phase[0].duration_s': expected a number > 0, got integer 0");
  }
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace kickbench::kickstack
