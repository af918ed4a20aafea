// PT2 identification with Ceres. See motor_identification.h.
#include "robot_model/motor_identification.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <memory>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <ceres/ceres.h>
#include <glog/logging.h>

#include "text/echo.h"

namespace kickbench::robot_model {
namespace {

constexpr int kNumParameters = 4;  // T, D, Vmax, K (shared by all responses of a joint)
enum ParameterIndex { kT = 0, kD = 1, kV = 2, kK = 3 };
constexpr std::array<const char*, kNumParameters> kParameterNames = {
    "time_constant_s", "damping", "max_velocity_rad_s", "gain"};

// A step response prepared for fitting. Residual layout: d rest residuals, then n fitted.
struct Prepared {
  const double* rest_samples = nullptr;  // s(0 .. d-1): (d)
  const double* measured = nullptr;      // s(d ..): (n)
  const double* command = nullptr;       // u(0 ..): (n)
  int num_rest = 0;                      // d
  int num_fitted = 0;                    // n
  double initial_rest_rad = 0.0;         // mean of s(0..d-1) (s(0) if d = 0)
  std::vector<double> sqrt_weight;       // (d + n): 1 for the rest samples, sqrt(decay^i)
  int num_residuals() const { return num_rest + num_fitted; }
};

std::vector<Prepared> Prepare(std::span<const StepResponse> responses,
                              const MotorIdentificationOptions& options) {
  const int d = options.skip_samples;
  std::vector<Prepared> prepared;
  prepared.reserve(responses.size());
  for (const StepResponse& r : responses) {
    const int n = static_cast<int>(r.measured_rad.size());
    if (n < d + 3 || r.command_rad.size() != r.measured_rad.size()) {
      std::ostringstream s;
      s << "step response " << r.joint << "/" << r.step_id;
      if (r.first_line > 0) s << " (line " << r.first_line << ")";
      s << ": expected at least skip_samples + 3 = " << d + 3 << " samples, got " << n;
      throw std::invalid_argument(s.str());
    }
    Prepared p;
    p.rest_samples = r.measured_rad.data();
    p.measured = r.measured_rad.data() + d;
    p.command = r.command_rad.data();
    p.num_rest = d;
    p.num_fitted = n - d;
    p.initial_rest_rad =
        d == 0 ? r.measured_rad[0]
               : std::accumulate(r.measured_rad.begin(), r.measured_rad.begin() + d, 0.0) / d;
    p.sqrt_weight.assign(d, 1.0);
    for (int i = 0; i < p.num_fitted; ++i) {
      p.sqrt_weight.push_back(std::sqrt(std::pow(options.decay, i)));
    }
    prepared.push_back(std::move(p));
  }
  return prepared;
}

// The unweighted residuals of one response: (d + n), rest residuals first.
template <typename S>
void ModelErrors(const Prepared& p, const Pt2Discretisation& disc, const S& t, const S& damping,
                 const S& vmax, const S& gain, const S& rest, S* errors) {
  for (int j = 0; j < p.num_rest; ++j) errors[j] = rest - p.rest_samples[j];
  S* e = errors + p.num_rest;
  S y = rest;
  S v(0.0);
  for (int i = 0; i < p.num_fitted; ++i) {
    e[i] = y - p.measured[i];
    if (i + 1 < p.num_fitted) Pt2StepT<S>(t, damping, vmax, gain, disc, S(p.command[i]), y, v);
  }
}

struct ResponseResidual {
  const Prepared* prepared;
  const Pt2Discretisation* discretisation;

