// Fuzz target: plant-effect overlays (engine::ParseEffectsToml), and a parsed overlay applied
// to the NAO V5 world (its joint names checked against the model).
#include "engine/condition.h"
#include "engine/effects_file.h"
#include "fuzz/fuzz_util.h"
#include "robot_model/robot_model.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const kickbench::robot_model::RobotModel model =
      kickbench::robot_model::LoadRobotModel(KICKBENCH_SOURCE_DIR "/robot_model/data/nao_v5.toml");
  kickbench::fuzz::ExpectReadOrInputError([&] {
    kickbench::engine::KickCondition condition;
    condition.effects = kickbench::engine::ParseEffectsToml(kickbench::fuzz::Text(data, size), "fuzzed.toml");
    kickbench::engine::ConditionWorld(condition, model);
  });
  return 0;
}
