// `kickbench run SUITE.toml`: every condition of an experiment suite (apps/suite.h), one
// directory of results per suite: trials.csv (all conditions), summary.json, table.md, and per
// condition <name>/ with its trials, summary and rest-position figure (plus the trace when
// asked for).
//
// Robustness: everything is written into a staging directory next to the output
// (.<name>.partial) and renamed into place only when the whole suite is done, so a reader
// never finds partial results looking complete. A condition in the staging directory counts
// as done once its marker file exists (written last). An interrupted run, started again with
// the same suite, binary and data files, resumes at the first unfinished condition; if any of
// them changed it starts afresh. Trials depend only on the suite, the condition, the trial
// index and the code, so a resumed run ends with byte-identical trials.csv files.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "apps/command.h"
#include "apps/kick_condition.h"
#include "apps/output.h"
#include "apps/suite.h"
#include "apps/suite_report.h"
#include "kickstack/keyframe_kick.h"
#include "robot_model/mirror.h"
#include "stats/csv_table.h"

namespace kickbench::apps {
namespace {

namespace fs = std::filesystem;

constexpr const char* kDoneMarker = ".complete";
constexpr const char* kManifest = "manifest.json";

struct RunOptions {
  std::string suite;
  std::string out;
  int threads = 0;
  bool restart = false;
  bool json = false;
  bool dry_run = false;
  std::string robot;
};

// --dry-run: what the suite would run.
void PrintPlan(const Suite& suite) {
  std::printf("suite %s (%s, hash %s): %d kicks per condition, seed %llu\n", suite.name.c_str(), suite.path.c_str(),
              suite.hash.c_str(), suite.trials, static_cast<unsigned long long>(suite.seed));
  if (suite.mirror_symmetric_robot) std::printf("  on the mirror-symmetric robot (left side mirrored to the right)\n");
  for (const SuiteCondition& sc : suite.conditions) {
    const KickCondition& c = sc.condition;
    const harness::Perturbations& p = c.perturbations;
    std::printf("  %-16s %-8s %-5s ball offset (%.1f, %.1f) mm, speed x%.2f%s%s\n", c.name.c_str(),
                kickstack::KickTypeName(c.kick), robot_model::SideName(c.leg), c.ball_offset.x() * 1e3,
                c.ball_offset.y() * 1e3, c.speed_fraction, sc.trace ? ", trace" : "",
                sc.reference ? ", with reference values" : "");
    if (!c.mirror_of.empty()) std::printf("    the mirror image of %s's trials (its seeds)\n", c.mirror_of.c_str());
    std::printf("    ball placement %s m, perception %s m, initial joints %s rad, actuator gain %s, torque %s, "
                "rolling deceleration %s, worn joints p = %g, sensor noise %s\n",
                p.ball_placement.Describe().c_str(), p.ball_perception.Describe().c_str(),
                p.initial_joint.Describe().c_str(), p.actuator_gain.Describe().c_str(),
                p.actuator_torque.Describe().c_str(), p.rolling_deceleration.Describe().c_str(),
                p.worn_joint_probability, p.sensor_noise ? "on" : "off");
  }
  for (const SuiteComparison& c : suite.comparisons) {
    std::printf("  compare: mean %s of %s < %s (one-sided Welch, alpha %g)\n", c.metric.c_str(), c.less.c_str(),
                c.greater.c_str(), c.alpha);
  }
}

std::string ReadFile(const fs::path& path) { return ReadFileOrThrow(path.string(), "result file"); }

// What the results depend on besides the suite: this binary and the data files it reads at
// run time (the robot description, the key-frame kick).
nlohmann::json Manifest(const Suite& suite, const std::string& robot_sidecar) {
  std::string data;  // every data file's name and bytes, in order
  for (const fs::path& dir : {fs::path(robot_sidecar).parent_path(), kickstack::DefaultKeyframeKickPath().parent_path()}) {
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(dir)) {
      if (e.is_regular_file()) files.push_back(e.path());
    }
    std::sort(files.begin(), files.end());
    for (const fs::path& f : files) data += f.filename().string() + '\0' + ReadFile(f);
  }
  return {{"suite_hash", suite.hash},
          {"binary_hash", ContentHash(ReadFile("/proc/self/exe"))},
          {"data_hash", ContentHash(data)},
          {"robot", robot_sidecar}};
}

std::string Clock(double seconds) {
  char buf[32];
  const int s = static_cast<int>(seconds + 0.5);
  std::snprintf(buf, sizeof buf, "%d:%02d", s / 60, s % 60);
  return buf;
}

int RunSuite(const RunOptions& o) {
  const Suite suite = LoadSuite(o.suite);  // every input error before anything is written
  CheckThreadsOption(o.threads);
  if (o.dry_run) {
    PrintPlan(suite);
    return 0;
  }
  WarnIfNotRelease();
  const std::string sidecar = RobotSidecarPath(o.robot);
  const robot_model::RobotModel model = suite.mirror_symmetric_robot
                                            ? robot_model::MirrorSymmetricModel(LoadRobotOption(o.robot))
                                            : LoadRobotOption(o.robot);

  fs::path out = fs::path(o.out.empty() ? "results/" + suite.name : o.out).lexically_normal();
  if (out.filename().empty()) out = out.parent_path();
  const fs::path staging = out.parent_path() / ("." + out.filename().string() + ".partial");
  const nlohmann::json manifest = Manifest(suite, sidecar);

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
      std::fprintf(stderr, "%s: discarding the unfinished run in %s (%s)\n", suite.name.c_str(), staging.c_str(),
                   o.restart ? "--restart" : "the suite, the binary or the data changed");
      fs::remove_all(staging);
    }
  }
  fs::create_directories(staging);
  if (!fs::exists(staging / kManifest)) WriteFileAtomically((staging / kManifest).string(), manifest.dump(2) + "\n");

  const KickSetup setup(model);
  nlohmann::json context = ContextBlock(o.threads, suite.seed);
  context["suite"] = {{"name", suite.name}, {"path", suite.path}, {"hash", suite.hash}, {"trials", suite.trials}};
  context["robot"] = model.name();
  const bool tty = ::isatty(2);
  const int n = static_cast<int>(suite.conditions.size());
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  int resumed = 0, run = 0;
  for (int i = 0; i < n; ++i) {
    const SuiteCondition& c = suite.conditions[i];
    const fs::path dir = staging / c.condition.name;
    if (fs::exists(dir / kDoneMarker)) {
      ++resumed;
      std::fprintf(stderr, "%s [%d/%d] %s: done in an earlier run, kept\n", suite.name.c_str(), i + 1, n,
                   c.condition.name.c_str());
      continue;
    }
    fs::remove_all(dir);
    const double t0 = elapsed();
    const auto progress = [&](int done) {
      if (!tty) return;
      const double per_kick = (elapsed() - t0) / done;
      const int left = (n - i - 1) * suite.trials + (suite.trials - done);
      std::fprintf(stderr, "\r%s [%d/%d] %s: %d/%d kicks, %s elapsed, about %s left   ", suite.name.c_str(), i + 1,
                   n, c.condition.name.c_str(), done, suite.trials, Clock(elapsed()).c_str(),
                   Clock(per_kick * left).c_str());
    };
    const auto outcomes = RunCondition(model, setup, c.condition, suite.trials, suite.seed, o.threads, progress);
    WriteConditionResults(dir.string(), c.condition, outcomes, context);
    if (c.trace) WriteKickTrace(model, setup, c.condition, setup.Spec(c.condition, suite.seed, 0), dir.string());
    WriteFileAtomically((dir / kDoneMarker).string(), "");
    ++run;
    std::fprintf(stderr, "%s%s [%d/%d] %s: %s\n", tty ? "\r\033[K" : "", suite.name.c_str(), i + 1, n,
                 c.condition.name.c_str(), ThroughputNote(outcomes, elapsed() - t0).c_str());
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
  const nlohmann::json doc = {{"context", context}, {"conditions", summaries}, {"comparisons", comparisons}};
  WriteFileAtomically((staging / "trials.csv").string(), csv);
  WriteFileAtomically((staging / "summary.json").string(), doc.dump(2) + "\n");
  WriteFileAtomically((staging / "table.md").string(), SuiteTableMarkdown(suite, summaries, comparisons));

  // Into place.
  fs::remove_all(out);
  fs::rename(staging, out);
  fs::remove(out / kManifest);
  for (const SuiteCondition& c : suite.conditions) fs::remove(out / c.condition.name / kDoneMarker);

  if (o.json) {
    std::cout << doc.dump(2) << "\n";
    return 0;
  }
  PrintConditionTable(summaries);
  for (const nlohmann::json& c : comparisons) {
    std::printf("%s %s < %s: %.4g vs %.4g, Welch t = %.2f, df = %.1f, p = %.3g (%s at %g)\n",
                c["metric"].get<std::string>().c_str(), c["less"].get<std::string>().c_str(),
                c["greater"].get<std::string>().c_str(), c["mean_less"].get<double>(),
                c["mean_greater"].get<double>(), c["t"].get<double>(), c["df"].get<double>(),
                c["p_value"].get<double>(), c["significant"].get<bool>() ? "significant" : "not significant",
                c["alpha"].get<double>());
  }
  std::printf("wrote %s/ (trials.csv, summary.json, table.md; %d conditions run, %d kept from an earlier run) "
              "in %s\n", out.c_str(), run, resumed, Clock(elapsed()).c_str());
  return 0;
}

}  // namespace

void RegisterRunCommand(CLI::App& app, CommandRegistry& registry) {
  auto o = std::make_shared<RunOptions>();
  CLI::App* run = app.add_subcommand("run", "Run every condition of an experiment suite (TOML, docs/suites.md)");
  run->add_option("suite", o->suite, "Suite file, e.g. experiments/table3.toml")->required();
  run->add_option("--out", o->out, "Output directory (default results/<suite name>)");
  run->add_option("--threads", o->threads, "Worker threads (0: all cores)")->capture_default_str();
  run->add_flag("--restart", o->restart, "Discard an unfinished earlier run instead of resuming it");
  run->add_flag("--json", o->json, "Print summary.json on stdout");
  run->add_flag("--dry-run", o->dry_run, "Validate the suite and print what it would run; run nothing");
  AddRobotOption(run, &o->robot);
  registry.Add(run, [o] { return RunSuite(*o); });
}

}  // namespace kickbench::apps
