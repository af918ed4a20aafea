// `kickbench motor ...`: the PT2 motor model (docs/motor_model.md).
//
//   motor fit STEPS.csv [--out FILE.toml] [--json] [--skip N] [--decay X] [--substeps N]
//                       [--velocity-limit symmetric|positive_only] [--free-gain]
//                       [--fixed-rest]
//       Fits T, D, Vmax (and K with --free-gain) per joint to the step responses of STEPS.csv
//       (format: robot_model/step_response_io.h), prints a table with standard errors (or one
//       JSON document with --json) and writes the parameters as [pt2.<joint>] tables, the
//       robot sidecar's format, to FILE.toml.
// `motor` is a command group: `record` and `evaluate` are to join `fit`.
// Input errors: std::invalid_argument naming file, line and problem (exit 2).
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "apps/command.h"
#include "apps/output.h"
#include "robot_model/motor_identification.h"
#include "robot_model/pt2_parameters_io.h"
#include "robot_model/step_response_io.h"

namespace kickbench::apps {
namespace {

using json = nlohmann::ordered_json;
namespace rm = kickbench::robot_model;

struct MotorFitOptions {
  std::string steps_file;
  std::string out_file;
  bool json = false;
  int skip = 3;
  double decay = 0.85;
  int substeps = 1;
  std::string velocity_limit = "symmetric";
  bool free_gain = false;
  bool fixed_rest = false;
};

// FNV-1a, 64 bit: identifies the input file in the context block.
std::string Fnv1a64(const std::string& bytes) {
  std::uint64_t h = 14695981039346656037ull;
  for (const unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buffer[24];
  std::snprintf(buffer, sizeof(buffer), "%016llx", static_cast<unsigned long long>(h));
  return buffer;
}

std::string ReadInput(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw std::invalid_argument("step responses " + path +
                                ": expected a readable file, could not open it");
  }
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string Format(const char* format, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), format, value);
  return buffer;
}

// "value +- sd" with the given printf format, or "value +- inf".
std::string WithError(const char* format, double value, double sd) {
  if (!std::isfinite(sd)) return Format(format, value) + " +- inf";
  return Format(format, value) + " +- " + Format(format, sd);
}

// JSON number, or null where the value is not finite (not identifiable).
json Number(double value) { return std::isfinite(value) ? json(value) : json(nullptr); }

rm::MotorIdentificationOptions ToIdentificationOptions(const MotorFitOptions& o) {
  if (o.skip < 0) {
    throw std::invalid_argument("--skip: expected a number of samples >= 0, got " +
                                std::to_string(o.skip));
  }
  if (!(o.decay > 0.0 && o.decay <= 1.0)) {
    throw std::invalid_argument("--decay: expected a weight decay in (0, 1], got " +
                                Format("%g", o.decay));
  }
  if (o.substeps < 1 || o.substeps > 10000) {
    throw std::invalid_argument("--substeps: expected an integer in [1, 10000], got " +
                                std::to_string(o.substeps));
  }
  rm::MotorIdentificationOptions options;
  options.skip_samples = o.skip;
  options.decay = o.decay;
  options.discretisation.substeps = o.substeps;
  options.discretisation.velocity_limit = rm::ParseVelocityLimit(o.velocity_limit, "--velocity-limit");
  options.fit_gain = o.free_gain;
  options.fit_rest_position = !o.fixed_rest;
  return options;
}

int RunMotorFit(const MotorFitOptions& o) {
  const rm::MotorIdentificationOptions options = ToIdentificationOptions(o);
  const std::string text = ReadInput(o.steps_file);
  rm::StepResponseReadOptions read_options;
  read_options.period_s = options.discretisation.period_s;
  read_options.min_samples = std::max(10, options.skip_samples + 3);
  const std::vector<rm::StepResponse> responses =
      rm::ParseStepResponses(text, o.steps_file, read_options);
  WarnIfNotRelease();
  const auto start = std::chrono::steady_clock::now();
  const std::vector<rm::Pt2Fit> fits = rm::FitPt2PerJoint(responses, options);
  const double total_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  const std::string scheme =
      "explicit Euler, " + std::to_string(options.discretisation.substeps) +
      " sub-step(s) per " + Format("%g", options.discretisation.period_s) + " s, velocity limit " +
      std::string(rm::VelocityLimitName(options.discretisation.velocity_limit));
  const std::string fit_setup = "skip " + std::to_string(options.skip_samples) + " samples, decay " +
                                Format("%g", options.decay) + ", gain " +
                                (options.fit_gain ? "fitted" : "fixed at 1") + ", rest angle " +
                                (options.fit_rest_position ? "fitted" : "mean of skipped samples");
  const std::string input_hash = Fnv1a64(text);
  // The fit uses no random numbers: seed 0.
  json context = ContextBlock(1, 0);
  context["program"] = "kickbench motor fit";
  context["input"] = o.steps_file;
  context["input_fnv1a64"] = input_hash;

  if (!o.out_file.empty()) {
    rm::Pt2ParameterSet set;
    set.discretisation = options.discretisation;
    std::map<std::string, std::vector<std::string>> joint_comments;
    for (const rm::Pt2Fit& f : fits) {
      set.joints[f.joint] = f.parameters;
      std::vector<std::string>& c = joint_comments[f.joint];
      c.push_back(std::to_string(f.num_responses) + " step responses, rms residual " +
                  Format("%.4g", f.rms_residual_rad * 180.0 / M_PI) + " deg; 1-sigma: T " +
                  Format("%.3g", f.standard_error.time_constant_s) + " s, D " +
                  Format("%.3g", f.standard_error.damping) + ", Vmax " +
                  Format("%.3g", f.standard_error.max_velocity_rad_s) + " rad/s" +
                  (options.fit_gain ? ", K " + Format("%.3g", f.standard_error.gain) : ""));
      for (const std::string& w : f.warnings) c.push_back("warning: " + w);
    }
    std::vector<std::string> context_lines = {"kickbench motor fit " + o.steps_file};
    for (const auto& [key, value] : context.items()) {
      if (key == "program") continue;
      context_lines.push_back(key + " " + (value.is_string() ? value.get<std::string>() : value.dump()));
    }
    context_lines.push_back("model: " + scheme);
    context_lines.push_back("fit: " + fit_setup);
    std::ostringstream out;
    rm::WritePt2Toml(out, set, context_lines, joint_comments);
    WriteFileAtomically(o.out_file, out.str());
  }

  if (o.json) {
    json doc;
    doc["context"] = context;
    doc["model"] = {{"period_s", options.discretisation.period_s},
                    {"substeps", options.discretisation.substeps},
                    {"velocity_limit", rm::VelocityLimitName(options.discretisation.velocity_limit)}};
    doc["fit"] = {{"skip_samples", options.skip_samples},
                  {"decay", options.decay},
                  {"fit_gain", options.fit_gain},
                  {"fit_rest_position", options.fit_rest_position}};
    json joints = json::array();
    for (const rm::Pt2Fit& f : fits) {
      json covariance = json::array();
      for (int r = 0; r < 4; ++r) {
        json row = json::array();
        for (int c = 0; c < 4; ++c) row.push_back(Number(f.covariance(r, c)));
        covariance.push_back(row);
      }
      joints.push_back({{"joint", f.joint},
                        {"num_responses", f.num_responses},
                        {"num_samples", f.num_samples},
                        {"time_constant_s", f.parameters.time_constant_s},
                        {"time_constant_s_sd", Number(f.standard_error.time_constant_s)},
                        {"damping", f.parameters.damping},
                        {"damping_sd", Number(f.standard_error.damping)},
                        {"max_velocity_rad_s", f.parameters.max_velocity_rad_s},
                        {"max_velocity_rad_s_sd", Number(f.standard_error.max_velocity_rad_s)},
                        {"gain", f.parameters.gain},
                        {"gain_sd", Number(f.standard_error.gain)},
                        {"covariance", covariance},
                        {"cost", f.cost},
                        {"rms_residual_rad", f.rms_residual_rad},
                        {"noise_sd_rad", f.noise_sd_rad},
                        {"velocity_limit_active", f.velocity_limit_active},
                        {"converged", f.converged},
                        {"num_starts", f.num_starts},
                        {"fit_time_s", f.fit_time_s},
                        {"warnings", f.warnings}});
    }
    doc["joints"] = joints;
    doc["total_time_s"] = total_s;
    if (!o.out_file.empty()) doc["out"] = o.out_file;
    std::cout << doc.dump(2) << "\n";
    return 0;
  }

  std::cout << "PT2 motor model fit of " << o.steps_file << ": " << responses.size()
            << " step responses, " << fits.size() << " joint(s)\n"
            << "  model: " << scheme << "\n"
            << "  fit:   " << fit_setup << "\n";
  std::printf("  %-14s %5s %7s  %-20s %-20s %-22s %-18s %9s %8s\n", "joint", "steps", "samples",
              "T [ms]", "D", "Vmax [rad/s]", "K", "rms [deg]", "fit [ms]");
  for (const rm::Pt2Fit& f : fits) {
    const std::string vmax =
        f.velocity_limit_active
            ? WithError("%.4f", f.parameters.max_velocity_rad_s, f.standard_error.max_velocity_rad_s)
            : ">= " + Format("%.4f", f.parameters.max_velocity_rad_s) + " (not reached)";
    const std::string gain = options.fit_gain
                                 ? WithError("%.4f", f.parameters.gain, f.standard_error.gain)
                                 : Format("%g", f.parameters.gain) + " (fixed)";
    std::printf("  %-14s %5d %7d  %-20s %-20s %-22s %-18s %9.4f %8.1f\n", f.joint.c_str(),
                f.num_responses, f.num_samples,
                WithError("%.4f", 1e3 * f.parameters.time_constant_s,
                          1e3 * f.standard_error.time_constant_s)
                    .c_str(),
                WithError("%.5f", f.parameters.damping, f.standard_error.damping).c_str(),
                vmax.c_str(), gain.c_str(), f.rms_residual_rad * 180.0 / M_PI,
                1e3 * f.fit_time_s);
  }
  for (const rm::Pt2Fit& f : fits) {
    for (const std::string& w : f.warnings) std::printf("  warning: %s: %s\n", f.joint.c_str(), w.c_str());
  }
  std::printf("  (+- one standard error; total fit time %.1f ms)\n", 1e3 * total_s);
  if (!o.out_file.empty()) std::printf("  wrote %s\n", o.out_file.c_str());
  std::fflush(stdout);
  return 0;
}

}  // namespace

