// The simulated world: a floating-base NAO (btMultiBody, reduced coordinates) on a field
// plane with the SPL ball, in Bullet (double precision); the actuator plant and the sensors.
//
// One SimWorld per trial and per thread (the Data half of the Model/Data split): it owns
// every Bullet object it uses and shares only the const RobotModel. Not thread-safe itself;
// distinct SimWorlds may run in distinct threads and give exactly the serial results.
//
// Timeline of one control cycle k (T = control period, 10 ms; dt = physics step, 1 ms):
//   ReadSensors()          samples the state at t_k = k T (encoders, IMU, with noise)
//   StepControlCycle(c_k)  pushes c_k into the delay line and runs T/dt physics steps; the
//                          servos act on the command of cycle k - d + 1 (see actuator.h)
// Frames: W world (field, z up), T torso. Units: SI.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "harness/actuator.h"
#include "harness/effects.h"
#include "harness/random.h"
#include "robot_model/kinematics.h"
#include "robot_model/mirror.h"
#include "robot_model/robot_model.h"

namespace kickbench::harness {

struct BallParams {
  double radius = 0.0325;            // m
  double mass = 0.055;               // kg
  double inertia_factor = 0.6;       // k in I = k m r^2 (hollow moulded ball)
  double rolling_deceleration = 0.3; // m/s^2, constant while rolling (B-Human 2015)
  double friction = 0.5;             // Coulomb, ball-floor (combined with the floor's 1.0)
  double restitution = 0.4;            // ball-robot, uncalibrated (a no-bounce ball: e <= 0.47);
                                       // floor contacts are inelastic
  // N/m; 0: Bullet's rigid contact with `restitution` as a velocity target. > 0: every ball
  // contact is a spring-damper (Bullet's contact stiffness and damping, implicit in the step)
  // whose damping gives `restitution` for an impact of the ball on a much heavier body.
  double contact_stiffness = 0.0;
  // true: ball-robot contacts are impulses computed by the project (harness/impact.h: Newton's
  // restitution with `restitution`, Coulomb friction with friction x the link's, the robot's
  // inverse mass at the point with its floor contacts held); Bullet's solver then never sees a
  // ball-robot contact. false: Bullet's contact rows.
  bool impulse_impact = true;
};

// How the servos act (harness/actuator.h).
enum class Actuation {
  // Explicit DC-motor torques with the torque-speed line, from the servo law each physics step,
  // the speed term implicit through the tree's inverse mass matrix: independent of the
  // constraint solver's iterations.
  kDcMotor,
  // The first wave's servo: a Bullet joint-motor velocity constraint per joint (first-order
  // speed lag, impulse <= stall torque x dt), solved by the iterative constraint solver, so only
  // as converged as the solver.
  kMotorConstraint,
};

// How the constraints of a step (contacts, and the joint motors of kMotorConstraint) are solved.
enum class ContactSolver {
  kPgs,      // Bullet's sequential impulse (projected Gauss-Seidel), solver_iterations sweeps
  kDantzig,  // Bullet's MLCP solver with the Dantzig pivoting method: a direct solve of the
             // step's LCP (friction as box limits scaled by the normal impulse); falls back to
             // PGS when pivoting fails
};

struct WorldConfig {
  double physics_step = 0.001;  // s
  double gravity = 9.80665;     // m/s^2
  double floor_friction = 1.0;
  int solver_iterations = 20;     // 10 left a 0.36 deg static sag (closed chain via the floor)
  Actuation actuation = Actuation::kDcMotor;
  // Where the reflected rotor inertia (armature) acts. false: in the child link's inertia about
  // the joint axis (so it also resists an ancestor joint with a parallel axis); true: on its
  // own joint only (kDcMotor only; docs/harness.md). The default stays false: with the rotor
  // on its joint the distal links are light in Bullet's mass matrix and the kicks fall
  // (docs/harness.md, "Reflected rotor inertia").
  bool rotor_inertia_on_joint = false;
  ContactSolver solver = ContactSolver::kPgs;
  bool sensor_noise = true;     // false: encoders quantise only, IMU exact
  // Draw the mirror image of the sensor noise (robot_model/mirror.h): joint j's encoder draw
  // goes to its mirror joint with the joint's sign, the IMU's roll, gyro x and z and accel y
  // change sign. With TrialSpec::mirrored: a right kick sees the mirror image of the left
  // kick's noise.
  bool mirrored_noise = false;
  bool fixed_base = false;      // true: the torso is held in place (suspended robot)
  bool with_ball = true;
  bool ball_robot_contact = true;  // false: the ball passes through the robot (for tests)
  BallParams ball;
  // The feet's Coulomb coefficient; < 0: the sidecar's (the foot_floor_friction effect).
  double foot_friction = -1.0;
  // The plant effects the world applies itself (harness/effects.h; none by default).
  PlantEffects effects;
  // Trials only (harness/trial.h): once the motion has ended (or the robot fell), the robot
  // stands still and the ball rolls out of its reach, the robot leaves the simulation and the
  // ball finishes alone (SimWorld::ReleaseRobot). The ball's floor contact is solved apart
  // from the robot's, so its path does not change: trials.csv byte-identical over 100 kicks
  // (docs/performance.md; tests/engine/fast_forward_test.cc bounds it by 1 mm). Ignored with a
  // field slope (the ball could roll back).
  bool fast_forward = true;
};

struct SensorReading {
  double time = 0.0;                // s
  Eigen::VectorXd joint_angles;     // rad (num_joints), 12-bit encoders
  double torso_roll = 0.0;          // rad, IMU angle estimate
  double torso_pitch = 0.0;         // rad
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();   // rad/s, torso frame
  Eigen::Vector3d accel = Eigen::Vector3d::Zero();  // m/s^2, specific force in the torso
                                                    // frame (reads +g up at rest)
};

// Ground truth of the robot (for outcomes, tests and traces; never seen by a controller).
struct RobotState {
  Eigen::Isometry3d X_WT = Eigen::Isometry3d::Identity();  // torso pose
  Eigen::Vector3d v_WT = Eigen::Vector3d::Zero();          // torso origin velocity
  Eigen::Vector3d w_WT = Eigen::Vector3d::Zero();          // torso angular velocity, W
  Eigen::VectorXd q, qdot;                                 // (num_joints)
};

struct BallState {
  Eigen::Vector3d p_WBall = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_WBall = Eigen::Vector3d::Zero();
  Eigen::Vector3d w_WBall = Eigen::Vector3d::Zero();
};

// Contact forces of the last control cycle, averaged over its physics steps.
struct ContactSummary {
  double floor_normal_force = 0.0;                  // N, floor on the robot
  Eigen::Vector3d p_WCop = Eigen::Vector3d::Zero(); // centre of pressure on the floor
                                                    // (meaningful when the force is > 0)
  double ball_robot_impulse = 0.0;                  // N s, summed over the cycle
  int ball_robot_link = -1;                         // link that touched the ball last, or -1
};

// The first foot-ball impact, resolved per physics step (for outcomes): the robot point that
// touched the ball, its velocity just before (the step's starting velocities through the
// contact Jacobian), and the ball's velocity and spin at the first step after that with no
// ball-robot contact that is followed by 2 ms without contact.
struct ImpactRecord {
  double contact_time = -1.0;                                // s, end of the first contact step
  int link = -1;                                             // robot link (model index)
  Eigen::Vector3d p_WContact = Eigen::Vector3d::Zero();      // m, the point on the robot
  Eigen::Vector3d v_WContactPoint = Eigen::Vector3d::Zero(); // m/s, before the impact
  double separation_time = -1.0;                             // s; -1: not yet separated
  bool separated = false;  // no contact for 2 ms after separation_time (else it is reset)
  Eigen::Vector3d v_WBallLaunch = Eigen::Vector3d::Zero();   // m/s, at separation
  Eigen::Vector3d w_WBallLaunch = Eigen::Vector3d::Zero();   // rad/s, at separation
};

// Extremes over the physics steps of the last control cycle, per joint (num_joints).
struct CycleExtremes {
  Eigen::VectorXd max_abs_torque;    // N m, applied servo torque
  Eigen::VectorXd max_abs_velocity;  // rad/s
};

class SimWorld {
 public:
  // seed: the trial seed; every noise source derives its own stream from it.
  // variation: per-joint actuator variation (num_joints) or empty.
  SimWorld(const robot_model::RobotModel& model, const WorldConfig& config, uint64_t seed,
           const std::vector<JointVariation>& variation = {});
  ~SimWorld();
  SimWorld(const SimWorld&) = delete;
  SimWorld& operator=(const SimWorld&) = delete;

