// Fuzz target: measured joint logs (engine::ParseJointLog against the NAO V5 model).
#include "engine/measured_data.h"
#include "fuzz/fuzz_util.h"
#include "robot_model/robot_model.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const kickbench::robot_model::RobotModel model =
      kickbench::robot_model::LoadRobotModel(KICKBENCH_SOURCE_DIR "/robot_model/data/nao_v5.toml");
  kickbench::fuzz::ExpectReadOrInputError(
      [&] { kickbench::engine::ParseJointLog(kickbench::fuzz::Text(data, size), "fuzzed.csv", model); });
  return 0;
}