  template <typename S>
  bool operator()(S const* const* parameters, S* residuals) const {
    ModelErrors<S>(*prepared, *discretisation, parameters[kT][0], parameters[kD][0],
                   parameters[kV][0], parameters[kK][0], parameters[4][0], residuals);
    using std::isfinite;
    for (int i = 0; i < prepared->num_residuals(); ++i) {
      residuals[i] *= prepared->sqrt_weight[i];
      if (!isfinite(residuals[i])) return false;  // diverged: Ceres rejects the step
    }
    return true;
  }
};

using Vector4 = std::array<double, kNumParameters>;

double Cost(const std::vector<Prepared>& prepared, const Pt2Discretisation& disc,
            const Vector4& x, std::span<const double> rest, std::vector<double>& scratch) {
  double cost = 0.0;
  for (std::size_t r = 0; r < prepared.size(); ++r) {
    const Prepared& p = prepared[r];
    scratch.resize(p.num_residuals());
    ModelErrors<double>(p, disc, x[kT], x[kD], x[kV], x[kK],
                        rest.empty() ? p.initial_rest_rad : rest[r], scratch.data());
    for (int i = 0; i < p.num_residuals(); ++i) {
      const double e = p.sqrt_weight[i] * scratch[i];
      cost += e * e;
    }
  }
  return std::isfinite(cost) ? cost : std::numeric_limits<double>::infinity();
}

// max |m(Vmax) - m(other_vmax)| over all model samples.
double ModelChange(const std::vector<Prepared>& prepared, const Pt2Discretisation& disc,
                   const Vector4& x, double other_vmax, std::span<const double> rest) {
  double change = 0.0;
  std::vector<double> a, b;
  Vector4 other = x;
  other[kV] = other_vmax;
  for (std::size_t r = 0; r < prepared.size(); ++r) {
    const Prepared& p = prepared[r];
    a.resize(p.num_residuals());
    b.resize(p.num_residuals());
    ModelErrors<double>(p, disc, x[kT], x[kD], x[kV], x[kK], rest[r], a.data());
    ModelErrors<double>(p, disc, other[kT], other[kD], other[kV], other[kK], rest[r], b.data());
    for (int i = 0; i < p.num_residuals(); ++i) change = std::max(change, std::abs(a[i] - b[i]));
  }
  return change;
}

struct Bounds {
  Vector4 lower, upper;
};

Bounds MakeBounds(const MotorIdentificationOptions& o) {
  return {{o.min_time_constant_s, o.min_damping, o.min_max_velocity_rad_s, o.min_gain},
          {o.max_time_constant_s, o.max_damping, o.max_max_velocity_rad_s, o.max_gain}};
}

struct Refinement {
  Vector4 x{};
  std::vector<double> rest;
  double cost = std::numeric_limits<double>::infinity();
  bool converged = false;
};

// Ceres reports its own troubles through glog on stderr ("Linear solver failure", "Terminating:
// ... invalid steps") even with logging_type SILENT; this fit says what went wrong itself (a
// one-line error), so glog is told to drop everything below FATAL, once, before the first solve.
void SilenceCeresLogging() {
  static const bool silenced = [] {
    FLAGS_minloglevel = google::GLOG_FATAL;
    return true;
  }();
  (void)silenced;
}

Refinement Refine(const std::vector<Prepared>& prepared, const MotorIdentificationOptions& o,
                  const Bounds& bounds, const Vector4& start) {
  SilenceCeresLogging();
  Refinement result;
  result.x = start;
  for (const Prepared& p : prepared) result.rest.push_back(p.initial_rest_rad);
  ceres::Problem problem;
  for (std::size_t r = 0; r < prepared.size(); ++r) {
    auto* cost = new ceres::DynamicAutoDiffCostFunction<ResponseResidual, kNumParameters + 1>(
        new ResponseResidual{&prepared[r], &o.discretisation});
    for (int k = 0; k < kNumParameters + 1; ++k) cost->AddParameterBlock(1);
    cost->SetNumResiduals(prepared[r].num_residuals());
    problem.AddResidualBlock(cost, nullptr, &result.x[kT], &result.x[kD], &result.x[kV],
                             &result.x[kK], &result.rest[r]);
    if (!o.fit_rest_position) problem.SetParameterBlockConstant(&result.rest[r]);
  }
  for (int k = 0; k < kNumParameters; ++k) {
    problem.SetParameterLowerBound(&result.x[k], 0, bounds.lower[k]);
    problem.SetParameterUpperBound(&result.x[k], 0, bounds.upper[k]);
  }
  if (!o.fit_gain) problem.SetParameterBlockConstant(&result.x[kK]);

  ceres::Solver::Options solver;
  solver.minimizer_type = ceres::TRUST_REGION;
  solver.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  solver.linear_solver_type = ceres::DENSE_QR;
  solver.max_num_iterations = o.max_iterations;
  solver.function_tolerance = 1e-15;
  solver.gradient_tolerance = 1e-20;
  solver.parameter_tolerance = 1e-13;
  solver.num_threads = 1;
  solver.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);
  result.cost = 2.0 * summary.final_cost;  // Ceres minimises J / 2
  result.converged = summary.termination_type == ceres::CONVERGENCE;
  if (!std::isfinite(result.cost)) result.cost = std::numeric_limits<double>::infinity();
  return result;
}

std::vector<double> Geometric(double lo, double hi, int n) {
  std::vector<double> v;
  for (int i = 0; i < n; ++i) v.push_back(lo * std::pow(hi / lo, i / double(n - 1)));
  return v;
}

// The fastest measured velocity in the direction(s) the limit applies to.
double FastestMeasuredVelocity(const std::vector<Prepared>& prepared, const Pt2Discretisation& disc) {
  double fastest = 0.0;
  for (const Prepared& p : prepared) {
    for (int i = 0; i + 1 < p.num_fitted; ++i) {
      const double v = (p.measured[i + 1] - p.measured[i]) / disc.period_s;
      fastest = std::max(fastest,
                         disc.velocity_limit == VelocityLimit::kSymmetric ? std::abs(v) : v);
    }
  }
  return fastest > 0.0 ? fastest : 1.0;
}

}  // namespace

