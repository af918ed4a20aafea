#include "engine/gate.h"

#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "engine/condition.h"
#include "engine/files.h"
#include "engine/runner.h"
#include "plotting/figure.h"
#include "robot_model/toml_reader.h"
#include "stats/proportion_tests.h"
#include "text/echo.h"

namespace kickbench::engine {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;
using stats::Verdict;

constexpr const char* kManifest = "manifest.json";

GateMargins ReadMargins(const robot_model::TomlTableReader& t, GateMargins m) {
  if (t.Has("distance_fraction")) m.distance_fraction = t.NumberInRange("distance_fraction", 1e-6, 1.0);
  if (t.Has("angle_deg")) m.angle_deg = t.NumberInRange("angle_deg", 1e-6, 90.0);
  if (t.Has("fall_rate")) m.fall_rate = t.NumberInRange("fall_rate", 1e-6, 1.0);
  return m;
}

// Distance (m) and unsigned angle (deg) of each kick, from its start and rest (kick along +x).
void KickMetrics(const KickSample& s, int n, Eigen::VectorXd* distance, Eigen::VectorXd* angle) {
  distance->resize(n);
  angle->resize(n);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d d = (s.rest.row(i) - s.start.row(i)).transpose();
    (*distance)[i] = d.norm();
    (*angle)[i] = std::abs(std::atan2(d.y(), d.x())) * 180.0 / M_PI;
  }
}

KickSample FromOutcomes(const std::string& name, const std::vector<harness::TrialOutcome>& outcomes) {
  KickSample s;
  s.name = name;
  const int n = static_cast<int>(outcomes.size());
  s.start.resize(n, 2);
  s.rest.resize(n, 2);
  for (int i = 0; i < n; ++i) {
    s.start.row(i) = outcomes[i].p_WBallStart.transpose();
    s.rest.row(i) = outcomes[i].p_WBallRest.transpose();
    s.fell.push_back(outcomes[i].fell ? 1 : 0);
    s.keys.push_back(std::to_string(outcomes[i].seed));
  }
  return s;
}

json LookJson(const stats::NonInferiorityLook& l) {
  return {{"difference", l.difference.estimate},
          {"standard_error", l.difference.standard_error},
          {"margin", l.margin},
          {"pass_bound", l.pass_bound},
          {"fail_bound", l.fail_bound},
          {"pass_level", l.pass_level},
          {"fail_level", l.fail_level},
          {"verdict", stats::VerdictName(l.verdict)}};
}

// One look at one condition: the first n_b kicks of the baseline and the first n_c of the
// candidate (paired: n_b = n_c, kick i with kick i).
json DecideCondition(const KickSample& baseline, int n_b, const KickSample& candidate, int n_c, double baseline_mean,
                     const GateMargins& m, stats::Design design, int looks, double alpha) {
  std::vector<stats::GateMetric> metrics(2);
  KickMetrics(baseline, n_b, &metrics[0].baseline, &metrics[1].baseline);
  KickMetrics(candidate, n_c, &metrics[0].candidate, &metrics[1].candidate);
  metrics[0].better = stats::Better::kHigher;
  metrics[0].margin = m.distance_fraction * baseline_mean;
  metrics[1].better = stats::Better::kLower;
  metrics[1].margin = m.angle_deg;
  std::vector<stats::NonInferiorityLook> details;
  Verdict v = stats::DecideLook(metrics, design, looks, alpha, &details, /*other_fail_tests=*/1);
  // Falls: FAIL when the rate's increase beyond the margin is shown (one-sided at the fail level).
  const double confidence = 1 - 2 * stats::FailLevel(2, looks, alpha, 1);
  int fb = 0, fc = 0;
  for (int i = 0; i < n_b; ++i) fb += baseline.fell[i];
  for (int i = 0; i < n_c; ++i) fc += candidate.fell[i];
  stats::DifferenceInterval falls;
  if (design == stats::Design::kPaired) {
    int both = 0, only_b = 0, only_c = 0;
    for (int i = 0; i < n_b; ++i) {
      both += baseline.fell[i] && candidate.fell[i];
      only_c += candidate.fell[i] && !baseline.fell[i];
      only_b += baseline.fell[i] && !candidate.fell[i];
    }
    falls = stats::NewcombeDifferencePaired(both, only_c, only_b, n_b - both - only_b - only_c, confidence);
  } else {
    falls = stats::NewcombeDifferenceUnpaired(fc, n_c, fb, n_b, confidence);
  }
  const bool falls_fail = falls.lower > m.fall_rate;
  if (falls_fail) v = Verdict::kFail;
  return {{"kicks", n_c},
          {"baseline_kicks", n_b},
          {"baseline_mean_distance_m", metrics[0].baseline.mean()},
          {"candidate_mean_distance_m", metrics[0].candidate.mean()},
          {"distance_m", LookJson(details[0])},
          {"abs_angle_deg", LookJson(details[1])},
          {"falls",
           {{"baseline", fb},
            {"candidate", fc},
            {"rate_difference", falls.estimate},
            {"lower_bound", falls.lower},
            {"upper_bound", falls.upper},
            {"margin", m.fall_rate},
            {"verdict", falls_fail ? "FAIL" : "not shown worse"}}},
          {"verdict", stats::VerdictName(v)}};
}

