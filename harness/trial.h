// One Monte Carlo trial: a fresh world, sampled perturbations, a controller, the outcome.
//
// Data flow (shared/DESIGN.md): TrialSpec (condition + index + derived seed) -> perturbations
// sampled from the seed -> a fresh SimWorld from the shared const RobotModel -> every 10 ms:
// sensors -> controller -> command -> delay line -> servos -> until the motion has ended and
// the ball is at rest (or the time limit) -> TrialOutcome. The outcome depends only on the
// spec, the controller and the code: trials may run in any order on any thread.
//
// Frames: W is the field; the robot starts with its torso above the origin facing +x; the
// intended kick direction is +x unless the spec says otherwise. Units: SI.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "harness/distribution.h"
#include "harness/world.h"
#include "kickstack/controller.h"
#include "robot_model/robot_model.h"
#include "stats/csv_writer.h"

namespace kickbench::harness {

// Per-trial Monte Carlo perturbations, each a distribution (harness/distribution.h); a
// Gaussian with sd = 0 switches one off. Defaults are documented in docs/kick_engine.md.
struct Perturbations {
  Distribution ball_placement = Distribution::Gaussian(0.005);   // m, per axis, where the ball really lies
  Distribution ball_perception = Distribution::Gaussian(0.005);  // m, per axis, where the robot believes it lies
  Distribution initial_joint = Distribution::Gaussian(0.5 * M_PI / 180);  // rad, leg joints of the initial pose
  Distribution actuator_gain = Distribution::Gaussian(0.05);     // relative deviation, per joint (robot-to-robot)
  Distribution actuator_torque = Distribution::Gaussian(0.05);   // relative deviation, per joint
  Distribution rolling_deceleration = Distribution::Gaussian(0.10);  // relative deviation, per trial
  double worn_joint_probability = 0.0;    // chance that a leg joint responds after 40 ms
  bool sensor_noise = true;