void RegisterMotorCommand(CLI::App& app, CommandRegistry& registry) {
  CLI::App* motor = app.add_subcommand(
      "motor", "The PT2 motor model: identification from step responses (docs/motor_model.md)");
  motor->require_subcommand(1);

  auto fit_options = std::make_shared<MotorFitOptions>();
  CLI::App* fit = motor->add_subcommand(
      "fit", "Fit the PT2 model (T, D, Vmax) per joint to step responses in a CSV file");
  fit->add_option("STEPS.csv", fit_options->steps_file,
                  "step responses: joint,step_id,t_s,command_rad,measured_rad at 100 Hz")
      ->required();
  fit->add_option("--out", fit_options->out_file,
                  "write the fitted [pt2.<joint>] tables (robot sidecar format) to this TOML file");
  fit->add_flag("--json", fit_options->json, "print one JSON document instead of the table");
  fit->add_option("--skip", fit_options->skip,
                  "response delay: samples before the model starts (paper: 3)")
      ->capture_default_str();
  fit->add_option("--decay", fit_options->decay, "weight decay^i of sample i (paper: 0.85)")
      ->capture_default_str();
  fit->add_option("--substeps", fit_options->substeps,
                  "explicit Euler sub-steps per 10 ms period (1: the released scheme)")
      ->capture_default_str();
  fit->add_option("--velocity-limit", fit_options->velocity_limit,
                  "symmetric (|y'| <= Vmax) or positive_only (as released)")
      ->capture_default_str();
  fit->add_flag("--free-gain", fit_options->free_gain, "fit the gain K too (default: K = 1)");
  fit->add_flag("--fixed-rest", fit_options->fixed_rest,
                "use the mean of the skipped samples as the rest angle instead of fitting it");
  registry.Add(fit, [fit_options] { return RunMotorFit(*fit_options); });
}

}  // namespace kickbench::apps
