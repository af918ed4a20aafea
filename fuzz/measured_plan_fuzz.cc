// Fuzz target: the discrepancy workflow's plan (engine::ParseDiscrepancyPlan, MEASURED.toml)
// against the NAO V5 model. Its data files resolve against a private directory that holds one
// file of each kind (fuzz/fuzz_util.h), so the plan's references to them are reached.
#include "engine/discrepancy.h"
#include "fuzz/fuzz_util.h"
#include "robot_model/robot_model.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const kickbench::robot_model::RobotModel model =
      kickbench::robot_model::LoadRobotModel(KICKBENCH_SOURCE_DIR "/robot_model/data/nao_v5.toml");
  static const std::string dir = [] {
    namespace fz = kickbench::fuzz;
    fz::WritePrivateFile("suite.toml", "[suite]\nname = \"s\"\ntrials = 3\nseed = 1\n[[conditions]]\n"
                                       "name = \"kf\"\nkick = \"keyframe\"\nleg = \"left\"\n");
    fz::WritePrivateFile("kicks.csv", "condition,ball_rest_x_m,ball_rest_y_m\nkf,1.2,0.1\nkf,1.3,0.0\nkf,1.1,-0.1\n");
    fz::WritePrivateFile("track.csv", "t_s,ball_x_m,ball_y_m\n0,0.2,0\n0.0333,0.27,0\n0.0667,0.33,0\n0.1,0.4,0\n");
    return fz::PrivateDir().string();
  }();
  kickbench::fuzz::ExpectReadOrInputError([&] {
    kickbench::engine::ParseDiscrepancyPlan(kickbench::fuzz::Text(data, size), "fuzzed.toml", dir, model);
  });
  return 0;
}
