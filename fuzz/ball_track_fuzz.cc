// Fuzz target: measured ball tracks (engine::ParseBallTrack).
#include "engine/measured_data.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  kickbench::fuzz::ExpectReadOrInputError(
      [&] { kickbench::engine::ParseBallTrack(kickbench::fuzz::Text(data, size), "fuzzed.csv"); });
  return 0;
}
