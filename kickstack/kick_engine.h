// The kick engine: the paper's kick stack as one 100 Hz controller (paper sections 2-4;
// shared reference "Engine state machine and balance"; docs/kick_engine.md).
//
// States (both kick types):
//   settle        the initial pose is held for 0.5 s (the robot settles on its feet).
//   weight_shift  the CoM moves over the support foot. DMP kick: the ZMP reference ramps
//                 linearly from the estimated ZMP to zmp_target over 1.4 s and the LQR
//                 preview controller moves the CoM; the kick starts once the estimated CoM
//                 is within 8 mm of the target (the stability gate; or after gate_timeout).
//                 Meanwhile the CoM height target sinks by com_lowering (15 mm), so that the
//                 kick leg stays bent.
//                 Key-frame kick: the CoM follows a smooth (quintic) shift over the first
//                 phase of the key-frame file, no ZMP feedback ("its own simpler balance").
//   kick          DMP kick: the kick DMP (imitating the key-frame kick-foot trajectory from
//                 the end of the file's weight-shift phase, the lift, on) with
//                 its goal from the ball position and its goal velocity from the requested
//                 kick speed; then the foot keeps moving at the kick speed for 3 cycles.
//                 Key-frame kick: the Bezier phases of the file, goal shifted to the ball.
//                 In kick and back_swing the kick-sole command is kept within the kick leg's
//                 reach (WithinReach: soft beyond LegReach(kick_soft_knee_rad) from the hip).
//                 DMP kick, kick to lower: the kick leg's joint command is servo-paced, no
//                 joint asked for more than swing_speed_fraction x its servo's speed.
//   back_swing    a DMP without forcing term brings the foot back above its start position,
//                 5 mm above the ground (1.0 s).
//   lower         the foot is put down (0.2 s).
//   return        the ZMP reference (DMP kick) or the CoM (key-frame kick) moves to the
//                 middle between the feet (1.0 s); done once the estimated ZMP is within
//                 8 mm of it (or after return_timeout).
//   done          the last command is held.
// Every cycle the CoM target (support-sole frame S) and the kick-sole pose (S) go through the
// whole-body balance (torso translation and rotation with the analytic leg IK) to the joint
// command; on one leg (kick to return) the support ankle's roll and pitch are then turned
// against the support sole's tilt on the floor, IMU tilt minus model tilt (sole_flat_gain).
// The estimated ZMP (motor-model prediction + FK + IMU, zmp_estimator.h) feeds the preview
// controller's observer.
//
// Frames: W the robot's start frame (the torso's ground projection at the start, x forward),
// S the support sole, K0 the kick-zero frame (the kick foot's start, parallel to S).
// Units: SI. KickEngineResources are immutable and shared by all trials; a KickEngine is one
// trial's controller (not thread-safe).
#pragma once

#include <array>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "kickstack/controller.h"
#include "kickstack/dmp.h"
#include "kickstack/keyframe_kick.h"
#include "kickstack/preview_controller.h"
#include "kickstack/whole_body_balance.h"
#include "kickstack/zmp_estimator.h"
#include "robot_model/leg_ik.h"
#include "robot_model/robot_model.h"

