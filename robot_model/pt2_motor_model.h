// The PT2 motor model of one NAO joint and the prediction of the present joint state from
// delayed measurements (paper section 2.2; docs/motor_model.md).
//
// Continuous model, per joint (y joint angle [rad], u commanded angle [rad]):
//
//   T^2 y'' + 2 D T lim(y') + y = K u,    lim(v) = clamp(v, -Vmax, Vmax)   (kSymmetric)
//                                           lim(v) = min(v, Vmax)            (kPositiveOnly)
//
// T time constant [s], D damping ratio [-], Vmax velocity limit [rad/s], K gain [-] (1 unless
// fitted). The velocity itself is limited, not only the damping term: y' := lim(y'). The paper
// writes min(y', Vmax); the released B-Human 2015 code clamps only positive velocities. The
// limit on |y'| (kSymmetric) is the physical one and the default; kPositiveOnly reproduces
// the release.
//
// Discretisation (the same function, Pt2StepT, is used by simulation, prediction and
// identification, so fit and use can never disagree): the control period dt (10 ms) is split
// into n equal sub-steps h = dt / n; each sub-step is an explicit Euler step of the state
// (y, v = y') with the command held (zero-order hold):
//
//   y <- y + h v
//   v <- lim(v + h / T^2 (K u - y_old - 2 D T v))
//
// With n = 1 this is exactly the released difference equation (written there with
// x = T y': dy = dt/T x, dx = dt/T (K u - y - 2 D x), then x limited to T Vmax). Larger n
// converge (first order in h) to the continuous model. The default is n = 1, because the
// released parameter values (ReleasedLegPt2Parameters) were fitted with it: fitted parameters
// belong to the scheme they were fitted with. The velocity state is always kept within the
// limit (an initial velocity outside it is limited first).
//
// Prediction (paper section 2: "re-initialise the model from the last measured angles and run
// it over the commands still in flight"). Time line, with u(j) the command sent in cycle j and
// y(j) the joint state that results from commands up to u(j - 1):
//   the measurement read in cycle k is q(k) = y(k - d)   (d = delay in cycles, 3 on the NAO);
//   the commands in flight are u(k - d), ..., u(k - 1);
//   the present state is y(k).
// The model is initialised at sample k - d - 1 from q(k - 1) and the velocity v(k - d - 1)
// that makes one model cycle with command u(k - d - 1) land exactly on q(k) (kModelConsistent,
// the default; for n = 1 this is the backward difference (q(k) - q(k-1)) / dt), then run over
// the d + 1 commands u(k - d - 1), ..., u(k - 1). If the plant is this model with this delay,
// the prediction is exact. Alternatives: kBackwardDifference (v(k - d) = (q(k) - q(k-1))/dt,
// then run over the d in-flight commands), kZero (v = 0, the joint assumed at rest).
//
// Units: SI throughout (rad, rad/s, s). All functions are pure and thread-safe.
#pragma once

#include <array>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