void ValidateMotorIdentificationOptions(const MotorIdentificationOptions& o,
                                        std::string_view where) {
  ValidatePt2Discretisation(o.discretisation, where);
  const std::string w(where);
  if (o.skip_samples < 0) {
    throw std::invalid_argument(w + ": skip_samples must be >= 0, got " +
                                std::to_string(o.skip_samples));
  }
  if (!(o.decay > 0.0 && o.decay <= 1.0)) {
    throw std::invalid_argument(w + ": decay must be in (0, 1], got " + text::Number(o.decay));
  }
  const Bounds b = MakeBounds(o);
  for (int k = 0; k < kNumParameters; ++k) {
    if (!(b.lower[k] > 0.0 && b.upper[k] > b.lower[k] && std::isfinite(b.upper[k]))) {
      throw std::invalid_argument(w + ": bounds of " + kParameterNames[k] +
                                  " must satisfy 0 < min < max < inf, got [" +
                                  std::to_string(b.lower[k]) + ", " + std::to_string(b.upper[k]) +
                                  "]");
    }
  }
  if (!(o.gain >= b.lower[kK] && o.gain <= b.upper[kK])) {
    throw std::invalid_argument(w + ": gain must lie within its bounds [" +
                                std::to_string(b.lower[kK]) + ", " + std::to_string(b.upper[kK]) +
                                "], got " + text::Number(o.gain));
  }
  if (o.num_refined_starts < 1 || o.max_iterations < 1) {
    throw std::invalid_argument(w + ": num_refined_starts and max_iterations must be >= 1");
  }
}

