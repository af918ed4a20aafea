// The plant-effect library: physical effects the simulated robot, ball and field may have
// beyond the model, each named, parameterised and off unless an overlay (engine/effects_file.h)
// switches it on. They are what the discrepancy workflow adds when simulation and measurement
// disagree (docs/effects.md). The controller never sees them: it keeps the model's values.
//
// Three kinds, by what they act on:
//   joints - the actuators of the joints an overlay names (all joints when it names none);
//   ball   - the ball and the field it rolls on;
//   robot  - the body and its sensors.
// An effect's parameters have an "off" value (no change), a hard range (what is physically
// meaningful; an overlay outside it is refused) and a prior range (where a real robot's value
// is expected: the discrepancy workflow searches there). Units are SI and in the names.
//
// Data flow: an overlay's list of EffectSettings -> ApplyEffects (with the model, for joint
// names) -> WorldConfig (overrides of the model's ball and contact values, and the resolved
// PlantEffects) -> SimWorld, which applies them every physics step (harness/world.cc).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "robot_model/robot_model.h"

namespace kickbench::harness {

struct WorldConfig;  // harness/world.h

enum class EffectTarget { kJoints, kBall, kRobot };
const char* EffectTargetName(EffectTarget target);  // "joints", "ball", "robot"

struct EffectParamInfo {
  std::string name;       // the overlay key, with its unit (e.g. "time_constant_s")
  std::string unit;       // "s", "rad", "N m", "1" (dimensionless), ...
  double off = 0.0;       // the value that changes nothing (or the model's value it replaces)
  double min = 0.0, max = 0.0;              // hard range, inclusive
  double prior_low = 0.0, prior_high = 0.0; // where a real robot's value is expected
  bool integer = false;   // whole numbers only (cycles)
};

struct EffectInfo {
  std::string name;
  EffectTarget target = EffectTarget::kJoints;
  std::string physics;  // one line: what it models and how it is applied
  std::string source;   // where the prior range comes from
  std::vector<EffectParamInfo> params;
};

// Every effect, in the order `kickbench effects list` prints them.
const std::vector<EffectInfo>& EffectLibrary();
// The effect called `name`, or nullptr.
const EffectInfo* FindEffect(const std::string& name);

// One effect as an overlay sets it: values in EffectInfo::params order, and for a joint effect
// the joints it acts on (model joint names; empty: every joint).
struct EffectSetting {
  std::string name;
  std::vector<double> values;
  std::vector<std::string> joints;
};
using EffectList = std::vector<EffectSetting>;

// The joint effects of one joint, resolved.
struct JointEffects {
  int extra_delay_cycles = 0;          // added to the model's (and a worn joint's) delay
  double command_lag_s = 0.0;          // first-order lag of the servo target
  double backlash_rad = 0.0;           // width of the dead band on reversal
  double coulomb_friction_N_m = 0.0;
  double viscous_friction_N_m_s = 0.0; // per rad/s
  double velocity_limit_scale = 1.0;
  double torque_limit_scale = 1.0;
  double encoder_offset_rad = 0.0;     // the encoder (and so the servo) reads q + offset
};

// The effects a SimWorld applies itself (the others are overrides of WorldConfig values).
struct PlantEffects {
  std::vector<JointEffects> joints;  // num_joints, or empty: no joint effect
  double rolling_drag_1_s = 0.0;     // rolling ball's deceleration per m/s of speed
  double air_drag_coefficient = 0.0; // Cd of the ball
  double field_slope_rad = 0.0;
  double field_slope_direction_rad = 0.0;  // downhill, from +x towards +y
  double torso_extra_mass_kg = 0.0;
  Eigen::Vector3d p_TExtraMass = Eigen::Vector3d::Zero();  // m, torso frame
  double imu_roll_bias_rad = 0.0, imu_pitch_bias_rad = 0.0;

  bool any_joint() const { return !joints.empty(); }
  bool any_ball_force() const {
    return rolling_drag_1_s != 0.0 || air_drag_coefficient != 0.0 || field_slope_rad != 0.0;
  }
};

// Air density for the drag law, kg/m^3 (dry air at 20 deg C and 101.325 kPa).
inline constexpr double kAirDensity = 1.204;

// Checks `effects` against the library and `model` (known names, values within their hard
// ranges, known joints, no joint set twice by one effect, non-joint effects at most once) and
// writes them into `config`: the ball's and feet's values they replace, and config->effects.
// Throws std::invalid_argument with one line naming `source` (the overlay's file), the effect
// and the key ("fx.toml: effect 'backlash': key 'joints': expected joint names of the model,
// got 'LKnee'").
void ApplyEffects(const EffectList& effects, const std::string& source, const robot_model::RobotModel& model,
                  WorldConfig* config);

// The value of parameter `param` of `setting` (by name; throws std::logic_error if unknown).
double EffectValue(const EffectSetting& setting, const std::string& param);

}  // namespace kickbench::harness
