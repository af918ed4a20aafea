// Fuzz target: gate files (engine::LoadGate), with their suite beside them.
#include "engine/gate.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const bool suite = [] {
    kickbench::fuzz::WritePrivateFile("gate_suite.toml", "[suite]\nname = \"g\"\ntrials = 3\nseed = 1\n"
                                                         "[[conditions]]\nname = \"kf\"\nkick = \"keyframe\"\n"
                                                         "leg = \"left\"\n");
    return true;
  }();
  (void)suite;
  const std::string path = kickbench::fuzz::WritePrivateFile("gate.toml", kickbench::fuzz::Text(data, size));
  kickbench::fuzz::ExpectReadOrInputError([&] { kickbench::engine::LoadGate(path); });
  return 0;
}
