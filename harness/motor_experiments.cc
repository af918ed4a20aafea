// The motor experiments on the simulated robot. See motor_experiments.h.
#include "harness/motor_experiments.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>

#include <tbb/parallel_for.h>

#include "harness/random.h"
#include "harness/world.h"
#include "robot_model/units.h"

#include "text/echo.h"

namespace kickbench::harness {
namespace {

namespace rm = kickbench::robot_model;


double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

// Runs body(i) for i in [0, n): in TBB tasks or serially. Each i writes only its own slot.
template <typename Body>
void ForEach(int n, bool parallel, const Body& body) {
  if (parallel && n > 1) {
    tbb::parallel_for(0, n, [&](int i) { body(i); });
  } else {
    for (int i = 0; i < n; ++i) body(i);
  }
}

// The experiment's simulations as tasks of `tasks` (or of a local map), results as bytes.
std::vector<std::string> RunTasks(const TaskMap* tasks, bool parallel, int n,
                                  const std::function<std::string(int)>& task) {
  return tasks ? tasks->Map(n, task) : LocalTaskMap(parallel).Map(n, task);
}

void PutResponses(const std::vector<rm::StepResponse>& responses, TaskBytesWriter* out) {
  out->Put<uint64_t>(responses.size());
  for (const rm::StepResponse& r : responses) {
    out->PutString(r.joint);
    out->Put<int>(r.step_id);
    out->Put<int>(r.first_line);
    out->PutDoubles(r.t_s);
    out->PutDoubles(r.command_rad);
    out->PutDoubles(r.measured_rad);
  }
}

std::vector<rm::StepResponse> GetResponses(TaskBytesReader* in) {
  std::vector<rm::StepResponse> responses(in->Get<uint64_t>());
  for (rm::StepResponse& r : responses) {
    r.joint = in->GetString();
    r.step_id = in->Get<int>();
    r.first_line = in->Get<int>();
    r.t_s = in->GetDoubles();
    r.command_rad = in->GetDoubles();
    r.measured_rad = in->GetDoubles();
  }
  return responses;
}

int MotorIndex(std::string_view name) {
  for (int m = 0; m < kNumLegMotors; ++m) {
    if (kLegMotorNames[m] == name) return m;
  }
  return -1;
}

// The joints a motor drives: itself, and RHipYawPitch for the LHipYawPitch motor.
std::vector<int> MotorJoints(const rm::RobotModel& model, int motor) {
  std::vector<int> joints = {model.JointIndex(std::string(kLegMotorNames[motor]))};
  if (kLegMotorNames[motor] == "LHipYawPitch") joints.push_back(model.JointIndex("RHipYawPitch"));
  return joints;
}

void ValidateRig(const SuspendedRigOptions& rig, const char* where) {
  if (!(rig.torso_height_m > 0.45 && rig.torso_height_m < 10.0)) {
    throw std::invalid_argument(std::string(where) +
                                ": torso_height_m: expected a height in (0.45, 10) m so that the "
                                "hanging feet clear the floor, got " +
                                std::to_string(rig.torso_height_m));
  }
  if (rig.solver_iterations < 0 || rig.solver_iterations > 10000) {
    throw std::invalid_argument(std::string(where) +
                                ": solver_iterations: expected 0 (default) .. 10000, got " +
                                std::to_string(rig.solver_iterations));
  }
  if (rig.settle_cycles < 0) {
    throw std::invalid_argument(std::string(where) + ": settle_cycles: expected >= 0, got " +
                                std::to_string(rig.settle_cycles));
  }
}

// The model the rig's worlds run on: `model`, or a copy with another encoder noise.
class RigModel {
 public:
  RigModel(const rm::RobotModel& model, const SuspendedRigOptions& rig) : model_(&model) {
    if (rig.encoder_noise_sd_deg >= 0.0) {
      copy_.emplace(model);
      rm::EncoderParams encoder = model.encoder();
      encoder.noise_sd = rig.encoder_noise_sd_deg * kRadPerDeg;
      copy_->SetSensorParams(encoder, model.imu());
      model_ = &*copy_;
    }
  }
  const rm::RobotModel& get() const { return *model_; }

