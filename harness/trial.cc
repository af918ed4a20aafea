#include "harness/trial.h"

#include <algorithm>
#include <charconv>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <mutex>

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "harness/random.h"
#include "robot_model/leg_ik.h"
#include "robot_model/mirror.h"
#include "stats/csv_writer.h"

namespace kickbench::harness {
namespace {

// Per joint: true for the 12 leg joints; and the two foot links (the AnkleRoll children).
struct LegParts {
  std::vector<bool> is_leg_joint;
  std::vector<int> foot_links;
};

LegParts FindLegParts(const robot_model::RobotModel& model) {
  LegParts parts;
  parts.is_leg_joint.assign(model.num_joints(), false);
  for (robot_model::Side side : {robot_model::Side::kLeft, robot_model::Side::kRight}) {
    const robot_model::LegGeometry leg = robot_model::GetLegGeometry(model, side);
    for (int j : leg.joint_index) parts.is_leg_joint[j] = true;
    parts.foot_links.push_back(model.joints()[leg.joint_index[5]].child_link);
  }
  return parts;
}

// The points of the feet's floor shapes (ShapeEdgePoints) within 5 mm of the floor, in W.
std::vector<Eigen::Vector2d> SupportPoints(const robot_model::RobotModel& model, const LegParts& legs,
                                           const std::vector<Eigen::Isometry3d>& X_WL) {
  std::vector<Eigen::Vector2d> points;
  for (int i : legs.foot_links) {
    for (const robot_model::CollisionShape& s : model.links()[i].collisions) {
      if (!s.TouchesFloor()) continue;
      for (const Eigen::Vector3d& p_SEdge : robot_model::ShapeEdgePoints(s)) {
        const Eigen::Vector3d p = X_WL[i] * s.X_LS * p_SEdge;
        if (p.z() < 0.005) points.push_back(p.head<2>());
      }
    }
  }
  return points;
}

double Cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
}

double DistanceToSegment(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

}  // namespace

double DistanceOutsideConvexHull(std::vector<Eigen::Vector2d> pts, const Eigen::Vector2d& p) {
  if (pts.empty()) return 0.0;
  // Andrew's monotone chain.
  std::sort(pts.begin(), pts.end(), [](const auto& a, const auto& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  std::vector<Eigen::Vector2d> hull(2 * pts.size());
  size_t k = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && Cross(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
    hull[k++] = pts[i];
  }
  for (size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && Cross(hull[k - 2], hull[k - 1], pts[i - 1]) <= 0) --k;
    hull[k++] = pts[i - 1];
  }
  hull.resize(k > 1 ? k - 1 : k);
  if (hull.size() == 1) return (hull[0] - p).norm();
  bool inside = hull.size() >= 3;
  double d = 1e300;
  for (size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2d& a = hull[i];
    const Eigen::Vector2d& b = hull[(i + 1) % hull.size()];
    if (Cross(a, b, p) < 0) inside = false;
    d = std::min(d, DistanceToSegment(p, a, b));
  }
  return inside ? 0.0 : d;
}

kickstack::ControllerInput ToControllerInput(const SensorReading& reading) {
  kickstack::ControllerInput in;
  in.time_s = reading.time;
  in.joint_angles = reading.joint_angles;
  in.torso_roll = reading.torso_roll;
  in.torso_pitch = reading.torso_pitch;
  in.gyro = reading.gyro;
  in.accel = reading.accel;
  return in;
}

const char* TrialStatusName(TrialStatus status) {
  switch (status) {
    case TrialStatus::kOk: return "ok";
    case TrialStatus::kFell: return "fell";
    case TrialStatus::kTimeout: return "timeout";
    case TrialStatus::kNoContact: return "no_contact";
    case TrialStatus::kDiverged: return "diverged";
  }
  return "?";
}

uint64_t TrialSeed(uint64_t suite_seed, const std::string& condition, int index) {
  return DeriveSeed(DeriveSeed(suite_seed, condition), static_cast<uint64_t>(index));
}

namespace {

// The fast-forward's conditions (WorldConfig::fast_forward). Out of reach: the ball is 0.3 m
// from every link origin (a NAO leg is 0.3 m long, and the motion has ended) and not rolling
// towards the torso. Still: torso under 1 cm/s and 0.05 rad/s, every joint under 0.05 rad/s.
bool BallOutOfReach(const std::vector<Eigen::Isometry3d>& X, const BallState& ball) {
  for (const Eigen::Isometry3d& x : X) {
    if ((x.translation() - ball.p_WBall).head<2>().norm() < 0.3) return false;
  }
  return ball.v_WBall.head<2>().dot((ball.p_WBall - X[0].translation()).head<2>()) >= 0.0;
}

bool RobotStill(const RobotState& r) {
  return r.v_WT.norm() < 0.01 && r.w_WT.norm() < 0.05 && r.qdot.cwiseAbs().maxCoeff() < 0.05;
}

}  // namespace

TrialOutcome RunTrial(const robot_model::RobotModel& model, const TrialSpec& spec,
                      const ControllerFactory& factory, const TrialObserver& observer) {
  const Perturbations& pert = spec.perturbations;
  const LegParts legs = FindLegParts(model);
  Rng rng(DeriveSeed(spec.seed, "perturbations"));
  // Draw every perturbation in a fixed order, used or not, so that switching one off does
  // not change the others.
  WorldConfig config = spec.world;
  config.sensor_noise = pert.sensor_noise;
  config.mirrored_noise = spec.mirrored;
  config.ball.rolling_deceleration *= std::max(0.0, 1.0 + pert.rolling_deceleration.Sample(rng));
  // Draw j goes to joint mirror[j].joint (itself unless spec.mirrored).
  std::vector<robot_model::JointMirror> mirror(model.num_joints());
  for (int j = 0; j < model.num_joints(); ++j) mirror[j] = {j, 1.0};
  if (spec.mirrored) mirror = robot_model::JointMirrorMap(model);
  const double lateral = spec.mirrored ? -1.0 : 1.0;
  std::vector<JointVariation> variation(model.num_joints());
  for (int j = 0; j < model.num_joints(); ++j) {
    JointVariation& v = variation[mirror[j].joint];
    v.gain_scale = std::max(0.2, 1.0 + pert.actuator_gain.Sample(rng));
    v.torque_scale = std::max(0.2, 1.0 + pert.actuator_torque.Sample(rng));
    const bool worn = rng.Uniform() < pert.worn_joint_probability;
    if (worn && legs.is_leg_joint[mirror[j].joint]) v.delay_cycles = model.actuation().delay_cycles + 1;
  }
  Eigen::VectorXd q0 = model.Pose(spec.initial_pose);
  for (int j = 0; j < model.num_joints(); ++j) {
    const double noise = pert.initial_joint.Sample(rng);
    if (legs.is_leg_joint[mirror[j].joint]) q0[mirror[j].joint] += mirror[j].sign * noise;
  }
  // A coupled joint follows its leader (RHipYawPitch = LHipYawPitch); in the mirror image the
  // leader takes the value drawn for the follower's mirror, which is the leader itself.
  for (int j = 0; spec.mirrored && j < model.num_joints(); ++j) {
    const robot_model::Joint& joint = model.joints()[j];
    if (joint.mimic_joint >= 0 && mirror[joint.mimic_joint].joint == j) {
      q0[joint.mimic_joint] = (q0[j] - joint.mimic_offset) / joint.mimic_multiplier;
    }
  }
  q0 = model.ClampToLimits(q0);
  // y before x: the order of the first release (kept so that its results stay reproducible).
  const double ball_offset_y = lateral * pert.ball_placement.Sample(rng);
  const Eigen::Vector2d ball_offset(pert.ball_placement.Sample(rng), ball_offset_y);
  const double perception_y = lateral * pert.ball_perception.Sample(rng);
  const Eigen::Vector2d perception(pert.ball_perception.Sample(rng), perception_y);

  TrialOutcome out;
  out.condition = spec.condition;
  out.index = spec.index;
  out.seed = spec.seed;

  SimWorld world(model, config, spec.seed, variation);
  world.PlaceRobotStanding(q0);
  const double r = config.ball.radius;
  out.p_WBallStart = spec.p_WBall + ball_offset;
  world.PlaceBall(Eigen::Vector3d(out.p_WBallStart.x(), out.p_WBallStart.y(), r));

  TrialContext context;
  context.p_WBall_perceived = out.p_WBallStart + perception;
  context.seed = DeriveSeed(spec.seed, "controller");
  std::unique_ptr<kickstack::Controller> controller = factory(model, spec, context);

  const double period = model.actuation().control_period;
  const int max_cycles = static_cast<int>(std::lround(spec.max_duration / period));
  std::vector<Eigen::Isometry3d> X_prev = world.LinkPosesFromBullet();
  int rest_cycles = 0;
  bool ended = false, diverged = false;
  const bool fast_forward = config.fast_forward && config.effects.field_slope_rad == 0.0;
  for (int k = 0; k < max_cycles && !ended; ++k) {
    if (world.robot_released()) {
      // The fast-forward: the ball alone until it rests (the robot no longer matters).
      world.StepControlCycle(world.servo_targets());
      const BallState ball = world.ball_state();
      if (!ball.p_WBall.allFinite() || ball.v_WBall.norm() > 100) {
        out.divergence = DivergenceDiagnostic(world);
        out.status = TrialStatus::kDiverged;
        diverged = true;
        break;
      }
      rest_cycles = ball.v_WBall.head<2>().norm() < spec.ball_rest_speed ? rest_cycles + 1 : 0;
      if (rest_cycles >= 10) ended = true;
      continue;
    }
    const SensorReading reading = world.ReadSensors();
    const Eigen::VectorXd command = controller->Step(ToControllerInput(reading));
    world.StepControlCycle(command);
    if (observer) observer(world, *controller, reading, command);
    if (out.motion_end_time_s < 0 && controller->Done()) out.motion_end_time_s = world.time();
    // A blown-up state ends the trial at once, before anything reads it as a fall or a kick.
    out.divergence = DivergenceDiagnostic(world);
    if (!out.divergence.empty()) {
      out.status = TrialStatus::kDiverged;
      diverged = true;
      ended = true;
      break;
    }

    const std::vector<Eigen::Isometry3d> X = world.LinkPosesFromBullet();
    const ContactSummary& contacts = world.last_cycle_contacts();
    if (out.contact_time_s < 0 && contacts.ball_robot_link >= 0) {
      out.contact_time_s = world.time();
      out.contact_link = model.links()[contacts.ball_robot_link].name;
      out.contact_link_speed_m_s =
          (X[contacts.ball_robot_link].translation() - X_prev[contacts.ball_robot_link].translation()).norm() /
          period;
    }
    const bool fallen = world.Fallen();
    if (fallen && !out.fell) out.fell = true;
    if (!out.fell && contacts.floor_normal_force > 0) {
      out.max_zmp_excursion_m = std::max(
          out.max_zmp_excursion_m, DistanceOutsideConvexHull(SupportPoints(model, legs, X), contacts.p_WCop.head<2>()));
    }
    X_prev = X;

    const BallState ball = world.ball_state();
    rest_cycles = ball.v_WBall.head<2>().norm() < spec.ball_rest_speed ? rest_cycles + 1 : 0;
    const bool motion_over = controller->Done() || out.fell;
    if (motion_over && rest_cycles >= 10 && (out.contact_time_s >= 0 || world.time() > out.motion_end_time_s + 1.0)) {
      ended = true;
    } else if (fast_forward && motion_over && out.contact_time_s >= 0 && BallOutOfReach(X, ball) &&
               (out.fell || RobotStill(world.robot_state()))) {
      world.ReleaseRobot();
    }
  }
  out.sim_time_s = world.time();
  const ImpactRecord& impact = world.impact();
  if (impact.contact_time >= 0) {
    out.v_WImpactPoint = impact.v_WContactPoint;
    out.separation_time_s = impact.separation_time;
    out.v_WBallLaunch = impact.v_WBallLaunch;
    out.w_WBallLaunch = impact.w_WBallLaunch;
  }
  const BallState ball = world.ball_state();
  out.p_WBallRest = ball.p_WBall.head<2>();
  const Eigen::Vector2d d = out.p_WBallRest - out.p_WBallStart;
  out.distance_m = d.norm();
  const Eigen::Vector2d dir(std::cos(spec.kick_direction), std::sin(spec.kick_direction));
  out.angle_rad = out.distance_m > 0 ? std::atan2(dir.x() * d.y() - dir.y() * d.x(), dir.dot(d)) : 0.0;
  if (!diverged) {
    if (out.fell) {
      out.status = TrialStatus::kFell;
    } else if (!ended) {
      out.status = TrialStatus::kTimeout;
    } else if (out.contact_time_s < 0) {
      out.status = TrialStatus::kNoContact;
    } else {
      out.status = TrialStatus::kOk;
    }
  }
  return out;
}

std::string DivergenceDiagnostic(const SimWorld& world) {
  const auto at = [&](const std::string& what, double value, const char* unit, double limit) {
    char buf[160];
    if (std::isfinite(value)) {
      std::snprintf(buf, sizeof buf, "t = %.3f s: %s %.6g %s (limit %g)", world.time(), what.c_str(), value, unit, limit);
    } else {
      std::snprintf(buf, sizeof buf, "t = %.3f s: %s %g (not finite)", world.time(), what.c_str(), value);
    }
    return std::string(buf);
  };
  const auto bad = [](double v, double limit) { return !std::isfinite(v) || std::abs(v) > limit; };
  const RobotState r = world.robot_state();
  const Eigen::Vector3d p = r.X_WT.translation();
  if (!r.X_WT.matrix().allFinite() || p.norm() > 1e3) {
    return at("torso position", r.X_WT.matrix().allFinite() ? p.norm() : NAN, "m", 1e3);
  }
  if (bad(r.v_WT.norm(), 100)) return at("torso speed", r.v_WT.norm(), "m/s", 100);
  if (bad(r.w_WT.norm(), 1000)) return at("torso angular speed", r.w_WT.norm(), "rad/s", 1000);
  const robot_model::RobotModel& model = world.model();
  for (int j = 0; j < model.num_joints(); ++j) {
    if (!std::isfinite(r.q[j])) return at("joint " + model.joints()[j].name + " angle", r.q[j], "rad", 0);
    if (bad(r.qdot[j], 500)) return at("joint " + model.joints()[j].name + " speed", r.qdot[j], "rad/s", 500);
  }
  if (world.config().with_ball) {
    const BallState b = world.ball_state();
    if (!b.p_WBall.allFinite() || b.p_WBall.norm() > 1e3) return at("ball position", b.p_WBall.norm(), "m", 1e3);
    if (bad(b.v_WBall.norm(), 100)) return at("ball speed", b.v_WBall.norm(), "m/s", 100);
  }
  return "";
}

std::vector<TrialOutcome> RunTrials(const robot_model::RobotModel& model,
                                    const std::vector<TrialSpec>& specs,
                                    const ControllerFactory& factory, int threads,
                                    const std::function<void(int done)>& progress) {
  std::vector<TrialOutcome> outcomes(specs.size());
  std::atomic<int> done{0};
  std::mutex progress_mutex;
  tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
  arena.execute([&] {
    tbb::parallel_for(size_t{0}, specs.size(), [&](size_t i) {
      outcomes[i] = RunTrial(model, specs[i], factory);
      const int n = ++done;
      if (progress) {
        std::lock_guard<std::mutex> lock(progress_mutex);
        progress(n);
      }
    });
  });
  return outcomes;
}

void AddTrialColumns(const TrialOutcome& o, stats::CsvWriter* csv) {
  // Numbers in the shortest text that reads back as the same double: the file holds the
  // outcome exactly.
  csv->Text("condition", o.condition);
  csv->Integer("trial", o.index);
  csv->Unsigned("seed", o.seed);
  csv->Text("status", TrialStatusName(o.status));
  csv->Integer("fell", o.fell ? 1 : 0);
  csv->Number("ball_start_x_m", o.p_WBallStart.x());
  csv->Number("ball_start_y_m", o.p_WBallStart.y());
  csv->Number("ball_rest_x_m", o.p_WBallRest.x());
  csv->Number("ball_rest_y_m", o.p_WBallRest.y());
  csv->Number("distance_m", o.distance_m);
  csv->Number("angle_deg", o.angle_rad * 180.0 / M_PI);
  csv->Number("contact_time_s", o.contact_time_s);
  csv->Text("contact_link", o.contact_link.empty() ? "none" : o.contact_link);
  csv->Number("contact_link_speed_m_s", o.contact_link_speed_m_s);
  csv->Number("max_zmp_excursion_m", o.max_zmp_excursion_m);
  csv->Number("motion_end_time_s", o.motion_end_time_s);
  csv->Number("sim_time_s", o.sim_time_s);
  csv->Number("impact_point_vx_m_s", o.v_WImpactPoint.x());
  csv->Number("impact_point_vy_m_s", o.v_WImpactPoint.y());
  csv->Number("impact_point_vz_m_s", o.v_WImpactPoint.z());
  csv->Number("separation_time_s", o.separation_time_s);
  csv->Number("ball_launch_vx_m_s", o.v_WBallLaunch.x());
  csv->Number("ball_launch_vy_m_s", o.v_WBallLaunch.y());
  csv->Number("ball_launch_vz_m_s", o.v_WBallLaunch.z());
  csv->Number("ball_spin_x_rad_s", o.w_WBallLaunch.x());
  csv->Number("ball_spin_y_rad_s", o.w_WBallLaunch.y());
  csv->Number("ball_spin_z_rad_s", o.w_WBallLaunch.z());
  csv->EndRow();
}

std::string TrialsCsv(const std::vector<TrialOutcome>& outcomes) {
  stats::CsvWriter csv;
  for (const TrialOutcome& o : outcomes) AddTrialColumns(o, &csv);
  return outcomes.empty() ? TrialsCsvHeader() : csv.str();
}

std::string TrialsCsvHeader() {
  stats::CsvWriter csv;
  AddTrialColumns(TrialOutcome{}, &csv);
  return csv.Header();
}

std::string TrialCsvRow(const TrialOutcome& outcome) {
  stats::CsvWriter csv;
  AddTrialColumns(outcome, &csv);
  return csv.Rows();
}

}  // namespace kickbench::harness
