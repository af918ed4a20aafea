#include "harness/effects.h"

#include <charconv>
#include <cmath>
#include <optional>
#include <set>
#include <stdexcept>

#include "harness/world.h"

namespace kickbench::harness {
namespace {

EffectParamInfo Param(std::string name, std::string unit, double off, double min, double max, double prior_low,
                      double prior_high, bool integer = false) {
  return {std::move(name), std::move(unit), off, min, max, prior_low, prior_high, integer};
}

std::vector<EffectInfo> MakeLibrary() {
  const double deg = M_PI / 180.0;
  const BallParams ball;
  std::vector<EffectInfo> l;
  // Actuators.
  l.push_back({"command_delay", EffectTarget::kJoints,
               "extra control cycles between a command and the servo acting on it (delay line longer by n)",
               "the paper (Sect. 2.1): 30 ms on most joints, 40 ms on worn ones",
               {Param("extra_cycles", "cycles", 0, 0, 10, 0, 2, true)}});
  l.push_back({"command_lag", EffectTarget::kJoints,
               "first-order lag of the servo target, tau x' = target - x, each physics step (motor board filtering)",
               "of the order of the PT2 time constants the paper fits (10-30 ms)",
               {Param("time_constant_s", "s", 0, 0, 1, 0, 0.03)}});
  l.push_back({"backlash", EffectTarget::kJoints,
               "gear play: the servo target follows the command with a dead band of this width on reversal (play operator)",
               "NAO gearboxes: about 1 deg of play reported by SPL teams; prior up to 2 deg",
               {Param("width_rad", "rad", 0, 0, 0.2, 0, 2 * deg)}});
  l.push_back({"coulomb_friction", EffectTarget::kJoints,
               "joint friction torque of constant size opposing the joint's speed; sticks below it (implicit per joint)",
               "a few percent of the 8.5-13 N m stall torques (shared/reference/nao.md)",
               {Param("torque_N_m", "N m", 0, 0, 5, 0, 0.3)}});
  l.push_back({"viscous_friction", EffectTarget::kJoints,
               "joint friction torque proportional to the joint's speed, -b qdot (implicit per joint)",
               "gear and bearing losses: a few percent of the motor's back-EMF damping tau_s / w0 (1.2-2.9 N m s/rad at the leg joints)",
               {Param("coefficient_N_m_s_rad", "N m s/rad", 0, 0, 5, 0, 0.1)}});
  l.push_back({"velocity_limit", EffectTarget::kJoints,
               "scales the motor's no-load speed at the joint (the torque-speed line's end)",
               "motor spread and wear; a hot motor loses speed",
               {Param("scale", "1", 1, 0.05, 2, 0.7, 1.05)}});
  l.push_back({"torque_limit", EffectTarget::kJoints,
               "scales the motor's stall torque at the joint (a weak battery: torque scales with its voltage)",
               "NAO battery 21.6 V nominal, about 19 V near empty (-10-15 %)",
               {Param("scale", "1", 1, 0.05, 2, 0.7, 1.05)}});
  l.push_back({"encoder_offset", EffectTarget::kJoints,
               "the joint encoder reads q + offset; the servo closes its loop on it, so the joint settles offset away",
               "joint calibration error of a few tenths of a degree to 1 deg",
               {Param("offset_rad", "rad", 0, -0.2, 0.2, -1 * deg, 1 * deg)}});
  // Ball and field.
  l.push_back({"rolling_deceleration", EffectTarget::kBall,
               "replaces the model's constant rolling deceleration of the ball (Bullet rolling friction)",
               "B-Human 2015 and SimRobot 0.3 m/s^2 (the model's); carpets differ",
               {Param("deceleration_m_s2", "m/s^2", ball.rolling_deceleration, 0, 10, 0.1, 1.0)}});
  l.push_back({"rolling_drag", EffectTarget::kBall,
               "a rolling deceleration proportional to the ball's speed, a = -c v (force at the centre)",
               "earlier B-Human ball model a = -0.5 v",
               {Param("rate_1_s", "1/s", 0, 0, 10, 0, 0.6)}});
  l.push_back({"air_drag", EffectTarget::kBall,
               "aerodynamic drag on the ball, F = -0.5 rho Cd A |v| v, rho = 1.204 kg/m^3",
               "a smooth sphere below the drag crisis: Cd about 0.47",
               {Param("drag_coefficient", "1", 0, 0, 2, 0, 0.6)}});
  l.push_back({"field_slope", EffectTarget::kBall,
               "the field tilted by the slope towards the downhill direction: the ball feels m g sin(slope) along it",
               "a carpet on an uneven floor: up to about 1 deg",
               {Param("slope_deg", "deg", 0, 0, 10, 0, 1),
                Param("direction_deg", "deg", 0, -360, 360, -180, 180)}});
  l.push_back({"foot_ball_restitution", EffectTarget::kBall,
               "replaces the model's coefficient of restitution of the foot-ball impact",
               "unmeasured; the SPL 'no-bounce' ball implies e <= 0.47 (shared/reference/nao.md)",
               {Param("restitution", "1", ball.restitution, 0, 1, 0.1, 0.7)}});
  l.push_back({"ball_floor_friction", EffectTarget::kBall,
               "replaces the model's Coulomb coefficient of the ball on the carpet (sliding before rolling)",
               "unmeasured; simulators use 0.3-1",
               {Param("friction", "1", ball.friction, 0, 5, 0.2, 1.0)}});
  l.push_back({"ball_mass", EffectTarget::kBall,
               "replaces the ball's mass (its inertia scales with it)",
               "SPL rules: 55 g (the model's); a worn or different ball",
               {Param("mass_kg", "kg", ball.mass, 0.005, 1, 0.045, 0.065)}});
  // Body and sensors.
  l.push_back({"torso_mass", EffectTarget::kRobot,
               "an extra point mass fixed to the torso at an offset from the torso frame's origin (a battery pack, a cover)",
               "the V5 total is 5.305 kg; additions of a few hundred grams",
               {Param("mass_kg", "kg", 0, 0, 5, 0, 0.3), Param("offset_x_m", "m", 0, -0.3, 0.3, -0.05, 0.05),
                Param("offset_y_m", "m", 0, -0.3, 0.3, -0.05, 0.05), Param("offset_z_m", "m", 0, -0.3, 0.3, -0.05, 0.1)}});
  l.push_back({"foot_floor_friction", EffectTarget::kRobot,
               "replaces the feet's Coulomb coefficient (on the floor, and with the ball's on the ball)",
               "unmeasured: SimRobot 1, Gazebo 0.5 (shared/reference/nao.md)",
               {Param("friction", "1", 1.0, 0, 10, 0.4, 1.2)}});
  l.push_back({"imu_bias", EffectTarget::kRobot,
               "constant offsets of the IMU's roll and pitch angle estimates",
               "IMU mounting and calibration: a few tenths of a degree to 1 deg",
               {Param("roll_rad", "rad", 0, -0.2, 0.2, -1 * deg, 1 * deg),
                Param("pitch_rad", "rad", 0, -0.2, 0.2, -1 * deg, 1 * deg)}});
  return l;
}

// The shortest text that reads back as `v`.
std::string Number(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string Expected(const EffectParamInfo& p) {
  return std::string(p.integer ? "a whole number" : "a number") + " in [" + Number(p.min) + ", " + Number(p.max) + "]";
}

}  // namespace

const char* EffectTargetName(EffectTarget target) {
  switch (target) {
    case EffectTarget::kJoints: return "joints";
    case EffectTarget::kBall: return "ball";
    case EffectTarget::kRobot: return "robot";
  }
  return "?";
}

const std::vector<EffectInfo>& EffectLibrary() {
  static const std::vector<EffectInfo> library = MakeLibrary();
  return library;
}

const EffectInfo* FindEffect(const std::string& name) {
  for (const EffectInfo& e : EffectLibrary()) {
    if (e.name == name) return &e;
  }
  return nullptr;
}

double EffectValue(const EffectSetting& setting, const std::string& param) {
  const EffectInfo* info = FindEffect(setting.name);
  if (info == nullptr) throw std::logic_error("effects: unknown effect " + setting.name);
  for (size_t i = 0; i < info->params.size(); ++i) {
    if (info->params[i].name == param) return i < setting.values.size() ? setting.values[i] : info->params[i].off;
  }
  throw std::logic_error("effects: " + setting.name + " has no parameter " + param);
}

void ApplyEffects(const EffectList& effects, const std::string& source, const robot_model::RobotModel& model,
                  WorldConfig* config) {
  std::set<std::string> seen;  // non-joint effects
  std::vector<std::set<std::string>> joint_seen(model.num_joints());
  PlantEffects& out = config->effects;
  for (const EffectSetting& s : effects) {
    const EffectInfo* info = FindEffect(s.name);
    const std::string where = source + ": effect '" + s.name + "'";
    if (info == nullptr) throw std::invalid_argument(where + ": unknown effect (`kickbench effects list` names them)");
    if (s.values.size() != info->params.size()) throw std::logic_error(where + ": wrong number of values");
    for (size_t i = 0; i < info->params.size(); ++i) {
      const EffectParamInfo& p = info->params[i];
      const double v = s.values[i];
      if (!std::isfinite(v) || v < p.min || v > p.max || (p.integer && v != std::round(v))) {
        throw std::invalid_argument(where + ": key '" + p.name + "': expected " + Expected(p) + ", got " +
                                    Number(v));
      }
    }
    auto value = [&](const std::string& name) { return EffectValue(s, name); };
    if (info->target != EffectTarget::kJoints) {
      if (!s.joints.empty()) throw std::invalid_argument(where + ": key 'joints': the effect acts on the " +
                                                         std::string(EffectTargetName(info->target)) + ", not on joints");
      if (!seen.insert(s.name).second) throw std::invalid_argument(where + ": set twice (it acts on the whole " +
                                                                   std::string(EffectTargetName(info->target)) + ")");
    }
    if (s.name == "rolling_deceleration") config->ball.rolling_deceleration = value("deceleration_m_s2");
    else if (s.name == "rolling_drag") out.rolling_drag_1_s = value("rate_1_s");
    else if (s.name == "air_drag") out.air_drag_coefficient = value("drag_coefficient");
    else if (s.name == "field_slope") {
      out.field_slope_rad = value("slope_deg") * M_PI / 180.0;
      out.field_slope_direction_rad = value("direction_deg") * M_PI / 180.0;
    } else if (s.name == "foot_ball_restitution") config->ball.restitution = value("restitution");
    else if (s.name == "ball_floor_friction") config->ball.friction = value("friction");
    else if (s.name == "ball_mass") config->ball.mass = value("mass_kg");
    else if (s.name == "torso_mass") {
      out.torso_extra_mass_kg = value("mass_kg");
      out.p_TExtraMass = Eigen::Vector3d(value("offset_x_m"), value("offset_y_m"), value("offset_z_m"));
    } else if (s.name == "foot_floor_friction") config->foot_friction = value("friction");
    else if (s.name == "imu_bias") {
      out.imu_roll_bias_rad = value("roll_rad");
      out.imu_pitch_bias_rad = value("pitch_rad");
    }
    if (info->target != EffectTarget::kJoints) continue;

    std::vector<int> joints;
    for (const std::string& name : s.joints) {
      const std::optional<int> j = model.FindJoint(name);
      if (!j) throw std::invalid_argument(where + ": key 'joints': expected joint names of the model, got '" + name + "'");
      joints.push_back(*j);
    }
    if (s.joints.empty()) {
      for (int j = 0; j < model.num_joints(); ++j) joints.push_back(j);
    }
    if (out.joints.empty()) out.joints.assign(model.num_joints(), JointEffects{});
    for (int j : joints) {
      if (!joint_seen[j].insert(s.name).second) {
        throw std::invalid_argument(where + ": joint " + model.joints()[j].name + " set twice");
      }
      JointEffects& e = out.joints[j];
      if (s.name == "command_delay") e.extra_delay_cycles = static_cast<int>(value("extra_cycles"));
      else if (s.name == "command_lag") e.command_lag_s = value("time_constant_s");
      else if (s.name == "backlash") e.backlash_rad = value("width_rad");
      else if (s.name == "coulomb_friction") e.coulomb_friction_N_m = value("torque_N_m");
      else if (s.name == "viscous_friction") e.viscous_friction_N_m_s = value("coefficient_N_m_s_rad");
      else if (s.name == "velocity_limit") e.velocity_limit_scale = value("scale");
      else if (s.name == "torque_limit") e.torque_limit_scale = value("scale");
      else if (s.name == "encoder_offset") e.encoder_offset_rad = value("offset_rad");
    }
  }
}

}  // namespace kickbench::harness
