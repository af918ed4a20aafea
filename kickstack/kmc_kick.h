// A B-Human KickEngine motion (.kmc, kickstack/kmc_motion.h) played as a 100 Hz controller
// the way B-Human's released KickEngine plays it (code release 2014, KickEngineData.cpp;
// docs/kmc.md gives every rule and its source):
//
//   settle   the initial pose is held for settle_duration_s (as the other kicks).
//   kick     every cycle: the phase clock (KmcPhaseClock) gives phase and fraction; every
//            channel's curve is evaluated (origins: the measured pose at the start in the
//            robot frame H, the CoM origin (0, 0), the head origin the measured head angles);
//            leftFootRot.z = -rightFootRot.z is enforced (the one nearer 0 wins); the legs
//            follow from the analytic leg IK with the sole point at <foot>Tra, the HipYawPitch
//            at leftFootRot.z and the ankle pitch and roll turned by <foot>Rot.y, .x; the
//            arms: the elbow on the upper arm's sphere towards <arm>Tra, the wrist along the
//            forearm direction Rz(s hz) Ry(hy) x (s = +1 left, -1 right), solved for the four
//            arm joints; the head: HeadPitch, HeadYaw = headTra (unless ignoreHead: held).
//   balance  (KmcBalance::kFilePid, the default: KickEngineData::balanceCOM) the CoM of the
//            commanded posture (model, not measured) in H, turned into the support sole's
//            orientation, minus the reference r = (comTra, max(left z, right z)) gives the error
//            e (mm); with the sum S of the errors (per cycle) and de = (e - e_prev) / dt:
//              b_y = -(kpx e_y + kix S_y + kdx de_y),   b_x = kpy e_x + kiy S_x + kdy de_x,
//              o_x = atan2(b_y, h),  o_y = atan2(b_x, h),  h = c_z - r_z (mm),
//            and the legs are solved again with the sole heights tilted by o_x and then
//            LHipRoll -= o_x, RHipRoll += o_x, both HipPitch += o_y.
//            (KmcBalance::kPreview: the project's balance in place of the file's PID: the
//            file's CoM reference, in the support-sole frame, as the ZMP reference of the LQR
//            preview controller with the estimated ZMP and CoM fed back, and the whole-body
//            balancer placing the CoM with the kick sole where the file puts it relative to
//            the support sole.)
//   mirror   a kick with the other leg than the file's: the measured pose is mirrored into
//            the file's frame at the start and every command mirrored back (JointRequest::
//            mirror; robot_model/mirror.h).
//   done     after the last phase the last command is held.
// With ball_kick_point the kick phase's kick-foot end point is moved to the ball at the start
// (a dynamic point, KmcTrajectory::SetEndPoint). Not played: the gyro balance B-Human adds with built-in gains (KickEngineData::
// addGyroBalance), loops (a looping file is played once), dynamic points and the odometry
// offsets (no walking here). Units inside: SI; the file's mm and ms are converted here.
// KmcKickResources are immutable and shared; a KmcKick is one trial's controller.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "kickstack/controller.h"
#include "kickstack/kick_engine.h"
#include "kickstack/kmc_motion.h"
#include "robot_model/leg_ik.h"
#include "robot_model/mirror.h"
#include "robot_model/robot_model.h"

namespace kickbench::kickstack {

enum class KmcBalance { kFilePid, kPreview };
const char* KmcBalanceName(KmcBalance balance);  // "file_pid" / "preview"

struct KmcKickParams {
  KmcBalance balance = KmcBalance::kFilePid;
  KmcPhaseClock::Mode clock = KmcPhaseClock::Mode::kBHuman;
  double settle_duration_s = 0.5;
  // false: the kick foot goes where the file says (no kick request with dynamic points);
  // true: the end point of the kick phase (the phase whose kick-foot end is furthest forward
  // of the support foot) is set from the perceived ball at the start, as a B-Human behaviour
  // requests it with a dynamic point (addDynPoint; the goal as the kick engine's: ball.x -
  // foot_length - ball radius, toe centre on the ball's y, sole at the ball radius).
  bool ball_kick_point = false;
  bool operator==(const KmcKickParams&) const = default;
};

// The robot frame H of the file: origin midway between the hip points, axes of T.
struct KmcRobotFrame {
  Eigen::Vector3d p_THipMid = Eigen::Vector3d::Zero();
};

// The pose of the channels (file units: mm, rad) of configuration q in the file's frame: the
// soles, their rotations (roll, pitch from the sole orientation, z the HipYawPitch with the
// right leg's sign turned), the elbows, the forearm directions as (0, hy, hz), the head.
// The CoM channel is (0, 0) as the engine starts it.
KmcOrigins MeasuredKmcOrigins(const robot_model::RobotModel& model, const Eigen::VectorXd& q);
// The same with the CoM channel the CoM of q (mm, in H, turned into the orientation of the
// support sole, x and y): what comTra describes.
KmcOrigins KmcChannelValues(const robot_model::RobotModel& model, const Eigen::VectorXd& q, robot_model::Side support);

// The automatic CoM reference of autoComTra = true (KickEngineData::calculatePreviewCom,
// getCOMReference, setStandLeg; docs/kmc.md rule 8), file units (mm). Each cycle, over the next
// `preview` cycles the feet's curves are evaluated (the release's look-ahead, which carries a
// phase's overshoot into the next phase in the old phase's units) and per look-ahead point
//   double support (|l.y + r.y| <= 2 mm):  (r.x + 30, 0, r.z),
//   left support (l.y + r.y < -2):         l + (30, 0, 0) with y <= 0,
//   right support (> 2):                   r + (30, 0, 0) with y >= 0,
// and once a support leg is locked (the current foot's y within 1 mm of the mean of the last
// 10 support references, whole mm) the mean with y + 10 (left) or y - 10 (right); the
// reference is the mean over the look-ahead. `origin` is the release's accumulating origin
// (never reset between cycles).
class KmcAutoComReference {
 public:
  KmcAutoComReference(const KmcMotion& motion, const KmcTrajectory& trajectory, const KmcOrigins& origins);
  // The reference for the cycle in `phase` at `time_in_phase_ms`, with the current feet.
  Eigen::Vector3d Update(int phase, double time_in_phase_ms, double cycle_s, const Eigen::Vector3d& left_foot,
                         const Eigen::Vector3d& right_foot);

