#include "kickstack/kmc_export.h"

#include <cmath>
#include <stdexcept>

#include "robot_model/kinematics.h"

namespace kickbench::kickstack {

ReferenceKickSamples SampleReferenceKick(std::shared_ptr<const KickEngineResources> resources, robot_model::Side leg) {
  const robot_model::RobotModel& model = *resources->model;
  const robot_model::Side support = leg == robot_model::Side::kLeft ? robot_model::Side::kRight : robot_model::Side::kLeft;
  const int sole = robot_model::GetLegGeometry(model, support).sole_frame;
  KickRequest request;
  request.type = KickType::kKeyframe;
  request.kick_leg = leg;
  request.p_WBall = resources->NominalBall(leg);
  KickEngine engine(resources, request);
  ReferenceKickSamples out;
  out.dt_s = model.actuation().control_period;
  out.leg = leg;
  ControllerInput in;
  in.joint_angles = model.Pose("stand");
  const auto measure = [&](const Eigen::VectorXd& q) {
    // The support sole flat on the floor: the torso's tilt is that of T in S.
    const Eigen::Matrix3d R_ST =
        robot_model::FramePose(model, robot_model::ComputeLinkPoses(model, q), sole).linear().transpose();
    const TorsoTilt tilt = RollPitchOf(R_ST);
    in.joint_angles = q;
    in.torso_roll = tilt.roll_rad;
    in.torso_pitch = tilt.pitch_rad;
    in.accel = R_ST.transpose() * Eigen::Vector3d(0, 0, 9.81);
  };
  measure(in.joint_angles);
  const int max_cycles = static_cast<int>(std::lround(60.0 / out.dt_s));
  for (int k = 0; k < max_cycles; ++k) {
    const Eigen::VectorXd q = engine.Step(in);
    const bool settling = engine.Phase() == "settle" || engine.Phase() == "start";
    if (settling) {
      out.commands.assign(1, q);  // the last settle command: where the motion starts
    } else {
      out.commands.push_back(q);
    }
    in.time_s += out.dt_s;
    measure(q);
    if (engine.Done()) break;
  }
  if (!engine.Done()) throw std::logic_error("reference kick: did not end within 60 s");
  for (const Eigen::VectorXd& q : out.commands) out.values.push_back(KmcChannelValues(model, q, support));
  return out;
}

KmcMotion ReferenceKickAsKmc(const ReferenceKickSamples& s, const std::string& name) {
  if (s.values.size() < 2) throw std::invalid_argument("reference kick export: needs at least two samples");
  const int d_ms = static_cast<int>(std::lround(s.dt_s * 1000));
  const int n = static_cast<int>(s.values.size());
  KmcMotion m;
  m.name = name;
  m.source = name + ".kmc";
  const KmcOrigins& first = s.values.front();
  m.foot_origin_mm = first[static_cast<int>(KmcChannel::kLeftFootTra)];
  m.foot_rot_origin_rad = first[static_cast<int>(KmcChannel::kLeftFootRot)];
  m.arm_origin_mm = first[static_cast<int>(KmcChannel::kLeftArmTra)];
  m.hand_rot_origin_rad = first[static_cast<int>(KmcChannel::kLeftHandRot)];
  m.com_origin_mm = first[static_cast<int>(KmcChannel::kCom)].head<2>();
  m.head_origin_rad = first[static_cast<int>(KmcChannel::kHead)].head<2>();
  m.stand_left = s.leg == robot_model::Side::kRight;
  for (int k = 0; k + 1 < n; ++k) {
    KmcPhase p;
    p.duration_ms = d_ms;
    for (int c = 0; c < kNumKmcChannels; ++c) {
      const Eigen::Vector3d& x = s.values[k + 1][c];
      // The Catmull-Rom tangent at the phase's end (at rest at the last sample).
      const Eigen::Vector3d v =
          k + 2 < n ? Eigen::Vector3d((s.values[k + 2][c] - s.values[k][c]) / (2 * s.dt_s)) : Eigen::Vector3d::Zero();
      p.points[c][0] = x - v * s.dt_s / 3;
      p.points[c][1] = x;
    }
    m.phases.push_back(p);
  }
  return m;
}

}  // namespace kickbench::kickstack
