#include "engine/world_settings.h"
#include "text/echo.h"

#include <cmath>
#include <stdexcept>

namespace kickbench::engine {
namespace {

std::string Number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

harness::WorldConfig ResolveWorld(const WorldSettings& s, const std::function<std::string(const std::string& key)>& name) {
  const auto fail = [&](const std::string& key, const std::string& expected, const std::string& got) {
    throw std::invalid_argument(name(key) + ": expected " + expected + ", got " + got);
  };
  harness::WorldConfig w;
  if (s.actuation == "motor_constraint") {
    w.actuation = harness::Actuation::kMotorConstraint;
  } else if (s.actuation != "dc_motor") {
    fail("actuation", "dc_motor or motor_constraint", text::Quote(s.actuation));
  }
  if (s.solver == "dantzig") {
    w.solver = harness::ContactSolver::kDantzig;
  } else if (s.solver != "pgs") {
    fail("solver", "pgs or dantzig", text::Quote(s.solver));
  }
  if (s.solver_iterations < 1 || s.solver_iterations > 10000) {
    fail("solver_iterations", "a count in [1, 10000]", std::to_string(s.solver_iterations));
  }
  w.solver_iterations = s.solver_iterations;
  const double steps_per_cycle = 10.0 / s.physics_step_ms;
  if (!(s.physics_step_ms >= 0.01 && s.physics_step_ms <= 10.0) ||
      std::abs(steps_per_cycle - std::round(steps_per_cycle)) > 1e-9) {
    fail("physics_step_ms", "a step in [0.01, 10] ms dividing 10 ms", Number(s.physics_step_ms));
  }
  w.physics_step = s.physics_step_ms * 1e-3;
  if (!(s.ball_contact_stiffness_N_m >= 0 && s.ball_contact_stiffness_N_m <= 1e9)) {
    fail("ball_contact_stiffness_N_m", "a stiffness in [0, 1e9] N/m", Number(s.ball_contact_stiffness_N_m));
  }
  w.ball.contact_stiffness = s.ball_contact_stiffness_N_m;
  if (s.ball_contact != "impulse" && s.ball_contact != "bullet") {
    fail("ball_contact", "impulse or bullet", text::Quote(s.ball_contact));
  }
  w.ball.impulse_impact = s.ball_contact == "impulse";
  if (s.rotor_inertia != "link" && s.rotor_inertia != "joint") {
    fail("rotor_inertia", "link or joint", text::Quote(s.rotor_inertia));
  }
  w.rotor_inertia_on_joint = s.rotor_inertia == "joint";
  w.fast_forward = s.fast_forward;
  if (w.rotor_inertia_on_joint && w.actuation != harness::Actuation::kDcMotor) {
    fail("rotor_inertia", "link with actuation motor_constraint (joint needs dc_motor)", "'joint'");
  }
  return w;
}

nlohmann::json WorldContext(const harness::WorldConfig& w) {
  nlohmann::json j = {{"actuation", w.actuation == harness::Actuation::kDcMotor ? "dc_motor" : "motor_constraint"},
          {"solver", w.solver == harness::ContactSolver::kPgs ? "pgs" : "dantzig"},
          {"ball_contact_stiffness_N_m", w.ball.contact_stiffness},
          {"ball_contact", w.ball.impulse_impact ? "impulse" : "bullet"},
          {"rotor_inertia", w.rotor_inertia_on_joint ? "joint" : "link"},
          {"solver_iterations", w.solver_iterations},
          {"physics_step_s", w.physics_step}};
  if (!w.fast_forward) j["fast_forward"] = false;  // only when off: the default's files stay as before
  return j;
}

}  // namespace kickbench::engine
