// Internal to the descriptor index (descriptor_index.cc, descriptor_index_bounded.cc): the
// 256-bit codes, their distance, and the running two nearest of one search.
#ifndef EVOLOOP_SLAM_DESCRIPTOR_CODES_H_
#define EVOLOOP_SLAM_DESCRIPTOR_CODES_H_

#include <array>
#include <climits>
#include <cstddef>
#include <cstdint>

#include "slam/descriptor_index.h"

// The scan loops are built twice on x86-64, with and without the popcount instruction (the
// Debian baseline lacks it), and the loader picks one: same results, 3-4x faster where present.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define EVOLOOP_POPCOUNT_CLONES __attribute__((target_clones("popcnt", "default")))
#else
#define EVOLOOP_POPCOUNT_CLONES
#endif

namespace evoloop::slam::descriptor_codes {

using Code = std::array<uint64_t, 4>;

inline int Distance(const Code& a, const Code& b) {
  return __builtin_popcountll(a[0] ^ b[0]) + __builtin_popcountll(a[1] ^ b[1]) +
         __builtin_popcountll(a[2] ^ b[2]) + __builtin_popcountll(a[3] ^ b[3]);
}

inline uint32_t Substring(const Code& code, int table) {
  return static_cast<uint32_t>(code[table / 4] >> (16 * (table % 4))) & 0xFFFFu;
}

// The two best (distance, id) pairs seen; a slot offered twice (found through two tables) is
// counted once.
struct TopTwo {
  int distance[2] = {INT_MAX, INT_MAX};
  int id[2] = {INT_MAX, INT_MAX};
  uint32_t slot[2] = {UINT32_MAX, UINT32_MAX};

  bool Seen(uint32_t s) const { return s == slot[0] || s == slot[1]; }
  // Neighbours found elsewhere (ids not stored here), under slots no stored one has.
  void Seed(const NearestTwo& seeds) {
    for (int k = 0; k < seeds.count; ++k) {
      Offer(seeds.neighbors[k].distance, seeds.neighbors[k].id, UINT32_MAX - 1 - k);
    }
  }
  void Offer(int d, int i, uint32_t s) {
    if (d > distance[1] || (d == distance[1] && i >= id[1])) return;
    if (d < distance[0] || (d == distance[0] && i < id[0])) {
      distance[1] = distance[0], id[1] = id[0], slot[1] = slot[0];
      distance[0] = d, id[0] = i, slot[0] = s;
    } else {
      distance[1] = d, id[1] = i, slot[1] = s;
    }
  }
  NearestTwo Result() const {
    NearestTwo result;
    for (int k = 0; k < 2 && slot[k] != UINT32_MAX; ++k) {
      result.neighbors[k] = {id[k], distance[k]};
      result.count = k + 1;
    }
    return result;
  }
};

// Scores slots [begin, end) (the unindexed tail, or everything for brute force).
void ScanSlots(const Code* codes, const int* ids, const uint8_t* alive, size_t begin, size_t end,
               const Code& query, TopTwo* top);

}  // namespace evoloop::slam::descriptor_codes

#endif  // EVOLOOP_SLAM_DESCRIPTOR_CODES_H_
