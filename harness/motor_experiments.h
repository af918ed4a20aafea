// The motor experiments of the paper's section 2 on the simulated robot: step responses for
// the PT2 identification (Sect. 2.2, Fig. 2a), the motor response delay (Sect. 2.1, Fig. 1)
// and the model evaluation on a walking-like motion (Sect. 2.3, Tables 1 and 2).
// docs/motor_model.md ("Experiments on the simulated robot").
//
// The simulated actuator (harness/actuator.h: delay line, speed servo with torque and
// velocity limits, 12-bit encoders with noise) plays the real NAO motor. Every experiment
// runs on the *suspended* robot: WorldConfig::fixed_base = true holds the torso still at
// `torso_height_m` above the floor, the legs hang free (feet about 0.3 m above the floor,
// nothing touches), so a joint moves against its link inertias and gravity only.
//
// Robots. A family of simulated robots (RobotFamilyOptions, fixed seed) differ in their leg
// actuators: per motor, the position gain, the torque limit, the velocity limit and the
// armature are scaled by factors drawn uniformly from [1 - spread, 1 + spread]; on robots
// >= 1 each motor is "worn" with probability `worn_probability` and then answers one cycle
// late (delay_cycles = 4, 40 ms, the paper's Fig. 1). Robot 0 is the "original" of Table 2:
// drawn like the others, never worn. RHipYawPitch is driven by the LHipYawPitch motor (one
// motor, URDF mimic): both joints get that motor's variation; the robot has 11 leg motors
// (kLegMotorNames) and 12 leg joints (robot_model::kLegJointNames).
//
// Time line of a control cycle k (as in world.h): read the sensors (sample k), send the
// command of cycle k, simulate 10 ms. A recorded sample k holds (t = k dt, command of cycle
// k, reading of cycle k); the step command is sent at sample 0, whose reading is the rest.
//
// Thread safety: every function builds its own worlds and is thread-safe; the ones with a
// `parallel` option run their independent worlds in TBB tasks, with results identical to a
// serial run (each world's seed is derived from (seed, robot, motor), never from the order).
// Units: SI inside (rad, s); `_deg` / `_s` / `_m` in option names where they are given so.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "harness/actuator.h"
#include "harness/effects.h"
#include "harness/task_map.h"
#include "robot_model/motor_identification.h"
#include "robot_model/pt2_motor_model.h"
#include "robot_model/robot_model.h"
#include "robot_model/step_response_io.h"

