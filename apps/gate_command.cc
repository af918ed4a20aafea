// `kickbench gate`: the release gate (engine/gate.h).
//   gate [--gate experiments/gate/gate.toml] [--baseline results/baseline] [--max-trials N]
//        [--engine NAME=VALUE]... [--out results/gate] [--threads N] [--json]
//       runs the candidate (this build, or the variant named by --engine) on the baseline's
//       seeds in stages and decides: exit 0 PASS, 1 FAIL, 3 INCONCLUSIVE, 2 bad input.
//   gate --update-baseline [--gate ...] [--baseline DIR]
//       writes a new baseline (every condition at the last stage) atomically.
//   gate --baseline-csv released.csv --candidate-csv new.csv [--gate ...]
//       real-robot mode: measured kicks, unpaired (Welch), one look, the gate's margins.
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "apps/command.h"
#include "apps/output.h"
#include "engine/gate.h"

namespace kickbench::apps {
namespace {

struct GateCommandOptions {
  std::string gate = "experiments/gate/gate.toml", baseline = "results/baseline", out = "results/gate";
  std::string baseline_csv, candidate_csv, robot;
  bool update_baseline = false, json = false, mpi = false;
  int threads = 0;
  engine::GateOptions run;
};

int RunGateCommand(const GateCommandOptions& o, const engine::Executor& executor) {
  CheckThreadsOption(o.threads);
  const engine::GateSpec gate = engine::LoadGate(o.gate);
  if (o.baseline_csv.empty() != o.candidate_csv.empty()) {
    throw std::invalid_argument("options --baseline-csv and --candidate-csv: expected both or neither, got one");
  }
  nlohmann::json result;
  if (!o.baseline_csv.empty()) {
    result = engine::GateMeasured(engine::ReadKickSample(o.baseline_csv), engine::ReadKickSample(o.candidate_csv),
                                  gate.defaults, gate.alpha);
  } else {
    WarnIfNotRelease();
    const robot_model::RobotModel model = LoadRobotOption(o.robot);
    if (o.update_baseline) {
      const nlohmann::json manifest = engine::WriteBaseline(gate, model, o.baseline, executor, &std::cerr);
      std::printf("wrote baseline %s: %d kicks per condition, code %s, suite hash %s\n", o.baseline.c_str(),
                  manifest["kicks"].get<int>(), manifest["code_version"].get<std::string>().c_str(),
                  manifest["suite_hash"].get<std::string>().c_str());
      return 0;
    }
    result = engine::RunGate(gate, o.baseline, model, o.run, executor, &std::cerr);
  }
  const std::string md = engine::GateMarkdown(result);
  WriteFileAtomically(o.out + "/gate.json", result.dump(2) + "\n");
  engine::WriteGateFigure(result, o.out);
  WriteFileAtomically(o.out + "/gate.md", md);
  std::cout << (o.json ? result.dump(2) + "\n" : md);
  return engine::GateExitStatus(engine::GateVerdict(result));
}

// --mpi: rank 0 runs the gate, the other ranks its kicks (engine/mpi/mpi_executor.h).
int RunGateCommand(const GateCommandOptions& o) {
  return RunOnExecutor(
      o.mpi, o.threads, [&](const engine::Executor& executor) { return RunGateCommand(o, executor); }, [&] {
        const std::vector<std::string> engine = o.update_baseline ? std::vector<std::string>{} : o.run.engine;
        return engine::GateTrialSource(engine::LoadGate(o.gate), LoadRobotOption(o.robot), RobotSidecarPath(o.robot),
                                       engine);
      });
}

}  // namespace

void RegisterGateCommand(CLI::App& app, CommandRegistry& registry) {
  auto o = std::make_shared<GateCommandOptions>();
  CLI::App* cmd = app.add_subcommand("gate", "Release gate: does the candidate kick fall short of the baseline? "
                                             "(exit 0 PASS, 1 FAIL, 3 INCONCLUSIVE, 2 bad input)");
  cmd->add_option("--gate", o->gate, "gate file (TOML; engine/gate.h)")->capture_default_str();
  cmd->add_option("--baseline", o->baseline, "baseline directory")->capture_default_str();
  cmd->add_flag("--update-baseline", o->update_baseline, "write a new baseline (explicit; replaces the old one)");
  cmd->add_option("--max-trials", o->run.max_trials, "stop the stages at N kicks per condition (default: the last)");
  cmd->add_option("--engine", o->run.engine, "the candidate variant: a kick-engine parameter NAME=VALUE (repeatable)");
  cmd->add_option("--baseline-csv", o->baseline_csv, "real-robot mode: the released kick's measured kicks (CSV)");
  cmd->add_option("--candidate-csv", o->candidate_csv, "real-robot mode: the new kick's measured kicks (CSV)");
  cmd->add_option("--out", o->out, "where gate.md, gate.json and the figure go")->capture_default_str();
  cmd->add_option("--threads", o->threads, "worker threads (0: all cores)")->capture_default_str();
  cmd->add_flag("--json", o->json, "print gate.json instead of the table");
  cmd->add_flag("--mpi", o->mpi, "run the kicks under MPI (mpirun/srun; every rank with the same options, "
                                 "--threads per rank); rank 0 writes (docs/mpi.md)");
  AddRobotOption(cmd, &o->robot);
  registry.Add(cmd, [o] { return RunGateCommand(*o); });
}

}  // namespace kickbench::apps
