// Fuzz target: the robot sidecar TOML (robot_model::LoadRobotModel), written next to a copy of
// the NAO V5 URDF so that its `robot.urdf` key can name it.
#include <filesystem>

#include "fuzz/fuzz_util.h"
#include "robot_model/robot_model.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const bool copied = [] {
    std::filesystem::copy_file(KICKBENCH_SOURCE_DIR "/robot_model/data/nao_v5.urdf",
                               kickbench::fuzz::PrivateDir() / "nao_v5.urdf",
                               std::filesystem::copy_options::overwrite_existing);
    return true;
  }();
  (void)copied;
  const std::string path = kickbench::fuzz::WritePrivateFile("sidecar.toml", kickbench::fuzz::Text(data, size));
  kickbench::fuzz::ExpectReadOrInputError([&] { kickbench::robot_model::LoadRobotModel(path); });
  return 0;
}
