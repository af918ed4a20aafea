// `kickbench effects list [--json]`: the plant-effect library (harness/effects.h), with each
// effect's parameters, units, off values, hard and prior ranges and what it acts on.
// `kickbench effects check FILE [--robot R] [--json]`: reads an overlay (engine/effects_file.h)
// and checks it against the robot; prints what it sets.
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "apps/command.h"
#include "apps/output.h"
#include "engine/effects_file.h"
#include "harness/world.h"

namespace kickbench::apps {
namespace {

struct EffectsOptions {
  bool json = false;
  std::string file;
  std::string robot;
};

int RunEffectsList(const EffectsOptions& o) {
  if (o.json) {
    std::cout << engine::EffectLibraryJson().dump(2) << "\n";
  } else {
    std::printf("%s", engine::EffectLibraryText().c_str());
  }
  return 0;
}

int RunEffectsCheck(const EffectsOptions& o) {
  const harness::EffectList effects = engine::LoadEffectsFile(o.file);
  const robot_model::RobotModel model = LoadRobotOption(o.robot);
  harness::WorldConfig world;
  harness::ApplyEffects(effects, o.file, model, &world);
  const nlohmann::json j = engine::EffectsJson(effects);
  if (o.json) {
    std::cout << j.dump(2) << "\n";
  } else {
    std::printf("%s: %zu effect%s, valid for robot %s\n", o.file.c_str(), effects.size(),
                effects.size() == 1 ? "" : "s", model.name().c_str());
    for (const nlohmann::json& e : j) std::printf("  %s\n", e.dump().c_str());
  }
  return 0;
}

}  // namespace

void RegisterEffectsCommand(CLI::App& app, CommandRegistry& registry) {
  auto o = std::make_shared<EffectsOptions>();
  CLI::App* effects = app.add_subcommand("effects", "The plant-effect library and overlays (docs/effects.md)");
  effects->require_subcommand(1);
  CLI::App* list = effects->add_subcommand("list", "Print every effect: parameters, units, ranges, what it acts on");
  list->add_flag("--json", o->json, "Print JSON instead of the text");
  registry.Add(list, [o] { return RunEffectsList(*o); });
  CLI::App* check = effects->add_subcommand("check", "Read an overlay and check it against the robot");
  check->add_option("file", o->file, "Overlay TOML file")->required();
  check->add_flag("--json", o->json, "Print the overlay as JSON");
  AddRobotOption(check, &o->robot);
  registry.Add(check, [o] { return RunEffectsCheck(*o); });
}

}  // namespace kickbench::apps
