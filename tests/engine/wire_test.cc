// Trial outcomes as bytes (engine/wire.h), what the MPI executor sends between ranks: every
// field comes back bit for bit (NaN payloads, -0.0, infinities, subnormals, any bytes in the
// strings), and bytes that are not an outcome are refused, never read past their end.
#include "engine/wire.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace kickbench::engine {
namespace {

uint64_t Bits(double v) { return std::bit_cast<uint64_t>(v); }

// Each double field a different awkward value, so that two swapped fields would show.
harness::TrialOutcome Awkward() {
  harness::TrialOutcome o;
  o.condition = std::string("dmp_left\0,\"x\"\n", 15);
  o.index = -7;
  o.seed = 0xfedcba9876543210ull;
  o.status = harness::TrialStatus::kDiverged;
  o.fell = true;
  o.p_WBallStart = Eigen::Vector2d(1.0 / 3.0, -0.0);
  o.p_WBallRest = Eigen::Vector2d(std::bit_cast<double>(0x7ff8dead0000beefull), 5e-324);
  o.distance_m = std::numeric_limits<double>::infinity();
  o.angle_rad = -std::numeric_limits<double>::infinity();
  o.contact_time_s = std::nextafter(1.0, 2.0);
  o.contact_link = "";
  o.contact_link_speed_m_s = -1e300;
  o.v_WImpactPoint = Eigen::Vector3d(0.1, 0.2, 0.3);
  o.separation_time_s = -1.0;
  o.v_WBallLaunch = Eigen::Vector3d(4.0, 5.0, 6.0);
  o.w_WBallLaunch = Eigen::Vector3d(7.0, 8.0, 9.0);
  o.max_zmp_excursion_m = 2.0e-310;
  o.motion_end_time_s = 10.25;
  o.sim_time_s = std::bit_cast<double>(0xfff0000000000001ull);  // a signalling NaN, sign set
  o.divergence = "t = 0.530 s: joint LKneePitch velocity 812 rad/s (limit 500)";
  return o;
}

TEST(Wire, AnOutcomeComesBackBitForBit) {
  const harness::TrialOutcome a = Awkward();
  WireWriter out;
  EncodeOutcome(a, &out);
  out.U32(42);  // what follows an outcome in a message is read after it
  WireReader in(out.bytes(), "test");
  const harness::TrialOutcome b = DecodeOutcome(&in);
  EXPECT_EQ(in.U32(), 42u);
  EXPECT_TRUE(in.AtEnd());

  EXPECT_EQ(b.condition, a.condition);
  EXPECT_EQ(b.index, a.index);
  EXPECT_EQ(b.seed, a.seed);
  EXPECT_EQ(b.status, a.status);
  EXPECT_EQ(b.fell, a.fell);
  EXPECT_EQ(b.contact_link, a.contact_link);
  EXPECT_EQ(b.divergence, a.divergence);
  const auto same = [](const auto& x, const auto& y, const char* name) {
    for (int i = 0; i < x.size(); ++i) EXPECT_EQ(Bits(x[i]), Bits(y[i])) << name << "[" << i << "]";
  };
  same(b.p_WBallStart, a.p_WBallStart, "p_WBallStart");
  same(b.p_WBallRest, a.p_WBallRest, "p_WBallRest");
  same(b.v_WImpactPoint, a.v_WImpactPoint, "v_WImpactPoint");
  same(b.v_WBallLaunch, a.v_WBallLaunch, "v_WBallLaunch");
  same(b.w_WBallLaunch, a.w_WBallLaunch, "w_WBallLaunch");
  for (const auto& [x, y, name] :
       {std::tuple{b.distance_m, a.distance_m, "distance_m"}, {b.angle_rad, a.angle_rad, "angle_rad"},
        {b.contact_time_s, a.contact_time_s, "contact_time_s"},
        {b.contact_link_speed_m_s, a.contact_link_speed_m_s, "contact_link_speed_m_s"},
        {b.separation_time_s, a.separation_time_s, "separation_time_s"},
        {b.max_zmp_excursion_m, a.max_zmp_excursion_m, "max_zmp_excursion_m"},
        {b.motion_end_time_s, a.motion_end_time_s, "motion_end_time_s"}, {b.sim_time_s, a.sim_time_s, "sim_time_s"}}) {
    EXPECT_EQ(Bits(x), Bits(y)) << name;
  }
  // And so the row of trials.csv written from it.
  harness::TrialOutcome finite = a;
  finite.p_WBallRest.x() = 1.5;
  finite.distance_m = finite.angle_rad = finite.sim_time_s = 2.5;
  WireWriter out2;
  EncodeOutcome(finite, &out2);
  WireReader in2(out2.bytes(), "test");
  EXPECT_EQ(harness::TrialCsvRow(DecodeOutcome(&in2)), harness::TrialCsvRow(finite));
}

TEST(Wire, RefusesBytesThatAreNotAnOutcome) {
  WireWriter out;
  EncodeOutcome(Awkward(), &out);
  const std::string bytes = out.bytes();
  for (size_t n : {size_t{0}, size_t{3}, size_t{20}, bytes.size() - 1}) {
    WireReader in(std::string_view(bytes).substr(0, n), "rank 1's message");
    EXPECT_THROW(DecodeOutcome(&in), std::runtime_error) << n << " bytes";
  }
  WireWriter long_string;
  long_string.U32(1000000);  // a string longer than the message
  WireReader in(long_string.bytes(), "rank 1's message");
  try {
    in.String();
    FAIL() << "read past the end";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("rank 1's message"), std::string::npos) << e.what();
  }
  WireWriter status;
  status.String("c");
  status.I32(0);
  status.U64(1);
  status.U8(200);  // no TrialStatus
  WireReader bad(status.bytes(), "test");
  EXPECT_THROW(DecodeOutcome(&bad), std::runtime_error);
}

}  // namespace
}  // namespace kickbench::engine