Pt2Fit FitPt2(std::span<const StepResponse> responses, const MotorIdentificationOptions& o) {
  const auto start_time = std::chrono::steady_clock::now();
  ValidateMotorIdentificationOptions(o, "motor identification options");
  if (responses.empty()) {
    throw std::invalid_argument(
        "motor identification: expected at least one step response, got none");
  }
  Pt2Fit fit;
  fit.joint = responses.front().joint;
  const std::vector<Prepared> prepared = Prepare(responses, o);
  const Pt2Discretisation& disc = o.discretisation;
  const Bounds bounds = MakeBounds(o);
  const int num_responses = static_cast<int>(prepared.size());
  fit.num_responses = num_responses;
  for (const Prepared& p : prepared) fit.num_samples += p.num_residuals();

  // 1. Grid search for starting points (rest angles at their initial estimates).
  const double fastest = FastestMeasuredVelocity(prepared, disc);
  const auto clamp = [&](double value, int k) {
    return std::clamp(value, bounds.lower[k], bounds.upper[k]);
  };
  const std::vector<double> t_grid = Geometric(clamp(0.004, kT), clamp(0.2, kT), 10);
  const std::vector<double> d_grid = {0.3, 0.5, 0.7, 0.85, 1.0, 1.2, 1.6, 2.2};
  const std::vector<double> v_grid = {0.5, 0.7, 0.85, 1.0, 1.2};
  struct Candidate {
    double cost;
    Vector4 x;
  };
  std::vector<Candidate> candidates;
  std::vector<double> scratch;
  for (const double t : t_grid) {
    for (const double d : d_grid) {
      for (const double v : v_grid) {
        const Vector4 x = {t, clamp(d, kD), clamp(v * fastest, kV), o.gain};
        candidates.push_back({Cost(prepared, disc, x, {}, scratch), x});
      }
    }
  }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const Candidate& a, const Candidate& b) { return a.cost < b.cost; });

  // 2. Levenberg-Marquardt from the best grid points.
  Refinement best;
  const int num_starts = std::min<int>(o.num_refined_starts, candidates.size());
  for (int s = 0; s < num_starts; ++s) {
    Refinement r = Refine(prepared, o, bounds, candidates[s].x);
    ++fit.num_starts;
    if (r.cost < best.cost) best = std::move(r);
  }
  if (!std::isfinite(best.cost)) {
    throw std::invalid_argument("motor identification of joint " + fit.joint +
                                ": every start diverged (no finite J); check the data");
  }
  fit.converged = best.converged;

  // 3. Is the velocity limit active? If not, report the smallest equivalent Vmax.
  constexpr double kUnchanged = 1e-12;  // rad
  fit.velocity_limit_active =
      ModelChange(prepared, disc, best.x, best.x[kV] * 1.001, best.rest) > kUnchanged;
  if (!fit.velocity_limit_active) {
    double lo = bounds.lower[kV];
    double hi = best.x[kV];
    if (ModelChange(prepared, disc, best.x, lo, best.rest) <= kUnchanged) {
      hi = lo;
    } else {
      for (int i = 0; i < 60 && hi - lo > 1e-9 * hi; ++i) {
        const double mid = 0.5 * (lo + hi);
        (ModelChange(prepared, disc, best.x, mid, best.rest) <= kUnchanged ? hi : lo) = mid;
      }
    }
    best.x[kV] = hi;
    best.cost = Cost(prepared, disc, best.x, best.rest, scratch);
    std::ostringstream s;
    s << "no sample runs at the velocity limit: max_velocity_rad_s = " << hi
      << " is only a lower bound; record larger steps";
    fit.warnings.push_back(s.str());
  }
  fit.parameters = {best.x[kT], best.x[kD], best.x[kV], best.x[kK]};
  fit.rest_rad = best.rest;
  fit.cost = best.cost;

  // 4. Jacobian of the unweighted residuals: (N x (4 + R)), columns T, D, Vmax, K, y0_r.
  using Jet = ceres::Jet<double, kNumParameters + 1>;
  const int num_columns = kNumParameters + num_responses;
  Eigen::MatrixXd jac = Eigen::MatrixXd::Zero(fit.num_samples, num_columns);
  Eigen::VectorXd errors(fit.num_samples);
  Eigen::VectorXd weights(fit.num_samples);
  {
    std::array<Jet, kNumParameters> x;
    for (int k = 0; k < kNumParameters; ++k) x[k] = Jet(best.x[k], k);
    std::vector<Jet> e;
    int row = 0;
    for (int r = 0; r < num_responses; ++r) {
      const Prepared& p = prepared[r];
      e.resize(p.num_residuals());
      ModelErrors<Jet>(p, disc, x[kT], x[kD], x[kV], x[kK], Jet(best.rest[r], kNumParameters),
                       e.data());
      for (int i = 0; i < p.num_residuals(); ++i, ++row) {
        errors(row) = e[i].a;
        jac.block<1, kNumParameters>(row, 0) = e[i].v.head<kNumParameters>().transpose();
        jac(row, kNumParameters + r) = e[i].v(kNumParameters);
        weights(row) = p.sqrt_weight[i] * p.sqrt_weight[i];
      }
    }
  }
  fit.rms_residual_rad = std::sqrt(errors.squaredNorm() / fit.num_samples);

  // 5. Sandwich covariance over the free, identifiable columns.
  std::vector<int> columns;  // free and identifiable
  for (int k = 0; k < kNumParameters; ++k) {
    if (k == kK && !o.fit_gain) continue;
    if (k == kV && !fit.velocity_limit_active) continue;
    if (jac.col(k).cwiseAbs().maxCoeff() > 0.0) columns.push_back(k);
  }
  if (o.fit_rest_position) {
    for (int r = 0; r < num_responses; ++r) columns.push_back(kNumParameters + r);
  }
  const int p = static_cast<int>(columns.size());
  const int dof = fit.num_samples - p;
  const double sigma2 = dof > 0 ? errors.squaredNorm() / dof : 0.0;
  fit.noise_sd_rad = std::sqrt(sigma2);
  const double inf = std::numeric_limits<double>::infinity();
  Vector4 se = {inf, inf, inf, 0.0};
  fit.covariance.setZero();
  double a_vv = 0.0;  // (J^T W J) of Vmax alone, for the grazing check
  if (p > 0) {
    Eigen::MatrixXd jq(fit.num_samples, p);
    for (int c = 0; c < p; ++c) jq.col(c) = jac.col(columns[c]);
    const Eigen::MatrixXd a = jq.transpose() * weights.asDiagonal() * jq;
    const Eigen::MatrixXd b = jq.transpose() * weights.cwiseProduct(weights).asDiagonal() * jq;
    // Scale to unit diagonal before inverting (the parameters differ by orders of magnitude).
    const Eigen::VectorXd scale = a.diagonal().cwiseSqrt().cwiseInverse();
    const Eigen::MatrixXd as = scale.asDiagonal() * a * scale.asDiagonal();
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(as);
    const double max_ev = eig.eigenvalues().maxCoeff();
    Eigen::VectorXd inv_ev = eig.eigenvalues();
    bool ill_conditioned = false;
    for (int i = 0; i < p; ++i) {
      if (inv_ev(i) > 1e-12 * max_ev) {
        inv_ev(i) = 1.0 / inv_ev(i);
      } else {
        inv_ev(i) = 0.0;
        ill_conditioned = true;
      }
    }
    if (ill_conditioned) {
      fit.warnings.push_back("the parameters are nearly unidentifiable from these step "
                             "responses (ill-conditioned J^T W J); record more and larger steps");
    }
    const Eigen::MatrixXd as_inv =
        eig.eigenvectors() * inv_ev.asDiagonal() * eig.eigenvectors().transpose();
    const Eigen::MatrixXd a_inv = scale.asDiagonal() * as_inv * scale.asDiagonal();
    const Eigen::MatrixXd cov = sigma2 * a_inv * b * a_inv;
    for (int r = 0; r < p; ++r) {
      if (columns[r] >= kNumParameters) continue;
      for (int c = 0; c < p; ++c) {
        if (columns[c] < kNumParameters) fit.covariance(columns[r], columns[c]) = cov(r, c);
      }
      se[columns[r]] = std::sqrt(std::max(0.0, cov(r, r)));
      if (columns[r] == kV) a_vv = a(r, r);
    }
  }
  for (int k = 0; k < kNumParameters; ++k) {
    if (se[k] == inf) fit.covariance(k, k) = inf;
  }
  fit.standard_error = {se[kT], se[kD], se[kV], se[kK]};

  // 6. Diagnostics.
  if (fit.velocity_limit_active && std::isfinite(se[kV]) && a_vv > 0.0) {
    // Raise Vmax by two standard errors (at least 0.1 %, for noise-free data).
    const double delta = std::max(2.0 * se[kV], 1e-3 * best.x[kV]);
    Vector4 raised = best.x;
    raised[kV] = best.x[kV] + delta;
    const double rise = Cost(prepared, disc, raised, best.rest, scratch) - best.cost;
    const double predicted = delta * delta * a_vv;
    if (rise < 0.25 * predicted) {
      fit.warnings.push_back(
          "the velocity limit is only grazed: max_velocity_rad_s is poorly determined above its "
          "estimate (its standard error is too optimistic); record larger steps");
    }
  }
  for (int k = 0; k < kNumParameters; ++k) {
    if (k == kK && !o.fit_gain) continue;
    if (k == kV && !fit.velocity_limit_active) continue;
    const double value = best.x[k];
    if (value <= bounds.lower[k] * (1.0 + 1e-9) || value >= bounds.upper[k] * (1.0 - 1e-9)) {
      fit.warnings.push_back(std::string(kParameterNames[k]) + " ended on its bound (" +
                             std::to_string(value) + "): its uncertainty is not meaningful");
    }
  }
  if (!fit.converged) {
    fit.warnings.push_back("Levenberg-Marquardt stopped before converging (iteration limit)");
  }
  fit.fit_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  return fit;
}

