// Fuzz target: B-Human's .kmc motion file (kickstack::ParseKmc), the curves a parsed motion
// gives (KmcTrajectory from the file's origins, sampled over its duration), and the writer's
// round trip: a parsed motion written and read again writes the same text.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "fuzz/fuzz_util.h"
#include "kickstack/kmc_motion.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace kickbench::kickstack;
  kickbench::fuzz::ExpectReadOrInputError([&] {
    const KmcMotion motion = ParseKmc(kickbench::fuzz::Text(data, size), "fuzzed.kmc");
    motion.KicksWithLeftFoot();
    const KmcTrajectory trajectory(motion, FileOrigins(motion));
    const double duration_s = trajectory.duration_s();
    for (int i = 0; i <= 20; ++i) {
      for (int c = 0; c < kNumKmcChannels; ++c) trajectory.AtTime(static_cast<KmcChannel>(c), duration_s * i / 20.0);
    }
    const std::string written = WriteKmc(motion);
    if (WriteKmc(ParseKmc(written, "rewritten.kmc")) != written) {
      std::fprintf(stderr, "fuzz: a parsed motion written and read again writes other text\n");
      std::abort();
    }
  });
  return 0;
}