namespace kickbench::robot_model {

// ---------------------------------------------------------------------------------------
// Parameters and scheme.

// The parameters of one joint's PT2 model.
struct Pt2Parameters {
  double time_constant_s = 0.02;       // T > 0 [s]
  double damping = 0.8;                // D > 0 [-]
  double max_velocity_rad_s = 6.0;     // Vmax > 0 [rad/s]
  double gain = 1.0;                   // K > 0 [-]
};

// Which velocities the limit applies to (see the header comment).
enum class VelocityLimit {
  kSymmetric,     // |y'| <= Vmax (physical; default)
  kPositiveOnly,  // y' <= Vmax only (as in the B-Human 2015 release)
};

// "symmetric" / "positive_only".
std::string_view VelocityLimitName(VelocityLimit limit);
// Inverse of VelocityLimitName; throws std::invalid_argument naming `where` otherwise.
VelocityLimit ParseVelocityLimit(std::string_view name, std::string_view where);

// How the model is discretised at the control rate.
struct Pt2Discretisation {
  double period_s = 0.01;      // control period dt [s] (100 Hz on the NAO)
  int substeps = 1;            // explicit Euler sub-steps per period (1 = released scheme)
  VelocityLimit velocity_limit = VelocityLimit::kSymmetric;
};

// Throws std::invalid_argument naming `where` if a parameter is not finite or not > 0, or the
// discretisation has period_s <= 0 or substeps < 1.
void ValidatePt2Parameters(const Pt2Parameters& parameters, std::string_view where);
void ValidatePt2Discretisation(const Pt2Discretisation& discretisation, std::string_view where);

// ---------------------------------------------------------------------------------------
// Simulation.

// The model state of one joint.
struct Pt2State {
  double position_rad = 0.0;       // y
  double velocity_rad_s = 0.0;     // y'
};

// The velocity limit lim(v) for any scalar type (double or ceres::Jet).
template <typename Scalar>
Scalar LimitPt2Velocity(const Scalar& v, const Scalar& max_velocity, VelocityLimit limit) {
  if (v > max_velocity) return max_velocity;
  if (limit == VelocityLimit::kSymmetric && v < -max_velocity) return -max_velocity;
  return v;
}

// One control period of the model, for any scalar type (double or ceres::Jet for
// identification): advances (y, v) in place with the command u held over the period.
// Preconditions: T > 0, substeps >= 1 (not checked here: hot path).
template <typename Scalar>
void Pt2StepT(const Scalar& time_constant, const Scalar& damping, const Scalar& max_velocity,
              const Scalar& gain, const Pt2Discretisation& discretisation, const Scalar& command,
              Scalar& y, Scalar& v) {
  const double h = discretisation.period_s / discretisation.substeps;
  const Scalar inv_t2 = Scalar(1.0) / (time_constant * time_constant);
  const Scalar two_dt = Scalar(2.0) * damping * time_constant;
  const Scalar target = gain * command;
  v = LimitPt2Velocity(v, max_velocity, discretisation.velocity_limit);
  for (int i = 0; i < discretisation.substeps; ++i) {
    const Scalar acceleration = inv_t2 * (target - y - two_dt * v);
    y = y + h * v;
    v = LimitPt2Velocity(Scalar(v + h * acceleration), max_velocity,
                         discretisation.velocity_limit);
  }
}

// One control period with command `command_rad`; returns the next state.
Pt2State Pt2Step(const Pt2Parameters& parameters, const Pt2Discretisation& discretisation,
                 const Pt2State& state, double command_rad);

// Runs the model from `initial` over `commands_rad` (one per period, oldest first).
// Returns the positions after each period: (commands_rad.size()).
std::vector<double> SimulatePt2(const Pt2Parameters& parameters,
                                const Pt2Discretisation& discretisation,
                                const Pt2State& initial, std::span<const double> commands_rad);

// ---------------------------------------------------------------------------------------
// Prediction of the present state from delayed measurements.

// How the velocity the model is re-initialised with is estimated (see the header comment).
enum class VelocityEstimate {
  kModelConsistent,     // v(k-d-1) so that one model cycle maps q(k-1) onto q(k) (default)
  kBackwardDifference,  // v(k-d) = (q(k) - q(k-1)) / dt
  kZero,                // v(k-d) = 0
};

// Predicts the present state y(k) of one joint.
//   previous_measured_rad  q(k-1), the measurement of the previous cycle
//   last_measured_rad      q(k), the latest measurement
//   commands_rad           (d + 1) commands, oldest first: u(k-d-1), u(k-d), ..., u(k-1);
//                          commands_rad[0] is the command that moved the joint from q(k-1)
//                          to q(k), the remaining d are in flight. d = 0 is allowed.
// Precondition: commands_rad is not empty (throws std::invalid_argument otherwise).
// If q(k) is not reachable from q(k-1) within the velocity limit (noise), kModelConsistent
// uses the limiting velocity.
Pt2State PredictPt2State(const Pt2Parameters& parameters, const Pt2Discretisation& discretisation,
                         double previous_measured_rad, double last_measured_rad,
                         std::span<const double> commands_rad,
                         VelocityEstimate velocity_estimate = VelocityEstimate::kModelConsistent);

// ---------------------------------------------------------------------------------------
// The 12 modelled leg joints (head and arm joints are not modelled: assumed to reach the
// request) and their parameter set.

enum class LegJoint {
  kLHipYawPitch, kLHipRoll, kLHipPitch, kLKneePitch, kLAnklePitch, kLAnkleRoll,
  kRHipYawPitch, kRHipRoll, kRHipPitch, kRKneePitch, kRAnklePitch, kRAnkleRoll,
};
inline constexpr int kNumLegJoints = 12;
// NAO joint names in LegJoint order ("LHipYawPitch", ...).
inline constexpr std::array<std::string_view, kNumLegJoints> kLegJointNames = {
    "LHipYawPitch", "LHipRoll", "LHipPitch", "LKneePitch", "LAnklePitch", "LAnkleRoll",
    "RHipYawPitch", "RHipRoll", "RHipPitch", "RKneePitch", "RAnklePitch", "RAnkleRoll"};

std::string_view LegJointName(LegJoint joint);
// The LegJoint called `name`, or -1 if `name` is not a modelled leg joint.
int FindLegJoint(std::string_view name);

// The PT2 parameters of the 12 leg joints, indexed by LegJoint.
struct LegPt2Parameters {
  std::array<Pt2Parameters, kNumLegJoints> joints;
  Pt2Parameters& operator[](LegJoint j) { return joints[static_cast<int>(j)]; }
  const Pt2Parameters& operator[](LegJoint j) const { return joints[static_cast<int>(j)]; }
};

// The values the paper's authors fitted on a real NAO (B-Human Code Release 2015; K = 1),
// fitted with the n = 1 Euler scheme at 10 ms. Note T = 0.019 s on many joints: apparently a
// lower bound of the original fit.
LegPt2Parameters ReleasedLegPt2Parameters();

using LegJointVector = Eigen::Matrix<double, kNumLegJoints, 1>;  // (12), LegJoint order

struct LegJointStates {
  LegJointVector position_rad = LegJointVector::Zero();
  LegJointVector velocity_rad_s = LegJointVector::Zero();
};

// PredictPt2State for all 12 leg joints; commands_rad: (d + 1) vectors, oldest first.
LegJointStates PredictLegJointStates(const LegPt2Parameters& parameters,
                                     const Pt2Discretisation& discretisation,
                                     const LegJointVector& previous_measured_rad,
                                     const LegJointVector& last_measured_rad,
                                     std::span<const LegJointVector> commands_rad,
                                     VelocityEstimate velocity_estimate =
                                         VelocityEstimate::kModelConsistent);

}  // namespace kickbench::robot_model