  // Puts the robot at rest in configuration q (coupling enforced) with both soles' lowest
  // point on the floor, the torso yawed by `yaw` about z with its origin above `p_W_xy`;
  // fills the delay line with q.
  void PlaceRobotStanding(const Eigen::VectorXd& q, double yaw = 0.0,
                          const Eigen::Vector2d& p_W_xy = Eigen::Vector2d::Zero());
  // Puts the robot at rest with an explicit torso pose.
  void PlaceRobot(const Eigen::Isometry3d& X_WT, const Eigen::VectorXd& q);

  // Puts the ball at p_WBall with the given linear and angular velocity.
  void PlaceBall(const Eigen::Vector3d& p_WBall, const Eigen::Vector3d& v_WBall = Eigen::Vector3d::Zero(),
                 const Eigen::Vector3d& w_WBall = Eigen::Vector3d::Zero());

  // Samples the sensors at the current time.
  SensorReading ReadSensors();
  // Pushes the command (num_joints, rad; coupling enforced) and advances one control cycle.
  void StepControlCycle(const Eigen::VectorXd& command);
  // Advances one physics step with the servos on the current delay-line targets.
  void StepPhysics();
  // An external force on the torso at its centre of mass (world frame, N), applied at every
  // physics step until changed: a hand holding or tilting the robot, a push. Default zero
  // (no force is added then).
  void SetExternalTorsoForce(const Eigen::Vector3d& f_W) { external_torso_force_W_ = f_W; }
  const Eigen::Vector3d& external_torso_force() const { return external_torso_force_W_; }