namespace kickbench::kickstack {

// kKmc: a B-Human KickEngine motion file, played by KmcKick (kickstack/kmc_kick.h), not by
// the KickEngine below.
enum class KickType { kKeyframe, kDmp, kKmc };
const char* KickTypeName(KickType type);  // "keyframe" / "dmp" / "kmc"

struct KickEngineParams {
  double settle_duration_s = 0.5;       // the initial pose is held first (the robot settles)
  Eigen::Vector2d zmp_target_m = Eigen::Vector2d(0.025, 0.0);  // S frame (mirrored in y)
  double weight_shift_duration_s = 1.4;
  double gate_tolerance_m = 0.008;
  double gate_timeout_s = 1.5;          // after the ramp
  int extra_kick_cycles = 3;            // foot keeps moving at the kick speed
  double back_swing_duration_s = 1.0;
  double back_swing_height_m = 0.005;
  double lower_duration_s = 0.2;
  double return_duration_s = 1.0;
  double return_tolerance_m = 0.008;
  double return_timeout_s = 2.0;        // after the return ramp
  double com_blend = 0.4;               // target = next + com_blend (previous - next)
  // DMP kick: the CoM height target sinks smoothly by this much over the weight shift. At the
  // start height (262 mm) the shifted torso (about 75 mm sideways and 38 mm forward of the
  // support ankle) left the kick leg straight and short of its target, the lift then asked
  // the knee for ~25 rad/s (servo limit 6.4), the toe dipped 13 deg and swung up to 13 mm
  // forward into the ball. 15 mm keeps the kick knee at about 50 deg (docs/kick_engine.md,
  // "The right-leg asymmetry"). The key-frame kick keeps its file's CoM.
  double com_lowering_m = 0.015;
  // The preview controller's observer corrects its state with the estimated CoM and ZMP
  // (the paper). On the simulated robot the released measurement-noise weights
  // R0 = diag(0.1, 0.7) make that loop unstable (every kick fell in the weight shift: the
  // measured ZMP lags the cart-table plan by ~0.2 s through the servo lag and the IMU filter,
  // and the error integral winds up); R0 x 100 keeps the feedback and the robot standing.
  double observer_measurement_noise_scale = 100.0;
  bool zmp_feedback = true;             // false: the preview plan open loop
  // false (default): the kick DMP imitates the key-frame kick foot from the end of the file's
  // first phase (its weight shift, 0.58 s with the foot at rest) on, tau = 0.38 s; true: the
  // whole file, tau = 0.96 s, as the B-Human release imitated its whole kick. With the rest
  // inside the DMP, every goal or speed other than the demonstration's moves the resting foot
  // (the path bends towards the goal while s f(s) A no longer cancels the moving target):
  // forward at reduced speed (24 mm at 1/2 speed, into a ball 21 mm ahead of the toe) and
  // down into the floor by the goal's z offset (ball radius 32.5 mm against the demonstrated
  // 37 mm: -2.7 mm), which stretches the kick knee fully before the lift (docs/kick_engine.md).
  bool dmp_imitates_weight_shift = false;
  // The kick-sole command is kept within the kick leg's reach (WithinReach): up to
  // LegReach(kick_soft_knee_rad) from the kick hip (last cycle's torso pose) it is kept; beyond
  // that its ankle distance saturates smoothly towards the straight leg (knee 0, l1 + l2), so
  // that the knee can stretch as far as the real robot's (its limit, -5.3 deg, lies beyond
  // straight, where the reach shrinks again) while the knee command stays continuous at the
  // singular straight leg. A hard limit at 20 deg kept the leg from stretching (the paper's
  // robot had to, for the 65 mm-left ball, Sect. 5); no limit let the leg IK answer an
  // unreachable target with the straight leg at once (the 80 mm forward ball: the knee
  // command fell from 0.95 to 0 rad within a cycle, docs/kick_engine.md "Reach"). <= 0: no
  // limit.
  double kick_soft_knee_rad = 0.35;
  // The kick target's foot point (reference "Kick target and request"): x = ball.x -
  // foot_length - ball radius. B-Human's constant, not the foot's front: the toe nose lies
  // 102 mm ahead of the ankle and a flat foot first touches a resting ball with its centre
  // 128.8 mm ahead (docs/robot_model.md, "Foot"), so the goal lies 11 mm past first contact.
  double foot_length_m = 0.085;
  // The toe disc's centre line on the left foot, m left of the ankle (mirrored for the right;
  // the URDF's toe cylinder, tests/kickstack/kick_reach_test.cc): the target's y puts it, not
  // the ankle, through the ball's centre, so that the rounded toe meets the ball head-on.
  double toe_centre_y_m = 0.0025;
  double ball_radius_m = 0.0325;
  // Sole-flat ankle correction on one leg (kick, back_swing, lower, return; issue 7). The
  // support sole's tilt against the floor is estimated as the IMU's torso tilt minus the
  // model's (torso in S of the predicted q, foot flat): alpha = phi - gamma (roll, pitch,
  // small angles). The support ankle's roll and pitch commands are turned against it,
  // dq = -gain alpha / (d sole tilt / d q), the derivative from the FK at the "stand" pose,
  // so that the sole is pushed back flat onto the floor (cf. B-Human's ankle balance from
  // gyro feedback). 0: off. 1 (default: the estimated tilt fully turned back): the suite's
  // reduced-speed falls 2 + 2 -> 0 + 0 (docs/kick_engine.md, "Sole-flat correction").
  double sole_flat_gain = 1.0;
  // Servo-paced swing (DMP kick; issue 7). In kick, back_swing and lower, one cycle's change
  // of the kick leg's command (HipRoll to AnkleRoll) is scaled down as a whole when a joint
  // would be asked to move faster than swing_speed_fraction x its servo's no-load speed, so
  // that the joints keep to the commanded path (same direction in joint space) instead of
  // each running at its own limit. Unpaced, the forward swing asked the hip for ~17 rad/s
  // (limit 6.4): the knee extended early while the hip was still back, the toe (pitched down
  // by the lagging ankle) struck the floor behind the ball and 2 of 30 seed-2 full-speed
  // kicks fell. 1.5 (the servo runs at its limit, the command leads it by a bounded amount):
  // 0 falls in both seeds' suites; 1.25 halves the distance (2.8 -> 1.7 m), 2.0 had 1 fall
  // (docs/kick_engine.md, "Servo-paced swing"). The key-frame kick is not paced (its
  // distance fell from 2.9 to 1.8 m). <= 0: off.
  double swing_speed_fraction = 1.5;

