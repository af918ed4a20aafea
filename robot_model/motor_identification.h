// Identification of the PT2 motor model of one joint from step responses (paper section 2.2;
// docs/motor_model.md).
//
// For each step response s (samples s(0..n-1), one per control period, the step command sent
// at sample 0) the model starts at rest at y0 and is compared with the measurement shifted by
// the response delay of `skip_samples` (= d) samples:
//
//   m(0) = y0,  m(i+1) = Pt2Step(m(i), u(i))          (u(i): command of sample i)
//   e(i) = m(i) - s(i + d),  i = 0 .. n - 1 - d
//   J    = sum_s [ sum_{j<d} (y0 - s(j))^2  +  sum_i decay^i e(i)^2 ]   (decay = 0.85)
//
// The second sum is the paper's J with its decay d(i) = 0.85^i. "Ignore the first three
// samples" (paper) is read as the shift by d: the model has no dead time of its own; the d
// skipped samples are the delay that the prediction bridges with its in-flight commands
// (pt2_motor_model.h). The skipped samples are not thrown away: the joint is at rest during
// them, so they measure the rest angle y0 (first sum). y0 is fitted per step response
// (fit_rest_position, default) or fixed at the mean of s(0..d-1) (s(0) if d = 0); fitting it
// keeps its noise out of (T, D, Vmax) and inside their uncertainty. Note that with n = 1 the
// model's own response starts one sample late (m(1) = y0): a plant whose first measured motion
// comes 3 cycles after the command corresponds to d = 1 with n = 1 and to d = 2 with n > 1.
//
// J is minimised over (T, D, Vmax) (and K if fit_gain; otherwise K is fixed, 1 by default)
// within box bounds, with Ceres' Levenberg-Marquardt. Derivatives: automatic differentiation
// (ceres::Jet) through the very same discretised model used for prediction (Pt2StepT). The
// velocity limit makes the model piecewise smooth (continuous, with kinks where a sample
// starts or stops running at the limit); the exact one-sided derivatives of autodiff work
// with LM. Local minima and flat regions (a start with Vmax above every reached velocity
// has dJ/dVmax = 0) are avoided by starting from a grid: J is evaluated on a grid of
// (T, D, Vmax), Vmax scaled from 0.5 to 1.2 times the fastest measured velocity (in the
// direction(s) the limit applies to), and the best `num_refined_starts` grid points are
// refined; the lowest J wins.
//
// Identifiability of Vmax: if raising Vmax by 0.1 % changes no model sample by more than
// 1e-12 rad, no sample runs at the limit and any larger Vmax fits equally well: the smallest
// such Vmax is reported (a lower bound, found by bisection), with an infinite standard error
// and a warning. If the limit is only grazed (raising Vmax by two standard errors, at least
// 0.1 %, raises J by less than a quarter of the quadratic prediction) a warning says so.
//
// Uncertainty: with J_e the Jacobian of the unweighted residuals at the optimum (over T, D,
// Vmax, [K] and the rest angles), W = diag(weights) and white measurement noise of variance
// sigma^2 estimated from the unweighted residuals, sigma^2 = sum e^2 / (N - p), the
// covariance of the weighted least-squares estimate is the sandwich
//   C = sigma^2 (J^T W J)^-1 (J^T W^2 J) (J^T W J)^-1
// (it reduces to sigma^2 (J^T J)^-1 for decay = 1); the (T, D, Vmax, K) block is reported.
//
// Thread-safe: no shared state (each call builds its own Ceres problems).
#pragma once

#include <limits>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "robot_model/pt2_motor_model.h"
#include "robot_model/step_response_io.h"

