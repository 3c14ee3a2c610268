// Nearest-neighbour search over binary descriptors for the visual vocabulary: exact brute force,
// or multi-index hashing (Norouzi et al., CVPR 2012) that stays fast at hundreds of thousands of
// words. Both are deterministic: results depend only on what was added and removed, never on
// a random seed, and ties go to the lower id (as RTAB-Map's brute-force row order does).
#ifndef EVOLOOP_SLAM_DESCRIPTOR_INDEX_H_
#define EVOLOOP_SLAM_DESCRIPTOR_INDEX_H_

#include <array>
#include <cstddef>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "slam/binary_descriptor.h"
#include "slam/huge_page_allocator.h"

namespace evoloop::slam {

namespace descriptor_codes {  // descriptor_codes.h, descriptor_index_bounded.cc
struct TopTwo;
struct Scratch;
}  // namespace descriptor_codes

enum class SearchStrategy {
  kBruteForce,         // exact (RTAB-Map's Kp/NNStrategy 3)
  kMultiIndexHashing,  // approximate; exact within (probe_radius + 1) * 16 - 1 bits
};

struct DescriptorIndexOptions {
  SearchStrategy strategy = SearchStrategy::kMultiIndexHashing;
  // Bits flipped per 16-bit substring when probing the hash tables. Every stored descriptor
  // within (probe_radius + 1) * 16 - 1 bits of the query is found; farther ones usually are.
  // 1 probes 17 buckets per table, 2 probes 137.
  int probe_radius = 1;
  // Descriptors added since the last table build are scanned linearly. The tables are rebuilt
  // when more than a quarter of the indexed count (at least 1024) wait, or max_unindexed.
  size_t max_unindexed = 4096;
  // Probe buckets (all but the query's own) holding more than this many descriptors are skipped;
  // 0 = none. Measured in docs/benchmarks.md: 3 to 6 times faster quantisation on real ORB
  // words, the same loop closures on the reference sequences.
  size_t max_probe_bucket = 64;
  // Hashed candidates one search may score (each once); 0 = no bound, the exhaustive search
  // of 16-bit substrings (the index before 2026-12-13, exact over its candidates). With a
  // bound the index also hashes 64- and 32-bit substrings, scans the smallest lists first and
  // stops once no unseen descriptor can change the answer (pigeonhole: a descriptor within d
  // bits shares one of any d + 1 substrings of a level with d < its substring count). Real
  // ORB words crowd round a few patterns, where 16-bit lists hold tens of thousands of near
  // misses; the longer substrings single out the few true neighbours. A query whose answer
  // is not certain within the budget (most new words: nearest 40+ bits away, beyond what the
  // tables can certify) keeps the best of the words it scored: approximate. Measured in
  // docs/slam.md on the pipeline bench's own words: 99.2 % of ratio-test outcomes equal brute
  // force at 430k words (98.5 % with 1024, 99.6 % with 4096), 99.1 % at 853k.
  size_t max_candidates = 2048;
};

struct Neighbor {
  int id = 0;
  int distance = 0;
};

// Up to two neighbours, nearest first.
struct NearestTwo {
  std::array<Neighbor, 2> neighbors;
  int count = 0;
};

// Not thread-safe for writes; Search() may run concurrently with other Search() calls.
class DescriptorIndex {
 public:
  explicit DescriptorIndex(const DescriptorIndexOptions& options = {});

  // Throws std::invalid_argument when `id` is already stored.
  void Add(int id, const Descriptor& descriptor);
  // False when `id` is not stored.
  bool Remove(int id);
  bool Contains(int id) const { return slot_of_.count(id) != 0; }
  size_t size() const { return slot_of_.size(); }
  const DescriptorIndexOptions& options() const { return options_; }