  double time() const { return static_cast<double>(step_count_) * config_.physics_step; }
  const robot_model::RobotModel& model() const { return model_; }
  const WorldConfig& config() const { return config_; }
  RobotState robot_state() const;
  BallState ball_state() const;
  const CycleExtremes& last_cycle_extremes() const { return extremes_; }
  const ContactSummary& last_cycle_contacts() const { return contacts_; }
  const ImpactRecord& impact() const { return impact_; }
  const Eigen::VectorXd& servo_targets() const { return targets_; }
  // The motor torques (num_joints, N m) applied in the last physics step.
  const Eigen::VectorXd& applied_torques() const { return applied_torque_; }
  const CommandDelayLine& delay_line() const { return delay_line_; }
  // Link poses (num_links) and whole-body CoM as Bullet has them (for cross-checks).
  std::vector<Eigen::Isometry3d> LinkPosesFromBullet() const;
  Eigen::Vector3d CenterOfMassFromBullet() const;
  // Torso tilt: angle between the torso's z axis and the world's z axis (rad).
  double TorsoTilt() const;
  // True once the torso has tilted beyond 45 deg or dropped below 0.15 m.
  bool Fallen() const;
  // Takes the robot out of the Bullet world (the fast-forward): from then on a physics step
  // moves the ball alone, the robot's state stays as it was and its servos are off. For good.
  void ReleaseRobot();
  bool robot_released() const { return robot_released_; }

 private:
  struct Bullet;  // the Bullet objects, kept out of this header