std::vector<Pt2Fit> FitPt2PerJoint(std::span<const StepResponse> responses,
                                   const MotorIdentificationOptions& options) {
  std::vector<std::string> order;
  for (const StepResponse& r : responses) {
    if (std::find(order.begin(), order.end(), r.joint) == order.end()) order.push_back(r.joint);
  }
  std::vector<Pt2Fit> fits;
  for (const std::string& joint : order) {
    std::vector<StepResponse> group;
    for (const StepResponse& r : responses) {
      if (r.joint == joint) group.push_back(r);
    }
    fits.push_back(FitPt2(group, options));
  }
  return fits;
}

double Pt2FitCost(const Pt2Parameters& parameters, std::span<const StepResponse> responses,
                  const MotorIdentificationOptions& options, std::span<const double> rest_rad) {
  const std::vector<Prepared> prepared = Prepare(responses, options);
  if (!rest_rad.empty() && rest_rad.size() != prepared.size()) {
    throw std::invalid_argument("Pt2FitCost: expected " + std::to_string(prepared.size()) +
                                " rest angles, got " + std::to_string(rest_rad.size()));
  }
  std::vector<double> scratch;
  return Cost(prepared, options.discretisation,
              {parameters.time_constant_s, parameters.damping, parameters.max_velocity_rad_s,
               parameters.gain},
              rest_rad, scratch);
}