  bool operator==(const KickEngineParams&) const = default;
};

// The kick engine's parameters by name, for variants as data (a suite's [conditions.engine]
// table, docs/suites.md): every number and switch of KickEngineParams except the ZMP target (a
// vector). The names are the members' (units in the names).
struct KickEngineParamField {
  const char* name;
  std::variant<double KickEngineParams::*, int KickEngineParams::*, bool KickEngineParams::*> field;
};
const std::vector<KickEngineParamField>& KickEngineParamFields();

// Hip-ankle distance of a leg with the knee bent by `knee_rad` (law of cosines), m.
double LegReach(const robot_model::LegGeometry& leg, double knee_rad);

// The sole target p_SSole (sole parallel to S) moved along the hip-ankle line so that its
// ankle point's distance n from the hip p_SHip becomes
//   n' = n                                  for n <= r0 = soft_reach,
//   n' = r1 - (r1 - r0) exp(-(n - r0) / (r1 - r0))   beyond (r1 = max_reach),
// continuous with its slope at r0 and below r1 for every n. Near the straight leg
// (r1 = l1 + l2) the knee angle k of the leg IK follows dk/dn' -> infinity, but dk/dn =
// -k / (2 (r1 - r0)) to first order: the knee straightens at a bounded rate, never reaching 0.
Eigen::Vector3d WithinReach(const robot_model::LegGeometry& leg, const Eigen::Vector3d& p_SHip,
                            const Eigen::Vector3d& p_SSole, double soft_reach, double max_reach);

// The servo-paced step (swing_speed_fraction): the change from `previous` to `target` of the
// joints `joints` scaled down as a whole, so that none moves more than `fraction` x its
// servo's no-load speed x `dt`; the other joints are `target`'s.
Eigen::VectorXd PacedStep(const robot_model::RobotModel& model, const Eigen::VectorXd& previous,
                          const Eigen::VectorXd& target, const std::vector<int>& joints,
                          double fraction, double dt);

// What is shared: the model, the balancer, the preview gains, the learnt DMPs.
// The demonstration the DMP kick imitates by default: the key-frame kick's kick-foot trajectory
// (SampleKickFootTrajectory), from the end of the file's first phase (the key-frame kick's
// weight shift, during which the foot rests) unless `imitate_weight_shift`.
Demonstration DefaultDmpDemonstration(const KeyframeKick& keyframe, bool imitate_weight_shift = false);

struct KickEngineResources {
  // `estimator`: the ZMP estimator's parameters (its PT2 motor model, e.g. one identified by
  // `kickbench motor fit`); null: SimulatedRobotZmpEstimatorParams(model), the PT2 model
  // equivalent to the plant's own servos. `demonstration`: the kick-foot trajectory the DMP
  // kick imitates (3 dimensions x, y, z of the left kick foot in K0, from the end of the weight
  // shift; DefaultDmpDemonstration's frame and units); null: DefaultDmpDemonstration(keyframe).
  static std::shared_ptr<const KickEngineResources> Create(const robot_model::RobotModel& model,
                                                           const KeyframeKick& keyframe,
                                                           KickEngineParams params = {},
                                                           const ZmpEstimatorParams* estimator = nullptr,
                                                           const Demonstration* demonstration = nullptr);
  const robot_model::RobotModel* model = nullptr;
  KickEngineParams params;
  KeyframeKick keyframe;
  std::unique_ptr<BezierChain> keyframe_curve;
  std::shared_ptr<const PreviewGains> gains;
  std::unique_ptr<WholeBodyBalancer> balancer;
  std::unique_ptr<DmpModel> kick_dmp;        // imitates the demonstration
  std::unique_ptr<DmpModel> back_swing_dmp;  // no forcing term
  ZmpEstimatorParams estimator;
  // d (sole roll in T) / d AnkleRoll and d (sole pitch in T) / d AnklePitch at the "stand"
  // pose, index by Side (the sole-flat correction's sign and scale).
  std::array<Eigen::Vector2d, 2> sole_tilt_per_ankle_rad{Eigen::Vector2d::Ones(), Eigen::Vector2d::Ones()};

