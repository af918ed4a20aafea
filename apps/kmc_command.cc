// `kickbench kmc export|check`: B-Human KickEngine motion files (.kmc, docs/kmc.md).
//   kmc export --out FILE.kmc [--leg left|right] [--keyframe-file F] [--robot SIDECAR]
//       the project's key-frame reference kick written as a .kmc (kickstack/kmc_export.h)
//   kmc check FILE.kmc [--json]
//       the file read (every error one line, exit 2) and described
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "apps/command.h"
#include "apps/output.h"
#include "engine/condition.h"
#include "engine/files.h"
#include "kickstack/kick_engine.h"
#include "kickstack/kmc_export.h"
#include "kickstack/kmc_motion.h"

namespace kickbench::apps {
namespace {

struct KmcOptions {
  std::string out, leg = "left", keyframe_file, robot, file;
  bool json = false;
};

int RunExport(const KmcOptions& o) {
  const robot_model::Side leg = engine::ParseLeg("option --leg", o.leg);
  if (o.out.empty()) throw std::invalid_argument("option --out: expected a file name (.kmc), got none");
  const kickstack::KeyframeKick keyframe =
      kickstack::LoadKeyframeKick(o.keyframe_file.empty() ? kickstack::DefaultKeyframeKickPath()
                                                           : std::filesystem::path(o.keyframe_file));
  const robot_model::RobotModel model = LoadRobotOption(o.robot);
  const auto resources = kickstack::KickEngineResources::Create(model, keyframe);
  const kickstack::ReferenceKickSamples samples = kickstack::SampleReferenceKick(resources, leg);
  const std::string stem = std::filesystem::path(o.out).stem().string();
  const kickstack::KmcMotion motion = kickstack::ReferenceKickAsKmc(samples, stem);
  const std::string header = "// " + keyframe.name + " (" + robot_model::SideName(leg) +
                             " foot) exported by kickbench `kmc export` (docs/kmc.md): one phase per " +
                             std::to_string(motion.phases.front().duration_ms) +
                             " ms control cycle, made for a continuous phase clock.\n";
  engine::WriteFileAtomically(o.out, header + kickstack::WriteKmc(motion));
  std::printf("wrote %s: %zu phases, %.2f s\n", o.out.c_str(), motion.phases.size(), motion.duration_ms() / 1000.0);
  return 0;
}

int RunCheck(const KmcOptions& o) {
  const kickstack::KmcMotion m = kickstack::LoadKmc(o.file);
  const nlohmann::json j = {{"file", o.file},
                            {"phases", m.phases.size()},
                            {"duration_s", m.duration_ms() / 1000.0},
                            {"kick_foot", m.KicksWithLeftFoot() ? "left" : "right"},
                            {"gains", {{"kpx", m.kpx}, {"kix", m.kix}, {"kdx", m.kdx}, {"kpy", m.kpy}, {"kiy", m.kiy}, {"kdy", m.kdy}}},
                            {"loop", m.loop},
                            {"auto_com_tra", m.auto_com_tra}};
  if (o.json) {
    std::cout << j.dump(2) << "\n";
  } else {
    std::printf("%s: %zu phases, %.3f s, kicks with the %s foot, loop %s, autoComTra %s\n", o.file.c_str(),
                m.phases.size(), m.duration_ms() / 1000.0, m.KicksWithLeftFoot() ? "left" : "right",
                m.loop ? "true" : "false", m.auto_com_tra ? "true" : "false");
  }
  return 0;
}

}  // namespace

void RegisterKmcCommand(CLI::App& app, CommandRegistry& registry) {
  auto o = std::make_shared<KmcOptions>();
  CLI::App* kmc = app.add_subcommand("kmc", "B-Human KickEngine motion files (.kmc): export the reference kick, check a file");
  kmc->require_subcommand(1);
  CLI::App* ex = kmc->add_subcommand("export", "Write the key-frame reference kick as a .kmc file (docs/kmc.md)");
  ex->add_option("--out", o->out, "The .kmc file to write")->required();
  ex->add_option("--leg", o->leg, "Kicking leg: left or right")->capture_default_str();
  ex->add_option("--keyframe-file", o->keyframe_file, "Another key-frame kick file (TOML) to export");
  AddRobotOption(ex, &o->robot);
  registry.Add(ex, [o] { return RunExport(*o); });
  CLI::App* check = kmc->add_subcommand("check", "Read a .kmc file and describe it (errors: one line, exit 2)");
  check->add_option("file", o->file, "The .kmc file")->required();
  check->add_flag("--json", o->json, "JSON on stdout");
  registry.Add(check, [o] { return RunCheck(*o); });
}

}  // namespace kickbench::apps
