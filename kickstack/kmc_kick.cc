#include "kickstack/kmc_kick.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "robot_model/kinematics.h"

namespace kickbench::kickstack {
namespace {

using robot_model::Side;

constexpr double kMm = 1e-3;
constexpr int kLFootTra = static_cast<int>(KmcChannel::kLeftFootTra);
constexpr int kLFootRot = static_cast<int>(KmcChannel::kLeftFootRot);
constexpr int kRFootTra = static_cast<int>(KmcChannel::kRightFootTra);
constexpr int kRFootRot = static_cast<int>(KmcChannel::kRightFootRot);
constexpr int kLArmTra = static_cast<int>(KmcChannel::kLeftArmTra);
constexpr int kLHandRot = static_cast<int>(KmcChannel::kLeftHandRot);
constexpr int kRArmTra = static_cast<int>(KmcChannel::kRightArmTra);
constexpr int kRHandRot = static_cast<int>(KmcChannel::kRightHandRot);
constexpr int kCom = static_cast<int>(KmcChannel::kCom);
constexpr int kHead = static_cast<int>(KmcChannel::kHead);

// The sole orientation of a <foot>Rot value: ankle pitch, then roll (its yaw is the
// HipYawPitch, set separately).
Eigen::Matrix3d SoleRotation(const Eigen::Vector3d& rot) {
  return (Eigen::AngleAxisd(rot.y(), Eigen::Vector3d::UnitY()) * Eigen::AngleAxisd(rot.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Vector3d HipMid(const robot_model::RobotModel& model) {
  return 0.5 * (robot_model::GetLegGeometry(model, Side::kLeft).p_THip + robot_model::GetLegGeometry(model, Side::kRight).p_THip);
}

struct ArmJoints {
  std::array<int, 4> joint{};  // ShoulderPitch, ShoulderRoll, ElbowYaw, ElbowRoll
  int shoulder_link = -1, elbow_link = -1, wrist_link = -1;
};

ArmJoints GetArm(const robot_model::RobotModel& model, Side side) {
  const std::string s = side == Side::kLeft ? "L" : "R";
  ArmJoints a;
  a.joint = {model.JointIndex(s + "ShoulderPitch"), model.JointIndex(s + "ShoulderRoll"), model.JointIndex(s + "ElbowYaw"),
             model.JointIndex(s + "ElbowRoll")};
  a.shoulder_link = model.LinkIndex(s + "Shoulder");
  a.elbow_link = model.LinkIndex(s + "Elbow");
  a.wrist_link = model.LinkIndex(s + "Wrist");
  return a;
}

// The forearm direction of a <hand>Rot value (simpleCalcArmJoints: Rz(s hz) Ry(hy) Rx(s hx) x;
// hx turns about the forearm itself and moves no point).
Eigen::Vector3d ForearmDirection(const Eigen::Vector3d& rot, double s) {
  return (Eigen::AngleAxisd(s * rot.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rot.y(), Eigen::Vector3d::UnitY()))
             .toRotationMatrix() *
         Eigen::Vector3d::UnitX();
}

// The four arm joints that put the elbow on the upper arm's sphere towards `arm_H` (m, frame
// T) and the wrist along `direction`; damped Gauss-Newton on the model's FK from `q` (the
// arm entries are replaced).
void SolveArm(const robot_model::RobotModel& model, const ArmJoints& arm, const Eigen::Vector3d& p_TArm,
              const Eigen::Vector3d& direction, Eigen::VectorXd* q) {
  auto X = robot_model::ComputeLinkPoses(model, *q);
  const Eigen::Vector3d p_TShoulder = X[arm.shoulder_link].translation();
  const double upper = (X[arm.elbow_link].translation() - p_TShoulder).norm();
  const double fore = (X[arm.wrist_link].translation() - X[arm.elbow_link].translation()).norm();
  Eigen::Vector3d to = p_TArm - p_TShoulder;
  if (to.norm() < 1e-6) to = Eigen::Vector3d::UnitX();
  const Eigen::Vector3d elbow = p_TShoulder + upper * to.normalized();
  const Eigen::Vector3d wrist = elbow + fore * direction.normalized();
  const auto residual = [&](const std::vector<Eigen::Isometry3d>& Y) {
    Eigen::Matrix<double, 6, 1> r;
    r << Y[arm.elbow_link].translation() - elbow, Y[arm.wrist_link].translation() - wrist;
    return r;
  };
  Eigen::Matrix<double, 6, 1> r = residual(X);
  for (int it = 0; it < 20 && r.norm() > 1e-10; ++it) {
    Eigen::Matrix<double, 6, 4> J;
    for (int j = 0; j < 4; ++j) {
      Eigen::VectorXd qh = *q;
      qh[arm.joint[j]] += 1e-7;
      J.col(j) = (residual(robot_model::ComputeLinkPoses(model, qh)) - r) / 1e-7;
    }
    const Eigen::Matrix4d A = J.transpose() * J + 1e-9 * Eigen::Matrix4d::Identity();
    const Eigen::Vector4d dq = -A.ldlt().solve(J.transpose() * r);
    for (int j = 0; j < 4; ++j) (*q)[arm.joint[j]] += std::clamp(dq[j], -0.5, 0.5);
    X = robot_model::ComputeLinkPoses(model, *q);
    r = residual(X);
  }
}

}  // namespace

const char* KmcBalanceName(KmcBalance balance) { return balance == KmcBalance::kFilePid ? "file_pid" : "preview"; }

KmcOrigins MeasuredKmcOrigins(const robot_model::RobotModel& model, const Eigen::VectorXd& q) {
  const auto X = robot_model::ComputeLinkPoses(model, q);
  const Eigen::Vector3d p_THipMid = HipMid(model);
  KmcOrigins o;
  for (Side side : {Side::kLeft, Side::kRight}) {
    const bool left = side == Side::kLeft;
    const double s = left ? 1.0 : -1.0;
    const robot_model::LegGeometry leg = robot_model::GetLegGeometry(model, side);
    const Eigen::Isometry3d X_TSole = robot_model::FramePose(model, X, leg.sole_frame);
    const Eigen::Matrix3d& R = X_TSole.linear();
    const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
    const double roll = std::atan2(R(2, 1), R(2, 2));
    o[left ? kLFootTra : kRFootTra] = (X_TSole.translation() - p_THipMid) / kMm;
    o[left ? kLFootRot : kRFootRot] = Eigen::Vector3d(roll, pitch, s * q[leg.joint_index[0]]);
    const ArmJoints arm = GetArm(model, side);
    const Eigen::Vector3d elbow = X[arm.elbow_link].translation(), wrist = X[arm.wrist_link].translation();
    const Eigen::Vector3d d = (wrist - elbow).normalized();
    o[left ? kLArmTra : kRArmTra] = (elbow - p_THipMid) / kMm;
    o[left ? kLHandRot : kRHandRot] = Eigen::Vector3d(0, std::atan2(-d.z(), std::hypot(d.x(), d.y())), s * std::atan2(d.y(), d.x()));
  }
  o[kCom] = Eigen::Vector3d::Zero();
  o[kHead] = Eigen::Vector3d(q[model.JointIndex("HeadPitch")], q[model.JointIndex("HeadYaw")], 0);
  return o;
}

KmcOrigins KmcChannelValues(const robot_model::RobotModel& model, const Eigen::VectorXd& q, Side support) {
  KmcOrigins o = MeasuredKmcOrigins(model, q);
  const auto X = robot_model::ComputeLinkPoses(model, q);
  const Eigen::Matrix3d R_TSup =
      robot_model::FramePose(model, X, robot_model::GetLegGeometry(model, support).sole_frame).linear();
  const Eigen::Vector3d com = R_TSup.transpose() * (robot_model::ComputeCenterOfMass(model, X) - HipMid(model)) / kMm;
  o[kCom] = Eigen::Vector3d(com.x(), com.y(), 0);
  return o;
}

std::shared_ptr<const KmcKickResources> KmcKickResources::Create(const robot_model::RobotModel& model, KmcMotion motion,
                                                                 KmcKickParams params) {
  auto r = std::make_shared<KmcKickResources>();
  r->model = &model;
  r->motion = std::move(motion);
  r->params = params;
  r->left = robot_model::GetLegGeometry(model, Side::kLeft);
  r->right = robot_model::GetLegGeometry(model, Side::kRight);
  r->mirror = robot_model::JointMirrorMap(model);
  r->frame.p_THipMid = HipMid(model);
  if (params.balance == KmcBalance::kPreview) {
    r->engine = KickEngineResources::Create(model, LoadKeyframeKick(DefaultKeyframeKickPath()));
  }
  return r;
}

Eigen::VectorXd KmcJointCommand(const KmcKickResources& res, const std::array<Eigen::Vector3d, kNumKmcChannels>& v,
                                const Eigen::Vector2d& o, const Eigen::VectorXd& q_hold, const Eigen::VectorXd& arm_guess) {
  const robot_model::RobotModel& model = *res.model;
  Eigen::VectorXd q = q_hold;
  // Legs (calcLegJoints): the sole height tilted by the roll offset o_x (x, y kept), the
  // HipYawPitch from leftFootRot.z (both legs: one motor), the ankle turned by Rot.y, Rot.x.
  const double hyp = v[kLFootRot].z();
  for (Side side : {Side::kLeft, Side::kRight}) {
    const bool left = side == Side::kLeft;
    const Eigen::Vector3d& p = v[left ? kLFootTra : kRFootTra];
    const Eigen::Vector3d& rot = v[left ? kLFootRot : kRFootRot];
    Eigen::Vector3d p_H = p;
    p_H.z() = std::sin(o.x()) * p.y() + std::cos(o.x()) * p.z();
    Eigen::Isometry3d X_TSole = Eigen::Isometry3d::Identity();
    X_TSole.linear() = SoleRotation(rot);
    X_TSole.translation() = res.frame.p_THipMid + p_H * kMm;
    const robot_model::LegGeometry& leg = left ? res.left : res.right;
    const robot_model::LegIkResult ik = robot_model::SolveLegIkWithHipYawPitch(leg, X_TSole, hyp);
    robot_model::SetLegAngles(leg, ik.q, &q);
  }
  q[res.left.joint_index[1]] -= o.x();
  q[res.right.joint_index[1]] += o.x();
  q[res.left.joint_index[2]] += o.y();
  q[res.right.joint_index[2]] += o.y();
  // Arms (simpleCalcArmJoints).
  for (Side side : {Side::kLeft, Side::kRight}) {
    const bool left = side == Side::kLeft;
    const ArmJoints arm = GetArm(model, side);
    Eigen::VectorXd qa = q;
    for (int j : arm.joint) qa[j] = arm_guess[j];
    SolveArm(model, arm, res.frame.p_THipMid + v[left ? kLArmTra : kRArmTra] * kMm,
             ForearmDirection(v[left ? kLHandRot : kRHandRot], left ? 1.0 : -1.0), &qa);
    for (int j : arm.joint) q[j] = qa[j];
  }
  if (!res.motion.ignore_head) {
    q[model.JointIndex("HeadPitch")] = v[kHead].x();
    q[model.JointIndex("HeadYaw")] = v[kHead].y();
  }
  return model.ClampToLimits(model.EnforceCoupling(q));
}

Eigen::Vector2d KmcNominalBall(const KmcKickResources& res, Side leg) {
  const robot_model::RobotModel& model = *res.model;
  const bool file_left = res.motion.KicksWithLeftFoot();
  const int kick_tra = file_left ? kLFootTra : kRFootTra, sup_tra = file_left ? kRFootTra : kLFootTra;
  Eigen::Vector3d best = Eigen::Vector3d::Constant(-1e300);
  for (const KmcPhase& p : res.motion.phases) {
    const Eigen::Vector3d d = p.points[kick_tra][1] - p.points[sup_tra][1];
    if (d.x() > best.x()) best = d;
  }
  const double s = (leg == Side::kLeft) == file_left ? 1.0 : -1.0;  // mirrored?
  const Side support = leg == Side::kLeft ? Side::kRight : Side::kLeft;
  const auto X = robot_model::ComputeLinkPoses(model, model.Pose("stand"));
  const Eigen::Vector3d p_TSup = robot_model::FramePose(model, X, robot_model::GetLegGeometry(model, support).sole_frame).translation();
  const KickEngineParams defaults;
  const double side = leg == Side::kLeft ? 1.0 : -1.0;
  return Eigen::Vector2d(p_TSup.x() + best.x() * kMm + defaults.foot_length_m + defaults.ball_radius_m,
                         p_TSup.y() + s * best.y() * kMm + side * defaults.toe_centre_y_m);
}

KmcAutoComReference::KmcAutoComReference(const KmcMotion& motion, const KmcTrajectory& trajectory,
                                         const KmcOrigins& origins)
    : motion_(&motion),
      trajectory_(&trajectory),
      left_origin_y_(origins[kLFootTra].y()),
      right_origin_y_(origins[kRFootTra].y()) {}

Eigen::Vector2d KmcAutoComReference::Average() const {
  if (stand_leg_.empty()) return Eigen::Vector2d::Zero();
  Eigen::Vector2i sum = Eigen::Vector2i::Zero();
  for (const Eigen::Vector2i& v : stand_leg_) sum += v;
  const int n = static_cast<int>(stand_leg_.size());
  return Eigen::Vector2d(sum.x() / n, sum.y() / n);  // whole mm, as the release's int vectors
}

Eigen::Vector3d KmcAutoComReference::Reference(const Eigen::Vector3d& l, const Eigen::Vector3d& r, Eigen::Vector2d* origin) {
  const auto add = [&](const Eigen::Vector3d& c) {
    const Eigen::Vector2i v(static_cast<int>(c.x()), static_cast<int>(c.y()));
    if (stand_leg_.size() < 10) {
      stand_leg_.push_back(v);
    } else {
      stand_leg_[next_] = v;
    }
    next_ = (next_ + 1) % 10;
  };
  *origin = Eigen::Vector2d(r.x() + 30, 0);
  Eigen::Vector3d ref(origin->x(), 0, r.z());  // double support
  const double sum = l.y() + r.y();
  if (std::abs(sum) > 2) {
    if (sum < -2 && !left_locked_ && !right_locked_) {
      origin->y() = left_origin_y_;
      ref = l + Eigen::Vector3d(30, 0, 0);
      ref.y() = std::min(ref.y(), 0.0);
      add(ref);
    }
    if (sum > 2 && !left_locked_ && !right_locked_) {
      origin->y() = right_origin_y_;
      ref = r + Eigen::Vector3d(30, 0, 0);
      ref.y() = std::max(ref.y(), 0.0);
      add(ref);
    }
    const Eigen::Vector2d avg = Average();
    if (left_locked_) {
      origin->y() = left_origin_y_;
      ref = Eigen::Vector3d(avg.x(), avg.y() + 10, l.z());
    }
    if (right_locked_) {
      origin->y() = right_origin_y_;
      ref = Eigen::Vector3d(avg.x(), avg.y() - 10, r.z());
    }
  }
  return ref;
}

Eigen::Vector3d KmcAutoComReference::Update(int phase, double time_in_phase_ms, double cycle_s,
                                            const Eigen::Vector3d& left_foot, const Eigen::Vector3d& right_foot) {
  // setStandLeg with the last cycle's origin.
  const Eigen::Vector2d avg = Average();
  if (std::abs(left_foot.y() - avg.y()) < 1) {
    left_locked_ = true;
    right_locked_ = false;
  }
  if (std::abs(right_foot.y() - avg.y()) < 1) {
    right_locked_ = true;
    left_locked_ = false;
  }
  if (std::abs(origin_.y()) < 1) left_locked_ = right_locked_ = false;
  // calculatePreviewCom.
  const int n = trajectory_->num_phases();
  Eigen::Vector3d ref = Eigen::Vector3d::Zero();
  double last_phase_ms = 0, current_ms = time_in_phase_ms, future = 0;
  int k = phase;
  for (int j = 1; j <= motion_->preview; ++j) {
    const double ahead_ms = j * cycle_s * 1000;
    if (k < n) {
      future = (current_ms + ahead_ms - last_phase_ms) / motion_->phases[k].duration_ms;
      if (future > 1 && k < n - 1) {
        future -= 1;
        last_phase_ms = ahead_ms;
        current_ms = 0;
        ++k;
      }
      if (future > 1 && k + 1 > n - 1) {
        if (motion_->loop) {
          future = 0;
          last_phase_ms = ahead_ms;
          current_ms = 0;
          k = 0;
        } else {
          future = 1;
          k = n - 1;
        }
      }
    } else {
      future = 1;
      k = n - 1;
    }
    Eigen::Vector2d o;
    ref += Reference(trajectory_->At(KmcChannel::kLeftFootTra, k, future).position,
                     trajectory_->At(KmcChannel::kRightFootTra, k, future).position, &o);
    origin_ += o;
  }
  origin_ /= motion_->preview;
  return ref / motion_->preview;
}

KmcKick::KmcKick(std::shared_ptr<const KmcKickResources> resources, Side kick_leg, const Eigen::Vector2d& p_WBall)
    : res_(std::move(resources)), kick_leg_(kick_leg), p_WBall_(p_WBall) {
  mirrored_ = (kick_leg == Side::kLeft) != res_->motion.KicksWithLeftFoot();
}

std::string KmcKick::Phase() const {
  switch (state_) {
    case State::kStart: return "start";
    case State::kSettle: return "settle";
    case State::kKick: return clock_ ? "phase_" + std::to_string(clock_->phase()) : "kick";
    case State::kDone: return "done";
  }
  return "?";
}

Eigen::VectorXd KmcKick::ToFile(const Eigen::VectorXd& q) const {
  return mirrored_ ? robot_model::MirrorConfiguration(res_->mirror, q) : q;
}
Eigen::VectorXd KmcKick::FromFile(const Eigen::VectorXd& q) const {
  return mirrored_ ? robot_model::MirrorConfiguration(res_->mirror, q) : q;
}

void KmcKick::Start(const ControllerInput& input) {
  const robot_model::RobotModel& model = *res_->model;
  q_hold_file_ = ToFile(command_);
  last_file_command_ = q_hold_file_;
  KmcOrigins origins = MeasuredKmcOrigins(model, q_hold_file_);
  trajectory_ = std::make_unique<KmcTrajectory>(res_->motion, origins);
  clock_ = std::make_unique<KmcPhaseClock>(*trajectory_, res_->params.clock, model.actuation().control_period);
  if (res_->motion.auto_com_tra) auto_com_ = std::make_unique<KmcAutoComReference>(res_->motion, *trajectory_, origins);
  if (res_->params.ball_kick_point) {
    // The kick phase and the goal relative to the support sole (kick_engine.cc's kick target).
    const bool file_left = res_->motion.KicksWithLeftFoot();
    const int kick_tra = file_left ? kLFootTra : kRFootTra, sup_tra = file_left ? kRFootTra : kLFootTra;
    int kick_phase = 0;
    for (int k = 1; k < trajectory_->num_phases(); ++k) {
      const auto ahead = [&](int p) {
        return (trajectory_->segment(static_cast<KmcChannel>(kick_tra), p).p[3] -
                trajectory_->segment(static_cast<KmcChannel>(sup_tra), p).p[3]).x();
      };
      if (ahead(k) > ahead(kick_phase)) kick_phase = k;
    }
    const KickEngineParams defaults;
    const Side support = kick_leg_ == Side::kLeft ? Side::kRight : Side::kLeft;
    const auto X = robot_model::ComputeLinkPoses(model, input.joint_angles);
    const Eigen::Isometry3d X_TS = robot_model::FramePose(model, X, robot_model::GetLegGeometry(model, support).sole_frame);
    const Eigen::Vector3d p_SBall =
        X_TS.inverse() * Eigen::Vector3d(p_WBall_.x(), p_WBall_.y(), X_TS.translation().z() + defaults.ball_radius_m);
    const double side = kick_leg_ == Side::kLeft ? 1.0 : -1.0;
    Eigen::Vector3d goal_S(p_SBall.x() - defaults.foot_length_m - defaults.ball_radius_m,
                           p_SBall.y() - side * defaults.toe_centre_y_m, defaults.ball_radius_m);
    if (mirrored_) goal_S.y() = -goal_S.y();
    const Eigen::Vector3d support_end = trajectory_->segment(static_cast<KmcChannel>(sup_tra), kick_phase).p[3];
    trajectory_->SetEndPoint(static_cast<KmcChannel>(kick_tra), kick_phase, support_end + goal_S / kMm);
  }
  if (res_->params.balance == KmcBalance::kPreview) {
    const KickEngineResources& e = *res_->engine;
    estimator_ = std::make_unique<ZmpEstimator>(model, e.estimator);
    estimator_->Reset(input.joint_angles, command_);
    preview_ = std::make_unique<PreviewController2d>(e.gains);
    const Side support = kick_leg_ == Side::kLeft ? Side::kRight : Side::kLeft;
    const auto X = robot_model::ComputeLinkPoses(model, input.joint_angles);
    X_ST_ = robot_model::FramePose(model, X, e.balancer->leg(support).sole_frame).inverse();
    com_target_S_ = X_ST_ * robot_model::ComputeCenterOfMass(model, X);
  }
}

Eigen::VectorXd KmcKick::Step(const ControllerInput& input) {
  const robot_model::RobotModel& model = *res_->model;
  const double dt = model.actuation().control_period;
  if (state_ == State::kDone) return command_;
  if (state_ == State::kStart) {
    command_ = input.joint_angles;
    const int l = res_->left.joint_index[0], r = res_->right.joint_index[0];
    command_[l] = command_[r] = 0.5 * (input.joint_angles[l] + input.joint_angles[r]);
    command_ = model.EnforceCoupling(command_);
    state_ = State::kSettle;
  }
  if (state_ == State::kSettle) {
    if (settle_cycles_++ < static_cast<int>(std::lround(res_->params.settle_duration_s / dt))) return command_;
    Start(input);
    state_ = State::kKick;
  }
  if (!clock_->Next()) {
    state_ = State::kDone;
    return command_;
  }
  const int phase = clock_->phase();
  const double u = clock_->fraction();
  std::array<Eigen::Vector3d, kNumKmcChannels> v;
  for (int c = 0; c < kNumKmcChannels; ++c) v[c] = trajectory_->At(static_cast<KmcChannel>(c), phase, u).position;
  // calcPositions: the two HipYawPitch values must agree; the one nearer 0 wins.
  if (v[kLFootRot].z() != -v[kRFootRot].z()) {
    if (std::abs(v[kLFootRot].z()) < std::abs(v[kRFootRot].z())) {
      v[kRFootRot] = -v[kLFootRot];
    } else {
      v[kLFootRot] = -v[kRFootRot];
    }
  }
  const bool file_left_kick = res_->motion.KicksWithLeftFoot();
  Eigen::VectorXd q_file;
  double support_ref_y = v[kCom].y();  // mirrorIfNecessary's tie-break: the reference's side
  if (res_->params.balance == KmcBalance::kFilePid) {
    const KmcMotion& m = res_->motion;
    // setStaticReference, or (autoComTra) the reference from the feet; then balanceCOM on the
    // commanded posture.
    if (auto_com_) {
      auto_ref_ = auto_com_->Update(phase, u * trajectory_->phase_duration_s(phase) * 1000, dt, v[kLFootTra], v[kRFootTra]);
    }
    const Eigen::Vector3d ref = auto_com_ ? auto_ref_
                                          : Eigen::Vector3d(v[kCom].x(), v[kCom].y(),
                                                            std::max(v[kLFootTra].z(), v[kRFootTra].z()));
    const Eigen::VectorXd q1 = KmcJointCommand(*res_, v, hip_offset_, q_hold_file_, last_file_command_);
    const auto X = robot_model::ComputeLinkPoses(model, q1);
    const Eigen::Vector3d com_H = (robot_model::ComputeCenterOfMass(model, X) - res_->frame.p_THipMid) / kMm;
    const robot_model::LegGeometry& sup = left_support_ ? res_->left : res_->right;
    const Eigen::Matrix3d R_TSup = robot_model::FramePose(model, X, sup.sole_frame).linear();
    const Eigen::Vector3d com = R_TSup.transpose() * com_H;
    support_ref_y = ref.y();
    const Eigen::Vector3d e = com - ref;
    error_sum_ += e.head<2>();
    const double height = com_H.z() - ref.z();
    const double by = -m.kpx * e.y() - m.kix * error_sum_.y() - m.kdx * (e.y() - last_error_.y()) / dt;
    const double bx = m.kpy * e.x() + m.kiy * error_sum_.x() + m.kdy * (e.x() - last_error_.x()) / dt;
    if (height != 0) {
      hip_offset_.x() = by != 0 ? std::atan2(by, height) : 0;
      hip_offset_.y() = bx != 0 ? std::atan2(bx, height) : 0;
    }
    last_error_ = e.head<2>();
    q_file = KmcJointCommand(*res_, v, hip_offset_, q_hold_file_, q1);
    trace_.com_target = ref * kMm;
    trace_.com_estimate = com * kMm;
    trace_.zmp_reference = ref.head<2>() * kMm;
  } else {
    // The project's balance: the file's CoM reference relative to the support sole as the
    // ZMP reference of the preview controller, the whole-body balancer placing the CoM.
    const KickEngineResources& eng = *res_->engine;
    const Side support = kick_leg_ == Side::kLeft ? Side::kRight : Side::kLeft;
    const double mirror_y = mirrored_ ? -1.0 : 1.0;
    const int sup_tra = file_left_kick ? kRFootTra : kLFootTra, kick_tra = file_left_kick ? kLFootTra : kRFootTra;
    const int kick_rot = file_left_kick ? kLFootRot : kRFootRot;
    const auto reference_S = [&](double t) {
      const Eigen::Vector3d c = trajectory_->AtTime(KmcChannel::kCom, t).position;
      const Eigen::Vector3d s = trajectory_->AtTime(static_cast<KmcChannel>(sup_tra), t).position;
      return Eigen::Vector2d((c.x() - s.x()) * kMm, mirror_y * (c.y() - s.y()) * kMm);
    };
    const double t_now = clock_->cycle() * dt;
    ZmpEstimatorInput est_in;
    est_in.joint_angles = input.joint_angles;
    est_in.imu_tilt = TorsoTilt{input.torso_roll, input.torso_pitch};
    est_in.accel_T = input.accel;
    est_in.support = support;
    const ZmpEstimate est = estimator_->Update(est_in);
    std::vector<Eigen::Vector2d> window(eng.gains->gd.size());
    for (size_t j = 0; j < window.size(); ++j) window[j] = reference_S(t_now + (j + 1) * dt);
    if (clock_->cycle() == 0) preview_->ResetBumpless(com_target_S_.head<2>(), Eigen::Vector2d::Zero(), est.p_SZmp, window);
    const CartTableTarget2d next = preview_->Step(est.p_SCom.head<2>(), est.p_SZmp, window);
    com_target_S_.head<2>() = next.com_m;
    Eigen::Vector3d p_SK = (v[kick_tra] - v[sup_tra]) * kMm;
    p_SK.y() *= mirror_y;
    Eigen::Isometry3d X_SK = Eigen::Isometry3d::Identity();
    Eigen::Vector3d rot = v[kick_rot];
    if (mirrored_) rot = Eigen::Vector3d(-rot.x(), rot.y(), -rot.z());
    X_SK.linear() = SoleRotation(rot);
    X_SK.translation() = p_SK;
    // Arms and head as the file says (legs replaced by the balancer's).
    const Eigen::VectorXd upper = FromFile(KmcJointCommand(*res_, v, Eigen::Vector2d::Zero(), q_hold_file_, last_file_command_));
    WholeBodyBalanceRequest wb;
    wb.support = support;
    wb.p_SCom = com_target_S_;
    wb.X_SK = X_SK;
    wb.q_upper = upper;
    wb.has_initial_X_ST = true;
    wb.X_ST_initial = X_ST_;
    const WholeBodyBalanceResult result = eng.balancer->Solve(wb);
    X_ST_ = result.X_ST;
    q_file = ToFile(result.q);
    trace_.com_target = com_target_S_;
    trace_.com_estimate = est.p_SCom;
    trace_.zmp_reference = window.front();
    trace_.zmp_estimate = est.p_SZmp;
    trace_.kick_foot = p_SK;
  }
  // mirrorIfNecessary: the support foot for the next cycle's balance, from the sole heights
  // (a difference over 5 mm) or else the side of the CoM reference.
  const double dz = v[kLFootTra].z() - v[kRFootTra].z();
  left_support_ = dz > 5 ? false : dz < -5 ? true : support_ref_y > 0;
  last_file_command_ = q_file;
  command_ = model.ClampToLimits(model.EnforceCoupling(FromFile(q_file)));
  if (estimator_) estimator_->RecordCommand(command_);
  if (res_->params.balance == KmcBalance::kFilePid) {
    const int kick_tra = file_left_kick ? kLFootTra : kRFootTra, sup_tra = file_left_kick ? kRFootTra : kLFootTra;
    trace_.kick_foot = (v[kick_tra] - v[sup_tra]) * kMm;
  }
  trace_.torso_command = TorsoTilt{};
  return command_;
}

}  // namespace kickbench::kickstack
