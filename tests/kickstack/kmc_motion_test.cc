// Tests of kickstack/kmc_motion.h: B-Human .kmc files read, their curves by the release's
// rules checked on small synthetic files against closed forms (docs/kmc.md, one test per
// rule), the phase clock, the writer, and one-line errors for bad files.
#include "kickstack/kmc_motion.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

namespace kickbench::kickstack {
namespace {

const std::string kData = std::string(KICKBENCH_SOURCE_DIR) + "/tests/data/kmc/";

// A synthetic file: every channel's points are `a` (P2) and `b` (P3) per phase, scaled per
// channel so that channels differ; `durations` in ms.
std::string Vec3(const Eigen::Vector3d& v) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "{x = %.17g; y = %.17g; z = %.17g;}", v.x(), v.y(), v.z());
  return buf;
}
std::string Vec2(const Eigen::Vector3d& v) {
  char buf[120];
  std::snprintf(buf, sizeof buf, "{x = %.17g; y = %.17g;}", v.x(), v.y());
  return buf;
}

struct SyntheticPhase {
  int duration_ms;
  Eigen::Vector3d p2, p3;
};

std::string SyntheticFile(const std::vector<SyntheticPhase>& phases, const std::string& extra = "") {
  std::string s =
      "footOrigin = {x = 1; y = 50; z = -230;};\nfootRotOrigin = {x = 0.1; y = 0.2; z = 0.3;};\n"
      "armOrigin = {x = 2; y = 113; z = 80;};\nhandRotOrigin = {x = 0.4; y = 0.5; z = -1.5;};\n"
      "comOrigin = {x = 3; y = 4;};\nheadOrigin = {x = 0.1; y = -0.2;};\n"
      "kpx = 0.3; kix = 0.04; kdx = 0; kpy = 0.3; kiy = 0.04; kdy = 0;\n"
      "preview = 100; loop = false; autoComTra = false; ignoreHead = false;\n" + extra +
      "phaseParameters = [\n";
  for (size_t k = 0; k < phases.size(); ++k) {
    s += "{ duration = " + std::to_string(phases[k].duration_ms) + ";\n";
    for (int c = 0; c < kNumKmcChannels; ++c) {
      const double scale = 1.0 + 0.1 * c;
      const auto v = c >= kNumKmcLimbs ? Vec2 : Vec3;
      s += std::string(KmcChannelKey(static_cast<KmcChannel>(c))) + "1 = " + v(scale * phases[k].p2) + ";\n";
      s += std::string(KmcChannelKey(static_cast<KmcChannel>(c))) + "2 = " + v(scale * phases[k].p3) + ";\n";
    }
    s += "odometryOffset = {x = 0; y = 0; z = 0;};\n}" + std::string(k + 1 < phases.size() ? "," : "") + "\n";
  }
  return s + "];\n";
}

Eigen::Vector3d Bezier(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& p2,
                       const Eigen::Vector3d& p3, double u) {
  const double v = 1 - u;
  return v * v * v * p0 + 3 * v * v * u * p1 + 3 * v * u * u * p2 + u * u * u * p3;
}

