// The world settings a condition may choose (the `kick` options --actuation, --solver, ...,
// and a suite's [defaults.world] / [conditions.world] tables), as they cross the boundary
// (units in the names), checked and turned into a harness::WorldConfig, and recorded back.
#pragma once

#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "harness/world.h"

namespace kickbench::engine {

struct WorldSettings {
  std::string actuation = "dc_motor";    // dc_motor | motor_constraint
  std::string solver = "pgs";            // pgs | dantzig
  std::string ball_contact = "impulse";  // impulse | bullet
  std::string rotor_inertia = "link";    // link | joint (harness::WorldConfig::rotor_inertia_on_joint)
  double ball_contact_stiffness_N_m = 0.0;  // 0: rigid; > 0: Bullet's compliant contact
  int solver_iterations = harness::WorldConfig{}.solver_iterations;
  bool fast_forward = true;  // harness::WorldConfig::fast_forward
  double physics_step_ms = harness::WorldConfig{}.physics_step * 1e3;
};

// The WorldConfig of `s`; throws std::invalid_argument "<name(key)>: expected ..., got ..."
// for a value out of range, where name("solver") says where the value came from (e.g.
// "option --solver" or "suite.toml: key 'conditions[2].world.solver'").
harness::WorldConfig ResolveWorld(const WorldSettings& s, const std::function<std::string(const std::string& key)>& name);

// The settings of a WorldConfig, for the context block of result files.
nlohmann::json WorldContext(const harness::WorldConfig& world);

}  // namespace kickbench::engine
