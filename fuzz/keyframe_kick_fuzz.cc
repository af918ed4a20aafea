// Fuzz target: the key-frame kick file (kickstack::ParseKeyframeKick) and the trajectory a
// parsed kick gives (the DMP's demonstration).
#include "fuzz/fuzz_util.h"
#include "kickstack/keyframe_kick.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  kickbench::fuzz::ExpectReadOrInputError([&] {
    const kickbench::kickstack::KeyframeKick kick =
        kickbench::kickstack::ParseKeyframeKick(kickbench::fuzz::Text(data, size), "fuzzed.toml");
    kickbench::kickstack::SampleKickFootTrajectory(kick);
  });
  return 0;
}