std::string ErrorOf(const std::string& text) {
  try {
    ParseKmc(text, "bad.kmc");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(KmcReaderTest, ReadsTheReleasedForwardKick) {
  const KmcMotion m = LoadKmc(kData + "kickForward_bhuman2014.kmc");
  EXPECT_EQ(m.name, "kickForward_bhuman2014");
  ASSERT_EQ(m.phases.size(), 7u);
  EXPECT_EQ(m.duration_ms(), 2000 + 2000 + 1000 + 1000 + 500 + 2000 + 4000);
  EXPECT_DOUBLE_EQ(m.kpx, 0.3);
  EXPECT_DOUBLE_EQ(m.kix, 0.04);
  EXPECT_EQ(m.preview, 100);
  EXPECT_FALSE(m.loop);
  EXPECT_FALSE(m.auto_com_tra);
  EXPECT_EQ(m.foot_origin_mm, Eigen::Vector3d(0, 55, -230));
  // Phase 4 (the kick): the right foot's end point is rightFootTra2.
  EXPECT_EQ(m.phases[4].points[static_cast<int>(KmcChannel::kRightFootTra)][1], Eigen::Vector3d(75, -100, -160));
  EXPECT_FALSE(m.KicksWithLeftFoot());  // it lifts the right foot (standing on the left)
}

TEST(KmcReaderTest, ReadsEveryFeatureAndWritesItBackExactly) {
  const KmcMotion m = LoadKmc(kData + "every_feature.kmc");
  ASSERT_EQ(m.phases.size(), 4u);
  ASSERT_TRUE(m.stand_left.has_value());
  EXPECT_FALSE(*m.stand_left);
  EXPECT_TRUE(m.KicksWithLeftFoot());
  EXPECT_DOUBLE_EQ(m.kdy, 0.001);
  EXPECT_EQ(m.phases[2].odometry_offset, Eigen::Vector3d(10, 0, 0.01));
  const KmcMotion back = ParseKmc(WriteKmc(m), "written.kmc");
  ASSERT_EQ(back.phases.size(), m.phases.size());
  for (size_t k = 0; k < m.phases.size(); ++k) {
    EXPECT_EQ(back.phases[k].duration_ms, m.phases[k].duration_ms);
    for (int c = 0; c < kNumKmcChannels; ++c) {
      EXPECT_EQ(back.phases[k].points[c][0], m.phases[k].points[c][0]);
      EXPECT_EQ(back.phases[k].points[c][1], m.phases[k].points[c][1]);
    }
  }
  EXPECT_EQ(back.stand_left, m.stand_left);
  EXPECT_EQ(back.kpx, m.kpx);
}

// Rule "phase 0 starts at the origin at rest, ends at <channel>2": P0 = P1 = origin.
TEST(KmcRulesTest, FirstPhaseStartsAtTheOriginAtRestAndEndsAtPointTwo) {
  const Eigen::Vector3d p2(10, 20, 30), p3(40, 50, 20);
  const KmcMotion m = ParseKmc(SyntheticFile({{200, p2, p3}}), "s.kmc");
  KmcOrigins o;
  for (int c = 0; c < kNumKmcChannels; ++c) o[c] = Eigen::Vector3d(-1.0 * c, 2, 3);
  const KmcTrajectory t(m, o);
  for (int c = 0; c < kNumKmcLimbs; ++c) {
    const auto ch = static_cast<KmcChannel>(c);
    const double s = 1.0 + 0.1 * c;
    EXPECT_LT((t.At(ch, 0, 0).position - o[c]).norm(), 1e-12);
    EXPECT_LT(t.At(ch, 0, 0).velocity.norm(), 1e-12);  // at rest
    EXPECT_LT((t.At(ch, 0, 1).position - s * p3).norm(), 1e-12);
    for (double u : {0.1, 0.37, 0.5, 0.9}) {
      EXPECT_LT((t.At(ch, 0, u).position - Bezier(o[c], o[c], s * p2, s * p3, u)).norm(), 1e-10) << c << " " << u;
    }
  }
  // The 2-D channels (CoM, head) have no z.
  EXPECT_EQ(t.At(KmcChannel::kCom, 0, 0.5).position.z(), 0.0);
}

// Rule "P1_k = P3_{k-1} + (d_{k-1} / d_k) (P3_{k-1} - P2_{k-1})": the tangent is kept, the
// velocity jumps by (d_{k-1} / d_k)^2 unless the durations are equal.
TEST(KmcRulesTest, JoinKeepsTheTangentWithTheReleasesDurationFactor) {
  const Eigen::Vector3d a2(10, 0, 0), a3(20, 10, 0), b2(30, 40, 5), b3(45, 40, 10);
  const KmcMotion m = ParseKmc(SyntheticFile({{300, a2, a3}, {100, b2, b3}}), "s.kmc");
  const KmcTrajectory t(m, FileOrigins(m));
  const auto ch = KmcChannel::kLeftFootTra;
  const Eigen::Vector3d p1 = a3 + (300.0 / 100.0) * (a3 - a2);
  EXPECT_LT((t.segment(ch, 1).p[1] - p1).norm(), 1e-12);
  for (double u : {0.0, 0.2, 0.5, 0.8, 1.0}) {
    EXPECT_LT((t.At(ch, 1, u).position - Bezier(a3, p1, b2, b3, u)).norm(), 1e-10);
  }
  const Eigen::Vector3d v_end = t.At(ch, 0, 1).velocity, v_start = t.At(ch, 1, 0).velocity;
  EXPECT_LT((v_end - 3 * (a3 - a2) / 0.3).norm(), 1e-9);
  EXPECT_LT((v_start - 9.0 * v_end).norm(), 1e-8);  // (300 / 100)^2
  // Equal durations: C1.
  const KmcMotion e = ParseKmc(SyntheticFile({{200, a2, a3}, {200, b2, b3}}), "s.kmc");
  const KmcTrajectory te(e, FileOrigins(e));
  EXPECT_LT((te.At(ch, 0, 1).velocity - te.At(ch, 1, 0).velocity).norm(), 1e-9);
}

// Rule "the file's origins as the editor uses them: the right side mirrored".
TEST(KmcRulesTest, FileOriginsMirrorTheLeftSide) {
  const KmcMotion m = ParseKmc(SyntheticFile({{100, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()}}), "s.kmc");
  const KmcOrigins o = FileOrigins(m);
  EXPECT_EQ(o[static_cast<int>(KmcChannel::kRightFootTra)], Eigen::Vector3d(1, -50, -230));
  EXPECT_EQ(o[static_cast<int>(KmcChannel::kRightFootRot)], Eigen::Vector3d(-0.1, 0.2, -0.3));
  EXPECT_EQ(o[static_cast<int>(KmcChannel::kRightArmTra)], Eigen::Vector3d(2, -113, 80));
  EXPECT_EQ(o[static_cast<int>(KmcChannel::kRightHandRot)], Eigen::Vector3d(-0.4, 0.5, 1.5));
  EXPECT_EQ(o[static_cast<int>(KmcChannel::kCom)], Eigen::Vector3d(3, 4, 0));
  EXPECT_EQ(o[static_cast<int>(KmcChannel::kHead)], Eigen::Vector3d(0.1, -0.2, 0));
}

// Rule "B-Human's phase clock": a phase of d ms lasts floor(d / dt) + 1 cycles, the overshoot
// is dropped; the continuous clock samples t = n dt.
TEST(KmcRulesTest, PhaseClocks) {
  const KmcMotion m = ParseKmc(SyntheticFile({{25, Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones()},
                                              {20, Eigen::Vector3d::Ones(), Eigen::Vector3d::Ones()}}),
                               "s.kmc");
  const KmcTrajectory t(m, FileOrigins(m));
  KmcPhaseClock b(t, KmcPhaseClock::Mode::kBHuman, 0.01);
  const std::vector<std::pair<int, double>> expected = {{0, 0.0}, {0, 0.4}, {0, 0.8}, {1, 0.0}, {1, 0.5}, {1, 1.0}};
  for (const auto& [phase, u] : expected) {
    ASSERT_TRUE(b.Next());
    EXPECT_EQ(b.phase(), phase);
    EXPECT_NEAR(b.fraction(), u, 1e-12);
  }
  EXPECT_FALSE(b.Next());
  KmcPhaseClock c(t, KmcPhaseClock::Mode::kContinuous, 0.01);
  const std::vector<std::pair<int, double>> cont = {{0, 0.0}, {0, 0.4}, {0, 0.8}, {1, 0.25}, {1, 0.75}};
  for (const auto& [phase, u] : cont) {
    ASSERT_TRUE(c.Next());
    EXPECT_EQ(c.phase(), phase);
    EXPECT_NEAR(c.fraction(), u, 1e-12);
  }
  EXPECT_FALSE(c.Next());
}

// Rule "a loop starts at the end of the previous one, the CoM at its last comTra end".
TEST(KmcRulesTest, NextLoopStartsWhereTheLastEnded) {
  const Eigen::Vector3d p2(1, 2, 3), p3(4, 5, 6);
  const KmcMotion m = ParseKmc(SyntheticFile({{100, p2, p3}, {100, p3, p2}}), "s.kmc");
  const KmcTrajectory t(m, FileOrigins(m));
  const KmcTrajectory next = t.NextLoop(m, Eigen::Vector2d(0.3, 0.4));
  for (int c = 0; c < kNumKmcLimbs + 1; ++c) {
    const auto ch = static_cast<KmcChannel>(c);
    EXPECT_LT((next.At(ch, 0, 0).position - t.end(ch)).norm(), 1e-12);
  }
  EXPECT_LT((next.At(KmcChannel::kHead, 0, 0).position - Eigen::Vector3d(0.3, 0.4, 0)).norm(), 1e-15);
}

// Rule "dynamic point" (addDynPoint): the phase ends at the point, its P2 moves with it, the
// next phase starts there with P1 = P3 + (d_{k+1} / d_k) (P3 - P2).
TEST(KmcRulesTest, DynamicPointMovesTheEndAndKeepsTheTangent) {
  const Eigen::Vector3d a2(10, 0, 0), a3(20, 10, 0), b2(30, 40, 5), b3(45, 40, 10);
  const KmcMotion m = ParseKmc(SyntheticFile({{300, a2, a3}, {100, b2, b3}}), "s.kmc");
  KmcTrajectory t(m, FileOrigins(m));
  const auto ch = KmcChannel::kRightFootTra;
  const double s = 1.0 + 0.1 * static_cast<int>(ch);
  const Eigen::Vector3d d(25, 5, -3), diff = s * a3 - d;
  t.SetEndPoint(ch, 0, d);
  EXPECT_LT((t.At(ch, 0, 1).position - d).norm(), 1e-12);
  EXPECT_LT((t.segment(ch, 0).p[2] - (s * a2 - diff)).norm(), 1e-12);
  EXPECT_LT((t.At(ch, 1, 0).position - d).norm(), 1e-12);
  EXPECT_LT((t.segment(ch, 1).p[1] - (d + (100.0 / 300.0) * (s * a3 - s * a2))).norm(), 1e-12);
  EXPECT_LT((t.At(ch, 1, 1).position - s * b3).norm(), 1e-12);
  // Other channels are untouched.
  EXPECT_LT((t.At(KmcChannel::kLeftFootTra, 0, 1).position - a3).norm(), 1e-12);
}

TEST(KmcReaderTest, ContinuousTimeMatchesPhaseAndFraction) {
  const KmcMotion m = LoadKmc(kData + "every_feature.kmc");
  const KmcTrajectory t(m, FileOrigins(m));
  EXPECT_NEAR(t.duration_s(), 2.05, 1e-12);
  EXPECT_LT((t.AtTime(KmcChannel::kLeftFootTra, 0.6 + 0.3 + 0.075).position -
             t.At(KmcChannel::kLeftFootTra, 2, 0.5).position).norm(), 1e-9);
}

TEST(KmcReaderTest, BadFilesGiveOneLineErrorsWithFileLineKeyExpectedAndGot) {
  const std::string good = SyntheticFile({{100, Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones()}});
  const auto replace = [&](const std::string& from, const std::string& to) {
    std::string s = good;
    const size_t at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return s.replace(at, from.size(), to);
  };
  struct Case {
    std::string text, expected;
  };
  const std::vector<Case> cases = {
      {replace("duration = 100", "duration = -5"),
       "bad.kmc:10: key 'phaseParameters[0].duration': expected a whole number in [1, 10000], got '-5'"},
      {replace("duration = 100", "duration = 2.5"), "expected a whole number in [1, 10000], got '2.5'"},
      {replace("kpx = 0.3", "kpx = fast"), "bad.kmc:7: key 'kpx': expected a number, got 'fast'"},
      {replace("loop = false", "loop = 0"), "bad.kmc:8: key 'loop': expected true or false, got '0'"},
      {replace("footOrigin = {x = 1; y = 50; z = -230;}", "footOrigin = {x = 1; y = 50;}"),
       "bad.kmc:1: key 'footOrigin.z': expected a value (the key is missing)"},
      {replace("footOrigin = {x = 1; y = 50; z = -230;}", "footOrigin = 3"),
       "bad.kmc:1: key 'footOrigin': expected {x = ..; y = ..; z = ..;}, got '3'"},
      {replace("kpx = 0.3;", "kpx = 0.3; kpz = 1;"), "bad.kmc:7: key 'kpz': expected a key of the format"},
      {replace("kpx = 0.3;", "kpx = 0.3"), "bad.kmc:7: syntax: expected ';' after the value of 'kpx', got 'kix'"},
      {replace("kpx = 0.3;", "kpx = 0.3; kpx = 1;"), "bad.kmc:7: syntax: expected each key once in a record ('kpx' again)"},
      {replace("headOrigin = {x = 0.1; y = -0.2;}", "headOrigin = {x = 0.1; y = nan;}"),
       "bad.kmc:6: key 'headOrigin.y': expected a number, got 'nan'"},
      {"footOrigin = {x = 0; /* never closed", "bad.kmc:1: syntax: expected '*/' closing the comment, got the end of the file"},
      {"phaseParameters = [ {duration = 1;} ", "bad.kmc:1: syntax: expected ',' or ']' in the array, got the end of the file"},
  };
  for (const Case& c : cases) {
    if (c.expected.empty()) continue;
    const std::string e = ErrorOf(c.text);
    EXPECT_NE(e.find(c.expected), std::string::npos) << e;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  }
  EXPECT_EQ(ErrorOf(good), "(no error)");
  // numberOfPhases must agree; a non-empty boostAngles is refused; phases must exist.
  EXPECT_NE(ErrorOf(SyntheticFile({{100, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()}}, "numberOfPhases = 2;\n"))
                .find("key 'numberOfPhases': expected the number of phases in phaseParameters (1), got '2'"),
            std::string::npos);
  EXPECT_NE(ErrorOf(SyntheticFile({{100, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()}}, "boostAngles = [ {a = 1;} ];\n"))
                .find("key 'boostAngles': expected an empty array [] (joint boosts are not supported)"),
            std::string::npos);
  const std::vector<SyntheticPhase> long_phases(7, {9000, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()});
  EXPECT_NE(ErrorOf(SyntheticFile(long_phases)).find("expected phases of at most 60000 ms in all, got 63000 ms"),
            std::string::npos);
  EXPECT_THROW(LoadKmc(kData + "no_such_file.kmc"), std::invalid_argument);
}

}  // namespace
}  // namespace kickbench::kickstack
