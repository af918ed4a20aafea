// Fuzz target: the step-response CSV of `kickbench motor fit` (robot_model::ParseStepResponses).
#include "fuzz/fuzz_util.h"
#include "robot_model/step_response_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  kickbench::fuzz::ExpectReadOrInputError(
      [&] { kickbench::robot_model::ParseStepResponses(kickbench::fuzz::Text(data, size), "fuzzed.csv"); });
  return 0;
}