  // Every perturbation off, sensor noise too: the nominal trial.
  static Perturbations None() {
    const Distribution zero = Distribution::Gaussian(0.0);
    return {zero, zero, zero, zero, zero, zero, 0.0, false};
  }
};

// What the controller may know at the start of a trial: the perceived ball position (true
// position plus perception noise) in the frame of the robot's start pose (= W here).
struct TrialContext {
  Eigen::Vector2d p_WBall_perceived = Eigen::Vector2d::Zero();
  uint64_t seed = 0;  // for controller-side randomness, if any
};

struct TrialSpec {
  std::string condition;
  int index = 0;
  uint64_t seed = 0;                        // derived with TrialSeed
  std::string initial_pose = "stand";
  Eigen::Vector2d p_WBall = Eigen::Vector2d(0.16, 0.05);  // nominal ball position, m
  double kick_direction = 0.0;              // rad from +x towards +y
  double max_duration = 20.0;               // s of simulated time
  double ball_rest_speed = 0.002;           // m/s: at rest below this for 0.1 s
  Perturbations perturbations;
  WorldConfig world;                        // ball and physics (before perturbation)
  // Draw the mirror image (robot_model/mirror.h) of this seed's perturbations and sensor
  // noise: per-joint draws go to the mirror joint (roll and yaw offsets negated), lateral ball
  // offsets change sign. On a mirror-symmetric model, the right kick with the left kick's
  // seed and `mirrored` is then the left kick's mirror image in every random input.
  bool mirrored = false;
};

// How a trial ended (trials.csv's `status` column: TrialStatusName).
enum class TrialStatus {
  kOk,         // the ball was kicked and came to rest, the robot stood
  kFell,       // the robot fell
  kTimeout,    // the time limit ended the trial
  kNoContact,  // the motion ended without touching the ball
  kDiverged,   // the simulation produced non-finite states
};
const char* TrialStatusName(TrialStatus status);  // "ok", "fell", "timeout", "no_contact", "diverged"

struct TrialOutcome {
  std::string condition;
  int index = 0;
  uint64_t seed = 0;
  TrialStatus status = TrialStatus::kOk;
  bool fell = false;
  Eigen::Vector2d p_WBallStart = Eigen::Vector2d::Zero();
  Eigen::Vector2d p_WBallRest = Eigen::Vector2d::Zero();
  double distance_m = 0.0;             // start to rest
  double angle_rad = 0.0;              // signed, displacement vs kick direction
  double contact_time_s = -1.0;        // first foot-ball contact; -1: none
  std::string contact_link;            // the robot link that touched the ball first
  double contact_link_speed_m_s = 0.0; // that link's origin speed at first contact
  // The impact, per physics step (harness::ImpactRecord; zero when there was none).
  Eigen::Vector3d v_WImpactPoint = Eigen::Vector3d::Zero();  // m/s, the robot's contact point
                                                             // just before the first impact
  double separation_time_s = -1.0;                           // ball leaves the robot; -1: never
  Eigen::Vector3d v_WBallLaunch = Eigen::Vector3d::Zero();   // m/s, at separation
  Eigen::Vector3d w_WBallLaunch = Eigen::Vector3d::Zero();   // rad/s, spin at separation
  double max_zmp_excursion_m = 0.0;  // largest distance of the centre of pressure outside the
                                     // support polygon (0: inside)
  double motion_end_time_s = -1.0;   // when the controller reported Done
  double sim_time_s = 0.0;           // simulated
  // kDiverged: what blew up, where and when, on one line ("t = 0.530 s: joint LKneePitch
  // velocity 812 rad/s (limit 500)"); empty otherwise. Not in trials.csv (summary.json has it).
  std::string divergence;
};

// The first sign of a blown-up simulation in `world`, as a diagnostic line, or "": a non-finite
// or exploding torso pose or velocity (beyond 1 km, 100 m/s, 1000 rad/s), joint angle or speed
// (beyond 500 rad/s), or ball state (beyond 1 km, 100 m/s). Checked after every control cycle.
std::string DivergenceDiagnostic(const SimWorld& world);

// What the controller gets of a sensor reading (every control cycle).
kickstack::ControllerInput ToControllerInput(const SensorReading& reading);

// The seed of trial `index` of `condition` in a suite seeded with `suite_seed`.
uint64_t TrialSeed(uint64_t suite_seed, const std::string& condition, int index);

using ControllerFactory = std::function<std::unique_ptr<kickstack::Controller>(
    const robot_model::RobotModel& model, const TrialSpec& spec, const TrialContext& context)>;

// Optional per-cycle observer (for traces): called after each control cycle.
using TrialObserver = std::function<void(const SimWorld& world, const kickstack::Controller& c,
                                         const SensorReading& reading,
                                         const Eigen::VectorXd& command)>;

// Runs one trial. Thread-safe: builds its own world; `model` is shared read-only.
TrialOutcome RunTrial(const robot_model::RobotModel& model, const TrialSpec& spec,
                      const ControllerFactory& factory, const TrialObserver& observer = {});

// Runs trials on `threads` threads (TBB; 0 = all cores); the result order is the spec order,
// and every result is identical to a serial run. `progress` (optional) is called after each
// finished trial with the number done so far, from worker threads, serialised.
std::vector<TrialOutcome> RunTrials(const robot_model::RobotModel& model,
                                    const std::vector<TrialSpec>& specs,
                                    const ControllerFactory& factory, int threads,
                                    const std::function<void(int done)>& progress = {});

// The per-trial CSV, trials.csv (header row; SI units in the names; no wall-clock values, so
// that equal inputs give byte-identical files): one row per outcome, each column written with
// its name (stats/csv_writer.h). The header and a single row, for files written in pieces.
void AddTrialColumns(const TrialOutcome& outcome, stats::CsvWriter* csv);
std::string TrialsCsv(const std::vector<TrialOutcome>& outcomes);
std::string TrialsCsvHeader();
std::string TrialCsvRow(const TrialOutcome& outcome);

// Distance of point p outside the convex hull of `points` (0 inside). Exposed for tests.
double DistanceOutsideConvexHull(std::vector<Eigen::Vector2d> points, const Eigen::Vector2d& p);

}  // namespace kickbench::harness
