#include "engine/motor_study.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <sstream>
#include <stdexcept>

#include <tbb/info.h>

#include "engine/effects_file.h"
#include "engine/files.h"
#include "plotting/figure.h"
#include "robot_model/pt2_parameters_io.h"
#include "robot_model/robot_model.h"
#include "robot_model/units.h"
#include "text/echo.h"

namespace kickbench::engine {
namespace {

using json = nlohmann::ordered_json;
namespace hn = kickbench::harness;
namespace rm = kickbench::robot_model;

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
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

// --- The simulation studies' shared pieces ---------------------------------------------

hn::RobotFamilyOptions Family(const SimulatedRobotOptions& o) {
  hn::RobotFamilyOptions f;
  f.seed = o.family_seed;
  return f;
}

hn::SuspendedRigOptions Rig(const SimulatedRobotOptions& o) {
  if (o.solver_iterations < 0) {
    throw std::invalid_argument("--solver-iterations: expected 0 (default) or more, got " +
                                std::to_string(o.solver_iterations));
  }
  hn::SuspendedRigOptions rig;
  rig.sensor_noise = !o.no_noise;
  rig.solver_iterations = o.solver_iterations;
  if (!o.effects_file.empty()) {
    rig.effects = LoadEffectsFile(o.effects_file);
    rig.effects_source = o.effects_file;
  }
  return rig;
}

int Threads() { return tbb::info::default_concurrency(); }

std::vector<std::string> ParseNames(const std::string& value) {
  std::vector<std::string> out;
  std::stringstream in(value);
  std::string item;
  while (std::getline(in, item, ',')) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

std::string Join(const std::vector<std::string>& items, const std::string& separator = ", ") {
  std::string s;
  for (const std::string& i : items) s += (s.empty() ? "" : separator) + i;
  return s;
}

std::string DescribeRobot(const hn::RobotVariant& robot) {
  return "robot " + std::to_string(robot.index) + ", worn motors (" +
         std::to_string(hn::RobotFamilyOptions{}.worn_delay_cycles * 10) + " ms): " +
         (robot.worn_motors.empty() ? std::string("none") : Join(robot.worn_motors));
}

// The context block of a simulation study, with the program name.
json SimContext(const std::string& program, uint64_t seed, const SimulatedRobotOptions& o) {
  json context = ContextBlock(Threads(), seed);
  context["program"] = program;
  context["robot"] = o.robot_sidecar;
  context["family_seed"] = o.family_seed;
  context["rig"] = "suspended: torso held at 0.6 m, legs hanging free, stand pose";
  context["encoder_noise"] = !o.no_noise;
  context["solver_iterations"] = o.solver_iterations;
  if (!o.effects_file.empty()) context["effects"] = {{"file", o.effects_file}, {"effects", EffectsJson(LoadEffectsFile(o.effects_file))}};
  return context;
}

// The context block as "key value" lines (CSV and TOML comments).
std::vector<std::string> ContextLines(const json& context) {
  std::vector<std::string> lines;
  for (const auto& [key, value] : context.items()) {
    lines.push_back(key + " " + (value.is_string() ? value.get<std::string>() : value.dump()));
  }
  return lines;
}

std::string CsvComment(const json& context) {
  std::string s;
  for (const std::string& l : ContextLines(context)) s += "# " + l + "\n";
  return s;
}

// Writes a figure; returns its JSON entry and tells `log` (when given) where it went.
json WriteFigureFiles(const plotting::Figure& figure, const std::filesystem::path& stem, std::ostream* log) {
  const plotting::FigureFiles files = plotting::WriteFigure(figure, stem);
  if (log != nullptr) {
    *log << "  figure " << (files.png_written ? files.png_path.string() : files.csv_path.string())
         << (files.png_written ? "" : " (no PNG: " + files.message + ")") << "\n";
  }
  return {{"csv", files.csv_path.string()},
          {"script", files.script_path.string()},
          {"png", files.png_written ? files.png_path.string() : ""}};
}

// A bar [x0, x1] x [y0, y1] drawn as an outline, appended to `s` (NaN-separated).
void AddBar(plotting::Series* s, double x0, double x1, double y0, double y1) {
  const double nan = std::nan("");
  const double xs[] = {x0, x0, x1, x1, x0, nan};
  const double ys[] = {y0, y1, y1, y0, y0, nan};
  for (int i = 0; i < 6; ++i) {
    s->x.push_back(xs[i]);
    s->y.push_back(ys[i]);
  }
}

const char* kRobotColors[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b",
                              "#e377c2", "#7f7f7f"};

std::vector<hn::Pt2SchemeCandidate> ParseSchemes(const std::string& value) {
  std::vector<hn::Pt2SchemeCandidate> out;
  for (const std::string& item : ParseNames(value)) {
    hn::Pt2SchemeCandidate c;
    char colon = 0;
    std::istringstream in(item);
    if (!(in >> c.substeps >> colon >> c.skip_samples) || colon != ':' || !(in >> std::ws).eof()) {
      throw std::invalid_argument("option --schemes: expected 'substeps:skip' pairs like 1:3,2:2, got '" +
                                  value + "'");
    }
    out.push_back(c);
  }
  if (out.empty()) throw std::invalid_argument("option --schemes: expected at least one 'substeps:skip'");
  return out;
}

json TrackingJson(const hn::TrackingError& t) {
  return {{"joint", t.joint},
          {"num_samples", t.num_samples},
          {"mean_abs_error_deg", Number(t.mean_abs_error_rad / kRadPerDeg)},
          {"variance_deg2", Number(t.variance_rad2 / (kRadPerDeg * kRadPerDeg))},
          {"max_abs_error_deg", Number(t.max_abs_error_rad / kRadPerDeg)},
          {"mean_error_deg", Number(t.mean_error_rad / kRadPerDeg)}};
}

}  // namespace

std::vector<double> ParseNumbers(const std::string& option, const std::string& value) {
  std::vector<double> out;
  std::stringstream in(value);
  std::string item;
  while (std::getline(in, item, ',')) {
    char* end = nullptr;
    const double x = std::strtod(item.c_str(), &end);
    if (item.empty() || end == item.c_str() || *end != '\0' || !std::isfinite(x)) {
      throw std::invalid_argument("option " + option + ": expected comma-separated numbers, got '" +
                                  value + "'");
    }
    out.push_back(x);
  }
  if (out.empty()) {
    throw std::invalid_argument("option " + option + ": expected at least one number, got " + text::Quote(value));
  }
  return out;
}

// --- motor fit --------------------------------------------------------------------------

MotorFitPlan PlanMotorFit(const MotorFitOptions& o) {
  MotorFitPlan plan;
  plan.options = o;
  plan.identification = ToIdentificationOptions(o);
  plan.steps_text = ReadFileOrThrow(o.steps_file, "step responses");
  rm::StepResponseReadOptions read_options;
  read_options.period_s = plan.identification.discretisation.period_s;
  read_options.min_samples = std::max(10, plan.identification.skip_samples + 3);
  plan.responses = rm::ParseStepResponses(plan.steps_text, o.steps_file, read_options);
  return plan;
}

MotorStudyReport RunMotorFit(const MotorFitPlan& plan) {
  const MotorFitOptions& o = plan.options;
  const rm::MotorIdentificationOptions& options = plan.identification;
  const std::vector<rm::StepResponse>& responses = plan.responses;
  const auto start = std::chrono::steady_clock::now();
  const std::vector<rm::Pt2Fit> fits = rm::FitPt2PerJoint(responses, options);
  const double total_s = SecondsSince(start);

  const std::string scheme =
      "explicit Euler, " + std::to_string(options.discretisation.substeps) +
      " sub-step(s) per " + Format("%g", options.discretisation.period_s) + " s, velocity limit " +
      std::string(rm::VelocityLimitName(options.discretisation.velocity_limit));
  const std::string fit_setup = "skip " + std::to_string(options.skip_samples) + " samples, decay " +
                                Format("%g", options.decay) + ", gain " +
                                (options.fit_gain ? "fitted" : "fixed at 1") + ", rest angle " +
                                (options.fit_rest_position ? "fitted" : "mean of skipped samples");
  const std::string input_hash = ContentHash(plan.steps_text);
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

  MotorStudyReport report;
  json& doc = report.document;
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

  std::string& text = report.text;
  text = "PT2 motor model fit of " + o.steps_file + ": " + std::to_string(responses.size()) +
         " step responses, " + std::to_string(fits.size()) + " joint(s)\n" + "  model: " + scheme +
         "\n" + "  fit:   " + fit_setup + "\n";
  text += StringPrintf("  %-14s %5s %7s  %-20s %-20s %-22s %-18s %9s %8s\n", "joint", "steps", "samples",
                       "T [ms]", "D", "Vmax [rad/s]", "K", "rms [deg]", "fit [ms]");
  for (const rm::Pt2Fit& f : fits) {
    const std::string vmax =
        f.velocity_limit_active
            ? WithError("%.4f", f.parameters.max_velocity_rad_s, f.standard_error.max_velocity_rad_s)
            : ">= " + Format("%.4f", f.parameters.max_velocity_rad_s) + " (not reached)";
    const std::string gain = options.fit_gain
                                 ? WithError("%.4f", f.parameters.gain, f.standard_error.gain)
                                 : Format("%g", f.parameters.gain) + " (fixed)";
    text += StringPrintf("  %-14s %5d %7d  %-20s %-20s %-22s %-18s %9.4f %8.1f\n", f.joint.c_str(),
                         f.num_responses, f.num_samples,
                         WithError("%.4f", 1e3 * f.parameters.time_constant_s,
                                   1e3 * f.standard_error.time_constant_s)
                             .c_str(),
                         WithError("%.5f", f.parameters.damping, f.standard_error.damping).c_str(),
                         vmax.c_str(), gain.c_str(), f.rms_residual_rad * 180.0 / M_PI,
                         1e3 * f.fit_time_s);
  }
  for (const rm::Pt2Fit& f : fits) {
    for (const std::string& w : f.warnings) text += "  warning: " + f.joint + ": " + w + "\n";
  }
  text += StringPrintf("  (+- one standard error; total fit time %.1f ms)\n", 1e3 * total_s);
  if (!o.out_file.empty()) text += "  wrote " + o.out_file + "\n";
  return report;
}

// --- motor record -----------------------------------------------------------------------

MotorRecordPlan PlanMotorRecord(const MotorRecordOptions& o) {
  if (o.robot_variant < 0) {
    throw std::invalid_argument("--robot-variant: expected an index >= 0, got " +
                                std::to_string(o.robot_variant));
  }
  MotorRecordPlan plan;
  plan.options = o;
  plan.recording.step_heights_deg = ParseNumbers("--heights-deg", o.heights_deg);
  plan.recording.samples_per_step = o.samples;
  plan.recording.seed = o.seed;
  plan.recording.rig = Rig(o.sim);
  return plan;
}

MotorStudyReport RunMotorRecord(const MotorRecordPlan& plan, bool write) {
  const MotorRecordOptions& o = plan.options;
  const hn::StepRecordingOptions& options = plan.recording;
  const rm::RobotModel model = rm::LoadRobotModel(o.sim.robot_sidecar);
  const hn::RobotVariant robot = hn::MakeRobotVariant(model, o.robot_variant, Family(o.sim));
  const auto start = std::chrono::steady_clock::now();
  const std::vector<rm::StepResponse> steps =
      hn::RecordStepResponses(model, robot, options, ParseNames(o.motors));
  const double wall_s = SecondsSince(start);
  if (!write) return {};

  json context = SimContext("kickbench motor record", o.seed, o.sim);
  context["robot_variant"] = o.robot_variant;
  context["worn_motors"] = robot.worn_motors;
  context["step_heights_deg"] = options.step_heights_deg;
  context["samples_per_step"] = options.samples_per_step;
  context["protocol"] = "per motor, each height, sign +/-: step away from the stand pose, then "
                        "back; t = 0 is the cycle the step command is sent";
  std::vector<std::string> lines = ContextLines(context);
  for (int m = 0; m < hn::kNumLegMotors; ++m) {
    const int j = model.JointIndex(std::string(hn::kLegMotorNames[m]));
    const hn::JointVariation& v = robot.variation[j];
    lines.push_back("variation " + std::string(hn::kLegMotorNames[m]) + ": gain " +
                    Format("%.4f", v.gain_scale) + ", torque " + Format("%.4f", v.torque_scale) +
                    ", velocity " + Format("%.4f", v.velocity_scale) + ", armature " +
                    Format("%.4f", v.armature_scale) + ", delay " +
                    std::to_string(robot.delay_cycles[j]) + " cycles");
  }
  std::ostringstream csv;
  rm::WriteStepResponses(csv, steps, lines);
  WriteFileAtomically(o.out, csv.str());

  std::map<std::string, int> per_joint;
  for (const auto& r : steps) ++per_joint[r.joint];
  MotorStudyReport report;
  report.document["context"] = context;
  report.document["out"] = o.out;
  report.document["num_responses"] = steps.size();
  report.document["responses_per_joint"] = per_joint;
  report.document["wall_time_s"] = wall_s;
  report.text =
      StringPrintf("kickbench motor record: %s (suspended robot, encoder noise %s)\n",
                   DescribeRobot(robot).c_str(), o.sim.no_noise ? "off" : "on") +
      StringPrintf("  %zu step responses of %zu joints (%d samples each, heights %s deg, both signs, "
                   "away and back) in %.1f s\n  wrote %s\n",
                   steps.size(), per_joint.size(), options.samples_per_step, o.heights_deg.c_str(),
                   wall_s, o.out.c_str());
  return report;
}

// --- motor delay ------------------------------------------------------------------------

MotorDelayPlan PlanMotorDelay(const MotorDelayOptions& o) {
  if (o.robots < 1 || o.robots > 64) {
    throw std::invalid_argument("--robots: expected 1 .. 64, got " + std::to_string(o.robots));
  }
  if (o.trials < 1 || o.trials > 100000) {
    throw std::invalid_argument("--trials: expected 1 .. 100000, got " + std::to_string(o.trials));
  }
  MotorDelayPlan plan;
  plan.options = o;
  hn::DelayExperimentOptions& options = plan.experiment;
  options.num_robots = o.robots;
  options.trials_per_motor = o.trials;
  options.seed = o.seed;
  options.simultaneous = o.simultaneous;
  options.family = Family(o.sim);
  options.rig = Rig(o.sim);
  options.rig.encoder_noise_sd_deg = o.encoder_noise_deg;
  return plan;
}

MotorStudyReport RunMotorDelay(const MotorDelayPlan& plan, std::ostream* log, bool write) {
  const MotorDelayOptions& o = plan.options;
  const hn::DelayExperimentOptions& options = plan.experiment;
  const rm::RobotModel model = rm::LoadRobotModel(o.sim.robot_sidecar);
  const auto start = std::chrono::steady_clock::now();
  const hn::DelayExperimentResult result = hn::RunDelayExperiment(model, options);
  const double wall_s = SecondsSince(start);
  if (!write) return {};
  const std::filesystem::path out(o.out);
  const double dt_ms = 1e3 * result.period_s;
  const double noise_deg =
      o.sim.no_noise ? 0.0 : (o.encoder_noise_deg >= 0 ? o.encoder_noise_deg : model.encoder().noise_sd / kRadPerDeg);

  json context = SimContext("kickbench motor delay", o.seed, o.sim);
  context["protocol"] = o.simultaneous ? "all 11 leg motors move in the same cycle"
                                       : "one motor at a time (the paper's protocol)";
  context["encoder_noise_sd_deg"] = noise_deg;
  context["encoder_resolution_deg"] = model.encoder().resolution() / kRadPerDeg;

  // Histogram, overall and per robot.
  const std::vector<int> histogram = result.Histogram();
  std::vector<std::vector<int>> per_robot(o.robots, std::vector<int>(result.watch_cycles + 1, 0));
  for (const hn::DelayTrial& t : result.trials) {
    ++per_robot[t.robot][t.delay_cycles < 0 ? 0 : t.delay_cycles];
  }
  const int total = static_cast<int>(result.trials.size());
  {
    std::ostringstream csv;
    csv << CsvComment(context) << "delay_ms,count,fraction";
    for (int r = 0; r < o.robots; ++r) csv << ",robot" << r;
    csv << "\n";
    for (int c = 1; c <= result.watch_cycles; ++c) {
      csv << c * dt_ms << "," << histogram[c] << "," << Format("%.6g", double(histogram[c]) / total);
      for (int r = 0; r < o.robots; ++r) csv << "," << per_robot[r][c];
      csv << "\n";
    }
    WriteFileAtomically((out / "delay_histogram.csv").string(), csv.str());
  }
  {
    std::ostringstream csv;
    csv << CsvComment(context) << "robot,motor,trial,move_deg,delay_ms,first_change_deg\n";
    for (const hn::DelayTrial& t : result.trials) {
      csv << t.robot << "," << hn::kLegMotorNames[t.motor] << "," << t.trial << ","
          << Format("%.6g", t.move_rad / kRadPerDeg) << ","
          << (t.delay_cycles < 0 ? -1.0 : t.delay_cycles * dt_ms) << ","
          << Format("%.6g", t.first_change_rad / kRadPerDeg) << "\n";
    }
    WriteFileAtomically((out / "delay_trials.csv").string(), csv.str());
  }
  // Per robot and motor: the 40 ms responders.
  json per_motor = json::array();
  std::ostringstream responders_csv, md;
  responders_csv << CsvComment(context)
                 << "robot,motor,configured_delay_ms,trials,count_10ms,count_20ms,count_30ms,"
                    "count_40ms,count_later,count_none\n";
  md << "| Delay [ms] | Count | Fraction |";
  for (int r = 0; r < o.robots; ++r) md << " Robot " << r << " |";
  md << "\n|---:|---:|---:|";
  for (int r = 0; r < o.robots; ++r) md << "---:|";
  md << "\n";
  // Rows up to the first empty bin after the last filled one (at least to 50 ms); the CSV
  // has them all.
  int last_row = std::min(result.watch_cycles, 5);
  for (int c = 1; c <= result.watch_cycles; ++c) {
    if (histogram[c] > 0) last_row = std::max(last_row, std::min(result.watch_cycles, c + 1));
  }
  for (int c = 1; c <= last_row; ++c) {
    md << "| " << c * dt_ms << " | " << histogram[c] << " | "
       << Format("%.3f", double(histogram[c]) / total) << " |";
    for (int r = 0; r < o.robots; ++r) md << " " << per_robot[r][c] << " |";
    md << "\n";
  }
  md << "| none | " << histogram[0] << " | " << Format("%.3f", double(histogram[0]) / total) << " |";
  for (int r = 0; r < o.robots; ++r) md << " " << per_robot[r][0] << " |";
  md << "\n\nMotors with responses at 40 ms (all other motors: none):\n\n"
     << "| Robot | Motor | Configured delay [ms] | 10 ms | 20 ms | 30 ms | 40 ms | later |\n"
     << "|---:|---|---:|---:|---:|---:|---:|---:|\n";
  struct Responder {
    int robot, motor, count;
  };
  std::vector<Responder> responders;
  for (int r = 0; r < o.robots; ++r) {
    for (int m = 0; m < hn::kNumLegMotors; ++m) {
      const std::vector<int> h = result.Histogram(r, m);
      auto at = [&](int c) { return c < static_cast<int>(h.size()) ? h[c] : 0; };
      int later = 0;
      for (int c = 5; c < static_cast<int>(h.size()); ++c) later += h[c];
      const int configured = result.robots[r].delay_cycles[model.JointIndex(std::string(hn::kLegMotorNames[m]))];
      responders_csv << r << "," << hn::kLegMotorNames[m] << "," << configured * dt_ms << ","
                     << o.trials << "," << at(1) << "," << at(2) << "," << at(3) << "," << at(4)
                     << "," << later << "," << at(0) << "\n";
      per_motor.push_back({{"robot", r},
                           {"motor", hn::kLegMotorNames[m]},
                           {"configured_delay_ms", configured * dt_ms},
                           {"histogram", h}});
      if (at(4) > 0) {
        responders.push_back({r, m, at(4)});
        md << "| " << r << " | " << hn::kLegMotorNames[m] << " | " << configured * dt_ms << " | "
           << at(1) << " | " << at(2) << " | " << at(3) << " | " << at(4) << " | " << later << " |\n";
      }
    }
  }
  WriteFileAtomically((out / "delay_40ms_responders.csv").string(), responders_csv.str());
  const double early_deg = result.MeanEarlyChange(2) / kRadPerDeg;
  md << "\n" << total << " trials (" << o.robots << " robots x " << hn::kNumLegMotors << " leg motors x "
     << o.trials << "), " << context["protocol"].get<std::string>() << "; encoder noise "
     << Format("%.3g", noise_deg) << " deg sd, resolution "
     << Format("%.4f", model.encoder().resolution() / kRadPerDeg) << " deg. Mean |first change| of the "
     << "10 and 20 ms responses: "
     << (std::isfinite(early_deg) ? Format("%.4f", early_deg) + " deg" : std::string("- (there are none)"))
     << " (paper: 0.087 deg).\n";
  WriteFileAtomically((out / "delay.md").string(), md.str());

  // Fig. 1: the histogram, bars stacked by robot; and the 40 ms responders.
  json figures;
  {
    plotting::Figure f;
    f.title = "Fig. 1: motor response delay (" + std::to_string(total) + " trials), stacked by robot";
    f.x_label = "delay from command to first changed encoder reading [ms]";
    f.y_label = "trials";
    f.x_column = "delay_ms";
    f.y_column = "trials";
    f.legend = "top left";
    f.x_range = std::array<double, 2>{0.0, (result.watch_cycles + 1) * dt_ms};
    std::vector<int> base(result.watch_cycles + 1, 0);
    for (int r = 0; r < o.robots; ++r) {
      plotting::Series& s = f.AddLine("robot " + std::to_string(r), {}, {});
      s.color = kRobotColors[r % 8];
      for (int c = 1; c <= result.watch_cycles; ++c) {
        if (per_robot[r][c] == 0) continue;
        AddBar(&s, c * dt_ms - 4.0, c * dt_ms + 4.0, base[c], base[c] + per_robot[r][c]);
        base[c] += per_robot[r][c];
      }
    }
    figures["histogram"] = WriteFigureFiles(f, out / "fig1_delay_histogram", log);
  }
  {
    plotting::Figure f;
    f.title = "Fig. 1 (zoom): trials answering at 40 ms, per robot and motor";
    f.x_label = "robot and motor (listed in delay.md / delay_40ms_responders.csv)";
    f.y_label = "trials at 40 ms (of " + std::to_string(o.trials) + ")";
    f.x_column = "responder";
    f.y_column = "trials_40ms";
    f.x_range = std::array<double, 2>{0.0, responders.size() + 1.0};
    f.legend = "top right";
    for (int r = 0; r < o.robots; ++r) {
      plotting::Series& s = f.AddLine("robot " + std::to_string(r), {}, {});
      s.color = kRobotColors[r % 8];
      for (size_t i = 0; i < responders.size(); ++i) {
        if (responders[i].robot == r) AddBar(&s, i + 0.6, i + 1.4, 0.0, responders[i].count);
      }
    }
    figures["responders_40ms"] = WriteFigureFiles(f, out / "fig1_delay_40ms", log);
  }

  MotorStudyReport report;
  json& summary = report.document;
  summary["context"] = context;
  summary["options"] = {{"robots", o.robots},
                        {"trials_per_motor", o.trials},
                        {"min_move_deg", options.min_move_deg},
                        {"max_move_deg", options.max_move_deg},
                        {"hold_cycles", options.hold_cycles},
                        {"watch_cycles", options.watch_cycles},
                        {"simultaneous", o.simultaneous}};
  json robots = json::array();
  for (const hn::RobotVariant& r : result.robots) robots.push_back({{"robot", r.index}, {"worn_motors", r.worn_motors}});
  summary["robots"] = robots;
  json bins = json::array();
  for (int c = 1; c <= result.watch_cycles; ++c) bins.push_back({{"delay_ms", c * dt_ms}, {"count", histogram[c]}});
  summary["histogram"] = bins;
  summary["none"] = histogram[0];
  summary["total"] = total;
  summary["mean_abs_change_10_20ms_deg"] = Number(early_deg);
  summary["per_motor"] = per_motor;
  summary["figures"] = figures;
  summary["wall_time_s"] = wall_s;
  WriteFileAtomically((out / "delay_summary.json").string(), summary.dump(2) + "\n");
  report.text = StringPrintf("kickbench motor delay: %d trials on the suspended robot in %.1f s -> %s\n",
                             total, wall_s, o.out.c_str()) +
                md.str();
  return report;
}

// --- motor evaluate ---------------------------------------------------------------------

MotorEvaluatePlan PlanMotorEvaluate(const MotorEvaluateOptions& o) {
  MotorEvaluatePlan plan;
  plan.options = o;
  hn::MotorEvaluationOptions& options = plan.evaluation;
  options.steps.step_heights_deg = ParseNumbers("--heights-deg", o.heights_deg);
  options.steps.samples_per_step = o.samples;
  options.steps.seed = o.seed;
  options.steps.rig = Rig(o.sim);
  options.family = Family(o.sim);
  options.seed = o.seed;
  if (o.fit_robot < 0) {
    throw std::invalid_argument("--fit-robot: expected an index >= 0, got " + std::to_string(o.fit_robot));
  }
  options.fit_robot = o.fit_robot;
  options.other_robots.clear();
  for (double r : ParseNumbers("--robots", o.robots)) {
    if (r < 0 || r != std::floor(r)) {
      throw std::invalid_argument("option --robots: expected robot indices >= 0, got " + text::Quote(o.robots));
    }
    options.other_robots.push_back(static_cast<int>(r));
  }
  if (!o.schemes.empty()) options.schemes = ParseSchemes(o.schemes);
  plan.figure_joint = rm::FindLegJoint(o.figure_joint);
  plan.walk_figure_joint = rm::FindLegJoint(o.walk_figure_joint);
  if (plan.figure_joint < 0 || plan.walk_figure_joint < 0) {
    throw std::invalid_argument("option --figure-joint / --walk-figure-joint: expected a leg joint "
                                "name (LHipYawPitch .. RAnkleRoll), got '" +
                                (plan.figure_joint < 0 ? o.figure_joint : o.walk_figure_joint) + "'");
  }
  return plan;
}

MotorStudyReport RunMotorEvaluate(const MotorEvaluatePlan& plan, std::ostream* log, bool write) {
  const MotorEvaluateOptions& o = plan.options;
  const hn::MotorEvaluationOptions& options = plan.evaluation;
  const int figure_joint = plan.figure_joint;
  const int walk_joint = plan.walk_figure_joint;
  const rm::RobotModel model = rm::LoadRobotModel(o.sim.robot_sidecar);
  const auto start = std::chrono::steady_clock::now();
  const hn::MotorEvaluationResult result = hn::RunMotorEvaluation(model, options);
  const double wall_s = SecondsSince(start);
  if (!write) return {};
  const std::filesystem::path out(o.out);
  const int d = result.shift_samples;

  json context = SimContext("kickbench motor evaluate", o.seed, o.sim);
  context["fit_robot"] = o.fit_robot;
  context["step_heights_deg"] = options.steps.step_heights_deg;
  context["samples_per_step"] = options.steps.samples_per_step;
  context["walking_motion"] = "5 s, 2 steps/s, hip pitch +-6 deg, knee lift 12 deg, ankle pitch "
                              "keeping the sole parallel, hip/ankle roll +-4 deg, hip yaw pitch "
                              "+-2 deg; suspended robot";
  const std::string scheme =
      "explicit Euler, " + std::to_string(result.discretisation.substeps) + " sub-step(s) per 10 ms, "
      "skip/shift d = " + std::to_string(d) + " samples, velocity limit " +
      std::string(rm::VelocityLimitName(result.discretisation.velocity_limit));

  // Identification data and fitted parameters.
  {
    std::ostringstream csv;
    rm::WriteStepResponses(csv, result.steps, ContextLines(context));
    WriteFileAtomically((out / "steps.csv").string(), csv.str());
    rm::Pt2ParameterSet set = rm::FromLegPt2Parameters(result.parameters, result.discretisation);
    std::map<std::string, std::vector<std::string>> comments;
    for (const rm::Pt2Fit& f : result.fits) {
      comments[f.joint].push_back(std::to_string(f.num_responses) + " step responses, rms residual " +
                                  Format("%.4g", f.rms_residual_rad / kRadPerDeg) + " deg");
      for (const std::string& w : f.warnings) comments[f.joint].push_back("warning: " + w);
    }
    std::vector<std::string> lines = ContextLines(context);
    lines.push_back("model: " + scheme + " (use the prediction with d = " + std::to_string(d) +
                    " in-flight cycles)");
    std::ostringstream toml;
    rm::WritePt2Toml(toml, set, lines, comments);
    WriteFileAtomically((out / "pt2_fitted.toml").string(), toml.str());
  }
  const std::string table1 = hn::Table1Markdown(result);
  const std::string table2 = hn::Table2Markdown(result);
  const std::string fit_table = hn::FitTableMarkdown(result);
  const std::string scheme_table = hn::SchemeTableMarkdown(result);
  WriteFileAtomically((out / "table1.md").string(), table1);
  WriteFileAtomically((out / "table2.md").string(), table2);
  WriteFileAtomically((out / "fit.md").string(), fit_table);
  WriteFileAtomically((out / "schemes.md").string(), scheme_table);

  // Fig. 2a: the steps of one joint, relative to the rest, with the fitted model.
  json figures;
  {
    plotting::Figure f;
    const std::string& name = result.fits[figure_joint].joint;
    f.title = "Fig. 2a: " + name + " step responses (robot " + std::to_string(o.fit_robot) +
              ") and the fitted PT2 model";
    f.x_label = "time since the step command [s]";
    f.y_label = "angle relative to the rest [deg]";
    f.x_column = "t_s";
    f.y_column = "angle_deg";
    f.legend = "outside right top";
    f.width_px = 1100;
    // Filled first and added last: AddLine may move the series held by reference.
    plotting::Series steps, measured, model_series;
    steps.label = "step (command)";
    steps.color = "#1f4fd0";
    measured.label = "measured";
    measured.color = "#d62728";
    model_series.label = "model (shifted by d)";
    model_series.color = "#2ca02c";
    model_series.dashed = true;
    const double nan = std::nan("");
    rm::MotorIdentificationOptions fo;
    fo.discretisation = result.discretisation;
    fo.skip_samples = d;
    int index = 0;
    for (const rm::StepResponse& r : result.steps) {
      if (r.joint != name) continue;
      const double rest = r.measured_rad.front();
      const double fitted_rest = result.fits[figure_joint].rest_rad.at(index++);
      if (r.step_id % 2 != 0) continue;  // the steps away from the rest pose
      for (size_t k = 0; k < r.t_s.size(); ++k) {
        steps.x.push_back(r.t_s[k]);
        steps.y.push_back((r.command_rad[k] - rest) / kRadPerDeg);
        measured.x.push_back(r.t_s[k]);
        measured.y.push_back((r.measured_rad[k] - rest) / kRadPerDeg);
      }
      const std::vector<double> m = rm::Pt2ModelResponse(result.parameters.joints[figure_joint], r, fo, fitted_rest);
      for (size_t i = 0; i < m.size(); ++i) {
        model_series.x.push_back(r.t_s[i + d]);
        model_series.y.push_back((m[i] - rest) / kRadPerDeg);
      }
      for (auto* s : {&steps, &measured, &model_series}) {
        s->x.push_back(nan);
        s->y.push_back(nan);
      }
    }
    f.series = {std::move(steps), std::move(measured), std::move(model_series)};
    figures["fig2a"] = WriteFigureFiles(f, out / ("fig2a_step_fit_" + name), log);
  }
  // Fig. 2b: prediction and measurement (shifted by d) of one joint while "walking".
  {
    plotting::Figure f;
    const hn::RobotEvaluation& ev = result.robots.front();
    const rm::StepResponse& rec = ev.recordings[walk_joint];
    f.title = "Fig. 2b: " + rec.joint + " during the walking-like motion (robot " +
              std::to_string(ev.robot) + "), 1.0 .. 3.0 s";
    f.x_label = "time [s]";
    f.y_label = "angle [deg]";
    f.x_column = "t_s";
    f.y_column = "angle_deg";
    f.legend = "outside right top";
    f.width_px = 1100;
    std::vector<double> m;
    hn::EvaluatePt2Tracking(result.parameters.joints[walk_joint], result.discretisation, rec, d, &m);
    plotting::Series cmd, meas, pred;
    cmd.label = "command";
    cmd.color = "#1f4fd0";
    meas.label = "measured, shifted by d";
    meas.color = "#d62728";
    pred.label = "model";
    pred.color = "#2ca02c";
    pred.dashed = true;
    for (size_t i = 0; i < m.size(); ++i) {
      const double t = rec.t_s[i];
      if (t < 1.0 || t > 3.0) continue;
      cmd.x.push_back(t);
      cmd.y.push_back(rec.command_rad[i] / kRadPerDeg);
      meas.x.push_back(t);
      meas.y.push_back(rec.measured_rad[i + d] / kRadPerDeg);
      pred.x.push_back(t);
      pred.y.push_back(m[i] / kRadPerDeg);
    }
    f.series = {std::move(cmd), std::move(meas), std::move(pred)};
    figures["fig2b"] = WriteFigureFiles(f, out / ("fig2b_walk_" + rec.joint), log);
  }
  // The walking runs of every robot: command, measured, model (one CSV).
  {
    std::ostringstream csv;
    csv << CsvComment(context) << "# model: " << scheme << "; model_rad(t) is aligned with measured_rad(t + d dt)\n"
        << "robot,joint,t_s,command_rad,measured_rad,model_rad\n";
    for (const hn::RobotEvaluation& ev : result.robots) {
      for (int j = 0; j < rm::kNumLegJoints; ++j) {
        std::vector<double> m;
        const rm::StepResponse& rec = ev.recordings[j];
        hn::EvaluatePt2Tracking(result.parameters.joints[j], result.discretisation, rec, d, &m);
        for (size_t k = 0; k < rec.t_s.size(); ++k) {
          csv << ev.robot << "," << rec.joint << "," << Format("%.2f", rec.t_s[k]) << ","
              << Format("%.9g", rec.command_rad[k]) << "," << Format("%.9g", rec.measured_rad[k]) << ",";
          if (k < m.size()) csv << Format("%.9g", m[k]);
          csv << "\n";
        }
      }
    }
    WriteFileAtomically((out / "walk_runs.csv").string(), csv.str());
  }

  // The JSON document.
  MotorStudyReport report;
  json& doc = report.document;
  doc["context"] = context;
  doc["model"] = {{"substeps", result.discretisation.substeps},
                  {"period_s", result.discretisation.period_s},
                  {"velocity_limit", rm::VelocityLimitName(result.discretisation.velocity_limit)},
                  {"shift_samples", d}};
  json schemes = json::array();
  for (size_t c = 0; c < result.schemes.size(); ++c) {
    const hn::Pt2SchemeResult& s = result.schemes[c];
    schemes.push_back({{"substeps", s.scheme.substeps},
                       {"skip_samples", s.scheme.skip_samples},
                       {"step_fit_rms_deg", s.rms_residual_rad / kRadPerDeg},
                       {"walk_fit_robot", TrackingJson(s.walk_fit_robot)},
                       {"chosen", static_cast<int>(c) == result.chosen_scheme},
                       {"fit_time_s", s.fit_time_s}});
  }
  doc["schemes"] = schemes;
  json fits = json::array();
  for (const rm::Pt2Fit& f : result.fits) {
    fits.push_back({{"joint", f.joint},
                    {"num_responses", f.num_responses},
                    {"time_constant_s", f.parameters.time_constant_s},
                    {"time_constant_s_sd", Number(f.standard_error.time_constant_s)},
                    {"damping", f.parameters.damping},
                    {"damping_sd", Number(f.standard_error.damping)},
                    {"max_velocity_rad_s", f.parameters.max_velocity_rad_s},
                    {"max_velocity_rad_s_sd", Number(f.standard_error.max_velocity_rad_s)},
                    {"rms_residual_deg", f.rms_residual_rad / kRadPerDeg},
                    {"velocity_limit_active", f.velocity_limit_active},
                    {"warnings", f.warnings}});
  }
  doc["fits"] = fits;
  json table1_rows = json::array();
  const hn::RobotEvaluation& original = result.robots.front();
  for (const hn::TrackingError& t : original.joints) {
    json row = TrackingJson(t);
    row["paper_mean_abs_error_deg"] = nullptr;
    row["paper_variance_deg2"] = nullptr;
    for (const hn::PaperJointError& p : hn::kPaperTable1) {
      if (p.joint == t.joint) {
        row["paper_mean_abs_error_deg"] = p.mean_abs_error_deg;
        row["paper_variance_deg2"] = p.variance_deg2;
      }
    }
    table1_rows.push_back(row);
  }
  json all = TrackingJson(original.pooled);
  all["paper_mean_abs_error_deg"] = hn::kPaperAllJointsMeanAbsErrorDeg;
  all["paper_variance_deg2"] = hn::kPaperAllJointsVarianceDeg2;
  doc["table1"] = {{"robot", original.robot}, {"joints", table1_rows}, {"all_leg_motors", all}};
  json table2_rows = json::array();
  for (size_t i = 0; i < result.robots.size(); ++i) {
    const hn::RobotEvaluation& ev = result.robots[i];
    json row = {{"name", i == 0 ? std::string("Original") : "NAO " + std::to_string(i)},
                {"robot", ev.robot},
                {"worn_motors", ev.worn_motors},
                {"all_leg_motors", TrackingJson(ev.pooled)},
                {"unworn_motors", TrackingJson(ev.pooled_unworn)},
                {"own_delay", TrackingJson(ev.pooled_own_delay)},
                {"joints", json::array()}};
    for (const hn::TrackingError& t : ev.joints) row["joints"].push_back(TrackingJson(t));
    row["paper_mean_abs_error_deg"] = i < hn::kPaperTable2.size() ? json(hn::kPaperTable2[i].mean_abs_error_deg) : json(nullptr);
    row["paper_variance_deg2"] = i < hn::kPaperTable2.size() ? json(hn::kPaperTable2[i].variance_deg2) : json(nullptr);
    table2_rows.push_back(row);
  }
  doc["table2"] = table2_rows;
  doc["figures"] = figures;
  doc["timing_s"] = {{"record_steps", result.record_time_s},
                     {"fit", result.fit_time_s},
                     {"walking_runs", result.walk_time_s},
                     {"total", wall_s}};
  WriteFileAtomically((out / "evaluation.json").string(), doc.dump(2) + "\n");

  std::ostringstream md;
  md << "Fitted on robot " << o.fit_robot << " from " << result.steps.size()
     << " step responses (heights " << o.heights_deg << " deg, both signs, away and back; "
     << "suspended robot); model: " << scheme << ".\n\n"
     << "Scheme candidates (chosen: lowest step-fit rms):\n\n" << scheme_table
     << "\nFitted parameters:\n\n" << fit_table
     << "\nTable 1: error of the model on the 5 s walking-like motion, robot " << o.fit_robot
     << ", measured angles shifted by d = " << d << " samples:\n\n" << table1
     << "\nTable 2: the same parameters on other robots:\n\n" << table2;
  WriteFileAtomically((out / "evaluation.md").string(), md.str());
  report.text =
      StringPrintf("kickbench motor evaluate -> %s (%.1f s: steps %.1f, fits %.1f, walking runs %.1f)\n",
                   o.out.c_str(), wall_s, result.record_time_s, result.fit_time_s, result.walk_time_s) +
      md.str();
  return report;
}

}  // namespace kickbench::engine
