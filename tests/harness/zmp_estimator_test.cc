// The ZMP estimator on the simulated robot (paper section 3): standing still on both feet and
// on one foot (a pose from the whole-body balance), the estimate against the centre of
// pressure of Bullet's contact forces (and, on both feet, against a noise-free twin); the
// robot tilted over a sole edge by a hand, the tilt augmentation against the plain cart-table
// estimate (the paper's Fig. 3a); tipping freely over an edge. docs/balance.md.
#include "kickstack/zmp_estimator.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "harness/world.h"
#include "kickstack/whole_body_balance.h"
#include "robot_model/kinematics.h"
#include "tests/robot_model/test_util.h"

namespace kickbench::harness {
namespace {

using kickstack::ZmpEstimate;
using kickstack::ZmpEstimator;
using kickstack::ZmpEstimatorInput;
using kickstack::ZmpEstimatorParams;
using robot_model::RobotModel;
using robot_model::Side;
using robot_model::testing::DefaultModel;

// The floor's sole box in its sole frame (docs/robot_model.md, "Foot"): x from -50 to +97.3 mm, y from -inner to
// +outer for the left sole (mirrored for the right).
constexpr double kSoleBack = -0.05072, kSoleFront = 0.0973, kSoleInner = 0.03877,
                 kSoleOuter = 0.05002;

struct CycleRecord {
  double t = 0;
  ZmpEstimate estimate;
  std::vector<ZmpEstimate> others;  // of the extra estimators, same readings and commands
  Eigen::Vector2d p_SCop = Eigen::Vector2d::Zero();  // Bullet's CoP in the kinematic S
  Eigen::Vector2d p_SComTrue = Eigen::Vector2d::Zero();  // Bullet's CoM
  double sole_roll = 0;
  double sole_pitch = 0;
};

ZmpEstimatorInput InputOf(const SensorReading& r, Side support) {
  ZmpEstimatorInput in;
  in.joint_angles = r.joint_angles;
  in.imu_tilt.roll_rad = r.torso_roll;
  in.imu_tilt.pitch_rad = r.torso_pitch;
  in.accel_T = r.accel;
  in.support = support;
  return in;
}

// The support sole's frame as Bullet has it (the true S; it equals the kinematic one while the
// foot is flat).
Eigen::Isometry3d SupportSoleInWorld(const SimWorld& world, Side support) {
  const RobotModel& model = world.model();
  const auto X_WL = world.LinkPosesFromBullet();
  return robot_model::FramePose(model, X_WL,
                                model.FrameIndex(support == Side::kLeft ? "LSole" : "RSole"));
}

// Runs `cycles` control cycles with commands from `command(k)`; the estimator sees every
// reading and command. The CoP of cycle k's physics steps is paired with the estimate of the
// reading at its end (cycle k + 1).
template <typename CommandFn>
std::vector<CycleRecord> RunCycles(SimWorld& world, ZmpEstimator& estimator, Side support, int cycles,
                             CommandFn command, std::vector<ZmpEstimator*> extra = {},
                             std::function<bool(const CycleRecord&)> stop = nullptr) {
  if (!stop) stop = [](const CycleRecord&) { return false; };
  std::vector<CycleRecord> out;
  for (int k = 0; k < cycles; ++k) {
    const SensorReading reading = world.ReadSensors();
    CycleRecord rec;
    rec.t = reading.time;
    rec.estimate = estimator.Update(InputOf(reading, support));
    for (ZmpEstimator* e : extra) rec.others.push_back(e->Update(InputOf(reading, support)));
    const Eigen::Isometry3d X_WS = SupportSoleInWorld(world, support);
    const Eigen::Isometry3d X_SW = X_WS.inverse();
    if (k > 0) rec.p_SCop = (X_SW * world.last_cycle_contacts().p_WCop).head<2>();
    rec.p_SComTrue = (X_SW * world.CenterOfMassFromBullet()).head<2>();
    rec.sole_pitch = RollPitch(X_WS.linear()).y();
    rec.sole_roll = RollPitch(X_WS.linear()).x();
    out.push_back(rec);
    const Eigen::VectorXd u = command(k);
    estimator.RecordCommand(u);
    for (ZmpEstimator* e : extra) e->RecordCommand(u);
    world.StepControlCycle(u);
    if (world.Fallen() || stop(rec)) break;
  }
  return out;
}

struct ErrorStats {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();  // mean of estimate - CoP
  double rms = 0, p95 = 0, max = 0;                 // of |estimate - CoP|
  int n = 0;
};

// other < 0: the main estimator, else the extra one with that index.
ErrorStats CompareWithCop(const std::vector<CycleRecord>& recs, size_t from, bool augmented,
                          int other = -1) {
  ErrorStats s;
  std::vector<double> e;
  for (size_t i = from; i < recs.size(); ++i) {
    const ZmpEstimate& z = other < 0 ? recs[i].estimate : recs[i].others[other];
    const Eigen::Vector2d& est = augmented ? z.p_SZmp : z.p_SZmpCartTable;
    const Eigen::Vector2d d = est - recs[i].p_SCop;
    s.mean += d;
    e.push_back(d.norm());
  }
  s.n = static_cast<int>(e.size());
  s.mean /= s.n;
  for (double v : e) s.rms += v * v;
  s.rms = std::sqrt(s.rms / s.n);
  std::sort(e.begin(), e.end());
  s.p95 = e[static_cast<size_t>(0.95 * static_cast<double>(e.size() - 1))];
  s.max = e.back();
  return s;
}

// The simulated robot's estimator (default tilt gain, towards the edge) and one with the
// paper's printed sign of P, both reset to the reading q0 in the stand pose.
struct TiltEstimators {
  ZmpEstimator towards;
  ZmpEstimator printed_sign;
};
TiltEstimators MakeTiltEstimators(const RobotModel& model, const Eigen::VectorXd& q0, const Eigen::VectorXd& stand) {
  const ZmpEstimatorParams params = kickstack::SimulatedRobotZmpEstimatorParams(model);
  ZmpEstimatorParams released = params;
  released.tilt_gain_m_per_rad = kickstack::ReleasedTiltGain();
  TiltEstimators e{ZmpEstimator(model, params), ZmpEstimator(model, released)};
  e.towards.Reset(q0, stand);
  e.printed_sign.Reset(q0, stand);
  return e;
}

void PrintStats(const char* what, const ErrorStats& s) {
  std::printf("%s: %d cycles, estimate - CoP mean (%.2f, %.2f) mm, |error| RMS %.2f mm, "
              "95%% %.2f mm, max %.2f mm\n",
              what, s.n, s.mean.x() * 1e3, s.mean.y() * 1e3, s.rms * 1e3, s.p95 * 1e3,
              s.max * 1e3);
}

// Inside the rectangle [x0, x1] x [y0, y1] (frame S).
bool Inside(const Eigen::Vector2d& p, double x0, double x1, double y0, double y1) {
  return p.x() >= x0 && p.x() <= x1 && p.y() >= y0 && p.y() <= y1;
}

// Standing still on both feet in the stand pose (default sensor noise, fixed seed): the
// estimate is inside the support polygon (the hull of both soles: the feet are parallel, so a
// rectangle) in every cycle and within 5 mm of Bullet's CoP.
TEST(ZmpEstimatorSim, StandingOnBothFeetMatchesTheCentreOfPressure) {
  const RobotModel& model = DefaultModel();
  WorldConfig config;
  config.with_ball = false;
  SimWorld world(model, config, 2026);
  const Eigen::VectorXd stand = model.Pose("stand");
  world.PlaceRobotStanding(stand);
  ZmpEstimator estimator(model, kickstack::SimulatedRobotZmpEstimatorParams(model));
  // Filter and model variants on the same readings: accelerometer averages over 1, 2, 8
  // cycles, the released (real-robot) PT2 values, the present instead of the command arrival.
  std::vector<std::unique_ptr<ZmpEstimator>> variants;
  for (int n : {1, 2, 8}) {
    ZmpEstimatorParams p = kickstack::SimulatedRobotZmpEstimatorParams(model);
    p.accel_average_cycles = n;
    variants.push_back(std::make_unique<ZmpEstimator>(model, p));
  }
  variants.push_back(std::make_unique<ZmpEstimator>(model));
  {
    ZmpEstimatorParams p = kickstack::SimulatedRobotZmpEstimatorParams(model);
    p.horizon = kickstack::PredictionHorizon::kPresent;
    variants.push_back(std::make_unique<ZmpEstimator>(model, p));
  }
  const Eigen::VectorXd q0 = world.ReadSensors().joint_angles;
  estimator.Reset(q0, stand);
  std::vector<ZmpEstimator*> extra;
  for (auto& v : variants) {
    v->Reset(q0, stand);
    extra.push_back(v.get());
  }
  // The same robot with exact sensors (encoders quantised only): the commands do not depend on
  // the readings, so its physics is the same, step for step, and the difference of the two
  // estimates is the sensor noise's part of the error.
  WorldConfig exact_config = config;
  exact_config.sensor_noise = false;
  SimWorld exact_world(model, exact_config, 2026);
  exact_world.PlaceRobotStanding(stand);
  ZmpEstimator exact_estimator(model, kickstack::SimulatedRobotZmpEstimatorParams(model));
  exact_estimator.Reset(exact_world.ReadSensors().joint_angles, stand);
  const auto exact_recs =
      RunCycles(exact_world, exact_estimator, Side::kLeft, 250, [&](int) { return stand; });
  const auto recs =
      RunCycles(world, estimator, Side::kLeft, 250, [&](int) { return stand; }, extra);
  ASSERT_EQ(recs.size(), 250u);
  ASSERT_EQ(exact_recs.size(), 250u);
  const size_t from = 50;  // after 0.5 s of settling
  for (size_t i = from; i < recs.size(); ++i) {
    ASSERT_TRUE(Inside(recs[i].estimate.p_SZmp, kSoleBack, kSoleFront,
                       -0.1 - kSoleOuter, kSoleOuter))
        << recs[i].t << ": " << recs[i].estimate.p_SZmp.transpose();
  }
  const ErrorStats augmented = CompareWithCop(recs, from, true);
  const ErrorStats plain = CompareWithCop(recs, from, false);
  PrintStats("both feet, tilt-augmented", augmented);
  PrintStats("both feet, plain cart-table", plain);
  const char* names[] = {"accel mean of 1", "accel mean of 2", "accel mean of 8",
                         "released PT2 values", "horizon: present"};
  for (int v = 0; v < 5; ++v) {
    PrintStats((std::string("both feet, variant ") + names[v]).c_str(),
               CompareWithCop(recs, from, true, v));
  }
  double com_error = 0;
  for (size_t i = from; i < recs.size(); ++i) {
    com_error += (recs[i].estimate.p_SCom.head<2>() - recs[i].p_SComTrue).norm();
  }
  std::printf("both feet: CoP (%.1f, %.1f) mm in the left sole frame; model CoM - Bullet CoM "
              "mean |.| %.2f mm\n",
              recs.back().p_SCop.x() * 1e3, recs.back().p_SCop.y() * 1e3,
              com_error / static_cast<double>(recs.size() - from) * 1e3);
  EXPECT_LT(augmented.mean.norm(), 0.005);
  EXPECT_LT(augmented.p95, 0.005);
  EXPECT_LT(plain.p95, 0.005);

  // Where the largest errors come from: not from the model, a time offset or the start (the
  // estimate from exact sensors is within 0.5 mm of the CoP in every cycle), but from the
  // accelerometer's white noise (sigma_a = 0.1 m/s^2 a reading: (c_z / g) sigma_a = 2.7 mm of
  // ZMP per axis, / sqrt(n) after the mean of n readings).
  const ErrorStats exact = CompareWithCop(exact_recs, from, true);
  PrintStats("both feet, exact sensors", exact);
  double noise_sq = 0;
  for (size_t i = from; i < recs.size(); ++i) {
    ASSERT_NEAR((recs[i].p_SCop - exact_recs[i].p_SCop).norm(), 0.0, 1e-9)
        << "not the same physics";
    noise_sq += (recs[i].estimate.p_SZmp - exact_recs[i].estimate.p_SZmp).squaredNorm();
  }
  const double noise_sd_per_axis =
      std::sqrt(noise_sq / (2.0 * static_cast<double>(recs.size() - from)));
  const int n_average = estimator.params().accel_average_cycles;
  const double expected_sd = recs[from].estimate.p_SCom.z() / 9.80665 *
                             model.imu().accel_noise_sd / std::sqrt(double(n_average));
  std::printf("both feet: the noise's part per axis SD %.2f mm (accelerometer alone, predicted: "
              "%.2f mm)\n",
              noise_sd_per_axis * 1e3, expected_sd * 1e3);
  EXPECT_LT(exact.max, 0.0005);
  EXPECT_NEAR(noise_sd_per_axis, expected_sd, 0.25 * expected_sd);
  // Against that noise, the mean of 8 readings (the estimator's accel_average_cycles; 35 ms of
  // lag instead of 15, which the kick engine does not take: it keeps the default 4) keeps every
  // cycle within 5 mm.
  const ErrorStats mean_of_8 = CompareWithCop(recs, from, true, 2);
  EXPECT_LT(mean_of_8.max, 0.005);
}

// One foot: the whole-body balance moves the CoM over the left sole in double support
// (1.5 s), lifts the right sole 20 mm (0.5 s), and the robot holds that pose (2 s). The
// estimate (left support) over the last second is inside the left sole and within 5 mm of
// the CoP; the right foot carries nothing.
TEST(ZmpEstimatorSim, StandingOnOneFootMatchesTheCentreOfPressure) {
  const RobotModel& model = DefaultModel();
  WorldConfig config;
  config.with_ball = false;
  SimWorld world(model, config, 2027);
  const Eigen::VectorXd stand = model.Pose("stand");
  world.PlaceRobotStanding(stand);
  const kickstack::WholeBodyBalancer balancer(model);
  ZmpEstimator estimator(model, kickstack::SimulatedRobotZmpEstimatorParams(model));
  estimator.Reset(world.ReadSensors().joint_angles, stand);

  // Start: the stand pose's CoM in the left sole frame.
  const auto X_TL = robot_model::ComputeLinkPoses(model, stand);
  const Eigen::Isometry3d X_TS = robot_model::FramePose(model, X_TL, model.FrameIndex("LSole"));
  const Eigen::Isometry3d X_SK0 =
      X_TS.inverse() * robot_model::FramePose(model, X_TL, model.FrameIndex("RSole"));
  const Eigen::Vector3d com0 = X_TS.inverse() * robot_model::ComputeCenterOfMass(model, X_TL);
  const Eigen::Vector3d com1(0.015, -0.012, 0.255);
  kickstack::WholeBodyBalanceRequest request;
  request.support = Side::kLeft;
  request.q_upper = stand;
  request.has_initial_X_ST = true;
  request.X_ST_initial = X_TS.inverse();
  double worst_com_error = 0;
  auto smooth = [](double s) { s = std::clamp(s, 0.0, 1.0); return s * s * (3 - 2 * s); };
  const auto recs = RunCycles(world, estimator, Side::kLeft, 400, [&](int k) {
    const double t = k * 0.01;
    request.p_SCom = com0 + smooth(t / 1.5) * (com1 - com0);
    request.X_SK = X_SK0;
    request.X_SK.translation().z() += 0.02 * smooth((t - 1.5) / 0.5);
    const kickstack::WholeBodyBalanceResult r = balancer.Solve(request);
    EXPECT_TRUE(r.reachable && r.within_limits) << t;
    worst_com_error = std::max(worst_com_error, r.com_error);
    request.X_ST_initial = r.X_ST;
    return r.q;
  });
  ASSERT_EQ(recs.size(), 400u) << "fell";
  const size_t from = 300;
  // The right foot is off the floor: the CoP is on the left sole.
  const Eigen::Isometry3d X_WR = SupportSoleInWorld(world, Side::kRight);
  std::printf("one foot: right sole %.1f mm above the floor, CoP (%.1f, %.1f) mm, whole-body "
              "CoM error %.2g mm\n",
              X_WR.translation().z() * 1e3, recs.back().p_SCop.x() * 1e3,
              recs.back().p_SCop.y() * 1e3, worst_com_error * 1e3);
  EXPECT_GT(X_WR.translation().z(), 0.01);
  for (size_t i = from; i < recs.size(); ++i) {
    ASSERT_TRUE(Inside(recs[i].p_SCop, kSoleBack, kSoleFront, -kSoleInner, kSoleOuter));
    ASSERT_TRUE(Inside(recs[i].estimate.p_SZmp, kSoleBack, kSoleFront, -kSoleInner, kSoleOuter))
        << recs[i].t << ": " << recs[i].estimate.p_SZmp.transpose();
  }
  const ErrorStats augmented = CompareWithCop(recs, from, true);
  const ErrorStats plain = CompareWithCop(recs, from, false);
  PrintStats("one foot, tilt-augmented", augmented);
  PrintStats("one foot, plain cart-table", plain);
  EXPECT_LT(augmented.mean.norm(), 0.005);
  EXPECT_LT(augmented.p95, 0.005);
}

// Tipping freely over the heels (no hand: unlike the paper's Fig. 3a, see the hand tests
// below): both ankles pitch the body back by 0.1 rad/s from t = 1 s; the CoM passes the heel
// edge and the robot falls over it (feet rotating toes-up about the heel, CoP at the edge).
// Both estimates then move AWAY from the edge (the foot-flat model CoM misses c_z per rad of
// the CoM's motion, and the falling body's backward acceleration moves the cart-table ZMP
// forward); the augmentation recovers 30 of those 262 mm/rad. During the tip:
//  - the IMU measures more backward pitch than the motor model expects (foot flat):
//    pitch_model - pitch_imu > 0; so the sign P = TowardsTiltGain() = (-30, +30) mm/rad moves
//    the augmented estimate back, TOWARDS the heel edge, by 30 mm/rad times that difference,
//    and the printed P = (30, -30) moves it away;
//  - the plain cart-table estimate does not move towards the edge (the model CoM does not
//    see the tilt; the falling body's backward acceleration moves it forward);
//  - the augmented estimate is nearer to the CoP than the plain one.
TEST(ZmpEstimatorSim, FreeTipOverTheHeelAugmentedEstimateNearerTheEdgeThanPlain) {
  const RobotModel& model = DefaultModel();
  WorldConfig config;
  config.with_ball = false;
  SimWorld world(model, config, 7);
  const Eigen::VectorXd stand = model.Pose("stand");
  world.PlaceRobotStanding(stand);
  const Eigen::VectorXd q0 = world.ReadSensors().joint_angles;
  auto [estimator, printed_sign] = MakeTiltEstimators(model, q0, stand);
  ZmpEstimatorParams imu = kickstack::SimulatedRobotZmpEstimatorParams(model);
  imu.com_orientation = kickstack::ComOrientation::kImu;
  ZmpEstimator imu_com(model, imu);
  imu_com.Reset(q0, stand);

  const int la = model.JointIndex("LAnklePitch"), ra = model.JointIndex("RAnklePitch");
  std::vector<ZmpEstimate> printed, with_imu;
  // The two extra estimators see the same readings and commands.
  std::vector<CycleRecord> recs;
  for (int k = 0; k < 500; ++k) {
    const SensorReading reading = world.ReadSensors();
    CycleRecord rec;
    rec.t = reading.time;
    rec.estimate = estimator.Update(InputOf(reading, Side::kLeft));
    printed.push_back(printed_sign.Update(InputOf(reading, Side::kLeft)));
    with_imu.push_back(imu_com.Update(InputOf(reading, Side::kLeft)));
    const Eigen::Isometry3d X_WS = SupportSoleInWorld(world, Side::kLeft);
    if (k > 0) rec.p_SCop = (X_WS.inverse() * world.last_cycle_contacts().p_WCop).head<2>();
    rec.sole_pitch = RollPitch(X_WS.linear()).y();
    recs.push_back(rec);
    Eigen::VectorXd u = stand;
    const double d = std::clamp(0.1 * (k - 100) * 0.01, 0.0, 0.4);
    u[la] += d;
    u[ra] += d;
    estimator.RecordCommand(u);
    printed_sign.RecordCommand(u);
    imu_com.RecordCommand(u);
    world.StepControlCycle(u);
    if (rec.sole_pitch < -0.2 || world.Fallen()) break;
  }
  // The tip: from the first cycle with the sole rotated by more than 5 mrad to the end
  // (sole pitched 0.2 rad toes-up).
  size_t tip = 0;
  // The robot may rock onto its heels and back before it tips for good: take the last
  // stretch of cycles with the sole rotated.
  tip = recs.size();
  while (tip > 0 && recs[tip - 1].sole_pitch < -0.005) --tip;
  ASSERT_LT(tip + 10, recs.size()) << "the robot did not tip over its heels";
  const size_t end = recs.size() - 1;
  ASSERT_LT(recs[end].sole_pitch, -0.15);

  std::printf("tipping over the heels from t = %.2f s to %.2f s (sole pitch %.3f rad):\n",
              recs[tip].t, recs[end].t, recs[end].sole_pitch);
  std::printf("   t      CoP   augmented  plain  printed-P  IMU-CoM  model-imu pitch [mm, rad]\n");
  double sum_aug = 0, sum_plain = 0, sum_imu = 0;
  for (size_t i = tip; i <= end; ++i) {
    const ZmpEstimate& e = recs[i].estimate;
    const double dpitch = e.model_tilt.pitch_rad - e.measured_tilt.pitch_rad;
    // The tilt difference: the IMU sees more backward pitch than the model.
    EXPECT_GT(dpitch, 0.0) << recs[i].t;
    // The augmented estimate is shifted towards the heel by |P_x| dpitch, the printed sign
    // away from it.
    EXPECT_NEAR(e.p_SZmp.x() - e.p_SZmpCartTable.x(), -0.030 * dpitch, 1e-12);
    EXPECT_NEAR(printed[i].p_SZmp.x() - printed[i].p_SZmpCartTable.x(), 0.030 * dpitch, 1e-12);
    // The CoP is at the heel edge.
    EXPECT_NEAR(recs[i].p_SCop.x(), kSoleBack, 0.002) << recs[i].t;
    sum_aug += std::abs(e.p_SZmp.x() - recs[i].p_SCop.x());
    sum_plain += std::abs(e.p_SZmpCartTable.x() - recs[i].p_SCop.x());
    sum_imu += std::abs(with_imu[i].p_SZmpCartTable.x() - recs[i].p_SCop.x());
    if ((i - tip) % 5 == 0 || i == end) {
      std::printf("  %.2f  %6.1f  %6.1f  %6.1f  %6.1f  %6.1f  %.3f\n", recs[i].t,
                  recs[i].p_SCop.x() * 1e3, e.p_SZmp.x() * 1e3, e.p_SZmpCartTable.x() * 1e3,
                  printed[i].p_SZmp.x() * 1e3, with_imu[i].p_SZmpCartTable.x() * 1e3, dpitch);
    }
  }
  const int n = static_cast<int>(end - tip + 1);
  const ZmpEstimate& first = recs[tip].estimate;
  const ZmpEstimate& last = recs[end].estimate;
  const double moved_aug = last.p_SZmp.x() - first.p_SZmp.x();
  const double moved_plain = last.p_SZmpCartTable.x() - first.p_SZmpCartTable.x();
  const double shift = last.p_SZmp.x() - last.p_SZmpCartTable.x();
  std::printf("over the tip: augmented moved %.1f mm, plain %.1f mm, printed sign %.1f mm; "
              "augmented - plain at the end %.1f mm (model - IMU pitch %.3f rad); mean |x - "
              "CoP_x|: augmented %.1f, plain %.1f, IMU-oriented CoM (plain) %.1f mm\n",
              moved_aug * 1e3, moved_plain * 1e3,
              (printed[end].p_SZmp.x() - printed[tip].p_SZmp.x()) * 1e3, shift * 1e3,
              last.model_tilt.pitch_rad - last.measured_tilt.pitch_rad, sum_aug / n * 1e3,
              sum_plain / n * 1e3, sum_imu / n * 1e3);
  EXPECT_LT(shift, -0.005);                     // towards the heel by more than 5 mm
  EXPECT_GT(moved_plain, -0.001);               // the plain one does not move towards it
  EXPECT_LT(moved_aug, moved_plain - 0.004);    // the augmented one moves 4 mm more towards it
  // The tilt difference grows with the foot's rotation over the edge.
  EXPECT_GT((last.model_tilt.pitch_rad - last.measured_tilt.pitch_rad) -
                (first.model_tilt.pitch_rad - first.measured_tilt.pitch_rad),
            0.8 * (recs[tip].sole_pitch - recs[end].sole_pitch));
  EXPECT_LT(sum_aug, sum_plain);                // and is nearer to the CoP

  // The Fig. 3a-like trace.
  const std::string path = ::testing::TempDir() + "zmp_tilt_backwards.csv";
  std::ofstream csv(path);
  csv << "t_s,cop_x_mm,zmp_augmented_x_mm,zmp_plain_x_mm,zmp_printed_sign_x_mm,"
         "zmp_imu_com_x_mm,pitch_model_rad,pitch_imu_rad,sole_pitch_rad\n";
  for (size_t i = 1; i < recs.size(); ++i) {
    const ZmpEstimate& e = recs[i].estimate;
    csv << recs[i].t << ',' << recs[i].p_SCop.x() * 1e3 << ',' << e.p_SZmp.x() * 1e3 << ','
        << e.p_SZmpCartTable.x() * 1e3 << ',' << printed[i].p_SZmp.x() * 1e3 << ','
        << with_imu[i].p_SZmpCartTable.x() * 1e3 << ',' << e.model_tilt.pitch_rad << ','
        << e.measured_tilt.pitch_rad << ',' << recs[i].sole_pitch << '\n';
  }
  std::printf("trace: %s\n", path.c_str());
}

// Sideways, tipping freely: both ankle rolls lean the body to the left at 0.1 rad/s from t = 1 s; the CoM
// moves over the left sole (the right foot unloads) and past its outer edge (+y), and the left
// foot rolls over that edge. The IMU measures more left lean (roll more negative) than the
// foot-flat model: roll_model - roll_imu > 0, so P_y = +30 mm/rad (the default) moves the
// augmented estimate towards the outer edge (+y) and the printed P_y = -30 away from it.
TEST(ZmpEstimatorSim, FreeTipOverTheOuterEdgeAugmentedEstimateNearerTheEdgeThanPlain) {
  const RobotModel& model = DefaultModel();
  WorldConfig config;
  config.with_ball = false;
  // The first wave's constraint servo at 10 solver iterations sags slightly under load
  // (docs/harness.md), enough for this lean (ankle rolls near their limit) to carry the CoM past
  // the outer edge; the stiffer DC-motor servo holds it. The subject here is the estimator.
  config.actuation = Actuation::kMotorConstraint;
  config.solver_iterations = 10;
  SimWorld world(model, config, 8);
  const Eigen::VectorXd stand = model.Pose("stand");
  world.PlaceRobotStanding(stand);
  const Eigen::VectorXd q0 = world.ReadSensors().joint_angles;
  auto [estimator, printed_sign] = MakeTiltEstimators(model, q0, stand);
  const int la = model.JointIndex("LAnkleRoll"), ra = model.JointIndex("RAnkleRoll");
  const auto recs = RunCycles(
      world, estimator, Side::kLeft, 700,
      [&](int k) {
        Eigen::VectorXd u = stand;
        const double d = std::clamp(0.1 * (k - 100) * 0.01, 0.0, 0.39);
        u[la] += d;
        u[ra] += d;
        return u;
      },
      {&printed_sign}, [](const CycleRecord& r) { return r.sole_roll < -0.2; });
  size_t tip = 0;
  tip = recs.size();  // the last stretch with the sole rotated (see above)
  while (tip > 0 && recs[tip - 1].sole_roll < -0.005) --tip;
  ASSERT_LT(tip + 10, recs.size()) << "the robot did not tip over the outer edge";
  const size_t end = recs.size() - 1;
  ASSERT_LT(recs[end].sole_roll, -0.15);
  std::printf("tipping over the left sole's outer edge from t = %.2f s to %.2f s (sole roll "
              "%.3f rad):\n   t      CoP_y  augmented  plain  printed-P  model-imu roll [mm, rad]\n",
              recs[tip].t, recs[end].t, recs[end].sole_roll);
  double sum_aug = 0, sum_plain = 0;
  for (size_t i = tip; i <= end; ++i) {
    const ZmpEstimate& e = recs[i].estimate;
    const double droll = e.model_tilt.roll_rad - e.measured_tilt.roll_rad;
    EXPECT_GT(droll, 0.0) << recs[i].t;
    EXPECT_NEAR(e.p_SZmp.y() - e.p_SZmpCartTable.y(), 0.030 * droll, 1e-12);
    EXPECT_NEAR(recs[i].p_SCop.y(), kSoleOuter, 0.002) << recs[i].t;
    sum_aug += std::abs(e.p_SZmp.y() - recs[i].p_SCop.y());
    sum_plain += std::abs(e.p_SZmpCartTable.y() - recs[i].p_SCop.y());
    if ((i - tip) % 5 == 0 || i == end) {
      std::printf("  %.2f  %6.1f  %6.1f  %6.1f  %6.1f  %.3f\n", recs[i].t,
                  recs[i].p_SCop.y() * 1e3, e.p_SZmp.y() * 1e3, e.p_SZmpCartTable.y() * 1e3,
                  recs[i].others[0].p_SZmp.y() * 1e3, droll);
    }
  }
  const ZmpEstimate& first = recs[tip].estimate;
  const ZmpEstimate& last = recs[end].estimate;
  const double shift = last.p_SZmp.y() - last.p_SZmpCartTable.y();
  const double moved_plain = last.p_SZmpCartTable.y() - first.p_SZmpCartTable.y();
  const double moved_aug = last.p_SZmp.y() - first.p_SZmp.y();
  const int n = static_cast<int>(end - tip + 1);
  std::printf("over the tip: augmented moved %.1f mm, plain %.1f mm; augmented - plain at the "
              "end %.1f mm; mean |y - CoP_y|: augmented %.1f mm, plain %.1f mm\n",
              moved_aug * 1e3, moved_plain * 1e3, shift * 1e3, sum_aug / n * 1e3,
              sum_plain / n * 1e3);
  EXPECT_GT(shift, 0.004);                    // towards the outer edge (+y)
  EXPECT_LT(moved_plain, 0.001);              // the plain one does not move towards it
  EXPECT_GT(moved_aug, moved_plain + 0.003);
  EXPECT_LT(sum_aug, sum_plain);
}

// The paper's Fig. 3a: "the estimated ZMP position with and without tilt detection while the
// robot is being tilted backwards". The robot stands in the stand pose (commands fixed) and a
// hand on the torso tilts it over a sole edge: a horizontal force at the torso's centre of mass
// (SimWorld::SetExternalTorsoForce), a PID on the support sole's measured tilt that makes it
// follow 0 -> 0.3 rad at 0.1 rad/s from t = 1 s and then hold 0.3 rad (the robot is not falling:
// the hand holds it). The joints stay where they are, so the motor model's CoM does not move and
// the accelerations are small: the plain cart-table estimate stays where it was ("tilting the
// robot over the edges of the supporting foot does not influence the estimated ZMP", paper
// section 3), while the augmented one moves by |P| (gamma - phi) towards the edge the robot
// is tilted over. Frame S: the left sole as the foot-flat model has it.
struct HandTilt {
  int axis = 0;         // 0: pitch backwards over the heels (x); 1: roll left over the left
                        // sole's outer edge (y)
  double edge_m = 0;    // the edge in S on that axis
  double towards = 0;   // +1 / -1: the direction from the CoM to the edge on that axis
};

struct HandTiltResult {
  std::vector<CycleRecord> recs;
  std::vector<ZmpEstimate> printed;  // the printed P = (30, -30)
  std::vector<double> tilt;          // the sole's tilt about the edge, rad (0 flat, > 0 tilted)
  std::vector<double> force;         // the hand's force along the axis, N
};

HandTiltResult RunHandTilt(const HandTilt& how, uint64_t seed) {
  const RobotModel& model = DefaultModel();
  WorldConfig config;
  config.with_ball = false;
  SimWorld world(model, config, seed);
  const Eigen::VectorXd stand = model.Pose("stand");
  world.PlaceRobotStanding(stand);
  const Eigen::VectorXd q0 = world.ReadSensors().joint_angles;
  auto [estimator, printed_sign] = MakeTiltEstimators(model, q0, stand);
  // The hand: torque about the edge ~ F * 0.33 m; gains for a ~16 rad/s, well damped loop on
  // the robot's ~0.4 kg m^2 about the edge; the integral carries the gravity moment.
  constexpr double kP = 300, kD = 30, kI = 600;  // N/rad, N s/rad, N/(rad s)
  double integral = 0, last_tilt = 0;
  HandTiltResult out;
  for (int k = 0; k < 700; ++k) {
    const SensorReading reading = world.ReadSensors();
    CycleRecord rec;
    rec.t = reading.time;
    rec.estimate = estimator.Update(InputOf(reading, Side::kLeft));
    out.printed.push_back(printed_sign.Update(InputOf(reading, Side::kLeft)));
    const Eigen::Isometry3d X_WS = SupportSoleInWorld(world, Side::kLeft);
    if (k > 0) rec.p_SCop = (X_WS.inverse() * world.last_cycle_contacts().p_WCop).head<2>();
    rec.sole_roll = RollPitch(X_WS.linear()).x();
    rec.sole_pitch = RollPitch(X_WS.linear()).y();
    // Tilted backwards: pitch < 0; to the left: roll < 0.
    const double tilt = -(how.axis == 0 ? rec.sole_pitch : rec.sole_roll);
    const double target = std::clamp(0.1 * (rec.t - 1.0), 0.0, 0.3);
    const double error = target - tilt;
    integral += error * 0.01;
    const double rate = k > 0 ? (tilt - last_tilt) / 0.01 : 0.0;
    last_tilt = tilt;
    const double f = kP * error - kD * rate + kI * integral;  // along the tilt direction
    // Backwards is -x; to the left is +y.
    world.SetExternalTorsoForce(how.axis == 0 ? Eigen::Vector3d(-f, 0, 0)
                                              : Eigen::Vector3d(0, f, 0));
    out.recs.push_back(rec);
    out.tilt.push_back(tilt);
    out.force.push_back(f);
    estimator.RecordCommand(stand);
    printed_sign.RecordCommand(stand);
    world.StepControlCycle(stand);
    if (world.Fallen()) break;
  }
  return out;
}

void CheckHandTilt(const HandTilt& how, const char* name) {
  const HandTiltResult r = RunHandTilt(how, 7);
  ASSERT_EQ(r.recs.size(), 700u) << "fell";
  const int i = how.axis;
  // Means over 0.5 s before the hand acts and over the last 2 s (held at 0.3 rad).
  const auto mean = [&](double t0, double t1, const std::function<double(size_t)>& f) {
    double sum = 0;
    int n = 0;
    for (size_t k = 0; k < r.recs.size(); ++k) {
      if (r.recs[k].t >= t0 - 1e-9 && r.recs[k].t < t1 - 1e-9) {
        sum += f(k);
        ++n;
      }
    }
    return sum / n;
  };
  const auto augmented = [&](size_t k) { return r.recs[k].estimate.p_SZmp[i]; };
  const auto plain = [&](size_t k) { return r.recs[k].estimate.p_SZmpCartTable[i]; };
  const auto printed = [&](size_t k) { return r.printed[k].p_SZmp[i]; };
  const auto cop = [&](size_t k) { return r.recs[k].p_SCop[i]; };
  const auto dtilt = [&](size_t k) {
    const ZmpEstimate& e = r.recs[k].estimate;
    return i == 0 ? e.model_tilt.pitch_rad - e.measured_tilt.pitch_rad
                  : e.model_tilt.roll_rad - e.measured_tilt.roll_rad;
  };
  const double b0 = 0.5, b1 = 1.0, h0 = 5.0, h1 = 7.0;
  const double tilt_held = mean(h0, h1, [&](size_t k) { return r.tilt[k]; });
  const double dtilt_held = mean(h0, h1, dtilt);
  // Movement towards the edge (> 0: towards it), mm.
  const double moved_aug = how.towards * (mean(h0, h1, augmented) - mean(b0, b1, augmented));
  const double moved_plain = how.towards * (mean(h0, h1, plain) - mean(b0, b1, plain));
  const double moved_printed = how.towards * (mean(h0, h1, printed) - mean(b0, b1, printed));
  std::printf("%s by hand: sole tilted %.3f rad (model - IMU %.3f rad), hand force %.1f N; CoP "
              "%.1f -> %.1f mm (edge %.1f mm); towards the edge: augmented moved %.1f mm, plain "
              "%.1f mm, printed P %.1f mm (30 mm/rad x model - IMU = %.1f mm)\n",
              name, tilt_held, dtilt_held, r.force.back(), mean(b0, b1, cop) * 1e3,
              mean(h0, h1, cop) * 1e3, how.edge_m * 1e3, moved_aug * 1e3, moved_plain * 1e3,
              moved_printed * 1e3, 30.0 * dtilt_held);
  std::printf("   t     tilt    CoP   augmented  plain  printed-P  [rad, mm]\n");
  for (size_t k = 50; k < r.recs.size(); k += 25) {
    std::printf("  %.2f  %.3f  %6.1f  %6.1f  %6.1f  %6.1f\n", r.recs[k].t, r.tilt[k],
                cop(k) * 1e3, augmented(k) * 1e3, plain(k) * 1e3, printed(k) * 1e3);
  }
  EXPECT_NEAR(tilt_held, 0.3, 0.01);
  EXPECT_NEAR(mean(h0, h1, cop), how.edge_m, 0.002);  // the foot stands on its edge
  EXPECT_NEAR(dtilt_held, tilt_held, 0.03);           // the IMU sees the tilt, the model not
  // The plain estimate does not move towards the edge (the servos' sag under the changed
  // load moves the model CoM by ~1.5 mm), the augmented one moves by 30 mm/rad times the
  // tilt difference towards it, the printed sign as far away from it.
  EXPECT_LT(std::abs(moved_plain), 0.003);
  EXPECT_GT(moved_aug, moved_plain + 0.8 * 0.030 * dtilt_held);
  EXPECT_GT(moved_aug, 0.006);
  EXPECT_LT(moved_printed, moved_plain - 0.8 * 0.030 * dtilt_held);

  // The Fig. 3a trace.
  const std::string path = ::testing::TempDir() + "zmp_hand_tilt_" + name + ".csv";
  std::ofstream csv(path);
  csv << "t_s,sole_tilt_rad,hand_force_N,cop_mm,zmp_augmented_mm,zmp_plain_mm,"
         "zmp_printed_sign_mm,model_minus_imu_rad\n";
  for (size_t k = 1; k < r.recs.size(); ++k) {
    csv << r.recs[k].t << ',' << r.tilt[k] << ',' << r.force[k] << ',' << cop(k) * 1e3 << ','
        << augmented(k) * 1e3 << ',' << plain(k) * 1e3 << ',' << printed(k) * 1e3 << ','
        << dtilt(k) << '\n';
  }
  std::printf("trace: %s\n", path.c_str());
}

TEST(ZmpEstimatorSim, TiltedBackwardsByHandTheAugmentedEstimateMovesTowardsTheHeel) {
  CheckHandTilt({0, kSoleBack, -1.0}, "backwards");
}

TEST(ZmpEstimatorSim, TiltedOverTheOuterEdgeByHandTheAugmentedEstimateMovesTowardsIt) {
  CheckHandTilt({1, kSoleOuter, +1.0}, "left");
}

}  // namespace
}  // namespace kickbench::harness
