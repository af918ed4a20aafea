#include "engine/runner.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>

#include "engine/condition.h"
#include "engine/effects_file.h"
#include "engine/files.h"
#include "engine/report.h"
#include "engine/results.h"
#include "engine/trace.h"
#include "kickstack/keyframe_kick.h"
#include "robot_model/mirror.h"
#include "stats/csv_table.h"
#include "text/echo.h"

namespace kickbench::engine {
namespace {

namespace fs = std::filesystem;

constexpr const char* kDoneMarker = ".complete";
constexpr const char* kManifest = "manifest.json";

std::string ReadFile(const fs::path& path) { return ReadFileOrThrow(path.string(), "result file"); }

}  // namespace

nlohmann::json ConditionsManifest(const std::vector<const KickCondition*>& conditions, const std::string& robot_sidecar) {
  std::string data;  // every data file's name and bytes, in order
  std::vector<fs::path> dirs = {fs::path(robot_sidecar).parent_path(), kickstack::DefaultKeyframeKickPath().parent_path()};
  std::vector<fs::path> variant_files;
  for (const KickCondition* c : conditions) {
    if (!c->robot_sidecar.empty()) dirs.push_back(fs::path(c->robot_sidecar).parent_path());
    if (!c->keyframe_file.empty()) variant_files.push_back(c->keyframe_file);
    if (!c->kick_file.empty()) variant_files.push_back(c->kick_file);  // a .kmc kick's file
    if (!c->demonstration_file.empty()) variant_files.push_back(c->demonstration_file);
    if (!c->motor_model_file.empty()) variant_files.push_back(c->motor_model_file);
    if (!c->effects_file.empty()) variant_files.push_back(c->effects_file);
  }
  std::sort(dirs.begin() + 2, dirs.end());
  dirs.erase(std::unique(dirs.begin() + 2, dirs.end()), dirs.end());
  for (const fs::path& dir : dirs) {
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(dir)) {
      if (e.is_regular_file()) files.push_back(e.path());
    }
    std::sort(files.begin(), files.end());
    for (const fs::path& f : files) data += f.filename().string() + '\0' + ReadFile(f);
  }
  for (const fs::path& f : variant_files) data += f.string() + '\0' + ReadFile(f);
  // The plant-effect overlays, by condition (their files' bytes are in data_hash too).
  nlohmann::json effects = nlohmann::json::object();
  for (const KickCondition* c : conditions) {
    if (c->effects_file.empty()) continue;
    effects[c->name] = {{"file", c->effects_file}, {"effects", EffectsJson(c->effects)}};
  }
  nlohmann::json manifest = {{"binary_hash", ContentHash(ReadFile("/proc/self/exe"))},
                             {"data_hash", ContentHash(data)},
                             {"robot", robot_sidecar}};
  if (!effects.empty()) manifest["effects"] = effects;
  return manifest;
}

nlohmann::json SuiteManifest(const Suite& suite, const std::string& robot_sidecar) {
  std::vector<const KickCondition*> conditions;
  for (const SuiteCondition& c : suite.conditions) conditions.push_back(&c.condition);
  nlohmann::json manifest = ConditionsManifest(conditions, robot_sidecar);
  manifest["suite_hash"] = suite.hash;
  return manifest;
}

SuiteSetups::SuiteSetups(const Suite& suite, const robot_model::RobotModel& model)
    : base_(suite.mirror_symmetric_robot ? &symmetric_.emplace(robot_model::MirrorSymmetricModel(model)) : &model) {
  setups_[base_] = std::make_unique<KickSetup>(*base_);
  for (const SuiteCondition& sc : suite.conditions) {
    const KickCondition& c = sc.condition;
    if (!c.robot_sidecar.empty() && !robots_.count(c.robot_sidecar)) {
      robot_model::RobotModel loaded = robot_model::LoadRobotModel(c.robot_sidecar);
      robots_[c.robot_sidecar] = std::make_unique<robot_model::RobotModel>(
          suite.mirror_symmetric_robot ? robot_model::MirrorSymmetricModel(loaded) : loaded);
      setups_[robots_[c.robot_sidecar].get()] = std::make_unique<KickSetup>(*robots_[c.robot_sidecar]);
    }
    setup(c).Resources(c);      // loads the key-frame file, builds the engine
    if (c.kick == kickstack::KickType::kKmc) setup(c).KmcResources(c);  // the .kmc kick's
    ConditionWorld(c, this->model(c));  // the effects' joints exist in the model
  }
}

const robot_model::RobotModel& SuiteSetups::model(const KickCondition& c) const {
  return c.robot_sidecar.empty() ? *base_ : *robots_.at(c.robot_sidecar);
}

const KickSetup& SuiteSetups::setup(const KickCondition& c) const { return *setups_.at(&model(c)); }

