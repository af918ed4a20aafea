// Fuzz target: measured kick outcomes (engine::ParseMeasuredKicks).
#include "engine/measured_data.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  kickbench::fuzz::ExpectReadOrInputError(
      [&] { kickbench::engine::ParseMeasuredKicks(kickbench::fuzz::Text(data, size), "fuzzed.csv"); });
  return 0;
}