// A condition's margins as gate.json records them.
json MarginsJson(const GateMargins& m, double baseline_mean) {
  return {{"distance_m", m.distance_fraction * baseline_mean},
          {"distance_fraction", m.distance_fraction},
          {"angle_deg", m.angle_deg},
          {"fall_rate", m.fall_rate}};
}

Verdict ParseVerdict(const std::string& s) {
  return s == "PASS" ? Verdict::kPass : (s == "FAIL" ? Verdict::kFail : Verdict::kInconclusive);
}

std::string BinaryHash() { return ContentHash(ReadFileOrThrow("/proc/self/exe", "the running binary")); }

// A gate suite's condition as the candidate runs it: with the --engine assignments.
KickCondition CandidateCondition(const KickCondition& released, const std::vector<std::string>& engine) {
  KickCondition c = released;
  for (const std::string& a : engine) SetEngineParam("--engine", a, &c.engine);
  return c;
}

class GateTrials : public TrialSource {
 public:
  GateTrials(const GateSpec& gate, const robot_model::RobotModel& model, const std::string& robot_sidecar,
             const std::vector<std::string>& engine)
      : gate_(gate), model_(model), robot_sidecar_(robot_sidecar), engine_(engine) {}
  std::string Fingerprint() const override {
    std::string engine;
    for (const std::string& a : engine_) engine += a + '\n';
    return json{{"gate_hash", gate_.hash}, {"manifest", SuiteManifest(gate_.suite, robot_sidecar_)}, {"engine", engine}}
        .dump();
  }
  void Prepare() override {
    setup_ = std::make_unique<KickSetup>(model_);
    for (const SuiteCondition& sc : gate_.suite.conditions) {
      const KickCondition c = CandidateCondition(sc.condition, engine_);
      conditions_.emplace(c.name, std::make_pair(c, setup_->Factory(c)));
    }
  }
  TrialRecipe Trial(const std::string& condition, int index) const override {
    const auto it = conditions_.find(condition);
    if (it == conditions_.end()) {
      throw std::invalid_argument("gate " + gate_.path + ": expected a condition of its suite, got " + text::Quote(condition));
    }
    return {&model_, setup_->Spec(it->second.first, gate_.suite.seed, index), it->second.second};
  }

 private:
  const GateSpec gate_;
  const robot_model::RobotModel model_;
  const std::string robot_sidecar_;
  const std::vector<std::string> engine_;
  std::unique_ptr<KickSetup> setup_;
  std::map<std::string, std::pair<KickCondition, harness::ControllerFactory>> conditions_;
};

}  // namespace

std::unique_ptr<TrialSource> GateTrialSource(const GateSpec& gate, const robot_model::RobotModel& model,
                                             const std::string& robot_sidecar, const std::vector<std::string>& engine) {
  return std::make_unique<GateTrials>(gate, model, robot_sidecar, engine);
}