namespace {

// The trials of a suite's conditions on the robots the suite asks for (SuiteSetups: the
// mirror-symmetric copy, a condition's own robot), optionally with extra effects after each
// condition's own and another seed (replay kicks, synth kicks).
class SuiteTrials : public TrialSource {
 public:
  SuiteTrials(const Suite& suite, const robot_model::RobotModel& model, std::string fingerprint,
              harness::EffectList extra, std::string extra_source, uint64_t seed)
      : suite_(suite), model_(model), fingerprint_(std::move(fingerprint)), extra_(std::move(extra)),
        extra_source_(std::move(extra_source)), seed_(seed) {}
  std::string Fingerprint() const override { return fingerprint_; }
  void Prepare() override {
    setups_ = std::make_unique<SuiteSetups>(suite_, model_);
    conditions_.clear();
    for (const SuiteCondition& sc : suite_.conditions) {
      conditions_.push_back(WithExtraEffects(sc.condition, extra_, extra_source_));
    }
    for (const KickCondition& c : conditions_) factories_[c.name] = {&c, setups_->setup(c).Factory(c)};
  }
  TrialRecipe Trial(const std::string& condition, int index) const override {
    const auto it = factories_.find(condition);
    if (it == factories_.end()) {
      throw std::invalid_argument("suite " + suite_.path + ": expected a condition of the suite, got " + text::Quote(condition));
    }
    const KickCondition& c = *it->second.first;
    return {&setups_->model(c), setups_->setup(c).Spec(c, seed_, index), it->second.second};
  }

 private:
  const Suite suite_;
  const robot_model::RobotModel model_;
  const std::string fingerprint_;
  const harness::EffectList extra_;
  const std::string extra_source_;
  const uint64_t seed_;
  std::unique_ptr<SuiteSetups> setups_;
  std::vector<KickCondition> conditions_;  // the suite's, with the extra effects
  std::map<std::string, std::pair<const KickCondition*, harness::ControllerFactory>> factories_;
};

}  // namespace

std::unique_ptr<TrialSource> SuiteTrialSource(const Suite& suite, const robot_model::RobotModel& model,
                                              const std::string& robot_sidecar) {
  return std::make_unique<SuiteTrials>(suite, model, SuiteManifest(suite, robot_sidecar).dump(), harness::EffectList{}, "",
                                       suite.seed);
}

std::unique_ptr<TrialSource> SuiteTrialSource(const Suite& suite, const robot_model::RobotModel& model,
                                              const std::string& robot_sidecar, const harness::EffectList& extra,
                                              const std::string& extra_source, uint64_t seed) {
  const nlohmann::json fingerprint = {{"manifest", SuiteManifest(suite, robot_sidecar)},
                                      {"extra_effects", EffectsJson(extra)},
                                      {"seed", seed}};
  return std::make_unique<SuiteTrials>(suite, model, fingerprint.dump(), extra, extra_source, seed);
}

fs::path DisplacedResultsPath(const fs::path& out) {
  return out.parent_path() / ("." + out.filename().string() + ".previous");
}

bool RestoreDisplacedResults(const fs::path& out) {
  const fs::path previous = DisplacedResultsPath(out);
  if (fs::exists(fs::symlink_status(out)) || !fs::exists(fs::symlink_status(previous))) return false;
  fs::rename(previous, out);
  return true;
}