namespace kickbench::harness {

// ---------------------------------------------------------------------------------------
// Motors and robots.

// The 11 leg motors, in the order of the paper's Table 1 rows (LHipYawPitch also drives
// RHipYawPitch).
inline constexpr int kNumLegMotors = 11;
inline constexpr std::array<std::string_view, kNumLegMotors> kLegMotorNames = {
    "LHipYawPitch", "LHipRoll",  "LHipPitch",  "LKneePitch",  "LAnklePitch", "LAnkleRoll",
    "RHipRoll",     "RHipPitch", "RKneePitch", "RAnklePitch", "RAnkleRoll"};

struct RobotFamilyOptions {
  uint64_t seed = 2015;            // the family: robot k's draws come from (seed, k)
  double gain_spread = 0.10;       // position gain scale in [1 - s, 1 + s]
  double torque_spread = 0.10;     // torque limit scale
  double velocity_spread = 0.05;   // velocity limit scale
  double armature_spread = 0.25;   // armature scale
  double worn_probability = 0.12;  // per motor, robots >= 1
  int worn_delay_cycles = 4;       // the delay of a worn motor (cycles)
};

// One simulated robot of the family.
struct RobotVariant {
  int index = 0;
  std::vector<JointVariation> variation;  // (num_joints); arms and head nominal
  std::vector<std::string> worn_motors;   // motors at worn_delay_cycles, kLegMotorNames order
  std::vector<int> delay_cycles;          // (num_joints): the effective delay of every joint
};

// Robot `index` (>= 0) of the family. Deterministic in (family, index).
RobotVariant MakeRobotVariant(const robot_model::RobotModel& model, int index,
                              const RobotFamilyOptions& family = {});

// The suspended test rig all experiments use.
struct SuspendedRigOptions {
  std::string pose = "stand";      // the rest pose of the legs (and the arms)
  double torso_height_m = 0.6;     // the held torso's height above the floor
  bool sensor_noise = true;        // encoder noise on (quantisation is always on)
  double encoder_noise_sd_deg = -1.0;  // < 0: the robot model's; else overrides it
  int settle_cycles = 50;          // cycles in the rest pose before the first experiment
  int solver_iterations = 0;       // Bullet constraint-solver iterations; 0: WorldConfig's
  EffectList effects;              // plant effects of the rig's robot (harness/effects.h)
  std::string effects_source;      // their file, for messages
};

// ---------------------------------------------------------------------------------------
// Step responses (identification data, Sect. 2.2).
//
// Protocol per motor, each motor in its own world (the others hold the rest pose): after
// settling, for each height h (in the given order) and sign s = +1, -1: the step to
// rest + s h is held for `samples_per_step` cycles and recorded, then the step back to the
// rest is recorded the same way. So every height gives four step responses (away and back,
// both signs), each starting at rest, numbered per joint in recording order (step_id 0, 1,
// ...). Targets are clamped to the joint limits minus `limit_margin_deg`. A step of the
// HipYawPitch motor is recorded on both joints (two responses with the same step_id).
struct StepRecordingOptions {
  std::vector<double> step_heights_deg = {2.0, 5.0, 10.0, 20.0};
  int samples_per_step = 40;       // 0.4 s at 100 Hz: settled before the next step
  double limit_margin_deg = 2.0;
  uint64_t seed = 1;               // the encoder-noise streams
  SuspendedRigOptions rig;
  bool parallel = true;
  const TaskMap* tasks = nullptr;  // where the motors' recordings run (null: here, `parallel`)
};

// The step responses of the given motors (names from kLegMotorNames; empty: all 11) on
// `robot`, in motor order then recording order. Throws std::invalid_argument for an unknown
// motor name or invalid options.
std::vector<robot_model::StepResponse> RecordStepResponses(
    const robot_model::RobotModel& model, const RobotVariant& robot,
    const StepRecordingOptions& options, const std::vector<std::string>& motors = {});

// ---------------------------------------------------------------------------------------
// Motor response delay (Sect. 2.1, Fig. 1).
//
// One trial: the motor is at rest (held at its current target for `hold_cycles`, 0.5 s: the
// hip pitch, the slowest to settle, creeps by about 0.05 deg for 0.3 s after a move, which
// the encoder sees), a move of a random size in [min_move_deg, max_move_deg] in a random
// direction is commanded (cycle 0, after that cycle's reading r(0)), and the delay is
// k * 10 ms for the first cycle k >= 1 whose encoder reading differs from r(0) at all (no
// threshold, as in the paper); no change within `watch_cycles` counts as "none". The
// direction is flipped when the move would leave the window of +-max_excursion_deg around
// the rest pose. By default the motors take turns, each in its own world (the paper's
// protocol). With `simultaneous` all 11 motors of a robot make their trial in the same
// cycle, each with its own random move and its own measurement: 11 times faster, the same
// moves, but the other joints' reaction torques can delay a joint's first visible motion by
// one cycle (measured noise-free over 4400 trials: 1 trial with 20 solver iterations, 235 of
// the hip-pitch and knee trials with 10).
struct DelayExperimentOptions {
  int num_robots = 4;              // robots 0 .. num_robots - 1 of the family
  int trials_per_motor = 100;
  double min_move_deg = 3.0, max_move_deg = 8.0;
  double max_excursion_deg = 15.0;
  int hold_cycles = 50;            // cycles from one command to the next (> watch_cycles)
  int watch_cycles = 8;
  bool simultaneous = false;
  uint64_t seed = 1;
  RobotFamilyOptions family;
  SuspendedRigOptions rig;
  bool parallel = true;
  const TaskMap* tasks = nullptr;  // where each world's trials run (null: here, `parallel`)
};

struct DelayTrial {
  int robot = 0;
  int motor = 0;                   // index into kLegMotorNames
  int trial = 0;
  int delay_cycles = -1;           // first changed reading, cycles after the command; -1: none
  double move_rad = 0.0;           // the commanded move (signed)
  double first_change_rad = 0.0;   // the changed reading minus r(0) (0 if none)
};

struct DelayExperimentResult {
  std::vector<RobotVariant> robots;        // (num_robots)
  std::vector<DelayTrial> trials;          // robot-major, then trial, then motor
  int watch_cycles = 0;
  double period_s = 0.01;