namespace kickbench::robot_model {

struct MotorIdentificationOptions {
  Pt2Discretisation discretisation;   // the scheme fitted (and later used for prediction)
  int skip_samples = 3;               // response delay d [samples] (paper: 3)
  double decay = 0.85;                // weight decay^i of sample i (paper: 0.85), in (0, 1]
  bool fit_gain = false;              // fit K too
  bool fit_rest_position = true;      // fit y0 per step response (else: mean of s(0..d-1))
  double gain = 1.0;                  // K when fixed; the start value when fitted
  // Box bounds (all strictly positive).
  double min_time_constant_s = 1e-3, max_time_constant_s = 1.0;
  double min_damping = 0.02, max_damping = 10.0;
  double min_max_velocity_rad_s = 1e-2, max_max_velocity_rad_s = 200.0;
  double min_gain = 0.2, max_gain = 5.0;
  int num_refined_starts = 6;         // grid points refined with Levenberg-Marquardt
  int max_iterations = 200;           // per refinement
};

// Throws std::invalid_argument naming `where` for an invalid option.
void ValidateMotorIdentificationOptions(const MotorIdentificationOptions& options,
                                        std::string_view where);

struct Pt2Fit {
  std::string joint;
  Pt2Parameters parameters;        // the estimate
  Pt2Parameters standard_error;    // 1 sigma of each parameter (gain: 0 when fixed; +inf when
                                   // the parameter is not identifiable from the data)
  Eigen::Matrix4d covariance = Eigen::Matrix4d::Zero();  // (4 x 4), order T, D, Vmax, K
  std::vector<double> rest_rad;    // y0 of each step response [rad], (num_responses)
  double cost = 0.0;               // J at the estimate [rad^2]
  double rms_residual_rad = 0.0;   // sqrt(mean e^2), unweighted, over all N samples
  double noise_sd_rad = 0.0;       // sigma (see header comment)
  int num_responses = 0;
  int num_samples = 0;             // samples N in J (all responses, skipped ones included)
  int num_starts = 0;              // Levenberg-Marquardt refinements run
  bool converged = false;          // the best refinement converged
  bool velocity_limit_active = false;  // some fitted sample runs at the velocity limit
  double fit_time_s = 0.0;         // wall-clock time of the fit
  std::vector<std::string> warnings;
};

// Fits one joint to `responses` (all of that joint; their `joint` names are not checked).
// Throws std::invalid_argument if `responses` is empty or a response has fewer than
// skip_samples + 3 samples (the message names joint, step and line).
Pt2Fit FitPt2(std::span<const StepResponse> responses, const MotorIdentificationOptions& options);

// Groups `responses` by joint (in order of first appearance) and fits each group.
std::vector<Pt2Fit> FitPt2PerJoint(std::span<const StepResponse> responses,
                                   const MotorIdentificationOptions& options);

// J of `parameters` on `responses` (as minimised by FitPt2) with the rest angles `rest_rad`
// ((responses.size()), e.g. Pt2Fit::rest_rad) or, if empty, the means of s(0..d-1).
double Pt2FitCost(const Pt2Parameters& parameters, std::span<const StepResponse> responses,
                  const MotorIdentificationOptions& options,
                  std::span<const double> rest_rad = {});

// The model response m(0 .. n-1-d) of `response`, aligned with measured_rad[d ..], from the
// rest angle `rest_rad` (NaN: the mean of s(0..d-1)).
std::vector<double> Pt2ModelResponse(const Pt2Parameters& parameters,
                                     const StepResponse& response,
                                     const MotorIdentificationOptions& options,
                                     double rest_rad = std::numeric_limits<double>::quiet_NaN());

// A step response of the PT2 plant `parameters` behind a delay of `delay_samples` cycles:
// at rest at `rest_rad` until the step command `command_rad` is sent at sample 0;
// measured_rad(k) = y(k - delay) (y(j) = rest for j <= 0), n = `num_samples`, t = k * dt.
// Noise-free; tests and benchmarks add noise and quantisation themselves.
StepResponse SimulatePt2StepResponse(const Pt2Parameters& parameters,
                                     const Pt2Discretisation& discretisation,
                                     const std::string& joint, int step_id, double rest_rad,
                                     double command_rad, int num_samples, int delay_samples);

}  // namespace kickbench::robot_model