SuiteRunResult RunSuite(const Suite& suite, const robot_model::RobotModel& model, const SuiteRunOptions& o,
                        const Executor& executor, const std::function<void(const SuiteRunEvent&)>& events) {
  const auto emit = [&](SuiteRunEvent e) {
    if (events) events(e);
  };
  // Every robot and kick engine the conditions use, before anything is written (a file that
  // does not load is an input error of this run).
  const SuiteSetups setups(suite, model);
  const robot_model::RobotModel& base = setups.base();

  fs::path out = fs::path(o.out.empty() ? "results/" + suite.name : o.out).lexically_normal();
  if (out.filename().empty()) out = out.parent_path();
  const fs::path staging = out.parent_path() / ("." + out.filename().string() + ".partial");
  const nlohmann::json manifest = SuiteManifest(suite, o.robot_sidecar);
  RestoreDisplacedResults(out);

  // Resume, or start afresh.
  if (fs::exists(staging)) {
    bool same = false;
    if (!o.restart && fs::exists(staging / kManifest)) {
      try {
        same = nlohmann::json::parse(ReadFile(staging / kManifest)) == manifest;
      } catch (const nlohmann::json::exception&) {
      }
    }
    if (!same) {
      SuiteRunEvent e;
      e.kind = SuiteRunEvent::Kind::kDiscarded;
      e.note = "discarding the unfinished run in " + staging.string() + " (" +
               (o.restart ? "--restart" : "the suite, the binary or the data changed") + ")";
      emit(e);
      fs::remove_all(staging);
    }
  }
  std::error_code made;
  fs::create_directories(staging, made);
  if (made) {
    throw std::invalid_argument("output " + out.string() + ": cannot create its staging directory " + staging.string() +
                                " (" + made.message() + ")");
  }
  if (!fs::exists(staging / kManifest)) WriteFileAtomically((staging / kManifest).string(), manifest.dump(2) + "\n");

  nlohmann::json context = ContextBlock(o.threads, suite.seed);
  context["suite"] = {{"name", suite.name}, {"path", suite.path}, {"hash", suite.hash}, {"trials", suite.trials}};
  context["robot"] = base.name();
  const int n = static_cast<int>(suite.conditions.size());
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  SuiteRunResult result;
  for (int i = 0; i < n; ++i) {
    const SuiteCondition& c = suite.conditions[i];
    const fs::path dir = staging / c.condition.name;
    if (fs::exists(dir / kDoneMarker)) {
      ++result.resumed;
      SuiteRunEvent e;
      e.kind = SuiteRunEvent::Kind::kKept;
      e.condition = i;
      emit(e);
      continue;
    }
    fs::remove_all(dir);
    const double t0 = elapsed();
    const auto progress = [&](int done) {
      SuiteRunEvent e;
      e.kind = SuiteRunEvent::Kind::kProgress;
      e.condition = i;
      e.done = done;
      e.elapsed_s = elapsed();
      e.condition_s = e.elapsed_s - t0;
      emit(e);
    };
    const robot_model::RobotModel& m = setups.model(c.condition);
    const KickSetup& setup = setups.setup(c.condition);
    const auto outcomes = RunCondition(m, setup, c.condition, suite.trials, suite.seed, executor, progress);
    WriteConditionResults(dir.string(), c.condition, outcomes, context);
    if (c.trace) WriteKickTrace(m, setup, c.condition, setup.Spec(c.condition, suite.seed, 0), dir.string());
    WriteFileAtomically((dir / kDoneMarker).string(), "");
    ++result.run;
    SuiteRunEvent e;
    e.kind = SuiteRunEvent::Kind::kConditionDone;
    e.condition = i;
    e.elapsed_s = elapsed();
    e.condition_s = e.elapsed_s - t0;
    e.note = ThroughputNote(outcomes, e.condition_s);
    emit(e);
  }

  // The suite's files, from the condition directories alone (so a resumed run writes what
  // an uninterrupted one does).
  std::string csv;
  std::vector<nlohmann::json> summaries;
  std::map<std::string, ConditionSamples> samples;
  for (const SuiteCondition& c : suite.conditions) {
    const fs::path dir = staging / c.condition.name;
    const std::string rows = ReadFile(dir / "trials.csv");
    const size_t header_end = rows.find('\n') + 1;
    if (csv.empty()) csv = rows.substr(0, header_end);
    csv += rows.substr(header_end);
    summaries.push_back(nlohmann::json::parse(ReadFile(dir / "summary.json"))["conditions"][0]);
    const stats::CsvTable table = stats::CsvTable::Parse(rows, (dir / "trials.csv").string());
    samples[c.condition.name] = {table.NumericColumn("distance_m"), table.NumericColumn("angle_deg").cwiseAbs()};
  }
  std::vector<nlohmann::json> comparisons;
  for (const SuiteComparison& cmp : suite.comparisons) {
    comparisons.push_back(RunComparison(cmp, samples.at(cmp.less), samples.at(cmp.greater)));
  }
  result.doc = {{"context", context}, {"conditions", summaries}, {"comparisons", comparisons}};
  WriteFileAtomically((staging / "trials.csv").string(), csv);
  WriteFileAtomically((staging / "summary.json").string(), result.doc.dump(2) + "\n");
  WriteFileAtomically((staging / "table.md").string(), SuiteTableMarkdown(suite, summaries, comparisons));

  // Into place: the previous results are moved aside, the staging directory renamed to `out`,
  // the previous results removed. A kill between the two renames leaves the previous results in
  // .<name>.previous, which the next run puts back (RestoreDisplacedResults) before it resumes.
  const fs::path previous = DisplacedResultsPath(out);
  fs::remove_all(previous);
  if (fs::exists(fs::symlink_status(out))) fs::rename(out, previous);
  fs::rename(staging, out);
  fs::remove_all(previous);
  fs::remove(out / kManifest);
  for (const SuiteCondition& c : suite.conditions) fs::remove(out / c.condition.name / kDoneMarker);
  result.out = out.string();
  result.elapsed_s = elapsed();
  return result;
}

}  // namespace kickbench::engine