GateSpec LoadGate(const std::string& path) {
  const std::string text = ReadFileOrThrow(path, "gate file");
  const toml::table table = robot_model::ParseTomlText(text, path);
  const robot_model::TomlTableReader root(path, table);
  root.RejectUnknown({"gate", "margins"});
  GateSpec g;
  g.path = path;
  g.hash = ContentHash(text);
  const robot_model::TomlTableReader gate = root.Table("gate");
  gate.RejectUnknown({"suite", "stages", "alpha"});
  const std::string suite = gate.String("suite");
  const fs::path suite_path = fs::path(suite).is_absolute() ? fs::path(suite) : fs::path(path).parent_path() / suite;
  g.suite = LoadSuite(suite_path.string());
  if (gate.Has("stages")) {
    const toml::array* stages = gate.Node("stages").as_array();
    if (stages == nullptr || stages->empty()) gate.Fail("stages", "an array of increasing kick counts, e.g. [30, 60, 120]");
    g.stages.clear();
    for (const toml::node& s : *stages) {
      const auto v = s.value<int64_t>();
      if (!v || *v < 4 || *v > 100000 || (!g.stages.empty() && *v <= g.stages.back())) {
        gate.Fail("stages", "increasing whole numbers in [4, 100000]");
      }
      g.stages.push_back(static_cast<int>(*v));
    }
  }
  if (gate.Has("alpha")) g.alpha = gate.NumberInRange("alpha", 1e-6, 0.5);
  if (g.suite.mirror_symmetric_robot) {
    throw std::invalid_argument(suite_path.string() + ": a gate suite runs on the robot as it is (no mirror_symmetric_robot)");
  }
  for (const SuiteCondition& sc : g.suite.conditions) {
    if (!sc.condition.robot_sidecar.empty()) {
      throw std::invalid_argument(suite_path.string() + ": condition '" + sc.condition.name +
                                  "': a gate condition runs on the gate's robot (no robot key)");
    }
    g.margins[sc.condition.name] = g.defaults;
  }
  if (root.Has("margins")) {
    const robot_model::TomlTableReader m = root.Table("margins");
    g.defaults = ReadMargins(m, g.defaults);
    for (auto& [name, margins] : g.margins) {
      margins = g.defaults;
      if (!m.Has(name)) continue;
      const robot_model::TomlTableReader own = m.Table(name);
      own.RejectUnknown({"distance_fraction", "angle_deg", "fall_rate"});
      margins = ReadMargins(own, g.defaults);
    }
    m.RejectUnknown();  // a table for a condition the suite does not have, or an unknown key
  }
  return g;
}

nlohmann::json WriteBaseline(const GateSpec& gate, const robot_model::RobotModel& model, const std::string& dir,
                   const Executor& executor, std::ostream* log) {
  const KickSetup setup(model);
  const int n = gate.stages.back();
  const fs::path staging = dir + ".partial";
  fs::remove_all(staging);
  fs::create_directories(staging);
  json conditions = json::array();
  for (const SuiteCondition& sc : gate.suite.conditions) {
    const KickCondition& c = sc.condition;
    if (log) *log << "baseline: " << c.name << ", " << n << " kicks\n" << std::flush;
    const auto outcomes = executor.Run(model, setup.Specs(c, gate.suite.seed, n), setup.Factory(c));
    WriteFileAtomically((staging / c.name / "trials.csv").string(), harness::TrialsCsv(outcomes));
    conditions.push_back(c.name);
  }
  json manifest = {{"gate", gate.path},
                   {"gate_hash", gate.hash},
                   {"suite", gate.suite.path},
                   {"suite_hash", gate.suite.hash},
                   {"suite_seed", gate.suite.seed},
                   {"kicks", n},
                   {"conditions", conditions},
                   {"code_version", CodeVersion()},
                   {"build_type", BuildType()},
                   {"binary_hash", BinaryHash()},
                   {"context", ContextBlock(0, gate.suite.seed)}};
  WriteFileAtomically((staging / kManifest).string(), manifest.dump(2) + "\n");
  // Into place: the old baseline aside, the new one in, the old one removed.
  const fs::path old = dir + ".old";
  fs::remove_all(old);
  if (fs::exists(dir)) fs::rename(dir, old);
  fs::rename(staging, dir);
  fs::remove_all(old);
  return manifest;
}