 private:
  Eigen::Vector3d Reference(const Eigen::Vector3d& l, const Eigen::Vector3d& r, Eigen::Vector2d* origin);
  Eigen::Vector2d Average() const;
  const KmcMotion* motion_;
  const KmcTrajectory* trajectory_;
  double left_origin_y_, right_origin_y_;
  bool left_locked_ = false, right_locked_ = false;
  std::vector<Eigen::Vector2i> stand_leg_;  // ring of the last 10
  size_t next_ = 0;
  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero();
};

// What is shared: the model, the motion, the legs and the mirror map.
struct KmcKickResources {
  static std::shared_ptr<const KmcKickResources> Create(const robot_model::RobotModel& model, KmcMotion motion,
                                                        KmcKickParams params = {});
  const robot_model::RobotModel* model = nullptr;
  KmcMotion motion;
  KmcKickParams params;
  robot_model::LegGeometry left, right;
  std::vector<robot_model::JointMirror> mirror;
  KmcRobotFrame frame;
  // For KmcBalance::kPreview: the project's kick engine resources (preview gains, balancer,
  // ZMP estimator parameters) built from the default key-frame kick.
  std::shared_ptr<const KickEngineResources> engine;
};

// The joint command for one cycle's channel values (file frame, file units) with the hip
// offsets o = (o_x, o_y) (rad) of the CoM balance; q_hold gives the joints the file does not
// drive (and the head when ignoreHead). `arm_guess` (num_joints) warm-starts the arm IK. The
// result is in the file's frame (not mirrored), within the joint limits.
Eigen::VectorXd KmcJointCommand(const KmcKickResources& res, const std::array<Eigen::Vector3d, kNumKmcChannels>& values,
                                const Eigen::Vector2d& hip_offset, const Eigen::VectorXd& q_hold,
                                const Eigen::VectorXd& arm_guess);

// The nominal ball (frame W, the robot standing in the "stand" pose, torso above the origin) of
// a .kmc kick with `leg`: ahead of the kick sole at its most forward key frame (relative to the
// support sole, mirrored for the other leg) by the kick engine's foot length and ball radius,
// level with the toe centre (KickEngineParams: foot_length_m, ball_radius_m, toe_centre_y_m).
Eigen::Vector2d KmcNominalBall(const KmcKickResources& resources, robot_model::Side leg);

class KmcKick : public Controller {
 public:
  // `kick_leg`: the leg that kicks; the file is mirrored if it kicks with the other one.
  // `p_WBall`: the perceived ball (frame W, used with ball_kick_point).
  KmcKick(std::shared_ptr<const KmcKickResources> resources, robot_model::Side kick_leg,
          const Eigen::Vector2d& p_WBall = Eigen::Vector2d::Zero());

  Eigen::VectorXd Step(const ControllerInput& input) override;
  bool Done() const override { return state_ == State::kDone; }
  std::string Phase() const override;
  const KickEngineTrace& trace() const { return trace_; }
  bool mirrored() const { return mirrored_; }

 private:
  enum class State { kStart, kSettle, kKick, kDone };
  void Start(const ControllerInput& input);
  Eigen::VectorXd ToFile(const Eigen::VectorXd& q) const;    // robot -> file frame
  Eigen::VectorXd FromFile(const Eigen::VectorXd& q) const;  // file frame -> robot

  std::shared_ptr<const KmcKickResources> res_;
  robot_model::Side kick_leg_;
  Eigen::Vector2d p_WBall_;
  bool mirrored_ = false;
  State state_ = State::kStart;
  int settle_cycles_ = 0;
  std::unique_ptr<KmcTrajectory> trajectory_;
  std::unique_ptr<KmcPhaseClock> clock_;
  std::unique_ptr<KmcAutoComReference> auto_com_;
  Eigen::Vector3d auto_ref_ = Eigen::Vector3d::Zero();
  Eigen::VectorXd q_hold_file_, command_, last_file_command_;
  // The file's PID state (balanceCOM).
  Eigen::Vector2d hip_offset_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d error_sum_ = Eigen::Vector2d::Zero(), last_error_ = Eigen::Vector2d::Zero();
  bool left_support_ = false;  // toLeftSupport (file frame), false at the start as in the release
  // kPreview.
  std::unique_ptr<ZmpEstimator> estimator_;
  std::unique_ptr<PreviewController2d> preview_;
  Eigen::Isometry3d X_ST_ = Eigen::Isometry3d::Identity();
  Eigen::Vector3d com_target_S_ = Eigen::Vector3d::Zero();
  KickEngineTrace trace_;
};

}  // namespace kickbench::kickstack
