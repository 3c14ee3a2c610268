#ifndef EVOLOOP_GA_RANDOM_H_
#define EVOLOOP_GA_RANDOM_H_

#include <cstdint>
#include <random>

namespace evoloop::ga {

// The GA's only source of randomness. std::mt19937_64's output is fixed by the standard; the
// <random> distributions are not (libstdc++ and libc++ differ), so the helpers below draw from
// the engine directly and a seed gives the same run with any standard library.
using Rng = std::mt19937_64;

// Uniform in [0, 1) from the top 53 bits of one draw.
inline double UniformDouble(Rng& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

// Uniform in [0, n), n > 0, unbiased: draws below 2^64 mod n are rejected, so every residue
// is equally likely.
inline uint64_t UniformIndex(Rng& rng, uint64_t n) {
  const uint64_t threshold = (0 - n) % n;  // 2^64 mod n
  uint64_t x = rng();
  while (x < threshold) x = rng();
  return x % n;
}

// True with probability p (p <= 0: never, p >= 1: always); always one draw.
inline bool Bernoulli(Rng& rng, double p) { return UniformDouble(rng) < p; }

// 0 or 1 with equal probability, from the top bit of one draw.
inline uint8_t RandomBit(Rng& rng) { return static_cast<uint8_t>(rng() >> 63); }

}  // namespace evoloop::ga

#endif  // EVOLOOP_GA_RANDOM_H_