nlohmann::json RunGate(const GateSpec& gate, const std::string& baseline_dir, const robot_model::RobotModel& model,
             const GateOptions& options, const Executor& executor, std::ostream* log) {
  const fs::path base(baseline_dir);
  const std::string manifest_path = (base / kManifest).string();
  if (!fs::is_regular_file(manifest_path)) {
    throw std::invalid_argument("baseline " + baseline_dir + ": expected a baseline directory with " + kManifest +
                                " (write one with --update-baseline), found none");
  }
  json manifest;
  try {
    manifest = json::parse(ReadFileOrThrow(manifest_path, "baseline manifest"));
  } catch (const json::exception& e) {
    throw std::invalid_argument(manifest_path + ": expected a JSON baseline manifest, got: " + e.what());
  }
  const auto field = [&](const char* key) {
    if (!manifest.contains(key)) throw std::invalid_argument(manifest_path + ": missing key '" + key + "'");
    return manifest[key];
  };
  if (field("suite_hash").get<std::string>() != gate.suite.hash) {
    throw std::invalid_argument("baseline " + baseline_dir + " is of another suite (" + field("suite").get<std::string>() +
                                ", hash " + field("suite_hash").get<std::string>() + "; the gate's " + gate.suite.path +
                                " has hash " + gate.suite.hash + "): update the baseline with --update-baseline");
  }
  int max_trials = options.max_trials > 0 ? options.max_trials : gate.stages.back();
  std::vector<int> stages;
  for (int s : gate.stages) {
    if (s <= max_trials) stages.push_back(s);
  }
  if (stages.empty()) {
    throw std::invalid_argument("option --max-trials: expected at least the first stage, " +
                                std::to_string(gate.stages.front()) + ", got " + std::to_string(max_trials));
  }
  if (field("kicks").get<int>() < stages.back()) {
    throw std::invalid_argument("baseline " + baseline_dir + " holds " + std::to_string(field("kicks").get<int>()) +
                                " kicks per condition, the gate's stages need " + std::to_string(stages.back()));
  }
  const KickSetup setup(model);
  const int looks = static_cast<int>(stages.size());
  json conditions = json::array();
  Verdict overall = Verdict::kPass;
  for (const SuiteCondition& sc : gate.suite.conditions) {
    const KickCondition c = CandidateCondition(sc.condition, options.engine);
    const KickSample baseline = ReadKickSample((base / c.name).string());
    const GateMargins& m = gate.margins.at(c.name);
    Eigen::VectorXd all_distance, all_angle;
    KickMetrics(baseline, baseline.n(), &all_distance, &all_angle);
    const double baseline_mean = all_distance.mean();
    std::vector<harness::TrialOutcome> outcomes;
    json looks_json = json::array();
    Verdict v = Verdict::kInconclusive;
    for (int n : stages) {
      if (log) *log << "gate: " << c.name << ", kicks " << outcomes.size() << " -> " << n << "\n" << std::flush;
      std::vector<harness::TrialSpec> specs;
      for (int i = static_cast<int>(outcomes.size()); i < n; ++i) specs.push_back(setup.Spec(c, gate.suite.seed, i));
      for (harness::TrialOutcome& o : executor.Run(model, specs, setup.Factory(c))) outcomes.push_back(o);
      const KickSample candidate = FromOutcomes(c.name, outcomes);
      for (int i = 0; i < n; ++i) {
        if (baseline.keys.empty() || baseline.keys[i] != candidate.keys[i]) {
          throw std::invalid_argument("baseline " + baseline_dir + ": condition '" + c.name + "' trial " +
                                      std::to_string(i) + " has another seed than the candidate's: a foreign baseline");
        }
      }
      const json look = DecideCondition(baseline, n, candidate, n, baseline_mean, m, stats::Design::kPaired, looks,
                                        gate.alpha);
      looks_json.push_back(look);
      v = ParseVerdict(look["verdict"].get<std::string>());
      if (v != Verdict::kInconclusive) break;
    }
    Eigen::VectorXd bd, ba, cd, ca;
    const KickSample candidate = FromOutcomes(c.name, outcomes);
    KickMetrics(baseline, candidate.n(), &bd, &ba);
    KickMetrics(candidate, candidate.n(), &cd, &ca);
    const Eigen::VectorXd diff = cd - bd;
    conditions.push_back({{"condition", c.name},
                          {"margins", MarginsJson(m, baseline_mean)},
                          {"looks", looks_json},
                          {"distance_differences_m", std::vector<double>(diff.data(), diff.data() + diff.size())},
                          {"verdict", stats::VerdictName(v)}});
    if (v == Verdict::kFail) {
      overall = Verdict::kFail;
    } else if (v == Verdict::kInconclusive && overall == Verdict::kPass) {
      overall = Verdict::kInconclusive;
    }
  }
  return json{{"context", ContextBlock(0, gate.suite.seed)},
          {"gate", gate.path},
          {"gate_hash", gate.hash},
          {"suite", gate.suite.path},
          {"design", "paired"},
          {"alpha", gate.alpha},
          {"stages", stages},
          {"baseline",
           {{"dir", baseline_dir},
            {"code_version", field("code_version")},
            {"binary_hash", field("binary_hash")},
            {"kicks", field("kicks")}}},
          {"candidate", {{"code_version", CodeVersion()}, {"binary_hash", BinaryHash()}, {"engine", options.engine}}},
          {"conditions", conditions},
          {"verdict", stats::VerdictName(overall)}};
}

