#include "kickstack/kick_engine.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "robot_model/kinematics.h"

namespace kickbench::kickstack {
namespace {

using robot_model::Side;

// Quintic smoothstep: 0 -> 1 with zero velocity and acceleration at both ends.
double Smooth(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * u * (10.0 + u * (-15.0 + 6.0 * u));
}

// The demonstration from t = from_s on (rows k >= round(from_s / dt)), time shifted to 0.
Demonstration DropLeadingSamples(const Demonstration& demo, double from_s) {
  const int k0 = static_cast<int>(std::lround(from_s / demo.dt_s));
  if (std::abs(k0 * demo.dt_s - from_s) > 1e-9 || k0 < 0 || demo.num_samples() - k0 < 3) {
    throw std::invalid_argument("kick engine: the key-frame weight shift must end on a sample of the demonstration");
  }
  Demonstration out;
  out.dt_s = demo.dt_s;
  const int n = demo.num_samples() - k0;
  out.position = demo.position.bottomRows(n);
  if (demo.velocity.size() != 0) out.velocity = demo.velocity.bottomRows(n);
  if (demo.acceleration.size() != 0) out.acceleration = demo.acceleration.bottomRows(n);
  return out;
}

Eigen::Isometry3d Translation(const Eigen::Vector3d& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = p;
  return X;
}

}  // namespace

double LegReach(const robot_model::LegGeometry& leg, double knee_rad) {
  const double l1 = leg.thigh_length, l2 = leg.tibia_length;
  return std::sqrt(l1 * l1 + l2 * l2 + 2.0 * l1 * l2 * std::cos(knee_rad));
}

Eigen::Vector3d WithinReach(const robot_model::LegGeometry& leg, const Eigen::Vector3d& p_SHip,
                            const Eigen::Vector3d& p_SSole, double soft_reach, double max_reach) {
  const Eigen::Vector3d up(0, 0, leg.foot_height);
  const Eigen::Vector3d d = p_SSole + up - p_SHip;
  const double n = d.norm();
  if (n <= soft_reach) return p_SSole;
  const double band = max_reach - soft_reach;
  const double reached = max_reach - band * std::exp(-(n - soft_reach) / band);
  return p_SHip + (reached / n) * d - up;
}

Eigen::VectorXd PacedStep(const robot_model::RobotModel& model, const Eigen::VectorXd& previous,
                          const Eigen::VectorXd& target, const std::vector<int>& joints,
                          double fraction, double dt) {
  double scale = 1.0;
  for (int i : joints) {
    const double step = std::abs(target[i] - previous[i]);
    const double allowed = fraction * model.joints()[i].actuator.velocity_limit * dt;
    if (step > allowed) scale = std::min(scale, allowed / step);
  }
  Eigen::VectorXd q = target;
  for (int i : joints) q[i] = previous[i] + scale * (target[i] - previous[i]);
  return q;
}

const char* KickTypeName(KickType type) {
  return type == KickType::kDmp ? "dmp" : type == KickType::kKmc ? "kmc" : "keyframe";
}

const std::vector<KickEngineParamField>& KickEngineParamFields() {
  using P = KickEngineParams;
  static const std::vector<KickEngineParamField> fields = {
      {"settle_duration_s", &P::settle_duration_s},
      {"weight_shift_duration_s", &P::weight_shift_duration_s},
      {"gate_tolerance_m", &P::gate_tolerance_m},
      {"gate_timeout_s", &P::gate_timeout_s},
      {"extra_kick_cycles", &P::extra_kick_cycles},
      {"back_swing_duration_s", &P::back_swing_duration_s},
      {"back_swing_height_m", &P::back_swing_height_m},
      {"lower_duration_s", &P::lower_duration_s},
      {"return_duration_s", &P::return_duration_s},
      {"return_tolerance_m", &P::return_tolerance_m},
      {"return_timeout_s", &P::return_timeout_s},
      {"com_blend", &P::com_blend},
      {"com_lowering_m", &P::com_lowering_m},
      {"observer_measurement_noise_scale", &P::observer_measurement_noise_scale},
      {"zmp_feedback", &P::zmp_feedback},
      {"dmp_imitates_weight_shift", &P::dmp_imitates_weight_shift},
      {"kick_soft_knee_rad", &P::kick_soft_knee_rad},
      {"foot_length_m", &P::foot_length_m},
      {"toe_centre_y_m", &P::toe_centre_y_m},
      {"ball_radius_m", &P::ball_radius_m},
      {"sole_flat_gain", &P::sole_flat_gain},
      {"swing_speed_fraction", &P::swing_speed_fraction}};
  return fields;
}

Demonstration DefaultDmpDemonstration(const KeyframeKick& keyframe, bool imitate_weight_shift) {
  // Without the weight shift: the DMP kick has done its own when the DMP starts.
  const Demonstration demo = SampleKickFootTrajectory(keyframe);
  return imitate_weight_shift ? demo : DropLeadingSamples(demo, keyframe.phases.front().duration_s);
}

std::shared_ptr<const KickEngineResources> KickEngineResources::Create(
    const robot_model::RobotModel& model, const KeyframeKick& keyframe, KickEngineParams params,
    const ZmpEstimatorParams* estimator, const Demonstration* demonstration) {
  auto r = std::make_shared<KickEngineResources>();
  r->model = &model;
  r->params = params;
  r->keyframe = keyframe;
  r->keyframe_curve = std::make_unique<BezierChain>(keyframe.KickFootCurve());
  PreviewControllerParams pc = PreviewControllerParams::SimulatedRobot();
  pc.observer_r0_diag *= params.observer_measurement_noise_scale;
  r->gains = std::make_shared<const PreviewGains>(ComputePreviewGains(pc));
  r->balancer = std::make_unique<WholeBodyBalancer>(model);
  // The DMP kick imitates the key-frame kick's kick-foot trajectory (the paper's Table 3) or
  // the demonstration given.
  r->kick_dmp = std::make_unique<DmpModel>(DmpModel::Imitate(
      DmpParameters{},
      demonstration ? *demonstration : DefaultDmpDemonstration(keyframe, params.dmp_imitates_weight_shift)));
  DmpParameters back;
  back.num_kernels = 20;
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(3);
  r->back_swing_dmp = std::make_unique<DmpModel>(back, Eigen::MatrixXd::Zero(20, 3), zero, zero, zero,
                                                 zero, params.back_swing_duration_s);
  r->estimator = estimator ? *estimator : SimulatedRobotZmpEstimatorParams(model);
  const Eigen::VectorXd q_stand = model.Pose("stand");
  for (Side side : {Side::kLeft, Side::kRight}) {
    const robot_model::LegGeometry& leg = r->balancer->leg(side);
    const double h = 1e-4;
    const auto tilt = [&](int joint) {
      Eigen::VectorXd q = q_stand;
      q[leg.joint_index[joint]] += h;
      return RollPitchOf(
          robot_model::FramePose(model, robot_model::ComputeLinkPoses(model, q), leg.sole_frame).linear());
    };
    const TorsoTilt t0 = RollPitchOf(
        robot_model::FramePose(model, robot_model::ComputeLinkPoses(model, q_stand), leg.sole_frame).linear());
    r->sole_tilt_per_ankle_rad[static_cast<int>(side)] =
        Eigen::Vector2d((tilt(5).roll_rad - t0.roll_rad) / h, (tilt(4).pitch_rad - t0.pitch_rad) / h);
  }
  return r;
}

Eigen::Vector2d KickEngineResources::NominalBall(Side leg) const {
  const auto X = robot_model::ComputeLinkPoses(*model, model->Pose("stand"));
  const Eigen::Vector3d p_TKick = robot_model::FramePose(*model, X, balancer->leg(leg).sole_frame).translation();
  Eigen::Vector3d end = kick_dmp->demo_goal_position();
  const double side = leg == Side::kRight ? -1.0 : 1.0;
  end.y() *= side;
  return Eigen::Vector2d(p_TKick.x() + end.x() + params.foot_length_m + params.ball_radius_m,
                         p_TKick.y() + end.y() + side * params.toe_centre_y_m);
}

KickEngine::KickEngine(std::shared_ptr<const KickEngineResources> resources, const KickRequest& request)
    : res_(std::move(resources)),
      request_(request),
      support_(request.kick_leg == Side::kLeft ? Side::kRight : Side::kLeft),
      mirror_(request.kick_leg == Side::kLeft ? 1.0 : -1.0),
      estimator_(*res_->model, res_->estimator) {
  if (request.type == KickType::kKmc) throw std::invalid_argument("kick engine: a .kmc kick is played by KmcKick");
  if (!(request.speed_fraction > 0) || request.speed_fraction > 2) {
    throw std::invalid_argument("kick request: speed fraction must be in (0, 2], got " +
                                std::to_string(request.speed_fraction));
  }
  q_upper_ = res_->model->Pose("stand");
  // The kick leg's joints the swing pacing scales; HipYawPitch (index 0) is shared with the
  // support leg and left alone.
  const robot_model::LegGeometry& kick = res_->balancer->leg(request.kick_leg);
  paced_joints_.assign(kick.joint_index.begin() + 1, kick.joint_index.end());
  kick_reach_ = LegReach(kick, res_->params.kick_soft_knee_rad);
  kick_max_reach_ = LegReach(kick, 0.0);
}

std::string KickEngine::Phase() const {
  switch (state_) {
    case State::kStart: return "start";
    case State::kSettle: return "settle";
    case State::kWeightShift: return "weight_shift";
    case State::kKick: return "kick";
    case State::kBackSwing: return "back_swing";
    case State::kLower: return "lower";
    case State::kReturn: return "return";
    case State::kDone: return "done";
  }
  return "?";
}

void KickEngine::Enter(State state) {
  state_ = state;
  state_cycle_ = 0;
}

void KickEngine::Start(const ControllerInput& input) {
  const robot_model::RobotModel& model = *res_->model;
  const KickEngineParams& p = res_->params;
  const auto X_TL = robot_model::ComputeLinkPoses(model, input.joint_angles);
  const robot_model::LegGeometry& sup = res_->balancer->leg(support_);
  const robot_model::LegGeometry& kick = res_->balancer->leg(request_.kick_leg);
  const Eigen::Isometry3d X_TS = robot_model::FramePose(model, X_TL, sup.sole_frame);
  const Eigen::Isometry3d X_TK = robot_model::FramePose(model, X_TL, kick.sole_frame);
  const Eigen::Isometry3d X_ST = X_TS.inverse();
  X_ST_ = X_ST;
  p_SKickZero_ = (X_ST * X_TK).translation();
  const Eigen::Vector3d com_S = X_ST * robot_model::ComputeCenterOfMass(model, X_TL);
  com_height_ = com_S.z();
  com_start_xy_ = com_S.head<2>();
  com_target_ = com_S;

  // The ball in S: W is the torso's ground projection at the start (torso upright).
  const Eigen::Vector3d p_TBall(request_.p_WBall.x(), request_.p_WBall.y(),
                                X_TS.translation().z() + p.ball_radius_m);
  const Eigen::Vector3d p_SBall = X_ST * p_TBall;
  // Kick target (reference "Kick target and request"), as a DMP goal in K0.
  goal_ = Eigen::Vector3d(p_SBall.x() - p.foot_length_m - p.ball_radius_m, p_SBall.y() - mirror_ * p.toe_centre_y_m,
                          p.ball_radius_m) -
          p_SKickZero_;
  goal_velocity_ = res_->kick_dmp->demo_goal_velocity();
  goal_velocity_.y() *= mirror_;
  const double speed = request_.kick_speed_m_s > 0 ? request_.kick_speed_m_s : goal_velocity_.x();
  goal_velocity_.x() = speed * request_.speed_fraction;

  zmp_target_ = Eigen::Vector2d(p.zmp_target_m.x(), mirror_ * p.zmp_target_m.y());
  zmp_middle_ = Eigen::Vector2d(p.zmp_target_m.x(), 0.5 * p_SKickZero_.y());
}

double KickEngine::ComHeight(double t) const {
  const KickEngineParams& p = res_->params;
  if (request_.type != KickType::kDmp) return com_height_;
  return com_height_ - p.com_lowering_m * Smooth(t / p.weight_shift_duration_s);
}

Eigen::Vector2d KickEngine::ZmpReference(double t) const {
  const KickEngineParams& p = res_->params;
  if (t < p.weight_shift_duration_s) {
    return zmp_start_ + (t / p.weight_shift_duration_s) * (zmp_target_ - zmp_start_);
  }
  if (return_start_t_ < 0 || t < return_start_t_) return zmp_target_;
  const double u = std::min(1.0, (t - return_start_t_) / p.return_duration_s);
  return zmp_target_ + u * (zmp_middle_ - zmp_target_);
}

Eigen::VectorXd KickEngine::Step(const ControllerInput& input) {
  const robot_model::RobotModel& model = *res_->model;
  const KickEngineParams& p = res_->params;
  const double dt = model.actuation().control_period;
  if (state_ == State::kDone) return command_;
  if (state_ == State::kStart || state_ == State::kSettle) {
    // Hold the pose the robot was placed in (its first measurement) while it settles; the
    // shared HipYawPitch motor gets the mean of the two joints' readings (no side preferred).
    if (state_ == State::kStart) {
      command_ = input.joint_angles;
      const int l = res_->balancer->leg(Side::kLeft).joint_index[0];
      const int r = res_->balancer->leg(Side::kRight).joint_index[0];
      command_[l] = command_[r] = 0.5 * (input.joint_angles[l] + input.joint_angles[r]);
      command_ = model.EnforceCoupling(command_);
      state_ = State::kSettle;
    }
    if (settle_cycles_++ < static_cast<int>(std::lround(p.settle_duration_s / dt))) return command_;
    state_ = State::kStart;
    Start(input);
    estimator_.Reset(input.joint_angles, command_);
  }
  ZmpEstimatorInput est_in;
  est_in.joint_angles = input.joint_angles;
  est_in.imu_tilt = TorsoTilt{input.torso_roll, input.torso_pitch};
  est_in.accel_T = input.accel;
  est_in.support = support_;
  const ZmpEstimate est = estimator_.Update(est_in);
  const double t = cycle_ * dt;

  if (state_ == State::kStart) {
    zmp_start_ = est.p_SZmp;
    if (request_.type == KickType::kDmp) {
      preview_ = std::make_unique<PreviewController2d>(res_->gains);
      std::vector<Eigen::Vector2d> window(res_->gains->gd.size());
      for (size_t j = 0; j < window.size(); ++j) window[j] = ZmpReference((j + 1) * dt);
      preview_->ResetBumpless(com_start_xy_, Eigen::Vector2d::Zero(), est.p_SZmp, window);
    }
    Enter(State::kWeightShift);
  }

  const bool dmp_kick = request_.type == KickType::kDmp;
  const double keyframe_shift_s = res_->keyframe.phases.front().duration_s;
  // --- state transitions and the kick-foot trajectory (K0 frame) ---
  switch (state_) {
    case State::kWeightShift: {
      bool go = false;
      if (dmp_kick) {
        const bool ramp_done = t >= p.weight_shift_duration_s;
        const bool stable = (est.p_SCom.head<2>() - zmp_target_).norm() < p.gate_tolerance_m;
        go = ramp_done && (stable || t >= p.weight_shift_duration_s + p.gate_timeout_s);
      } else {
        go = t >= keyframe_shift_s;
      }
      if (go) {
        if (dmp_kick) {
          DmpRequest r;
          r.start_position = foot_K0_;
          r.start_velocity = Eigen::Vector3d::Zero();
          r.goal_position = goal_;
          r.goal_velocity = goal_velocity_;
          r.duration_s = res_->kick_dmp->demo_duration_s();
          dmp_ = StartDmp(*res_->kick_dmp, r);
          return_start_t_ = t + r.duration_s + p.extra_kick_cycles * dt + p.back_swing_duration_s +
                            p.lower_duration_s;
        }
        Enter(State::kKick);
      }
      break;
    }
    default:
      break;
  }
  switch (state_) {
    case State::kKick: {
      bool main_done;
      if (dmp_kick) {
        main_done = dmp_.finished();
        if (!main_done) {
          StepDmp(*res_->kick_dmp, dt, &dmp_);
          foot_K0_ = dmp_.position();
          foot_velocity_K0_ = dmp_.velocity();
        }
      } else {
        const BezierChain& curve = *res_->keyframe_curve;
        const double tk = keyframe_shift_s + (state_cycle_ + 1) * dt;
        main_done = tk > curve.duration_s() + 1e-9;
        if (!main_done) {
          const CurvePoint c = curve.Evaluate(tk);
          // The key frames are for the nominal ball: shift the swing smoothly so that it ends
          // at the goal from the actual ball (applied from the start of the wind-up).
          const Eigen::Vector3d end = curve.Evaluate(curve.duration_s()).position;
          Eigen::Vector3d mirrored = c.position, mirrored_v = c.velocity;
          mirrored.y() *= mirror_;
          mirrored_v.y() *= mirror_;
          Eigen::Vector3d end_m = end;
          end_m.y() *= mirror_;
          const double u = (tk - keyframe_shift_s) / (curve.duration_s() - keyframe_shift_s);
          foot_K0_ = mirrored + Smooth(u) * (goal_ - end_m);
          foot_velocity_K0_ = mirrored_v;
        }
      }
      if (main_done) {
        // The foot keeps moving at its end velocity for a few cycles, then swings back.
        foot_K0_ += foot_velocity_K0_ * dt;
        if (++extra_cycles_done_ >= p.extra_kick_cycles) {
          DmpRequest r;
          r.start_position = foot_K0_;
          // The foot brakes: the back-swing starts from rest (starting it at the kick speed
          // would carry the foot ~0.4 m further forward, beyond the leg's reach).
          r.start_velocity = Eigen::Vector3d::Zero();
          r.goal_position = Eigen::Vector3d(0, 0, p.back_swing_height_m);
          r.goal_velocity = Eigen::Vector3d::Zero();
          r.duration_s = p.back_swing_duration_s;
          dmp_ = StartDmp(*res_->back_swing_dmp, r);
          Enter(State::kBackSwing);
        }
      }
      break;
    }
    case State::kBackSwing:
      StepDmp(*res_->back_swing_dmp, dt, &dmp_);
      foot_K0_ = dmp_.position();
      if (dmp_.finished()) {
        lower_from_ = foot_K0_;
        Enter(State::kLower);
      }
      break;
    case State::kLower: {
      const double u = Smooth((state_cycle_ + 1) * dt / p.lower_duration_s);
      foot_K0_ = (1.0 - u) * lower_from_;
      if (u >= 1.0) {
        if (return_start_t_ < 0 || !dmp_kick) return_start_t_ = t + dt;
        Enter(State::kReturn);
      }
      break;
    }
    case State::kReturn: {
      const double since = t - return_start_t_;
      const bool ramp_done = since >= p.return_duration_s;
      const Eigen::Vector2d zmp = dmp_kick ? est.p_SZmp : est.p_SCom.head<2>();
      if (ramp_done && ((zmp - zmp_middle_).norm() < p.return_tolerance_m ||
                        since >= p.return_duration_s + p.return_timeout_s)) {
        Enter(State::kDone);
      }
      break;
    }
    default:
      break;
  }

  // --- CoM target (S) ---
  if (dmp_kick) {
    std::vector<Eigen::Vector2d> window(res_->gains->gd.size());
    for (size_t j = 0; j < window.size(); ++j) window[j] = ZmpReference(t + (j + 1) * dt);
    const CartTableTarget2d next = p.zmp_feedback ? preview_->Step(est.p_SCom.head<2>(), est.p_SZmp, window)
                                                  : preview_->StepWithoutFeedback(window);
    const Eigen::Vector2d blended = next.com_m + p.com_blend * (com_target_.head<2>() - next.com_m);
    com_target_ = Eigen::Vector3d(blended.x(), blended.y(), ComHeight(t));
    trace_.zmp_reference = window.front();
  } else {
    // Key-frame kick: a smooth CoM shift over the support foot in the first phase, back to
    // the middle in the return phase; no ZMP feedback.
    Eigen::Vector2d c;
    if (state_ == State::kReturn || state_ == State::kDone) {
      c = zmp_target_ + Smooth((t - return_start_t_) / p.return_duration_s) * (zmp_middle_ - zmp_target_);
    } else {
      c = com_start_xy_ + Smooth(t / keyframe_shift_s) * (zmp_target_ - com_start_xy_);
    }
    com_target_ = Eigen::Vector3d(c.x(), c.y(), ComHeight(t));
    trace_.zmp_reference = c;
  }

  // --- the swinging kick sole within the kick leg's reach (from last cycle's torso pose) ---
  if (p.kick_soft_knee_rad > 0 && (state_ == State::kKick || state_ == State::kBackSwing)) {
    const robot_model::LegGeometry& kick = res_->balancer->leg(request_.kick_leg);
    const Eigen::Vector3d p_SSole = p_SKickZero_ + foot_K0_;
    foot_K0_ = WithinReach(kick, X_ST_ * kick.p_THip, p_SSole, kick_reach_, kick_max_reach_) - p_SKickZero_;
  }

  // --- whole body ---
  WholeBodyBalanceRequest wb;
  wb.support = support_;
  wb.p_SCom = com_target_;
  wb.X_SK = Translation(p_SKickZero_ + foot_K0_);
  wb.q_upper = q_upper_;
  wb.has_initial_X_ST = true;  // Start() set X_ST_
  wb.X_ST_initial = X_ST_;
  const WholeBodyBalanceResult result = res_->balancer->Solve(wb);
  X_ST_ = result.X_ST;
  const bool paced = dmp_kick && p.swing_speed_fraction > 0 &&
                     (state_ == State::kKick || state_ == State::kBackSwing || state_ == State::kLower);
  command_ = paced ? PacedStep(model, command_, result.q, paced_joints_, p.swing_speed_fraction, dt)
                   : result.q;
  if (p.sole_flat_gain > 0 && (state_ == State::kKick || state_ == State::kBackSwing ||
                               state_ == State::kLower || state_ == State::kReturn)) {
    // The support sole's tilt against the floor (IMU minus model) is turned back by the ankle.
    const robot_model::LegGeometry& sup = res_->balancer->leg(support_);
    const Eigen::Vector2d& d = res_->sole_tilt_per_ankle_rad[static_cast<int>(support_)];
    const double roll = est.measured_tilt.roll_rad - est.model_tilt.roll_rad;
    const double pitch = est.measured_tilt.pitch_rad - est.model_tilt.pitch_rad;
    command_[sup.joint_index[5]] -= p.sole_flat_gain * roll / d.x();
    command_[sup.joint_index[4]] -= p.sole_flat_gain * pitch / d.y();
    command_ = model.ClampToLimits(command_);
  }
  estimator_.RecordCommand(command_);

  trace_.zmp_estimate = est.p_SZmp;
  trace_.com_target = com_target_;
  trace_.com_estimate = est.p_SCom;
  trace_.kick_foot = p_SKickZero_ + foot_K0_;
  trace_.torso_command = RollPitchOf(X_ST_.linear());
  ++cycle_;
  ++state_cycle_;
  return command_;
}

}  // namespace kickbench::kickstack
