// Deterministic random numbers: seeds derived by hashing, a generator per noise source.
//
// There is no global generator. A trial seed is split into independent streams by hashing
// it with a label ("encoder", "imu", ...) through SplitMix64, so adding a noise source never
// changes the numbers another source draws. Gaussian samples use Box-Muller on the 53-bit
// uniform doubles of std::mt19937_64, so results are bit-identical on every standard library
// (std::normal_distribution is not specified bit for bit). Not thread-safe: one per thread.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>
#include <string_view>

namespace kickbench::harness {

// SplitMix64 finaliser (Steele, Lea, Flood 2014): a bijective 64-bit mix.
constexpr uint64_t Mix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// FNV-1a of a string, then mixed with `seed`: the seed of a named sub-stream.
constexpr uint64_t DeriveSeed(uint64_t seed, std::string_view label) {
  uint64_t h = 0xcbf29ce484222325ULL;
  for (char c : label) h = (h ^ static_cast<unsigned char>(c)) * 0x100000001b3ULL;
  return Mix64(seed ^ Mix64(h));
}
constexpr uint64_t DeriveSeed(uint64_t seed, uint64_t index) { return Mix64(seed ^ Mix64(index + 1)); }

class Rng {
 public:
  explicit Rng(uint64_t seed) : engine_(seed) {}
  // Uniform in [0, 1).
  double Uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  // Standard normal (Box-Muller, both values used).
  double Gaussian() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u1;
    do {
      u1 = Uniform();
    } while (u1 <= 0.0);
    const double u2 = Uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2.0 * M_PI * u2);
    has_spare_ = true;
    return r * std::cos(2.0 * M_PI * u2);
  }
  double Gaussian(double mean, double sd) { return mean + sd * Gaussian(); }

 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace kickbench::harness