  // The nominal ball position (frame W, the robot standing in the "stand" pose with its torso
  // above the origin) for a kick with `leg`: where the demonstrated kick-foot trajectory ends
  // on it, by inverting the kick target (ball.x = goal.x + foot length + radius, ball.y = goal.y).
  Eigen::Vector2d NominalBall(robot_model::Side leg) const;
};

struct KickRequest {
  KickType type = KickType::kDmp;
  robot_model::Side kick_leg = robot_model::Side::kLeft;
  Eigen::Vector2d p_WBall = Eigen::Vector2d(0.16, 0.05);  // perceived ball position, W
  // Kick speed along x (m/s); <= 0: the demonstration's end speed. Scaled by speed_fraction.
  double kick_speed_m_s = 0.0;
  double speed_fraction = 1.0;
};

// What the engine did, for traces (all in S).
struct KickEngineTrace {
  Eigen::Vector2d zmp_reference = Eigen::Vector2d::Zero();
  Eigen::Vector2d zmp_estimate = Eigen::Vector2d::Zero();
  Eigen::Vector3d com_target = Eigen::Vector3d::Zero();
  Eigen::Vector3d com_estimate = Eigen::Vector3d::Zero();
  Eigen::Vector3d kick_foot = Eigen::Vector3d::Zero();  // kick sole position in S
  TorsoTilt torso_command;  // torso roll and pitch in S of the command (whole-body balance)
};

class KickEngine : public Controller {
 public:
  KickEngine(std::shared_ptr<const KickEngineResources> resources, const KickRequest& request);

  Eigen::VectorXd Step(const ControllerInput& input) override;
  bool Done() const override { return state_ == State::kDone; }
  std::string Phase() const override;
  const KickEngineTrace& trace() const { return trace_; }
  // The DMP goal (K0 frame) and goal velocity chosen from the ball and the requested speed.
  const Eigen::Vector3d& kick_goal() const { return goal_; }
  const Eigen::Vector3d& kick_goal_velocity() const { return goal_velocity_; }

 private:
  enum class State { kStart, kSettle, kWeightShift, kKick, kBackSwing, kLower, kReturn, kDone };
  void Start(const ControllerInput& input);
  Eigen::Vector2d ZmpReference(double t) const;  // at time t since the start (S)
  double ComHeight(double t) const;              // CoM height target at time t (S)
  Eigen::Vector3d KickFootInK0();                // advances the kick-foot trajectory
  void Enter(State state);

  std::shared_ptr<const KickEngineResources> res_;
  KickRequest request_;
  robot_model::Side support_;
  double mirror_ = 1.0;  // +1: left kick (support right, kick foot at +y)
  State state_ = State::kStart;
  int cycle_ = 0;             // cycles since the start (after settling)
  int settle_cycles_ = 0;
  int state_cycle_ = 0;       // cycles in the current state
  ZmpEstimator estimator_;
  std::unique_ptr<PreviewController2d> preview_;
  Eigen::Vector3d p_SKickZero_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d goal_ = Eigen::Vector3d::Zero(), goal_velocity_ = Eigen::Vector3d::Zero();
  Eigen::Vector2d zmp_start_ = Eigen::Vector2d::Zero(), zmp_target_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d zmp_middle_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d com_start_xy_ = Eigen::Vector2d::Zero();
  double com_height_ = 0.262;
  double return_start_t_ = -1;  // planned (s since the start)
  DmpState dmp_;
  Eigen::Vector3d foot_K0_ = Eigen::Vector3d::Zero(), foot_velocity_K0_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d lower_from_ = Eigen::Vector3d::Zero();
  int extra_cycles_done_ = 0;
  Eigen::Vector3d com_target_ = Eigen::Vector3d::Zero();
  Eigen::Isometry3d X_ST_ = Eigen::Isometry3d::Identity();
  Eigen::VectorXd q_upper_, command_;
  std::vector<int> paced_joints_;  // kick leg, HipRoll to AnkleRoll (swing pacing)
  double kick_reach_ = 0.0;        // LegReach(kick_soft_knee_rad) of the kick leg
  double kick_max_reach_ = 0.0;    // LegReach(0), the straight kick leg
  KickEngineTrace trace_;
};

}  // namespace kickbench::kickstack