  // counts[c] = trials whose delay is c cycles (c = 1 .. watch_cycles); counts[0] = none.
  std::vector<int> Histogram() const;
  // The same for one robot and motor.
  std::vector<int> Histogram(int robot, int motor) const;
  // Mean |first change| of the trials answering within `max_cycles` (the paper's 0.087 deg
  // for 10 and 20 ms); NaN if there are none.
  double MeanEarlyChange(int max_cycles) const;
};

DelayExperimentResult RunDelayExperiment(const robot_model::RobotModel& model,
                                         const DelayExperimentOptions& options);

// ---------------------------------------------------------------------------------------
// The walking-like motion (Sect. 2.3).
//
// A 5 s leg motion shaped like a walking gait at `steps_per_s` steps per second (gait
// frequency f = steps_per_s / 2, phase phi = 2 pi f t, the right leg half a cycle behind the
// left), added to the rest pose and faded in over `ramp_s` with a raised cosine a(t):
//   HipPitch   -a A_hp sin(phi_leg)                 leg swings forward and back
//   KneePitch   a A_k  max(0, sin(phi_leg))^2       knee lifts in the swing half
//   AnklePitch -(dHipPitch + dKneePitch)            sole kept parallel to the torso
//   HipRoll     a A_r  sin(phi)   (both legs)       lateral sway at the gait frequency
//   AnkleRoll  -dHipRoll
//   HipYawPitch a A_y  sin(2 phi)                   a small turning component
// The arms and head hold the rest pose. Peak joint speeds are about 1.3 rad/s (knee), far
// below the velocity limits: the motion tests the linear part of the model, as walking does.
struct WalkingMotionOptions {
  double duration_s = 5.0;
  double steps_per_s = 2.0;
  double hip_pitch_amplitude_deg = 6.0;
  double knee_lift_deg = 12.0;
  double hip_roll_amplitude_deg = 4.0;
  double hip_yaw_pitch_amplitude_deg = 2.0;
  double ramp_s = 0.5;
};

// The commands of the motion, one per control cycle: (num_cycles) vectors of (num_joints),
// coupling enforced, within the joint limits (throws std::invalid_argument otherwise).
std::vector<Eigen::VectorXd> WalkingLikeCommands(const robot_model::RobotModel& model,
                                                 const WalkingMotionOptions& motion,
                                                 const std::string& pose = "stand");

// Runs `commands` on the suspended `robot` (after the rig's settling in commands[0]) and
// returns one recording per leg joint (robot_model::kLegJointNames order) in the
// step-response layout: step_id 0, sample k = (t, command, reading) of cycle k.
std::vector<robot_model::StepResponse> RecordMotion(const robot_model::RobotModel& model,
                                                    const RobotVariant& robot,
                                                    const std::vector<Eigen::VectorXd>& commands,
                                                    const SuspendedRigOptions& rig, uint64_t seed);

// ---------------------------------------------------------------------------------------
// Model evaluation (Tables 1 and 2).
//
// The PT2 model runs open loop over the motion's commands from the rest angle (the mean of
// the first d readings), as the kick's ZMP estimation runs it (initialised once, never
// updated from sensors); the measurement shifted back by the delay d = skip_samples of the
// fit, e(i) = m(i) - s(i + d), i = 0 .. n - 1 - d, removes the measurement delay as in the
// paper (the same alignment the fit uses). Reported per joint: mean |e| and the variance of e
// (the paper's "Avg. error" and "Variance", in deg and deg^2), and max |e|.
struct TrackingError {
  std::string joint;
  int num_samples = 0;
  double mean_abs_error_rad = 0.0;
  double variance_rad2 = 0.0;      // of the signed error e, about its mean
  double max_abs_error_rad = 0.0;
  double mean_error_rad = 0.0;
};

// The error of `parameters` on one recording, aligned with `shift_samples` (the delay d).
// `model_out` (optional) receives m(0 .. n-1-d).
TrackingError EvaluatePt2Tracking(const robot_model::Pt2Parameters& parameters,
                                  const robot_model::Pt2Discretisation& discretisation,
                                  const robot_model::StepResponse& recording, int shift_samples,
                                  std::vector<double>* model_out = nullptr);

// Pools per-joint errors: mean |e| over all samples and the variance of all e.
TrackingError PoolTrackingErrors(const std::vector<TrackingError>& joints,
                                 const std::string& label);

// A candidate discretisation for the fit: Euler sub-steps n and the delay d (skip samples).
struct Pt2SchemeCandidate {
  int substeps = 1;
  int skip_samples = 3;
};

// The fit of all leg joints with one candidate scheme, and how it did.
struct Pt2SchemeResult {
  Pt2SchemeCandidate scheme;
  std::vector<robot_model::Pt2Fit> fits;   // (12), kLegJointNames order
  double rms_residual_rad = 0.0;           // step-fit rms over all samples of all joints
  TrackingError walk_fit_robot;            // on the fit robot's walking run (all leg motors)
  double fit_time_s = 0.0;
};

struct MotorEvaluationOptions {
  StepRecordingOptions steps;                        // on robot `fit_robot`
  // The fit: its discretisation.substeps and skip_samples are taken from the chosen scheme.
  robot_model::MotorIdentificationOptions fit;
  // Candidate schemes, each fitted to the same steps; the one with the lowest step-fit rms
  // residual is used for the tables (the walking errors play no part in the choice). The
  // paper's scheme is n = 1, d = 3; for the simulated servo the right d depends on n (the
  // n = 1 model starts to move one sample late), so d is chosen with n.
  std::vector<Pt2SchemeCandidate> schemes = {{1, 1}, {1, 2}, {1, 3}, {2, 1}, {2, 2},
                                             {2, 3}, {4, 1}, {4, 2}, {4, 3}};
  WalkingMotionOptions walk;
  RobotFamilyOptions family;
  int fit_robot = 0;                                 // the "original"
  std::vector<int> other_robots = {1, 2, 3, 4, 5};   // "NAO 1" .. "NAO 5"
  uint64_t seed = 1;                                 // noise of the walking runs
  bool parallel = true;
  // Where the step recordings and the walking runs go (null: here, `parallel`); the fits run
  // in this process.
  const TaskMap* tasks = nullptr;
};

struct RobotEvaluation {
  int robot = 0;
  std::vector<std::string> worn_motors;
  std::vector<TrackingError> joints;     // (12), kLegJointNames order
  // Pooled over the 11 joints of the paper's Table 1 (RHipYawPitch, driven by the
  // LHipYawPitch motor, would count that motor twice).
  TrackingError pooled;
  TrackingError pooled_unworn;           // over the motors with the nominal delay
  // The same with each joint's measurement shifted by its own delay (the fit's shift plus
  // the joint's extra delay cycles, as the delay experiment measures it): separates the
  // portability of the PT2 dynamics from a worn joint's extra delay.
  TrackingError pooled_own_delay;
  std::vector<robot_model::StepResponse> recordings;  // (12) the walking-like runs
};

struct MotorEvaluationResult {
  std::vector<robot_model::StepResponse> steps;      // identification data (fit_robot)
  std::vector<Pt2SchemeResult> schemes;              // every candidate, in the given order
  int chosen_scheme = 0;                             // index into schemes
  robot_model::Pt2Discretisation discretisation;     // of the chosen scheme
  int shift_samples = 0;                             // d of the chosen scheme
  std::vector<robot_model::Pt2Fit> fits;             // (12) of the chosen scheme
  robot_model::LegPt2Parameters parameters;
  std::vector<RobotEvaluation> robots;               // fit_robot first, then other_robots
  double record_time_s = 0.0, fit_time_s = 0.0, walk_time_s = 0.0;  // wall clock
};

// Records the steps of robot `fit_robot`, fits the 12 leg joints with every candidate
// scheme, runs the walking-like motion on it and on the other robots, and evaluates the
// parameters of the chosen scheme on each. Throws std::invalid_argument for invalid options.
MotorEvaluationResult RunMotorEvaluation(const robot_model::RobotModel& model,
                                         const MotorEvaluationOptions& options);

// ---------------------------------------------------------------------------------------
// The paper's figures (Tables 1 and 2), for side-by-side tables.

struct PaperJointError {
  std::string_view joint;
  double mean_abs_error_deg;
  double variance_deg2;
};
// Table 1 (11 rows, as printed: no RHipYawPitch) and its "over all leg joints" line.
inline constexpr std::array<PaperJointError, 11> kPaperTable1 = {{
    {"LAnklePitch", 0.196, 0.04},   {"LAnkleRoll", 0.153, 0.02},  {"LHipPitch", 0.216, 0.053},
    {"LHipRoll", 0.111, 0.009},     {"LHipYawPitch", 0.048, 0.003}, {"LKneePitch", 0.363, 0.145},
    {"RAnklePitch", 0.216, 0.054},  {"RAnkleRoll", 0.170, 0.025}, {"RHipPitch", 0.307, 0.092},
    {"RHipRoll", 0.097, 0.007},     {"RKneePitch", 0.297, 0.118},
}};
inline constexpr double kPaperAllJointsMeanAbsErrorDeg = 0.185;
inline constexpr double kPaperAllJointsVarianceDeg2 = 0.0573;
// Table 2: Original, NAO 1 .. NAO 5.
inline constexpr std::array<PaperJointError, 6> kPaperTable2 = {{
    {"Original", 0.185, 0.057}, {"NAO 1", 0.159, 0.055}, {"NAO 2", 0.183, 0.065},
    {"NAO 3", 0.179, 0.056},    {"NAO 4", 0.181, 0.071}, {"NAO 5", 0.197, 0.061},
}};

// Markdown tables: Table 1 (per joint of the fit robot, paper values alongside), Table 2
// (per robot, paper values alongside; robots beyond the paper's six get "-"), the fitted
// parameters of the chosen scheme, and the scheme comparison.
std::string Table1Markdown(const MotorEvaluationResult& result);
std::string Table2Markdown(const MotorEvaluationResult& result);
std::string FitTableMarkdown(const MotorEvaluationResult& result);
std::string SchemeTableMarkdown(const MotorEvaluationResult& result);

}  // namespace kickbench::harness