nlohmann::json GateMeasured(const KickSample& released, const KickSample& candidate, const GateMargins& margins, double alpha) {
  Eigen::VectorXd distance, angle;
  KickMetrics(released, released.n(), &distance, &angle);
  const json look = DecideCondition(released, released.n(), candidate, candidate.n(), distance.mean(), margins,
                                    stats::Design::kIndependent, 1, alpha);
  const std::string verdict = look["verdict"].get<std::string>();
  return json{{"context", ContextBlock(0, 0)},
              {"design", "Welch (independent)"},
              {"alpha", alpha},
              {"baseline", {{"csv", released.source}}},
              {"candidate", {{"csv", candidate.source}}},
              {"conditions",
               json::array({{{"condition", "measured"},
                             {"margins", MarginsJson(margins, distance.mean())},
                             {"looks", json::array({look})},
                             {"verdict", verdict}}})},
              {"verdict", verdict}};
}

stats::Verdict GateVerdict(const nlohmann::json& gate) { return ParseVerdict(gate["verdict"].get<std::string>()); }

int GateExitStatus(stats::Verdict verdict) {
  return verdict == Verdict::kPass ? 0 : (verdict == Verdict::kFail ? 1 : 3);
}

std::string GateMarkdown(const nlohmann::json& g) {
  std::ostringstream md;
  md << "| condition | kicks | baseline mean | candidate mean | distance difference (bound) | margin | "
        "angle difference (bound) | falls | verdict |\n|---|---:|---:|---:|---|---:|---|---|---|\n";
  for (const auto& c : g["conditions"]) {
    const auto& l = c["looks"].back();
    md << "| `" << c["condition"].get<std::string>() << "` | " << l["kicks"].get<int>() << " | "
       << Format("%.3f m", l["baseline_mean_distance_m"].get<double>()) << " | "
       << Format("%.3f m", l["candidate_mean_distance_m"].get<double>()) << " | "
       << Format("%+.3f", l["distance_m"]["difference"].get<double>()) << " (L "
       << Format("%+.3f", l["distance_m"]["pass_bound"].get<double>()) << ", U "
       << Format("%+.3f", l["distance_m"]["fail_bound"].get<double>()) << ") | "
       << Format("%.3f m", c["margins"]["distance_m"].get<double>()) << " | "
       << Format("%+.2f", l["abs_angle_deg"]["difference"].get<double>()) << " deg (U "
       << Format("%+.2f", l["abs_angle_deg"]["pass_bound"].get<double>()) << ", margin "
       << Format("%g", c["margins"]["angle_deg"].get<double>()) << ") | " << l["falls"]["baseline"].get<int>()
       << " -> " << l["falls"]["candidate"].get<int>() << " | **" << c["verdict"].get<std::string>() << "** |\n";
  }
  md << "\nOverall: **" << g["verdict"].get<std::string>() << "** (paired by trial seed unless stated: "
     << g["design"].get<std::string>() << "; alpha " << Format("%g", g["alpha"].get<double>())
     << " spent equally over the looks; L and U: the one-sided bounds at each look's level)\n";
  return md.str();
}

void WriteGateFigure(const nlohmann::json& g, const std::string& dir) {
  plotting::Figure f;
  f.title = "candidate - baseline distance per paired kick, and minus the margin (dashed)";
  f.x_label = "trial";
  f.y_label = "distance difference [m]";
  f.x_column = "trial";
  f.y_column = "difference_m";
  for (const auto& c : g["conditions"]) {
    if (!c.contains("distance_differences_m")) continue;
    const std::vector<double> d = c["distance_differences_m"].get<std::vector<double>>();
    std::vector<double> x(d.size());
    for (size_t i = 0; i < d.size(); ++i) x[i] = static_cast<double>(i);
    f.AddScatter(c["condition"].get<std::string>(), x, d);
    const double m = c["margins"]["distance_m"].get<double>();
    f.AddLine("", {0.0, static_cast<double>(d.size())}, {-m, -m}).dashed = true;
  }
  plotting::WriteFigure(f, fs::path(dir) / "gate_differences");
}

}  // namespace kickbench::engine
