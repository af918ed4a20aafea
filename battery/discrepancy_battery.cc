// The full battery of the discrepancy workflow (`make battery`, docs/discrepancy.md): every
// effect of the library hidden in synthetic data, null and out-of-library cases; writes
// OUT/battery.md (the confusion, parameter errors and shrinks, every case), OUT/battery.json and
// each case's data and workflow report under OUT/cases/NAME.
// Usage: discrepancy_battery [--out DIR] [--per-effect N] [--nulls N] [--outside N]
//        [--kinds joints,ball,kicks] [--seed S] [--only NAME,...]
#include <cstdio>
#include <filesystem>
#include <atomic>
#include <iostream>
#include <mutex>

#include <CLI/CLI.hpp>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "battery/battery.h"
#include "engine/files.h"
#include "robot_model/robot_model.h"
#include "stats/csv_table.h"

int main(int argc, char** argv) {
  using namespace kickbench;
  CLI::App app("The discrepancy workflow's battery: effects hidden in synthetic data, verdicts scored");
  std::string out = "results/discrepancy_battery", kinds_text = "joints,ball,kicks", only;
  int per_effect = 3, nulls = 6, outside = 3, parallel = 2;
  uint64_t seed = 2026;
  app.add_option("--out", out, "Output directory")->capture_default_str();
  app.add_option("--per-effect", per_effect, "Cases per effect")->capture_default_str();
  app.add_option("--nulls", nulls, "Null cases per data kind")->capture_default_str();
  app.add_option("--outside", outside, "Out-of-library cases per data kind (joints, ball)")->capture_default_str();
  app.add_option("--kinds", kinds_text, "Data kinds: joints, ball, kicks")->capture_default_str();
  app.add_option("--seed", seed, "Seed of the battery's draws and data")->capture_default_str();
  app.add_option("--only", only, "Run only these cases (comma-separated names)");
  app.add_option("--parallel", parallel, "Cases run at once")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    std::vector<battery::DataSet> kinds;
    for (const std::string& k : stats::SplitNameList(kinds_text)) {
      if (k == "joints") kinds.push_back(battery::DataSet::kJoints);
      else if (k == "ball") kinds.push_back(battery::DataSet::kBall);
      else if (k == "kicks") kinds.push_back(battery::DataSet::kKicks);
      else throw std::invalid_argument("option --kinds: expected joints, ball or kicks, got '" + k + "'");
    }
    std::vector<battery::BatteryCase> cases = battery::MakeBattery(per_effect, nulls, outside, seed, kinds);
    if (!only.empty()) {
      const std::vector<std::string> names = stats::SplitNameList(only);
      std::erase_if(cases, [&](const battery::BatteryCase& c) { return std::find(names.begin(), names.end(), c.name) == names.end(); });
    }
    const robot_model::RobotModel model = robot_model::LoadRobotModel(robot_model::DefaultSidecarPath());
    const std::string partial = out + ".partial";
    std::filesystem::remove_all(partial);
    std::filesystem::create_directories(partial + "/cases");
    std::vector<battery::CaseScore> scores(cases.size());
    std::atomic<int> done{0};
    std::mutex print;
    tbb::task_arena arena(std::max(1, parallel));
    arena.execute([&] {
      tbb::parallel_for(size_t{0}, cases.size(), [&](size_t i) {
        const std::string dir = partial + "/cases/" + cases[i].name;
        const engine::ThreadExecutor executor(1);
        battery::WriteCase(model, cases[i], battery::BatterySize{}, dir, executor);
        scores[i] = battery::RunCase(model, cases[i], dir, executor);
        const std::lock_guard<std::mutex> lock(print);
        std::fprintf(stderr, "battery: %d/%zu %s: %s %s%s (%.0f s)\n", ++done, cases.size(), cases[i].name.c_str(),
                     engine::VerdictName(scores[i].verdict), scores[i].named.c_str(),
                     scores[i].correct || scores[i].ambiguous_ok ? "" : " MISS", scores[i].seconds);
      }, tbb::simple_partitioner());
    });
    engine::WriteFileAtomically(partial + "/battery.md",
                                "# The discrepancy workflow's battery\n\nSeed " + std::to_string(seed) + ", " +
                                    std::to_string(cases.size()) + " cases (docs/discrepancy.md).\n\n" +
                                    battery::BatteryMarkdown(scores));
    std::filesystem::remove_all(out);
    std::filesystem::rename(partial, out);
    std::printf("%s", battery::BatteryMarkdown(scores).c_str());
    std::printf("wrote %s/battery.md\n", out.c_str());
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "discrepancy_battery: %s\n", e.what());
    return 2;
  }
  return 0;
}