std::vector<double> Pt2ModelResponse(const Pt2Parameters& parameters,
                                     const StepResponse& response,
                                     const MotorIdentificationOptions& options, double rest_rad) {
  const std::vector<Prepared> prepared =
      Prepare(std::span<const StepResponse>(&response, 1), options);
  const Prepared& p = prepared.front();
  std::vector<double> errors(p.num_residuals());
  ModelErrors<double>(p, options.discretisation, parameters.time_constant_s, parameters.damping,
                      parameters.max_velocity_rad_s, parameters.gain,
                      std::isnan(rest_rad) ? p.initial_rest_rad : rest_rad, errors.data());
  std::vector<double> model(p.num_fitted);
  for (int i = 0; i < p.num_fitted; ++i) model[i] = errors[p.num_rest + i] + p.measured[i];
  return model;
}

StepResponse SimulatePt2StepResponse(const Pt2Parameters& parameters,
                                     const Pt2Discretisation& discretisation,
                                     const std::string& joint, int step_id, double rest_rad,
                                     double command_rad, int num_samples, int delay_samples) {
  StepResponse r;
  r.joint = joint;
  r.step_id = step_id;
  // y[j] = y(j): the plant without delay, y(0) = rest.
  std::vector<double> y(std::max(num_samples, 1));
  double position = rest_rad;
  double velocity = 0.0;
  for (int j = 0; j < num_samples; ++j) {
    y[j] = position;
    Pt2StepT<double>(parameters.time_constant_s, parameters.damping,
                     parameters.max_velocity_rad_s, parameters.gain, discretisation, command_rad,
                     position, velocity);
  }
  for (int k = 0; k < num_samples; ++k) {
    r.t_s.push_back(k * discretisation.period_s);
    r.command_rad.push_back(command_rad);
    const int j = k - delay_samples;
    r.measured_rad.push_back(j <= 0 ? rest_rad : y[j]);
  }
  return r;
}

}  // namespace kickbench::robot_model