  void BuildRobot();
  void BuildBall();
  void UpdateServos();
  void UpdateMotorConstraints();
  // The joint effects on the servo's target (lag, backlash) for this physics step; returns
  // the targets the servos act on (targets_ itself when no joint effect is set).
  const Eigen::VectorXd& EffectiveTargets();
  // Joint j's position as its servo and encoder see it (with the encoder offset effect).
  double MeasuredJoint(int j) const;
  // The joint friction effects (returned, N m) for the joints' response qddot = a + Minv tau:
  // per joint with friction, its motor torque (`motor`, updated) and friction solved together,
  // implicit in the joint's own speed at the end of the step (sticking when Coulomb friction
  // can hold it), the other joints' torques held.
  Eigen::VectorXd SolveJointFriction(const Eigen::VectorXd& qdot, const Eigen::VectorXd& a,
                                     const Eigen::MatrixXd& Minv, Eigen::VectorXd* motor) const;
  // The ball effects' force on the ball for this physics step (world frame, N).
  Eigen::Vector3d BallEffectForce() const;
  void AccumulateContacts();
  void RecordImpact(bool ball_contact, int bullet_link, const Eigen::Vector3d& p_W);
  // Fills J (rows: 3 per floor contact point of the last step) and U = Minv J^T; the
  // articulated-body caches must be those of the present state. Returns the number of rows.
  int HeldContactRows(Eigen::MatrixXd& J, Eigen::MatrixXd& U);
  // BallParams::impulse_impact: the ball-robot impulse of this step, if the two overlap and
  // approach; returns whether they overlap (then *link and *p_W say where).
  bool ResolveBallImpact(int* bullet_link, Eigen::Vector3d* p_W);
  Eigen::Vector3d ImuPointVelocity() const;

  const robot_model::RobotModel& model_;
  WorldConfig config_;
  std::vector<ServoParams> servo_;
  CommandDelayLine delay_line_;
  Eigen::VectorXd targets_;
  Eigen::VectorXd lagged_target_;     // command_lag effect: the lag's state per joint
  Eigen::VectorXd backlash_target_;   // backlash effect: the play operator's output
  Eigen::VectorXd speed_filter_;    // w_f per joint (actuator.h), rad/s
  Eigen::VectorXd applied_torque_;  // the motor torque of the last physics step, N m
  Eigen::MatrixXd inverse_mass_;    // joint block of the tree's inverse mass matrix (scratch)
  // Reflected rotor inertia per joint (kg m^2, the sidecar's armature times the robot's
  // scale): in the child link's inertia (BuildRobot), or with rotor_inertia_on_joint on its
  // own joint (UpdateServos, ResolveBallImpact).
  Eigen::VectorXd armature_;
  // Free-tree velocity response (6 + n) to a unit force on each joint, this step's (scratch).
  Eigen::MatrixXd joint_force_response_;
  CycleExtremes extremes_;
  ContactSummary contacts_;
  ImpactRecord impact_;
  bool robot_released_ = false;   // ReleaseRobot was called
  bool impulse_contact_ = false;  // the last step's ResolveBallImpact found an overlap
  int impulse_link_ = -1;         // ... on this Bullet link
  Eigen::Vector3d impulse_point_W_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d cop_moment_ = Eigen::Vector3d::Zero();  // sum of f_i p_i over the cycle
  std::unique_ptr<Bullet> bt_;
  Rng encoder_rng_, imu_rng_;
  std::vector<robot_model::JointMirror> noise_mirror_;  // config_.mirrored_noise: joint map
  int64_t step_count_ = 0;
  int steps_per_cycle_ = 10;
  Eigen::Vector3d last_imu_velocity_ = Eigen::Vector3d::Zero();
  bool has_last_imu_velocity_ = false;
  Eigen::Vector3d external_torso_force_W_ = Eigen::Vector3d::Zero();
};

// Roll and pitch of a rotation (robot_model/kinematics.h).
using robot_model::RollPitch;

}  // namespace kickbench::harness
