#include "engine/synth.h"

#include <algorithm>
#include <cmath>

#include "engine/condition.h"
#include "engine/runner.h"
#include "harness/joint_drive.h"
#include "harness/random.h"
#include "harness/standing_sim.h"
#include "harness/trial.h"
#include "robot_model/pt2_motor_model.h"

namespace kickbench::engine {

JointLog SynthStepLog(const robot_model::RobotModel& model, const harness::WorldConfig& world, uint64_t seed,
                      const std::vector<std::string>& joints, const std::vector<double>& heights_rad, int hold_cycles) {
  const Eigen::VectorXd stand = model.Pose("stand");
  const double margin = 2.0 * M_PI / 180.0;
  std::vector<Eigen::VectorXd> commands(20, stand);  // a short rest first
  for (const std::string& name : joints) {
    const int j = model.JointIndex(name);
    const robot_model::Joint& joint = model.joints()[j];
    for (double h : heights_rad) {
      for (double sign : {1.0, -1.0}) {
        Eigen::VectorXd q = stand;
        q[j] = std::clamp(stand[j] + sign * h, joint.lower + margin, joint.upper - margin);
        commands.insert(commands.end(), hold_cycles, q);
        commands.insert(commands.end(), hold_cycles, stand);
      }
    }
  }
  harness::JointDriveOptions o;
  o.suspended = true;
  o.world = world;
  o.world.sensor_noise = true;
  o.seed = seed;
  const std::vector<Eigen::VectorXd> readings = harness::DriveJoints(model, o, commands);
  JointLog log;
  log.rig = Rig::kSuspended;
  log.joints = joints;
  const int n = static_cast<int>(commands.size());
  log.t.resize(n);
  log.cmd.resize(n, joints.size());
  log.meas.resize(n, joints.size());
  for (int i = 0; i < n; ++i) {
    log.t[i] = i * model.actuation().control_period;
    for (size_t c = 0; c < joints.size(); ++c) {
      const int j = model.JointIndex(joints[c]);
      log.cmd(i, c) = model.EnforceCoupling(commands[i])[j];
      log.meas(i, c) = readings[i][j];
    }
  }
  return log;
}

JointLog SynthKickLog(const robot_model::RobotModel& model, const KickCondition& condition_in, uint64_t seed, int index) {
  // The plant is the model with the overlay, observed by its noisy encoders: no robot-to-robot
  // variation or placement noise, which a replay could not know either.
  KickCondition condition = condition_in;
  condition.perturbations = harness::Perturbations::None();
  condition.perturbations.sensor_noise = true;
  const KickSetup setup(model);
  const harness::TrialSpec spec = setup.Spec(condition, seed, index);
  std::vector<int> legs;
  for (std::string_view name : robot_model::kLegJointNames) legs.push_back(model.JointIndex(std::string(name)));
  std::vector<double> t;
  std::vector<Eigen::VectorXd> cmd, meas;
  harness::RunTrial(model, spec, setup.Factory(condition),
                    [&](const harness::SimWorld&, const kickstack::Controller&, const harness::SensorReading& reading,
                        const Eigen::VectorXd& command) {
                      t.push_back(reading.time);
                      meas.push_back(reading.joint_angles);
                      cmd.push_back(model.EnforceCoupling(command));
                    });
  JointLog log;
  log.rig = Rig::kStanding;
  for (std::string_view name : robot_model::kLegJointNames) log.joints.emplace_back(name);
  const int n = static_cast<int>(t.size());
  log.t = Eigen::Map<const Eigen::VectorXd>(t.data(), n) - Eigen::VectorXd::Constant(n, t.empty() ? 0.0 : t[0]);
  log.cmd.resize(n, legs.size());
  log.meas.resize(n, legs.size());
  for (int i = 0; i < n; ++i) {
    for (size_t c = 0; c < legs.size(); ++c) {
      log.cmd(i, c) = cmd[i][legs[c]];
      log.meas(i, c) = meas[i][legs[c]];
    }
  }
  return log;
}

BallTrack SynthBallTrack(const robot_model::RobotModel& model, const harness::WorldConfig& world, uint64_t seed,
                         const BallTrackOptions& options) {
  harness::StandingSimOptions o;
  o.with_robot = false;
  o.world = world;
  o.world.sensor_noise = false;
  o.p_WBall = options.p_Start;
  o.ball_speed = options.speed_m_s;
  o.ball_heading = options.heading_rad;
  o.ball_sliding = options.sliding;
  o.duration = options.max_duration_s;
  const harness::StandingSimResult sim = harness::RunStandingSim(model, o);
  // The track ends 0.3 s after the ball has stopped (or at the end of the run).
  double end = sim.samples.back().time;
  for (const harness::StandingSimSample& s : sim.samples) {
    if (s.time > 0.1 && s.ball.v_WBall.head<2>().norm() < 1e-3) {
      end = std::min(end, s.time + 0.3);
      break;
    }
  }
  harness::Rng rng(harness::DeriveSeed(seed, "synth_ball_track"));
  std::vector<double> t;
  std::vector<Eigen::Vector2d> p;
  const double period = model.actuation().control_period;
  for (int i = 0;; ++i) {
    const double ti = i / options.rate_hz;
    if (ti > end) break;
    const size_t k = std::min(sim.samples.size() - 2, static_cast<size_t>(ti / period));
    const double a = std::clamp((ti - sim.samples[k].time) / period, 0.0, 1.0);
    const Eigen::Vector2d truth = ((1 - a) * sim.samples[k].ball.p_WBall + a * sim.samples[k + 1].ball.p_WBall).head<2>();
    const double sd = options.noise_sd_m + options.noise_per_m * truth.norm();
    const double nx = rng.Gaussian(0.0, sd);
    const double ny = rng.Gaussian(0.0, sd);
    t.push_back(ti);
    p.push_back(truth + Eigen::Vector2d(nx, ny));
  }
  BallTrack track;
  track.t = Eigen::Map<const Eigen::VectorXd>(t.data(), static_cast<Eigen::Index>(t.size()));
  track.p.resize(static_cast<Eigen::Index>(p.size()), 2);
  for (size_t i = 0; i < p.size(); ++i) track.p.row(static_cast<Eigen::Index>(i)) = p[i].transpose();
  return track;
}

std::vector<MeasuredKick> SynthKicks(const robot_model::RobotModel& model, const Suite& suite,
                                     const harness::EffectList& extra, const std::string& extra_source, uint64_t seed,
                                     const Executor& executor, double tape_sd_m) {
  const SuiteSetups setups(suite, model);  // the robots the suite asks for (mirror-symmetric, its own)
  harness::Rng rng(harness::DeriveSeed(seed, "synth_tape_measure"));
  std::vector<MeasuredKick> out;
  for (const SuiteCondition& sc : suite.conditions) {
    const KickCondition c = WithExtraEffects(sc.condition, extra, extra_source);
    // Trial seeds from `seed`, not the suite's: a replay through the suite draws other kicks,
    // as a real robot's are.
    for (const harness::TrialOutcome& o : RunCondition(setups.model(c), setups.setup(c), c, suite.trials, seed, executor)) {
      MeasuredKick k;
      k.condition = c.name;
      const double rx = rng.Gaussian(0.0, tape_sd_m), ry = rng.Gaussian(0.0, tape_sd_m);
      const double sx = rng.Gaussian(0.0, tape_sd_m), sy = rng.Gaussian(0.0, tape_sd_m);
      k.p_Rest = o.p_WBallRest + Eigen::Vector2d(rx, ry);
      k.has_fell = true;
      k.fell = o.fell;
      k.has_start = true;
      k.p_Start = o.p_WBallStart + Eigen::Vector2d(sx, sy);
      out.push_back(k);
    }
  }
  return out;
}

}  // namespace kickbench::engine
