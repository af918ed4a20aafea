// Fuzz target: the robot URDF (robot_model::LoadRobotModel with the NAO V5 sidecar).
#include "fuzz/fuzz_util.h"
#include "robot_model/robot_model.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = kickbench::fuzz::WritePrivateFile("robot.urdf", kickbench::fuzz::Text(data, size));
  kickbench::fuzz::ExpectReadOrInputError([&] {
    kickbench::robot_model::LoadRobotModel(path, KICKBENCH_SOURCE_DIR "/robot_model/data/nao_v5.toml");
  });
  return 0;
}
