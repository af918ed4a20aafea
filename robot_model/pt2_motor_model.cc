// The PT2 motor model: simulation and prediction. See pt2_motor_model.h.
#include "robot_model/pt2_motor_model.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "text/echo.h"

namespace kickbench::robot_model {
namespace {

void RequirePositive(double value, std::string_view name, std::string_view where) {
  if (!std::isfinite(value) || !(value > 0.0)) {
    throw std::invalid_argument(std::string(where) + ": " + std::string(name) +
                                " must be a finite number > 0, got " + text::Number(value));
  }
}

// Position after one period from (y0, v0) with command u.
double PositionAfterOnePeriod(const Pt2Parameters& p, const Pt2Discretisation& disc, double y0,
                              double v0, double u) {
  double y = y0;
  double v = v0;
  Pt2StepT<double>(p.time_constant_s, p.damping, p.max_velocity_rad_s, p.gain, disc, u, y, v);
  return y;
}

// The initial velocity v0 with PositionAfterOnePeriod(y0, v0, u) == y1 (kModelConsistent).
double ModelConsistentVelocity(const Pt2Parameters& p, const Pt2Discretisation& disc, double y0,
                               double y1, double u) {
  const double vmax = p.max_velocity_rad_s;
  const double backward = (y1 - y0) / disc.period_s;
  if (disc.substeps == 1) {
    // y1 = y0 + dt lim(v0): closed form.
    return LimitPt2Velocity(backward, vmax, disc.velocity_limit);
  }
  // Otherwise y1(v0) is continuous and piecewise affine: a bracketing root search (Illinois
  // regula falsi; exact after one iteration on an affine piece).
  const auto f = [&](double v0) { return PositionAfterOnePeriod(p, disc, y0, v0, u) - y1; };
  double hi = vmax;
  double f_hi = f(hi);
  if (f_hi <= 0.0) return hi;  // not reachable below the limit: use the limit
  double lo = -vmax;
  double f_lo = f(lo);
  if (disc.velocity_limit == VelocityLimit::kSymmetric) {
    if (f_lo >= 0.0) return lo;
  } else {
    // No lower limit: expand the bracket downwards.
    double width = std::max(vmax, std::abs(backward)) + 1.0;
    for (int i = 0; i < 64 && f_lo > 0.0; ++i) {
      lo -= width;
      width *= 2.0;
      f_lo = f(lo);
    }
    if (f_lo > 0.0) return lo;
  }
  const double tolerance = 8.0 * std::numeric_limits<double>::epsilon() *
                           (std::abs(y0) + std::abs(y1) + disc.period_s * vmax + 1e-3);
  int side = 0;
  double c = lo;
  for (int iteration = 0; iteration < 200; ++iteration) {
    c = (lo * f_hi - hi * f_lo) / (f_hi - f_lo);
    const double f_c = f(c);
    if (std::abs(f_c) <= tolerance || hi - lo <= 1e-15 * (1.0 + std::abs(c))) return c;
    if (f_c * f_hi > 0.0) {
      hi = c;
      f_hi = f_c;
      if (side == -1) f_lo *= 0.5;
      side = -1;
    } else {
      lo = c;
      f_lo = f_c;
      if (side == +1) f_hi *= 0.5;
      side = +1;
    }
  }
  return c;
}

}  // namespace

std::string_view VelocityLimitName(VelocityLimit limit) {
  switch (limit) {
    case VelocityLimit::kSymmetric: return "symmetric";
    case VelocityLimit::kPositiveOnly: return "positive_only";
  }
  return "symmetric";
}

VelocityLimit ParseVelocityLimit(std::string_view name, std::string_view where) {
  if (name == "symmetric") return VelocityLimit::kSymmetric;
  if (name == "positive_only") return VelocityLimit::kPositiveOnly;
  throw std::invalid_argument(std::string(where) +
                              ": expected velocity limit 'symmetric' or 'positive_only', got '" +
                              std::string(name) + "'");
}

void ValidatePt2Parameters(const Pt2Parameters& parameters, std::string_view where) {
  RequirePositive(parameters.time_constant_s, "time_constant_s", where);
  RequirePositive(parameters.damping, "damping", where);
  RequirePositive(parameters.max_velocity_rad_s, "max_velocity_rad_s", where);
  RequirePositive(parameters.gain, "gain", where);
}

void ValidatePt2Discretisation(const Pt2Discretisation& discretisation, std::string_view where) {
  RequirePositive(discretisation.period_s, "period_s", where);
  if (discretisation.substeps < 1) {
    throw std::invalid_argument(std::string(where) + ": substeps must be >= 1, got " +
                                std::to_string(discretisation.substeps));
  }
}

Pt2State Pt2Step(const Pt2Parameters& parameters, const Pt2Discretisation& discretisation,
                 const Pt2State& state, double command_rad) {
  double y = state.position_rad;
  double v = state.velocity_rad_s;
  Pt2StepT<double>(parameters.time_constant_s, parameters.damping,
                   parameters.max_velocity_rad_s, parameters.gain, discretisation, command_rad,
                   y, v);
  return {y, v};
}

std::vector<double> SimulatePt2(const Pt2Parameters& parameters,
                                const Pt2Discretisation& discretisation,
                                const Pt2State& initial, std::span<const double> commands_rad) {
  std::vector<double> positions;
  positions.reserve(commands_rad.size());
  double y = initial.position_rad;
  double v = initial.velocity_rad_s;
  for (const double u : commands_rad) {
    Pt2StepT<double>(parameters.time_constant_s, parameters.damping,
                     parameters.max_velocity_rad_s, parameters.gain, discretisation, u, y, v);
    positions.push_back(y);
  }
  return positions;
}

Pt2State PredictPt2State(const Pt2Parameters& parameters, const Pt2Discretisation& discretisation,
                         double previous_measured_rad, double last_measured_rad,
                         std::span<const double> commands_rad,
                         VelocityEstimate velocity_estimate) {
  if (commands_rad.empty()) {
    throw std::invalid_argument(
        "PredictPt2State: expected at least one command (the one between the two "
        "measurements), got none");
  }
  Pt2State state;
  std::span<const double> remaining = commands_rad;
  switch (velocity_estimate) {
    case VelocityEstimate::kModelConsistent:
      // Start one cycle earlier, at q(k-1), so that the first command lands on q(k).
      state.position_rad = previous_measured_rad;
      state.velocity_rad_s = ModelConsistentVelocity(
          parameters, discretisation, previous_measured_rad, last_measured_rad, commands_rad[0]);
      break;
    case VelocityEstimate::kBackwardDifference:
      state.position_rad = last_measured_rad;
      state.velocity_rad_s = (last_measured_rad - previous_measured_rad) / discretisation.period_s;
      remaining = commands_rad.subspan(1);
      break;
    case VelocityEstimate::kZero:
      state.position_rad = last_measured_rad;
      state.velocity_rad_s = 0.0;
      remaining = commands_rad.subspan(1);
      break;
  }
  double y = state.position_rad;
  double v = state.velocity_rad_s;
  for (const double u : remaining) {
    Pt2StepT<double>(parameters.time_constant_s, parameters.damping,
                     parameters.max_velocity_rad_s, parameters.gain, discretisation, u, y, v);
  }
  // The velocity state is kept within the limit even when no step was taken.
  v = LimitPt2Velocity(v, parameters.max_velocity_rad_s, discretisation.velocity_limit);
  return {y, v};
}

std::string_view LegJointName(LegJoint joint) {
  return kLegJointNames[static_cast<int>(joint)];
}

int FindLegJoint(std::string_view name) {
  for (int i = 0; i < kNumLegJoints; ++i) {
    if (kLegJointNames[i] == name) return i;
  }
  return -1;
}

LegPt2Parameters ReleasedLegPt2Parameters() {
  // {T [s], D, Vmax [rad/s], K}, B-Human Code Release 2015 (shared/reference/kickstack.md).
  LegPt2Parameters p;
  p[LegJoint::kLHipYawPitch] = {0.027061, 0.757535, 4.080238, 1.0};
  p[LegJoint::kLHipRoll] = {0.019, 0.938838, 5.232352, 1.0};
  p[LegJoint::kLHipPitch] = {0.031250, 0.637515, 6.601306, 1.0};
  p[LegJoint::kLKneePitch] = {0.020888, 0.785481, 7.251227, 1.0};
  p[LegJoint::kLAnklePitch] = {0.023186, 0.817387, 8.420235, 1.0};
  p[LegJoint::kLAnkleRoll] = {0.019, 0.972825, 5.314440, 1.0};
  p[LegJoint::kRHipYawPitch] = {0.027061, 0.757535, 4.080238, 1.0};
  p[LegJoint::kRHipRoll] = {0.019, 0.942384, 5.617104, 1.0};
  p[LegJoint::kRHipPitch] = {0.019, 0.884693, 7.182242, 1.0};
  p[LegJoint::kRKneePitch] = {0.019, 0.807772, 7.575865, 1.0};
  p[LegJoint::kRAnklePitch] = {0.019, 0.928369, 8.306587, 1.0};
  p[LegJoint::kRAnkleRoll] = {0.019, 0.872457, 5.520550, 1.0};
  return p;
}

LegJointStates PredictLegJointStates(const LegPt2Parameters& parameters,
                                     const Pt2Discretisation& discretisation,
                                     const LegJointVector& previous_measured_rad,
                                     const LegJointVector& last_measured_rad,
                                     std::span<const LegJointVector> commands_rad,
                                     VelocityEstimate velocity_estimate) {
  if (commands_rad.empty()) {
    throw std::invalid_argument(
        "PredictLegJointStates: expected at least one command vector, got none");
  }
  LegJointStates out;
  // At most a few commands are in flight: a small stack buffer per joint, no allocation on
  // the common path.
  constexpr std::size_t kInline = 16;
  std::array<double, kInline> buffer{};
  std::vector<double> heap;
  double* commands = buffer.data();
  if (commands_rad.size() > kInline) {
    heap.resize(commands_rad.size());
    commands = heap.data();
  }
  for (int j = 0; j < kNumLegJoints; ++j) {
    for (std::size_t c = 0; c < commands_rad.size(); ++c) commands[c] = commands_rad[c](j);
    const Pt2State s = PredictPt2State(
        parameters.joints[j], discretisation, previous_measured_rad(j), last_measured_rad(j),
        std::span<const double>(commands, commands_rad.size()), velocity_estimate);
    out.position_rad(j) = s.position_rad;
    out.velocity_rad_s(j) = s.velocity_rad_s;
  }
  return out;
}

}  // namespace kickbench::robot_model
