// MEASURED.toml, the discrepancy workflow's plan (docs/discrepancy.md):
//   [workflow]                       optional; every key optional
//   effects = "our_robot.toml"       the current model's overlay
//   alpha = 0.05   seed = 1001   null_samples = 40   ball_null_samples = 399   fit_kicks = 8   check_kicks = 30
//   refine = 3     ambiguity_aic = 6.0   candidates = ["backlash", ...]
//   ball_noise_sd_m = 0.01   ball_noise_per_m = 0.02   ball_fit_samples = 10
//   [[datasets]]
//   name = "steps"                   default: the file's stem (or the suite's name)
//   kind = "joints"                  joints | ball | kicks | aggregates
//   file = "steps.csv"               not for aggregates
//   suite = "suite.toml"             kicks and aggregates
//   conditions = ["dmp_left"]        kicks and aggregates: a subset of the suite's
//   role = "fit"                     fit | holdout
#include <filesystem>
#include <set>

#include "engine/discrepancy.h"
#include "engine/effects_file.h"
#include "engine/files.h"
#include "harness/world.h"
#include "robot_model/toml_reader.h"
#include "text/echo.h"

namespace kickbench::engine {
namespace {

namespace fs = std::filesystem;
using robot_model::TomlTableReader;

std::string Resolve(const std::string& base_dir, const std::string& file) {
  const fs::path p(file);
  return p.is_absolute() || base_dir.empty() ? file : (fs::path(base_dir) / p).string();
}

void ReadSettings(const TomlTableReader& w, DiscrepancySettings* s) {
  w.RejectUnknown({"effects", "alpha", "seed", "null_samples", "ball_null_samples", "fit_kicks", "check_kicks", "refine",
                   "ambiguity_aic", "candidates", "ball_noise_sd_m", "ball_noise_per_m", "ball_fit_samples"});
  if (w.Has("alpha")) s->alpha = w.NumberInRange("alpha", 1e-6, 0.5);
  if (w.Has("seed")) s->seed = static_cast<uint64_t>(w.Integer("seed", 0, INT64_MAX));
  if (w.Has("null_samples")) s->null_samples = static_cast<int>(w.Integer("null_samples", 5, 10000));
  if (w.Has("ball_null_samples")) s->ball_null_samples = static_cast<int>(w.Integer("ball_null_samples", 19, 100000));
  if (w.Has("fit_kicks")) s->fit_kicks = static_cast<int>(w.Integer("fit_kicks", 2, 1000));
  if (w.Has("check_kicks")) s->check_kicks = static_cast<int>(w.Integer("check_kicks", 3, 10000));
  if (w.Has("refine")) s->refine = static_cast<int>(w.Integer("refine", 1, 100));
  if (w.Has("ambiguity_aic")) s->ambiguity_aic = w.NumberInRange("ambiguity_aic", 0.0, 1e6);
  if (w.Has("ball_noise_sd_m")) s->ball_noise_sd_m = w.NumberInRange("ball_noise_sd_m", 1e-6, 1.0);
  if (w.Has("ball_fit_samples")) s->ball_fit_samples = static_cast<int>(w.Integer("ball_fit_samples", 2, 100000));
  if (w.Has("ball_noise_per_m")) s->ball_noise_per_m = w.NumberInRange("ball_noise_per_m", 0.0, 1.0);
  if (w.Has("candidates")) {
    const toml::array* a = w.Node("candidates").as_array();
    if (a == nullptr || a->empty()) w.Fail("candidates", "a non-empty array of effect names");
    for (const toml::node& n : *a) {
      const std::optional<std::string> name = n.value<std::string>();
      if (!name || harness::FindEffect(*name) == nullptr) {
        w.Fail("candidates", "names of effects of the library (kickbench effects list)",
               name ? "'" + *name + "'" : robot_model::DescribeTomlNode(n));
      }
      s->candidates.push_back(*name);
    }
  }
}

std::vector<std::string> ReadConditions(const TomlTableReader& t, const Suite& suite) {
  std::vector<std::string> all;
  for (const SuiteCondition& c : suite.conditions) all.push_back(c.condition.name);
  if (!t.Has("conditions")) return all;
  const toml::array* a = t.Node("conditions").as_array();
  if (a == nullptr || a->empty()) t.Fail("conditions", "a non-empty array of condition names of " + suite.path);
  std::vector<std::string> out;
  for (const toml::node& n : *a) {
    const std::optional<std::string> name = n.value<std::string>();
    if (!name || std::find(all.begin(), all.end(), *name) == all.end()) {
      t.Fail("conditions", "names of conditions of " + suite.path, name ? "'" + *name + "'" : robot_model::DescribeTomlNode(n));
    }
    out.push_back(*name);
  }
  return out;
}

}  // namespace

const char* DataKindName(DataKind kind) {
  switch (kind) {
    case DataKind::kJoints: return "joints";
    case DataKind::kBall: return "ball";
    case DataKind::kKicks: return "kicks";
    case DataKind::kAggregates: return "aggregates";
  }
  return "?";
}

DiscrepancyPlan ParseDiscrepancyPlan(const std::string& text, const std::string& source, const std::string& base_dir,
                                     const robot_model::RobotModel& model) {
  const toml::table root = robot_model::ParseTomlText(text, source);
  const TomlTableReader top(source, root);
  top.RejectUnknown({"workflow", "datasets"});
  DiscrepancyPlan plan;
  plan.path = source;
  if (top.Has("workflow")) {
    const TomlTableReader w = top.Table("workflow");
    ReadSettings(w, &plan.settings);
    if (w.Has("effects")) {
      plan.model_effects_file = Resolve(base_dir, w.String("effects"));
      plan.model_effects = LoadEffectsFile(plan.model_effects_file);
      harness::WorldConfig check;
      harness::ApplyEffects(plan.model_effects, plan.model_effects_file, model, &check);
    }
  }
  if (!top.Has("datasets")) top.Fail("datasets", "at least one [[datasets]] table");
  std::set<std::string> names;
  for (const TomlTableReader& t : top.Tables("datasets")) {
    t.RejectUnknown({"name", "kind", "file", "suite", "conditions", "role"});
    MeasuredDataset d;
    const std::string kind = t.Choice("kind", {"joints", "ball", "kicks", "aggregates"});
    d.kind = kind == "joints" ? DataKind::kJoints : kind == "ball" ? DataKind::kBall
             : kind == "kicks" ? DataKind::kKicks : DataKind::kAggregates;
    d.holdout = t.Has("role") && t.Choice("role", {"fit", "holdout"}) == "holdout";
    if (d.kind == DataKind::kKicks || d.kind == DataKind::kAggregates) {
      d.suite = LoadSuite(Resolve(base_dir, t.String("suite")));
      d.conditions = ReadConditions(t, d.suite);
      // The workflow simulates every kick on the one robot it calibrates (the plan's).
      if (d.suite.mirror_symmetric_robot) {
        t.Fail("suite", "a suite on the robot as it is (the workflow calibrates that robot)",
               text::Quote(d.suite.path) + " with mirror_symmetric_robot = true");
      }
      for (const SuiteCondition& sc : d.suite.conditions) {
        if (!sc.condition.robot_sidecar.empty() &&
            std::find(d.conditions.begin(), d.conditions.end(), sc.condition.name) != d.conditions.end()) {
          t.Fail("conditions", "conditions on the plan's robot (the workflow calibrates that robot)",
                 text::Quote(sc.condition.name) + " with a robot of its own");
        }
      }
    } else if (t.Has("suite") || t.Has("conditions")) {
      t.Fail(t.Has("suite") ? "suite" : "conditions", "no suite for a " + kind + " dataset");
    }
    if (d.kind == DataKind::kAggregates) {
      if (t.Has("file")) t.Fail("file", "no file for aggregates (they are the suite's reference tables)");
      d.file = d.suite.path;
      for (const std::string& c : d.conditions) {
        const auto it = std::find_if(d.suite.conditions.begin(), d.suite.conditions.end(),
                                     [&](const SuiteCondition& s) { return s.condition.name == c; });
        if (!it->reference || !it->reference->avg_ball_location_cm) {
          t.Fail("conditions", "conditions with a reference avg_ball_location_cm in " + d.suite.path, text::Quote(c));
        }
      }
    } else {
      d.file = Resolve(base_dir, t.String("file"));
    }
    d.name = t.Has("name") ? t.String("name")
             : d.kind == DataKind::kAggregates ? d.suite.name : fs::path(d.file).stem().string();
    if (!IsValidConditionName(d.name)) t.Fail("name", "1-64 letters, digits, '_' or '-'", text::Quote(d.name));
    if (!names.insert(d.name).second) t.Fail("name", "a name not used by another dataset", text::Quote(d.name));
    switch (d.kind) {
      case DataKind::kJoints: d.log = ReadJointLog(d.file, model); break;
      case DataKind::kBall: d.track = ReadBallTrack(d.file); break;
      case DataKind::kKicks:
        for (MeasuredKick& k : ReadMeasuredKicks(d.file)) {
          if (std::find(d.conditions.begin(), d.conditions.end(), k.condition) != d.conditions.end()) {
            d.kicks.push_back(std::move(k));
          }
        }
        for (const std::string& c : d.conditions) {
          const auto n = std::count_if(d.kicks.begin(), d.kicks.end(), [&](const MeasuredKick& k) { return k.condition == c; });
          if (n < 3) t.Fail("conditions", "conditions with at least 3 kicks in " + d.file, "'" + c + "' with " + std::to_string(n));
        }
        break;
      case DataKind::kAggregates: break;
    }
    plan.datasets.push_back(std::move(d));
  }
  if (std::none_of(plan.datasets.begin(), plan.datasets.end(), [](const MeasuredDataset& d) { return !d.holdout; })) {
    top.Fail("datasets", "at least one dataset with role = \"fit\"", "only held-out datasets");
  }
  return plan;
}

DiscrepancyPlan LoadDiscrepancyPlan(const std::string& path, const robot_model::RobotModel& model) {
  return ParseDiscrepancyPlan(ReadFileOrThrow(path, "measured-data plan"), path, fs::path(path).parent_path().string(),
                              model);
}

}  // namespace kickbench::engine
