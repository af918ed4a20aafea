// Fuzz target: experiment suites (engine::ParseSuite), files named relative to experiments/.
#include "engine/suite.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  kickbench::fuzz::ExpectReadOrInputError([&] {
    kickbench::engine::ParseSuite(kickbench::fuzz::Text(data, size), KICKBENCH_SOURCE_DIR "/experiments/fuzzed.toml");
  });
  return 0;
}