 private:
  const rm::RobotModel* model_;
  std::optional<rm::RobotModel> copy_;
};

// A suspended robot at rest in `q_rest` after the rig's settling.
std::unique_ptr<SimWorld> MakeSuspendedWorld(const rm::RobotModel& model,
                                             const RobotVariant& robot,
                                             const SuspendedRigOptions& rig,
                                             const Eigen::VectorXd& q_rest, uint64_t seed) {
  WorldConfig config;
  config.fixed_base = true;
  config.with_ball = false;
  config.sensor_noise = rig.sensor_noise;
  if (rig.solver_iterations > 0) config.solver_iterations = rig.solver_iterations;
  ApplyEffects(rig.effects, rig.effects_source, model, &config);
  auto world = std::make_unique<SimWorld>(model, config, seed, robot.variation);
  Eigen::Isometry3d X_WT = Eigen::Isometry3d::Identity();
  X_WT.translation().z() = rig.torso_height_m;
  world->PlaceRobot(X_WT, q_rest);
  for (int k = 0; k < rig.settle_cycles; ++k) {
    world->ReadSensors();
    world->StepControlCycle(q_rest);
  }
  return world;
}

double Clamp(double x, double lo, double hi) { return std::min(std::max(x, lo), hi); }

// Mean, variance and extremes of the errors e (rad).
TrackingError Summarise(const std::string& joint, const std::vector<double>& e) {
  TrackingError t;
  t.joint = joint;
  t.num_samples = static_cast<int>(e.size());
  if (e.empty()) return t;
  double sum = 0.0, sum_abs = 0.0;
  for (double x : e) {
    sum += x;
    sum_abs += std::abs(x);
    t.max_abs_error_rad = std::max(t.max_abs_error_rad, std::abs(x));
  }
  t.mean_error_rad = sum / e.size();
  t.mean_abs_error_rad = sum_abs / e.size();
  double ss = 0.0;
  for (double x : e) ss += (x - t.mean_error_rad) * (x - t.mean_error_rad);
  t.variance_rad2 = e.size() > 1 ? ss / (e.size() - 1) : 0.0;
  return t;
}

std::string Fixed(double value, int digits) {
  if (!std::isfinite(value)) return "-";
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*f", digits, value);
  return buffer;
}

// The paper's Table 1 joints (all leg joints but RHipYawPitch, whose motor is LHipYawPitch's).
bool InPaperTable1(std::string_view joint) {
  for (const PaperJointError& p : kPaperTable1) {
    if (p.joint == joint) return true;
  }
  return false;
}

}  // namespace

// ---------------------------------------------------------------------------------------

RobotVariant MakeRobotVariant(const rm::RobotModel& model, int index,
                              const RobotFamilyOptions& family) {
  if (index < 0) {
    throw std::invalid_argument("robot variant: expected an index >= 0, got " +
                                std::to_string(index));
  }
  auto check_spread = [](double s, const char* name) {
    if (!(s >= 0.0 && s < 1.0)) {
      throw std::invalid_argument(std::string("robot family: ") + name +
                                  ": expected a spread in [0, 1), got " + text::Number(s));
    }
  };
  check_spread(family.gain_spread, "gain_spread");
  check_spread(family.torque_spread, "torque_spread");
  check_spread(family.velocity_spread, "velocity_spread");
  check_spread(family.armature_spread, "armature_spread");
  if (!(family.worn_probability >= 0.0 && family.worn_probability <= 1.0)) {
    throw std::invalid_argument("robot family: worn_probability: expected a probability, got " +
                                std::to_string(family.worn_probability));
  }
  if (family.worn_delay_cycles < 1) {
    throw std::invalid_argument("robot family: worn_delay_cycles: expected >= 1, got " +
                                std::to_string(family.worn_delay_cycles));
  }
  RobotVariant robot;
  robot.index = index;
  robot.variation.assign(model.num_joints(), JointVariation{});
  robot.delay_cycles.assign(model.num_joints(), model.actuation().delay_cycles);
  Rng rng(DeriveSeed(DeriveSeed(family.seed, "robot"), static_cast<uint64_t>(index)));
  for (int m = 0; m < kNumLegMotors; ++m) {
    // Always draw all five numbers, so that a motor's draws never depend on another's.
    JointVariation v;
    v.gain_scale = 1.0 + family.gain_spread * rng.Uniform(-1.0, 1.0);
    v.torque_scale = 1.0 + family.torque_spread * rng.Uniform(-1.0, 1.0);
    v.velocity_scale = 1.0 + family.velocity_spread * rng.Uniform(-1.0, 1.0);
    v.armature_scale = 1.0 + family.armature_spread * rng.Uniform(-1.0, 1.0);
    const bool worn = index >= 1 && rng.Uniform() < family.worn_probability;
    if (worn) {
      v.delay_cycles = family.worn_delay_cycles;
      robot.worn_motors.emplace_back(kLegMotorNames[m]);
    }
    for (int j : MotorJoints(model, m)) {
      robot.variation[j] = v;
      if (worn) robot.delay_cycles[j] = family.worn_delay_cycles;
    }
  }
  return robot;
}

// ---------------------------------------------------------------------------------------

std::vector<rm::StepResponse> RecordStepResponses(const rm::RobotModel& model,
                                                  const RobotVariant& robot,
                                                  const StepRecordingOptions& options,
                                                  const std::vector<std::string>& motors) {
  ValidateRig(options.rig, "step recording");
  if (options.step_heights_deg.empty()) {
    throw std::invalid_argument("step recording: step_heights_deg: expected at least one height");
  }
  for (double h : options.step_heights_deg) {
    if (!(h > 0.0 && h <= 90.0)) {
      throw std::invalid_argument("step recording: step_heights_deg: expected heights in (0, 90] "
                                  "deg, got " + text::Number(h));
    }
  }
  if (options.samples_per_step < 10) {
    throw std::invalid_argument("step recording: samples_per_step: expected >= 10, got " +
                                std::to_string(options.samples_per_step));
  }
  std::vector<int> motor_list;
  if (motors.empty()) {
    for (int m = 0; m < kNumLegMotors; ++m) motor_list.push_back(m);
  } else {
    for (const std::string& name : motors) {
      const int m = MotorIndex(name);
      if (m < 0) {
        throw std::invalid_argument("step recording: motor '" + name +
                                    "': expected a leg motor (LHipYawPitch, LHipRoll, ..., "
                                    "RAnkleRoll; RHipYawPitch is driven by LHipYawPitch)");
      }
      motor_list.push_back(m);
    }
  }
  const RigModel rig_model(model, options.rig);
  const rm::RobotModel& sim_model = rig_model.get();
  const Eigen::VectorXd q_rest = sim_model.EnforceCoupling(sim_model.Pose(options.rig.pose));
  const double dt = sim_model.actuation().control_period;

  const auto record_motor = [&](int i) {
    const int motor = motor_list[i];
    const std::vector<int> joints = MotorJoints(sim_model, motor);
    const int j = joints.front();
    const rm::Joint& joint = sim_model.joints()[j];
    auto world = MakeSuspendedWorld(
        sim_model, robot, options.rig, q_rest,
        DeriveSeed(DeriveSeed(options.seed, "steps"), static_cast<uint64_t>(robot.index * 64 + motor)));
    std::vector<rm::StepResponse> out;
    int step_id = 0;
    const double margin = options.limit_margin_deg * kRadPerDeg;
    auto record = [&](double target) {
      Eigen::VectorXd command = q_rest;
      command[j] = target;
      command = sim_model.EnforceCoupling(command);
      std::vector<rm::StepResponse> responses(joints.size());
      for (size_t r = 0; r < joints.size(); ++r) {
        responses[r].joint = sim_model.joints()[joints[r]].name;
        responses[r].step_id = step_id;
      }
      for (int k = 0; k < options.samples_per_step; ++k) {
        const SensorReading reading = world->ReadSensors();
        for (size_t r = 0; r < joints.size(); ++r) {
          responses[r].t_s.push_back(k * dt);
          responses[r].command_rad.push_back(command[joints[r]]);
          responses[r].measured_rad.push_back(reading.joint_angles[joints[r]]);
        }
        world->StepControlCycle(command);
      }
      for (auto& r : responses) out.push_back(std::move(r));
      ++step_id;
    };
    for (double h_deg : options.step_heights_deg) {
      for (double sign : {1.0, -1.0}) {
        const double target =
            Clamp(q_rest[j] + sign * h_deg * kRadPerDeg, joint.lower + margin, joint.upper - margin);
        record(target);     // away from the rest
        record(q_rest[j]);  // and back
      }
    }
    TaskBytesWriter bytes;
    PutResponses(out, &bytes);
    return bytes.Take();
  };
  std::vector<rm::StepResponse> all;
  for (const std::string& bytes :
       RunTasks(options.tasks, options.parallel, static_cast<int>(motor_list.size()), record_motor)) {
    TaskBytesReader in(bytes);
    for (rm::StepResponse& r : GetResponses(&in)) all.push_back(std::move(r));
  }
  return all;
}

// ---------------------------------------------------------------------------------------

std::vector<int> DelayExperimentResult::Histogram() const {
  std::vector<int> counts(watch_cycles + 1, 0);
  for (const DelayTrial& t : trials) ++counts[t.delay_cycles < 0 ? 0 : t.delay_cycles];
  return counts;
}

std::vector<int> DelayExperimentResult::Histogram(int robot, int motor) const {
  std::vector<int> counts(watch_cycles + 1, 0);
  for (const DelayTrial& t : trials) {
    if (t.robot == robot && t.motor == motor) ++counts[t.delay_cycles < 0 ? 0 : t.delay_cycles];
  }
  return counts;
}

double DelayExperimentResult::MeanEarlyChange(int max_cycles) const {
  double sum = 0.0;
  int n = 0;
  for (const DelayTrial& t : trials) {
    if (t.delay_cycles >= 1 && t.delay_cycles <= max_cycles) {
      sum += std::abs(t.first_change_rad);
      ++n;
    }
  }
  return n > 0 ? sum / n : std::numeric_limits<double>::quiet_NaN();
}

DelayExperimentResult RunDelayExperiment(const rm::RobotModel& model,
                                         const DelayExperimentOptions& options) {
  ValidateRig(options.rig, "delay experiment");
  if (options.num_robots < 1 || options.trials_per_motor < 1) {
    throw std::invalid_argument("delay experiment: expected num_robots >= 1 and "
                                "trials_per_motor >= 1, got " + std::to_string(options.num_robots) +
                                " and " + std::to_string(options.trials_per_motor));
  }
  if (!(options.min_move_deg > 0.0 && options.max_move_deg >= options.min_move_deg &&
        options.max_excursion_deg >= options.max_move_deg)) {
    throw std::invalid_argument("delay experiment: expected 0 < min_move_deg <= max_move_deg <= "
                                "max_excursion_deg");
  }
  if (options.watch_cycles < 1 || options.hold_cycles <= options.watch_cycles) {
    throw std::invalid_argument("delay experiment: expected 1 <= watch_cycles < hold_cycles, got " +
                                std::to_string(options.watch_cycles) + " and " +
                                std::to_string(options.hold_cycles));
  }
  const RigModel rig_model(model, options.rig);
  const rm::RobotModel& sim_model = rig_model.get();
  const Eigen::VectorXd q_rest = sim_model.EnforceCoupling(sim_model.Pose(options.rig.pose));

  DelayExperimentResult result;
  result.watch_cycles = options.watch_cycles;
  result.period_s = sim_model.actuation().control_period;
  for (int r = 0; r < options.num_robots; ++r) {
    result.robots.push_back(MakeRobotVariant(sim_model, r, options.family));
  }
  const int num_trials = options.trials_per_motor;
  result.trials.resize(static_cast<size_t>(options.num_robots) * num_trials * kNumLegMotors);
  auto slot = [&](int robot, int trial, int motor) -> DelayTrial& {
    return result.trials[(static_cast<size_t>(robot) * num_trials + trial) * kNumLegMotors + motor];
  };
  // The moves of motor m of robot r come from their own stream, the same in both modes.
  auto move_rng = [&](int robot, int motor) {
    return Rng(DeriveSeed(DeriveSeed(options.seed, "delay-moves"),
                          static_cast<uint64_t>(robot * 64 + motor)));
  };
  // One world running the trials of `motors` (all at once in each trial).
  // Returns them as bytes: each trial's (trial, motor) slot, delay, move and first change.
  auto run = [&](int robot, const std::vector<int>& motors, uint64_t world_seed) {
    std::vector<DelayTrial> trials(static_cast<size_t>(num_trials) * motors.size());
    auto mine = [&](int trial, int motor_in_list) -> DelayTrial& {
      return trials[static_cast<size_t>(trial) * motors.size() + motor_in_list];
    };
    auto world = MakeSuspendedWorld(sim_model, result.robots[robot], options.rig, q_rest, world_seed);
    std::vector<Rng> rngs;
    std::vector<int> joint(motors.size());
    for (size_t i = 0; i < motors.size(); ++i) {
      rngs.push_back(move_rng(robot, motors[i]));
      joint[i] = MotorJoints(sim_model, motors[i]).front();
    }
    Eigen::VectorXd command = q_rest;
    for (int trial = 0; trial < num_trials; ++trial) {
      for (size_t i = 0; i < motors.size(); ++i) {
        const int j = joint[i];
        const double size = rngs[i].Uniform(options.min_move_deg, options.max_move_deg) * kRadPerDeg;
        double move = rngs[i].Uniform() < 0.5 ? -size : size;
        if (std::abs(command[j] + move - q_rest[j]) > options.max_excursion_deg * kRadPerDeg) move = -move;
        command[j] += move;
        DelayTrial& t = mine(trial, static_cast<int>(i));
        t.robot = robot;
        t.motor = motors[i];
        t.trial = trial;
        t.move_rad = move;
      }
      command = sim_model.EnforceCoupling(command);
      const SensorReading r0 = world->ReadSensors();
      world->StepControlCycle(command);
      for (int k = 1; k < options.hold_cycles; ++k) {
        const SensorReading r = world->ReadSensors();
        if (k <= options.watch_cycles) {
          for (size_t i = 0; i < motors.size(); ++i) {
            DelayTrial& t = mine(trial, static_cast<int>(i));
            const int j = joint[i];
            if (t.delay_cycles < 0 && r.joint_angles[j] != r0.joint_angles[j]) {
              t.delay_cycles = k;
              t.first_change_rad = r.joint_angles[j] - r0.joint_angles[j];
            }
          }
        }
        world->StepControlCycle(command);
      }
    }
    TaskBytesWriter out;
    for (const DelayTrial& t : trials) {
      out.Put<int>(t.trial);
      out.Put<int>(t.motor);
      out.Put<int>(t.delay_cycles);
      out.Put<double>(t.move_rad);
      out.Put<double>(t.first_change_rad);
    }
    return out.Take();
  };
  // Each world's trials into their slots of the result.
  const auto place = [&](int robot, const std::string& bytes) {
    TaskBytesReader in(bytes);
    while (!in.AtEnd()) {
      const int trial = in.Get<int>(), motor = in.Get<int>();
      DelayTrial& t = slot(robot, trial, motor);
      t.robot = robot;
      t.trial = trial;
      t.motor = motor;
      t.delay_cycles = in.Get<int>();
      t.move_rad = in.Get<double>();
      t.first_change_rad = in.Get<double>();
    }
  };
  const uint64_t world_seeds = DeriveSeed(options.seed, "delay-world");
  if (options.simultaneous) {
    std::vector<int> all(kNumLegMotors);
    for (int m = 0; m < kNumLegMotors; ++m) all[m] = m;
    const std::vector<std::string> worlds = RunTasks(options.tasks, options.parallel, options.num_robots, [&](int robot) {
      return run(robot, all, DeriveSeed(world_seeds, static_cast<uint64_t>(robot)));
    });
    for (int robot = 0; robot < options.num_robots; ++robot) place(robot, worlds[robot]);
  } else {
    const std::vector<std::string> worlds =
        RunTasks(options.tasks, options.parallel, options.num_robots * kNumLegMotors, [&](int task) {
          const int robot = task / kNumLegMotors, motor = task % kNumLegMotors;
          return run(robot, {motor}, DeriveSeed(world_seeds, static_cast<uint64_t>(1000 + robot * 64 + motor)));
        });
    for (int task = 0; task < options.num_robots * kNumLegMotors; ++task) place(task / kNumLegMotors, worlds[task]);
  }
  return result;
}

// ---------------------------------------------------------------------------------------

std::vector<Eigen::VectorXd> WalkingLikeCommands(const rm::RobotModel& model,
                                                 const WalkingMotionOptions& motion,
                                                 const std::string& pose) {
  if (!(motion.duration_s > 0.0 && motion.duration_s <= 600.0) || !(motion.steps_per_s > 0.0) ||
      !(motion.ramp_s >= 0.0)) {
    throw std::invalid_argument("walking motion: expected duration_s in (0, 600], steps_per_s > 0 "
                                "and ramp_s >= 0");
  }
  const double dt = model.actuation().control_period;
  const int n = static_cast<int>(std::lround(motion.duration_s / dt));
  const Eigen::VectorXd q0 = model.EnforceCoupling(model.Pose(pose));
  const double omega = 2.0 * M_PI * motion.steps_per_s / 2.0;
  struct Leg {
    int hip_pitch, knee, ankle_pitch, hip_roll, ankle_roll;
    double phase;
  };
  const Leg legs[2] = {
      {model.JointIndex("LHipPitch"), model.JointIndex("LKneePitch"),
       model.JointIndex("LAnklePitch"), model.JointIndex("LHipRoll"),
       model.JointIndex("LAnkleRoll"), 0.0},
      {model.JointIndex("RHipPitch"), model.JointIndex("RKneePitch"),
       model.JointIndex("RAnklePitch"), model.JointIndex("RHipRoll"),
       model.JointIndex("RAnkleRoll"), M_PI}};
  const int hip_yaw_pitch = model.JointIndex("LHipYawPitch");
  std::vector<Eigen::VectorXd> commands;
  commands.reserve(n);
  for (int k = 0; k < n; ++k) {
    const double t = k * dt;
    const double a = t < motion.ramp_s ? 0.5 * (1.0 - std::cos(M_PI * t / motion.ramp_s)) : 1.0;
    const double phi = omega * t;
    Eigen::VectorXd q = q0;
    for (const Leg& leg : legs) {
      const double s = std::sin(phi + leg.phase);
      const double d_hip = -a * motion.hip_pitch_amplitude_deg * kRadPerDeg * s;
      const double d_knee = a * motion.knee_lift_deg * kRadPerDeg * std::max(0.0, s) * std::max(0.0, s);
      q[leg.hip_pitch] += d_hip;
      q[leg.knee] += d_knee;
      q[leg.ankle_pitch] -= d_hip + d_knee;
      const double d_roll = a * motion.hip_roll_amplitude_deg * kRadPerDeg * std::sin(phi);
      q[leg.hip_roll] += d_roll;
      q[leg.ankle_roll] -= d_roll;
    }
    q[hip_yaw_pitch] += a * motion.hip_yaw_pitch_amplitude_deg * kRadPerDeg * std::sin(2.0 * phi);
    q = model.EnforceCoupling(q);
    for (int j = 0; j < model.num_joints(); ++j) {
      const rm::Joint& joint = model.joints()[j];
      if (q[j] < joint.lower || q[j] > joint.upper) {
        throw std::invalid_argument("walking motion: joint " + joint.name + " leaves its limits at t = " +
                                    std::to_string(t) + " s (" + std::to_string(q[j] / kRadPerDeg) +
                                    " deg); reduce the amplitudes");
      }
    }
    commands.push_back(std::move(q));
  }
  return commands;
}

std::vector<rm::StepResponse> RecordMotion(const rm::RobotModel& model, const RobotVariant& robot,
                                           const std::vector<Eigen::VectorXd>& commands,
                                           const SuspendedRigOptions& rig, uint64_t seed) {
  ValidateRig(rig, "motion recording");
  if (commands.empty()) throw std::invalid_argument("motion recording: no commands");
  const RigModel rig_model(model, rig);
  const rm::RobotModel& sim_model = rig_model.get();
  auto world = MakeSuspendedWorld(sim_model, robot, rig, sim_model.EnforceCoupling(commands[0]), seed);
  const double dt = sim_model.actuation().control_period;
  std::vector<int> joints;
  std::vector<rm::StepResponse> out(rm::kNumLegJoints);
  for (int i = 0; i < rm::kNumLegJoints; ++i) {
    joints.push_back(sim_model.JointIndex(std::string(rm::kLegJointNames[i])));
    out[i].joint = std::string(rm::kLegJointNames[i]);
    out[i].step_id = 0;
  }
  for (size_t k = 0; k < commands.size(); ++k) {
    const SensorReading reading = world->ReadSensors();
    const Eigen::VectorXd command = sim_model.EnforceCoupling(commands[k]);
    for (int i = 0; i < rm::kNumLegJoints; ++i) {
      out[i].t_s.push_back(static_cast<double>(k) * dt);
      out[i].command_rad.push_back(command[joints[i]]);
      out[i].measured_rad.push_back(reading.joint_angles[joints[i]]);
    }
    world->StepControlCycle(command);
  }
  return out;
}

// ---------------------------------------------------------------------------------------

TrackingError EvaluatePt2Tracking(const rm::Pt2Parameters& parameters,
                                  const rm::Pt2Discretisation& discretisation,
                                  const rm::StepResponse& recording, int shift_samples,
                                  std::vector<double>* model_out) {
  rm::MotorIdentificationOptions options;
  options.discretisation = discretisation;
  options.skip_samples = shift_samples;
  options.fit_rest_position = false;
  const std::vector<double> m = rm::Pt2ModelResponse(parameters, recording, options);
  std::vector<double> e(m.size());
  for (size_t i = 0; i < m.size(); ++i) e[i] = m[i] - recording.measured_rad[i + shift_samples];
  if (model_out != nullptr) *model_out = m;
  return Summarise(recording.joint, e);
}

TrackingError PoolTrackingErrors(const std::vector<TrackingError>& joints,
                                 const std::string& label) {
  TrackingError p;
  p.joint = label;
  double sum = 0.0, sum_abs = 0.0;
  for (const TrackingError& t : joints) {
    p.num_samples += t.num_samples;
    sum += t.mean_error_rad * t.num_samples;
    sum_abs += t.mean_abs_error_rad * t.num_samples;
    p.max_abs_error_rad = std::max(p.max_abs_error_rad, t.max_abs_error_rad);
  }
  if (p.num_samples == 0) {
    p.mean_error_rad = p.mean_abs_error_rad = p.variance_rad2 = p.max_abs_error_rad =
        std::numeric_limits<double>::quiet_NaN();
    return p;
  }
  p.mean_error_rad = sum / p.num_samples;
  p.mean_abs_error_rad = sum_abs / p.num_samples;
  double ss = 0.0;
  for (const TrackingError& t : joints) {
    const double dm = t.mean_error_rad - p.mean_error_rad;
    ss += (t.num_samples - 1) * t.variance_rad2 + t.num_samples * dm * dm;
  }
  p.variance_rad2 = p.num_samples > 1 ? ss / (p.num_samples - 1) : 0.0;
  return p;
}

MotorEvaluationResult RunMotorEvaluation(const rm::RobotModel& model,
                                         const MotorEvaluationOptions& options) {
  rm::ValidateMotorIdentificationOptions(options.fit, "motor evaluation");
  if (options.schemes.empty()) {
    throw std::invalid_argument("motor evaluation: schemes: expected at least one candidate");
  }
  for (const Pt2SchemeCandidate& c : options.schemes) {
    if (c.substeps < 1 || c.substeps > 1000 || c.skip_samples < 0 || c.skip_samples > 10) {
      throw std::invalid_argument("motor evaluation: scheme (substeps " + std::to_string(c.substeps) +
                                  ", skip " + std::to_string(c.skip_samples) +
                                  "): expected substeps in [1, 1000] and skip in [0, 10]");
    }
  }
  MotorEvaluationResult result;
  const RobotVariant fit_robot = MakeRobotVariant(model, options.fit_robot, options.family);

  // 1. The identification data.
  auto start = std::chrono::steady_clock::now();
  StepRecordingOptions steps = options.steps;
  steps.parallel = options.parallel;
  steps.tasks = options.tasks;
  result.steps = RecordStepResponses(model, fit_robot, steps);
  result.record_time_s = Seconds(start);

  // 2. The walking-like runs (they do not depend on the fit).
  start = std::chrono::steady_clock::now();
  const std::vector<Eigen::VectorXd> commands =
      WalkingLikeCommands(model, options.walk, options.steps.rig.pose);
  std::vector<int> robots = {options.fit_robot};
  robots.insert(robots.end(), options.other_robots.begin(), options.other_robots.end());
  result.robots.resize(robots.size());
  std::vector<RobotVariant> variants(robots.size());
  for (size_t i = 0; i < robots.size(); ++i) {
    variants[i] = MakeRobotVariant(model, robots[i], options.family);
    result.robots[i].robot = robots[i];
    result.robots[i].worn_motors = variants[i].worn_motors;
  }
  const std::vector<std::string> walks =
      RunTasks(options.tasks, options.parallel, static_cast<int>(robots.size()), [&](int i) {
        TaskBytesWriter out;
        PutResponses(RecordMotion(model, variants[i], commands, options.steps.rig,
                                  DeriveSeed(DeriveSeed(options.seed, "walk"), static_cast<uint64_t>(robots[i]))),
                     &out);
        return out.Take();
      });
  for (size_t i = 0; i < robots.size(); ++i) {
    TaskBytesReader in(walks[i]);
    result.robots[i].recordings = GetResponses(&in);
  }
  result.walk_time_s = Seconds(start);

  // 3. The fits, one per candidate scheme and joint.
  start = std::chrono::steady_clock::now();
  std::vector<std::vector<rm::StepResponse>> by_joint(rm::kNumLegJoints);
  for (const rm::StepResponse& r : result.steps) {
    const int j = rm::FindLegJoint(r.joint);
    if (j >= 0) by_joint[j].push_back(r);
  }
  const int num_schemes = static_cast<int>(options.schemes.size());
  result.schemes.resize(num_schemes);
  std::vector<double> fit_times(num_schemes * rm::kNumLegJoints, 0.0);
  for (int c = 0; c < num_schemes; ++c) {
    result.schemes[c].scheme = options.schemes[c];
    result.schemes[c].fits.resize(rm::kNumLegJoints);
  }
  auto fit_options = [&](const Pt2SchemeCandidate& c) {
    rm::MotorIdentificationOptions f = options.fit;
    f.discretisation.substeps = c.substeps;
    f.skip_samples = c.skip_samples;
    return f;
  };
  ForEach(num_schemes * rm::kNumLegJoints, options.parallel, [&](int task) {
    const int c = task / rm::kNumLegJoints, j = task % rm::kNumLegJoints;
    rm::Pt2Fit fit = rm::FitPt2(by_joint[j], fit_options(options.schemes[c]));
    fit.joint = std::string(rm::kLegJointNames[j]);
    fit_times[task] = fit.fit_time_s;
    result.schemes[c].fits[j] = std::move(fit);
  });
  for (int c = 0; c < num_schemes; ++c) {
    Pt2SchemeResult& sr = result.schemes[c];
    double ss = 0.0;
    int n = 0;
    std::vector<TrackingError> walk;
    const rm::MotorIdentificationOptions f = fit_options(sr.scheme);
    for (int j = 0; j < rm::kNumLegJoints; ++j) {
      ss += sr.fits[j].rms_residual_rad * sr.fits[j].rms_residual_rad * sr.fits[j].num_samples;
      n += sr.fits[j].num_samples;
      sr.fit_time_s += fit_times[c * rm::kNumLegJoints + j];
      if (InPaperTable1(rm::kLegJointNames[j])) {
        walk.push_back(EvaluatePt2Tracking(sr.fits[j].parameters, f.discretisation,
                                           result.robots.front().recordings[j], f.skip_samples));
      }
    }
    sr.rms_residual_rad = n > 0 ? std::sqrt(ss / n) : 0.0;
    sr.walk_fit_robot = PoolTrackingErrors(walk, "all leg motors");
    if (sr.rms_residual_rad < result.schemes[result.chosen_scheme].rms_residual_rad) {
      result.chosen_scheme = c;
    }
  }
  const rm::MotorIdentificationOptions chosen = fit_options(options.schemes[result.chosen_scheme]);
  result.discretisation = chosen.discretisation;
  result.shift_samples = chosen.skip_samples;
  result.fits = result.schemes[result.chosen_scheme].fits;
  for (int j = 0; j < rm::kNumLegJoints; ++j) result.parameters.joints[j] = result.fits[j].parameters;
  result.fit_time_s = Seconds(start);

  // 4. The evaluation of the chosen parameters on every robot.
  const int nominal_delay = model.actuation().delay_cycles;
  for (size_t i = 0; i < robots.size(); ++i) {
    RobotEvaluation& ev = result.robots[i];
    std::vector<TrackingError> table, unworn, own;
    for (int j = 0; j < rm::kNumLegJoints; ++j) {
      const std::string name(rm::kLegJointNames[j]);
      const int extra = variants[i].delay_cycles[model.JointIndex(name)] - nominal_delay;
      ev.joints.push_back(EvaluatePt2Tracking(result.parameters.joints[j], result.discretisation,
                                              ev.recordings[j], result.shift_samples));
      if (!InPaperTable1(name)) continue;
      table.push_back(ev.joints.back());
      if (extra == 0) unworn.push_back(ev.joints.back());
      own.push_back(extra == 0 ? ev.joints.back()
                               : EvaluatePt2Tracking(result.parameters.joints[j],
                                                     result.discretisation, ev.recordings[j],
                                                     result.shift_samples + extra));
    }
    ev.pooled = PoolTrackingErrors(table, "all leg motors");
    ev.pooled_unworn = PoolTrackingErrors(unworn, "unworn leg motors");
    ev.pooled_own_delay = PoolTrackingErrors(own, "all leg motors, own delay");
  }
  return result;
}

// ---------------------------------------------------------------------------------------

std::string Table1Markdown(const MotorEvaluationResult& result) {
  if (result.robots.empty()) throw std::invalid_argument("Table 1: no evaluated robot");
  const RobotEvaluation& ev = result.robots.front();
  std::map<std::string, const TrackingError*> by_name;
  for (const TrackingError& t : ev.joints) by_name[t.joint] = &t;
  std::ostringstream md;
  md << "| Joint | Avg. error [deg] | Variance [deg^2] | Max. error [deg] | Paper avg. error [deg] "
        "| Paper variance |\n"
     << "|---|---:|---:|---:|---:|---:|\n";
  auto row = [&](const std::string& name, const TrackingError& t, double paper_mean,
                 double paper_var) {
    md << "| " << name << " | " << Fixed(t.mean_abs_error_rad / kRadPerDeg, 3) << " | "
       << Fixed(t.variance_rad2 / (kRadPerDeg * kRadPerDeg), 4) << " | " << Fixed(t.max_abs_error_rad / kRadPerDeg, 3)
       << " | " << Fixed(paper_mean, 3) << " | " << Fixed(paper_var, 4) << " |\n";
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const PaperJointError& p : kPaperTable1) {
    const auto it = by_name.find(std::string(p.joint));
    if (it != by_name.end()) row(std::string(p.joint), *it->second, p.mean_abs_error_deg, p.variance_deg2);
  }
  for (const TrackingError& t : ev.joints) {
    if (!InPaperTable1(t.joint)) row(t.joint + " (same motor as LHipYawPitch)", t, nan, nan);
  }
  row("**All leg motors**", ev.pooled, kPaperAllJointsMeanAbsErrorDeg, kPaperAllJointsVarianceDeg2);
  return md.str();
}

std::string Table2Markdown(const MotorEvaluationResult& result) {
  std::ostringstream md;
  md << "| Robot | Worn motors (40 ms) | Avg. error [deg] | Variance [deg^2] | Avg. error, unworn "
        "motors [deg] | Avg. error, own delay [deg] | Paper avg. error [deg] | Paper variance |\n"
     << "|---|---|---:|---:|---:|---:|---:|---:|\n";
  for (size_t i = 0; i < result.robots.size(); ++i) {
    const RobotEvaluation& ev = result.robots[i];
    std::string worn;
    for (const std::string& w : ev.worn_motors) worn += (worn.empty() ? "" : ", ") + w;
    if (worn.empty()) worn = "-";
    const std::string name = i == 0 ? "Original (robot " + std::to_string(ev.robot) + ")"
                                    : "NAO " + std::to_string(i) + " (robot " +
                                          std::to_string(ev.robot) + ")";
    const bool paper = i < kPaperTable2.size();
    md << "| " << name << " | " << worn << " | " << Fixed(ev.pooled.mean_abs_error_rad / kRadPerDeg, 3)
       << " | " << Fixed(ev.pooled.variance_rad2 / (kRadPerDeg * kRadPerDeg), 4) << " | "
       << Fixed(ev.pooled_unworn.mean_abs_error_rad / kRadPerDeg, 3) << " | "
       << Fixed(ev.pooled_own_delay.mean_abs_error_rad / kRadPerDeg, 3) << " | "
       << (paper ? Fixed(kPaperTable2[i].mean_abs_error_deg, 3) : "-") << " | "
       << (paper ? Fixed(kPaperTable2[i].variance_deg2, 3) : "-") << " |\n";
  }
  return md.str();
}


std::string FitTableMarkdown(const MotorEvaluationResult& result) {
  std::ostringstream md;
  md << "| Joint | Steps | T [ms] | D | Vmax [rad/s] | rms residual [deg] | Vmax reached | Warnings |\n"
     << "|---|---:|---:|---:|---:|---:|---|---|\n";
  for (const rm::Pt2Fit& f : result.fits) {
    std::string warnings;
    for (const std::string& w : f.warnings) warnings += (warnings.empty() ? "" : "; ") + w;
    md << "| " << f.joint << " | " << f.num_responses << " | "
       << Fixed(1e3 * f.parameters.time_constant_s, 2) << " +- "
       << Fixed(1e3 * f.standard_error.time_constant_s, 2) << " | "
       << Fixed(f.parameters.damping, 3) << " +- " << Fixed(f.standard_error.damping, 3) << " | "
       << Fixed(f.parameters.max_velocity_rad_s, 3) << " +- "
       << Fixed(f.standard_error.max_velocity_rad_s, 3) << " | "
       << Fixed(f.rms_residual_rad / kRadPerDeg, 4) << " | " << (f.velocity_limit_active ? "yes" : "no")
       << " | " << (warnings.empty() ? "-" : warnings) << " |\n";
  }
  return md.str();
}

std::string SchemeTableMarkdown(const MotorEvaluationResult& result) {
  std::ostringstream md;
  md << "| Sub-steps n | Skip d | Step-fit rms [deg] | Walk avg. error, fit robot [deg] | Walk "
        "variance [deg^2] | Chosen |\n"
     << "|---:|---:|---:|---:|---:|---|\n";
  for (size_t c = 0; c < result.schemes.size(); ++c) {
    const Pt2SchemeResult& s = result.schemes[c];
    md << "| " << s.scheme.substeps << " | " << s.scheme.skip_samples << " | "
       << Fixed(s.rms_residual_rad / kRadPerDeg, 4) << " | "
       << Fixed(s.walk_fit_robot.mean_abs_error_rad / kRadPerDeg, 4) << " | "
       << Fixed(s.walk_fit_robot.variance_rad2 / (kRadPerDeg * kRadPerDeg), 5) << " | "
       << (static_cast<int>(c) == result.chosen_scheme ? "**yes**" : "") << " |\n";
  }
  return md.str();
}

}  // namespace kickbench::harness
