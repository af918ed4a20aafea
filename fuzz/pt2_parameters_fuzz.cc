// Fuzz target: the PT2 parameter file (robot_model::ParsePt2Toml).
#include "fuzz/fuzz_util.h"
#include "robot_model/pt2_parameters_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  kickbench::fuzz::ExpectReadOrInputError(
      [&] { kickbench::robot_model::ParsePt2Toml(kickbench::fuzz::Text(data, size), "fuzzed.toml"); });
  return 0;
}
