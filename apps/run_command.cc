// `kickbench run SUITE.toml`: every condition of an experiment suite (engine/suite.h) run by
// the engine's suite runner (engine/runner.h: staging, resume, the suite's files); this file
// parses the options, prints progress and the table.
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
#include "apps/output.h"
#include "engine/results.h"
#include "engine/runner.h"
#include "engine/suite.h"

namespace kickbench::apps {
namespace {

struct RunOptions {
  std::string suite;
  std::string out;
  int threads = 0;
  bool restart = false;
  bool json = false;
  bool dry_run = false;
  bool mpi = false;
  std::string robot;
};

// --dry-run: what the suite would run.
void PrintPlan(const engine::Suite& suite) {
  std::printf("suite %s (%s, hash %s): %d kicks per condition, seed %llu\n", suite.name.c_str(), suite.path.c_str(),
              suite.hash.c_str(), suite.trials, static_cast<unsigned long long>(suite.seed));
  if (suite.mirror_symmetric_robot) std::printf("  on the mirror-symmetric robot (left side mirrored to the right)\n");
  for (const engine::SuiteCondition& sc : suite.conditions) {
    const engine::KickCondition& c = sc.condition;
    const harness::Perturbations& p = c.perturbations;
    std::printf("  %-16s %-8s %-5s ball offset (%.1f, %.1f) mm, speed x%.2f%s%s\n", c.name.c_str(),
                kickstack::KickTypeName(c.kick), robot_model::SideName(c.leg), c.ball_offset.x() * 1e3,
                c.ball_offset.y() * 1e3, c.speed_fraction, sc.trace ? ", trace" : "",
                sc.reference ? ", with reference values" : "");
    if (!c.mirror_of.empty()) std::printf("    the mirror image of %s's trials (its seeds)\n", c.mirror_of.c_str());
    std::printf("    variant: %s\n", engine::VariantJson(c).dump().c_str());
    std::printf("    ball placement %s m, perception %s m, initial joints %s rad, actuator gain %s, torque %s, "
                "rolling deceleration %s, worn joints p = %g, sensor noise %s\n",
                p.ball_placement.Describe().c_str(), p.ball_perception.Describe().c_str(),
                p.initial_joint.Describe().c_str(), p.actuator_gain.Describe().c_str(),
                p.actuator_torque.Describe().c_str(), p.rolling_deceleration.Describe().c_str(),
                p.worn_joint_probability, p.sensor_noise ? "on" : "off");
  }
  for (const engine::SuiteComparison& c : suite.comparisons) {
    std::printf("  compare: mean %s of %s < %s (one-sided Welch, alpha %g)\n", c.metric.c_str(), c.less.c_str(),
                c.greater.c_str(), c.alpha);
  }
}

// --dry-run --json: the same plan as one JSON document.
nlohmann::json PlanJson(const engine::Suite& suite) {
  nlohmann::json conditions = nlohmann::json::array();
  for (const engine::SuiteCondition& sc : suite.conditions) {
    const engine::KickCondition& c = sc.condition;
    const harness::Perturbations& p = c.perturbations;
    conditions.push_back({{"name", c.name},
                          {"label", sc.label},
                          {"kick", kickstack::KickTypeName(c.kick)},
                          {"leg", robot_model::SideName(c.leg)},
                          {"ball_offset_mm", {c.ball_offset.x() * 1e3, c.ball_offset.y() * 1e3}},
                          {"speed_fraction", c.speed_fraction},
                          {"trace", sc.trace},
                          {"reference", sc.reference.has_value()},
                          {"mirror_of", c.mirror_of},
                          {"variant", engine::VariantJson(c)},
                          {"perturbations",
                           {{"ball_placement_m", p.ball_placement.Describe()},
                            {"ball_perception_m", p.ball_perception.Describe()},
                            {"initial_joint_rad", p.initial_joint.Describe()},
                            {"actuator_gain", p.actuator_gain.Describe()},
                            {"actuator_torque", p.actuator_torque.Describe()},
                            {"rolling_deceleration", p.rolling_deceleration.Describe()},
                            {"worn_joint_probability", p.worn_joint_probability},
                            {"sensor_noise", p.sensor_noise}}}});
  }
  nlohmann::json comparisons = nlohmann::json::array();
  for (const engine::SuiteComparison& c : suite.comparisons) {
    comparisons.push_back({{"metric", c.metric}, {"less", c.less}, {"greater", c.greater}, {"alpha", c.alpha}});
  }
  return {{"suite",
           {{"name", suite.name},
            {"path", suite.path},
            {"hash", suite.hash},
            {"trials", suite.trials},
            {"seed", suite.seed},
            {"mirror_symmetric_robot", suite.mirror_symmetric_robot}}},
          {"conditions", conditions},
          {"comparisons", comparisons}};
}

std::string Clock(double seconds) {
  char buf[32];
  const int s = static_cast<int>(seconds + 0.5);
  std::snprintf(buf, sizeof buf, "%d:%02d", s / 60, s % 60);
  return buf;
}

int RunSuiteCommand(const RunOptions& o, const engine::Executor& executor) {
  const engine::Suite suite = engine::LoadSuite(o.suite);  // every input error before anything is written
  CheckThreadsOption(o.threads);
  if (o.dry_run) {
    LoadRobotOption(o.robot);  // a missing or bad --robot is an error here too
    if (o.json) {
      std::cout << PlanJson(suite).dump(2) << "\n";
    } else {
      PrintPlan(suite);
    }
    return 0;
  }
  WarnIfNotRelease();
  engine::SuiteRunOptions options;
  options.out = o.out;
  options.robot_sidecar = RobotSidecarPath(o.robot);
  options.restart = o.restart;
  options.threads = o.threads;
  const robot_model::RobotModel model = LoadRobotOption(o.robot);
  const bool tty = ::isatty(2);
  const int n = static_cast<int>(suite.conditions.size());
  const auto events = [&](const engine::SuiteRunEvent& e) {
    using Kind = engine::SuiteRunEvent::Kind;
    const std::string& name = e.kind == Kind::kDiscarded ? suite.name : suite.conditions[e.condition].condition.name;
    switch (e.kind) {
      case Kind::kDiscarded:
        std::fprintf(stderr, "%s: %s\n", suite.name.c_str(), e.note.c_str());
        break;
      case Kind::kKept:
        std::fprintf(stderr, "%s [%d/%d] %s: done in an earlier run, kept\n", suite.name.c_str(), e.condition + 1, n,
                     name.c_str());
        break;
      case Kind::kProgress: {
        if (!tty) break;
        const double per_kick = e.condition_s / e.done;
        const int left = (n - e.condition - 1) * suite.trials + (suite.trials - e.done);
        std::fprintf(stderr, "\r%s [%d/%d] %s: %d/%d kicks, %s elapsed, about %s left   ", suite.name.c_str(),
                     e.condition + 1, n, name.c_str(), e.done, suite.trials, Clock(e.elapsed_s).c_str(),
                     Clock(per_kick * left).c_str());
        break;
      }
      case Kind::kConditionDone:
        std::fprintf(stderr, "%s%s [%d/%d] %s: %s\n", tty ? "\r\033[K" : "", suite.name.c_str(), e.condition + 1, n,
                     name.c_str(), e.note.c_str());
        break;
    }
  };
  const engine::SuiteRunResult r = engine::RunSuite(suite, model, options, executor, events);
  if (o.json) {
    std::cout << r.doc.dump(2) << "\n";
    return 0;
  }
  std::printf("%s", engine::ConditionTable(r.doc["conditions"].get<std::vector<nlohmann::json>>()).c_str());
  for (const nlohmann::json& c : r.doc["comparisons"]) {
    std::printf("%s %s < %s: %.4g vs %.4g, Welch t = %.2f, df = %.1f, p = %.3g (%s at %g)\n",
                c["metric"].get<std::string>().c_str(), c["less"].get<std::string>().c_str(),
                c["greater"].get<std::string>().c_str(), c["mean_less"].get<double>(),
                c["mean_greater"].get<double>(), c["t"].get<double>(), c["df"].get<double>(),
                c["p_value"].get<double>(), c["significant"].get<bool>() ? "significant" : "not significant",
                c["alpha"].get<double>());
  }
  std::printf("wrote %s/ (trials.csv, summary.json, table.md; %d conditions run, %d kept from an earlier run) "
              "in %s\n", r.out.c_str(), r.run, r.resumed, Clock(r.elapsed_s).c_str());
  return 0;
}

// --mpi: rank 0 runs the suite, the other ranks its trials (engine/mpi/mpi_executor.h).
int RunSuiteCommand(const RunOptions& o) {
  return RunOnExecutor(
      o.mpi, o.threads, [&](const engine::Executor& executor) { return RunSuiteCommand(o, executor); },
      [&] { return engine::SuiteTrialSource(engine::LoadSuite(o.suite), LoadRobotOption(o.robot), RobotSidecarPath(o.robot)); });
}

}  // namespace

void RegisterRunCommand(CLI::App& app, CommandRegistry& registry) {
  auto o = std::make_shared<RunOptions>();
  CLI::App* run = app.add_subcommand("run", "Run every condition of an experiment suite (TOML, docs/suites.md)");
  run->add_option("suite", o->suite, "Suite file, e.g. experiments/table3.toml")->required();
  run->add_option("--out", o->out, "Output directory (default results/<suite name>)");
  run->add_option("--threads", o->threads, "Worker threads (0: all cores)")->capture_default_str();
  run->add_flag("--restart", o->restart, "Discard an unfinished earlier run instead of resuming it");
  run->add_flag("--json", o->json, "Print summary.json on stdout (with --dry-run: the plan as JSON)");
  run->add_flag("--dry-run", o->dry_run, "Validate the suite and print what it would run; run nothing");
  run->add_flag("--mpi", o->mpi, "Run under MPI (mpirun/srun; every rank with the same options, --threads per rank); "
                                  "rank 0 writes the results (docs/mpi.md)");
  AddRobotOption(run, &o->robot);
  registry.Add(run, [o] { return RunSuiteCommand(*o); });
}

}  // namespace kickbench::apps