  // The two stored descriptors nearest to `query` by Hamming distance, ties to the lower id
  // (with max_candidates, the nearest among those scored; exact when they are within d bits
  // of the query and a level certifies d, see DescriptorIndexOptions).
  NearestTwo Search(const Descriptor& query) const;
  // The same for many queries.
  std::vector<NearestTwo> Search(const std::vector<Descriptor>& queries) const;
  // The two nearest among the stored descriptors and `seeds` (neighbours found elsewhere, ids
  // not stored here), for the ratio test nearest <= ratio * second (ratio > 0): a bounded
  // search may stop as soon as no unseen descriptor can change the test's outcome or the
  // nearest id, so the second may be farther than the true second. ratio <= 0: as Search.
  NearestTwo Search(const Descriptor& query, const NearestTwo& seeds, float ratio) const;
  // The exact two nearest, every stored descriptor scored whatever the strategy: the reference
  // that checks measure the search against (slow: linear in the size).
  NearestTwo SearchAll(const Descriptor& query) const;
  // Search(query, seeds, ratio) with another candidate budget (> 0; bounded search only), for
  // measuring what the budget costs in agreement with SearchAll on the same words.
  NearestTwo SearchWithBudget(const Descriptor& query, const NearestTwo& seeds, float ratio,
                              size_t max_candidates) const;

 private:
  using Code = std::array<uint64_t, 4>;
  static constexpr int kTables = 16;  // 16 substrings of 16 bits
  static constexpr size_t kBuckets = size_t{1} << 16;

  // The bounded search's tables over a range of slots: 4 tables of 64-bit substrings, 8 of
  // 32-bit and 16 of 16-bit ones (kLevelTables), each bucket by bucket (offsets, then slots).
  static constexpr int kSegmentTables = 28;
  struct Segment {
    uint32_t begin = 0;
    uint32_t end = 0;
    int bits = 0;                                // log2 of the buckets per table (16-bit: <= 16)
    std::array<size_t, kSegmentTables> first{};  // where each table's offsets start
    std::vector<uint32_t, HugePageAllocator<uint32_t>> offsets;  // per table: buckets + 1
    std::vector<uint32_t, HugePageAllocator<uint32_t>> entries;  // per table: end - begin slots
  };

  void Rebuild();
  void Compact();
  void BuildSegment(uint32_t begin, uint32_t end, Segment* segment) const;
  void IndexTail();
  NearestTwo SearchExhaustive(const Code& query, const NearestTwo& seeds,
                              std::vector<uint32_t>* candidates) const;
  NearestTwo SearchBounded(const Code& query, const NearestTwo& seeds, float ratio,
                           size_t max_candidates) const;
  // The probe lists of every 16-bit table, smallest first, until the budget is spent.
  void ScoreSmallestFirst(const Code& query, descriptor_codes::Scratch* state, size_t* budget,
                          descriptor_codes::TopTwo* top) const;
  bool bounded() const {
    return options_.strategy == SearchStrategy::kMultiIndexHashing && options_.max_candidates > 0;
  }

  DescriptorIndexOptions options_;
  std::vector<Code, HugePageAllocator<Code>> codes_;  // by slot (read at random)
  std::vector<int> ids_;                              // by slot
  std::vector<uint8_t> alive_;                        // by slot; 0 once removed
  std::unordered_map<int, uint32_t> slot_of_;
  size_t dead_ = 0;              // removed slots not compacted yet
  size_t built_ = 0;             // slots [0, built_) are in the hash tables
  std::vector<uint16_t> masks_;  // probe masks: every 16-bit value with <= probe_radius bits
  // Exhaustive search (max_candidates 0): per table bucket start offsets (kBuckets + 1) and the
  // slots, bucket by bucket.
  std::vector<uint32_t, HugePageAllocator<uint32_t>> offsets_;
  std::vector<uint32_t, HugePageAllocator<uint32_t>> entries_;
  // Bounded search: the slots up to a full build, and those added since (rebuilt alone, so that
  // a build costs what was added rather than the whole index).
  Segment base_;
  Segment recent_;
};

}  // namespace evoloop::slam

#endif  // EVOLOOP_SLAM_DESCRIPTOR_INDEX_H_
