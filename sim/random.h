#ifndef EVOLOOP_SIM_RANDOM_H_
#define EVOLOOP_SIM_RANDOM_H_

#include <cstdint>
#include <random>

namespace evoloop::sim {

// Mixes two values into a new seed (SplitMix64 finaliser), so that every stream of random
// draws is a pure function of (seed, what it is for).
inline uint64_t MixSeed(uint64_t a, uint64_t b) {
  uint64_t z = a + 0x9E3779B97F4A7C15ULL * (b + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

// A fast stream of 64-bit random words for per-pixel noise: SplitMix64, fully specified and
// portable like std::mt19937_64, and several times faster per word.
class NoiseStream {
 public:
  explicit NoiseStream(uint64_t seed) : state_(seed) {}
  uint64_t Next() {
    uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }

 private:
  uint64_t state_;
};

// Random draws with portable results: std::mt19937_64's raw output is specified by the
// standard, std's distributions are not, so the mapping to ranges is our own.
class Random {
 public:
  explicit Random(uint64_t seed) : engine_(seed) {}

  uint64_t Bits() { return engine_(); }
  // [0, 1) with 53 random bits.
  double Uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  // An integer in [lo, hi].
  int Int(int lo, int hi) {
    if (hi <= lo) return lo;
    return lo + static_cast<int>((engine_() >> 32) * static_cast<uint64_t>(hi - lo + 1) >> 32);
  }
  bool Chance(double p) { return Uniform() < p; }

 private:
  std::mt19937_64 engine_;
};

}  // namespace evoloop::sim

#endif  // EVOLOOP_SIM_RANDOM_H_
