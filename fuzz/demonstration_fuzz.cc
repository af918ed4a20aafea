// Fuzz target: the DMP kick's demonstration files (engine::ReadDemonstrationCsv).
#include "engine/demonstration_file.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = kickbench::fuzz::WritePrivateFile("demo.csv", kickbench::fuzz::Text(data, size));
  kickbench::fuzz::ExpectReadOrInputError([&] { kickbench::engine::ReadDemonstrationCsv(path); });
  return 0;
}
