// `kickbench discrepancy MEASURED.toml --out DIR [--threads N] [--robot R] [--json]`: the
// discrepancy workflow (engine/discrepancy.h, docs/discrepancy.md): find where simulation and
// the measured data disagree, name the effect that explains it, add it as an overlay, show the
// gap shrink on the held-out data. Writes DIR/report.md (with figures), DIR/discrepancy.json
// and DIR/overlay.toml; prints the four steps.
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include <tbb/task_arena.h>

#include "apps/command.h"
#include "apps/output.h"
#include "engine/discrepancy.h"
#include "engine/files.h"

namespace kickbench::apps {
namespace {

struct DiscrepancyOptions {
  std::string plan;
  std::string out;
  std::string robot;
  int threads = 0;
  bool json = false;
  bool quiet = false;
  bool mpi = false;
};

int RunDiscrepancyCommand(const DiscrepancyOptions& o, const engine::Executor& executor) {
  const robot_model::RobotModel model = LoadRobotOption(o.robot);
  const engine::DiscrepancyPlan plan = engine::LoadDiscrepancyPlan(o.plan, model);
  WarnIfNotRelease();
  nlohmann::json context = engine::ContextBlock(o.threads, plan.settings.seed);
  context["program"] = "kickbench discrepancy";
  context["plan"] = {{"path", o.plan}, {"hash", engine::ContentHash(engine::ReadFileOrThrow(o.plan, "measured-data plan"))}};
  const engine::DiscrepancyProgress progress = [&](const std::string& line) {
    if (!o.quiet) std::fprintf(stderr, "discrepancy: %s\n", line.c_str());
  };
  tbb::task_arena arena(o.threads > 0 ? o.threads : tbb::task_arena::automatic);
  engine::DiscrepancyResult r;
  arena.execute([&] { r = engine::RunDiscrepancy(model, plan, executor, progress); });
  engine::WriteDiscrepancy(o.out, plan, r, context);
  if (o.json) {
    std::cout << engine::DiscrepancyJson(plan, r).dump(2) << "\n";
  } else {
    std::printf("%swrote %s/report.md, discrepancy.json and overlay.toml\n", engine::DiscrepancyText(r).c_str(),
                o.out.c_str());
  }
  return 0;
}

// --mpi: rank 0 runs the workflow, the other ranks its simulated kicks (the log and track
// replays stay on rank 0's threads; engine/mpi/mpi_executor.h).
int RunDiscrepancyCommand(const DiscrepancyOptions& o) {
  CheckThreadsOption(o.threads);
  return RunOnExecutor(
      o.mpi, o.threads, [&](const engine::Executor& executor) { return RunDiscrepancyCommand(o, executor); },
      [&] {
        const robot_model::RobotModel model = LoadRobotOption(o.robot);
        return engine::DiscrepancyTrialSource(engine::LoadDiscrepancyPlan(o.plan, model), model,
                                              RobotSidecarPath(o.robot));
      });
}

}  // namespace

void RegisterDiscrepancyCommand(CLI::App& app, CommandRegistry& registry) {
  auto o = std::make_shared<DiscrepancyOptions>();
  CLI::App* c = app.add_subcommand(
      "discrepancy", "Find where simulation and measurement disagree, name the missing effect, add it, show the gap shrink (docs/discrepancy.md)");
  c->add_option("plan", o->plan, "MEASURED.toml: the measured datasets, their kinds and roles (fit, holdout)")->required();
  c->add_option("--out", o->out, "Output directory (report.md, discrepancy.json, overlay.toml)")->required();
  c->add_option("--threads", o->threads, "Worker threads (0: all cores)")->capture_default_str();
  c->add_flag("--json", o->json, "Print discrepancy.json instead of the four steps");
  c->add_flag("--quiet", o->quiet, "No progress lines on stderr");
  AddMpiFlag(c, &o->mpi);
  AddRobotOption(c, &o->robot);
  registry.Add(c, [o] { return RunDiscrepancyCommand(*o); });
}

}  // namespace kickbench::apps
