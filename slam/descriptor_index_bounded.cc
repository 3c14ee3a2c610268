// The bounded multi-index-hash search (DescriptorIndexOptions::max_candidates > 0): its tables
// of 64-, 32- and 16-bit substrings and the search that stops once the answer is certain.
#include <algorithm>
#include <cstring>
#include <vector>

#include "slam/descriptor_codes.h"
#include "slam/descriptor_index.h"

namespace evoloop::slam {
namespace descriptor_codes {

// Per-thread marks of the slots one bounded search has scored, so that a slot in several
// lists costs one distance (and one unit of the budget).
struct Scratch {
  std::vector<uint64_t> seen;
  std::vector<uint32_t> touched;        // words of `seen` that are not zero
  std::vector<const uint32_t*> probes;  // probed buckets' offsets
  std::vector<uint32_t> gathered;       // one table's probed slots
  std::vector<uint32_t> gathered_next;  // and the next table's
  std::vector<const uint32_t*> lists;   // every probed list's slots, smallest first
  std::vector<uint32_t> sizes;          // and their sizes
  std::vector<uint32_t> by_size;        // counting sort: probes of each size
};
}  // namespace descriptor_codes

using descriptor_codes::Scratch;

namespace {

using descriptor_codes::Code;
using descriptor_codes::Distance;
using descriptor_codes::ScanSlots;
using descriptor_codes::Substring;
using descriptor_codes::TopTwo;

// The bounded search's levels: 4 tables of 64-bit substrings, 8 of 32-bit, 16 of 16-bit. A
// descriptor within d bits of the query differs in at most d substrings of a level, so with
// d < the level's table count it is in one of any d + 1 of the query's lists there.
constexpr int kLevels = 3;
constexpr int kLevelTables[kLevels] = {4, 8, 16};
constexpr int kLevelFirst[kLevels] = {0, 4, 12};

inline uint32_t Hash32(uint32_t v, int bits) { return (v * 0x9E3779B1u) >> (32 - bits); }

int TableBits(int table, int bits) { return table < 12 || bits < 16 ? bits : 16; }

// Table `table`'s bucket of a 16-bit substring value (exact when the table has 2^16 buckets).
inline uint32_t Bucket16(uint32_t value, int bits) {
  return bits >= 16 ? value : Hash32(value, bits);
}

inline uint32_t BucketOf(const Code& code, int table, int bits) {
  if (table < 4) return static_cast<uint32_t>((code[table] * 0x9E3779B97F4A7C15ull) >> (64 - bits));
  if (table < 12) {
    const int t = table - 4;
    return Hash32(static_cast<uint32_t>(code[t / 2] >> (32 * (t % 2))), bits);
  }
  return Bucket16(Substring(code, table - 12), bits);
}

// The largest distance at which a descriptor not seen yet could still change the outcome of
// the ratio test on `top` (ratio > 0) or its nearest id; without a ratio, its second.
int DecisionRadius(const TopTwo& top, float ratio) {
  const int a = top.distance[0];
  const int b = top.distance[1];
  if (ratio <= 0.0f) return b;
  int x = 0;
  if (static_cast<float>(a) > ratio * static_cast<float>(b)) {
    // Rejected: a pass needs a new nearest n and a second s with n <= ratio * s, and s <= a
    // (a stays among the two), so n <= ratio * a.
    const float limit = ratio * static_cast<float>(a);
    x = limit >= 256.0f ? 256 : static_cast<int>(limit);
    while (x > 0 && static_cast<float>(x) > limit) --x;
    while (x < 256 && static_cast<float>(x + 1) <= limit) ++x;
    return x;
  }
  // Accepted: a descriptor as near changes the id, one nearer than nearest / ratio the test.
  x = a;
  if (ratio < 1.0f) {
    const float guess = static_cast<float>(a) / ratio;
    x = guess >= 256.0f ? 256 : std::max(a, static_cast<int>(guess) - 1);
    while (x > a && !(static_cast<float>(a) > ratio * static_cast<float>(x))) --x;
    while (x < 256 && static_cast<float>(a) > ratio * static_cast<float>(x + 1)) ++x;
  }
  return x;
}

// Whether every descriptor that could still change the answer has been scored: scanned[l] of
// level l's lists are done, and `balls` 16-bit substrings' every bucket within probe_radius
// bits (a descriptor within d bits has at most d / (probe_radius + 1) substrings farther; the
// unindexed tail is always done).
bool Certified(const TopTwo& top, const int* scanned, int balls, int probe_radius, float ratio) {
  if (top.slot[1] == UINT32_MAX) return false;  // fewer than two neighbours
  const int radius = DecisionRadius(top, ratio);
  for (int l = 0; l < kLevels; ++l) {
    if (radius < kLevelTables[l] && scanned[l] > radius) return true;
  }
  return radius < 16 * (probe_radius + 1) && balls > radius / (probe_radius + 1);
}

thread_local Scratch scratch;

// Scores a list of slots not seen yet; false once the budget is spent. The descriptors are
// random reads: prefetched well ahead, into the next list (which follows) as well.
EVOLOOP_POPCOUNT_CLONES
bool ScoreList(const Code* codes, const int* ids, const uint8_t* alive, const uint32_t* list,
               uint32_t count, const uint32_t* next, uint32_t next_count, const Code& query,
               Scratch* marks, size_t* budget, TopTwo* top) {
  constexpr uint32_t kAhead = 32;
  uint64_t* seen = marks->seen.data();
  for (uint32_t i = 0; i < count; ++i) {
    const uint32_t ahead = i + kAhead;
    if (ahead < count) {
      __builtin_prefetch(codes + list[ahead]);
    } else if (ahead - count < next_count) {
      __builtin_prefetch(codes + next[ahead - count]);
    }
    const uint32_t s = list[i];
    uint64_t& word = seen[s >> 6];
    const uint64_t bit = uint64_t{1} << (s & 63);
    if (word & bit) continue;
    if (word == 0) marks->touched.push_back(s >> 6);
    word |= bit;
    const int d = Distance(codes[s], query);
    // Removed slots are rare: checked only where one could win, sparing a random read.
    if (d <= top->distance[1] && alive[s]) top->Offer(d, ids[s], s);
    if (--*budget == 0) return false;
  }
  return true;
}

}  // namespace

void DescriptorIndex::IndexTail() {
  // The words since the last full build get tables of their own until they reach a quarter of
  // the full ones: each build then costs about what was added, not the whole index.
  const size_t base_count = base_.end - base_.begin;
  const size_t recent_count = codes_.size() - base_.end;
  if (base_count == 0 || recent_count * 4 > base_count) {
    Rebuild();
    return;
  }
  BuildSegment(base_.end, static_cast<uint32_t>(codes_.size()), &recent_);
  built_ = codes_.size();
}

void DescriptorIndex::BuildSegment(uint32_t begin, uint32_t end, Segment* segment) const {
  const uint32_t count = end - begin;
  int bits = 1;
  while (bits < 20 && (uint32_t{1} << (bits + 1)) <= count) ++bits;  // about 1..2 per bucket
  bits = std::max(bits, 8);
  segment->begin = begin;
  segment->end = end;
  segment->bits = bits;
  size_t total = 0;
  for (int k = 0; k < kSegmentTables; ++k) {
    segment->first[k] = total;
    total += (size_t{1} << TableBits(k, bits)) + 1;
  }
  segment->offsets.assign(total, 0);
  segment->entries.resize(size_t{kSegmentTables} * count);
  std::vector<uint32_t> keys(count);
  std::vector<uint32_t> cursor;
  for (int k = 0; k < kSegmentTables; ++k) {
    const size_t buckets = size_t{1} << TableBits(k, bits);
    uint32_t* offsets = segment->offsets.data() + segment->first[k];
    for (uint32_t i = 0; i < count; ++i) {
      keys[i] = BucketOf(codes_[begin + i], k, TableBits(k, bits));
      ++offsets[keys[i] + 1];
    }
    for (size_t b = 0; b < buckets; ++b) offsets[b + 1] += offsets[b];
    cursor.assign(offsets, offsets + buckets);
    uint32_t* entries = segment->entries.data() + static_cast<size_t>(k) * count;
    for (uint32_t i = 0; i < count; ++i) entries[cursor[keys[i]]++] = begin + i;
  }
}

NearestTwo DescriptorIndex::SearchBounded(const Code& query, const NearestTwo& seeds, float ratio,
                                          size_t max_candidates) const {
  TopTwo top;
  top.Seed(seeds);
  ScanSlots(codes_.data(), ids_.data(), alive_.data(), built_, codes_.size(), query, &top);
  if (built_ == 0) return top.Result();
  Scratch& marks = scratch;
  if (marks.seen.size() < (codes_.size() + 63) / 64) marks.seen.resize((codes_.size() + 63) / 64);
  const Segment* segments[2] = {&base_, &recent_};
  // Every table's bucket in both segments first, prefetched together: each is a cache miss.
  const uint32_t* bucket[kSegmentTables][2] = {};
  for (int k = 0; k < kSegmentTables; ++k) {
    for (int g = 0; g < 2; ++g) {
      const Segment& seg = *segments[g];
      if (seg.end == seg.begin) continue;
      bucket[k][g] = seg.offsets.data() + seg.first[k] + BucketOf(query, k, TableBits(k, seg.bits));
      __builtin_prefetch(bucket[k][g]);
    }
  }
  size_t budget = max_candidates;
  int scanned[kLevels] = {0, 0, 0};
  int own_order[kTables];  // the 16-bit tables, smallest own list first
  for (int t = 0; t < kTables; ++t) own_order[t] = t;
  bool more = true;  // budget left and not certified
  // Level by level, each level's lists smallest first: a small list is a rare substring.
  for (int l = 0; l < kLevels && more; ++l) {
    struct List {
      uint32_t size;
      int table;
      const uint32_t* slots[2];
      uint32_t count[2];
    } lists[16];
    const int tables = kLevelTables[l];
    for (int j = 0; j < tables; ++j) {
      const int k = kLevelFirst[l] + j;
      List list{0, k, {nullptr, nullptr}, {0, 0}};
      for (int g = 0; g < 2; ++g) {
        if (bucket[k][g] == nullptr) continue;
        const Segment& seg = *segments[g];
        list.slots[g] =
            seg.entries.data() + static_cast<size_t>(k) * (seg.end - seg.begin) + bucket[k][g][0];
        list.count[g] = bucket[k][g][1] - bucket[k][g][0];
        list.size += list.count[g];
      }
      for (int g = 0; g < 2; ++g) {
        if (list.count[g] > 0) __builtin_prefetch(list.slots[g]);  // another miss: in flight too
      }
      lists[j] = list;
      for (int i = j; i > 0 && lists[i].size < lists[i - 1].size; --i) {
        std::swap(lists[i], lists[i - 1]);
      }
    }
    if (l == kLevels - 1) {
      for (int j = 0; j < tables; ++j) own_order[j] = lists[j].table - kLevelFirst[l];
    }
    for (int j = 0; j < tables && more; ++j) {
      if (Certified(top, scanned, 0, 0, ratio)) {
        more = false;
        break;
      }
      // The list after this one, to prefetch into: the other segment's, or the next table's.
      for (int g = 0; g < 2 && more; ++g) {
        const uint32_t* next = nullptr;
        uint32_t next_count = 0;
        if (g == 0) {
          next = lists[j].slots[1], next_count = lists[j].count[1];
        } else if (j + 1 < tables) {
          next = lists[j + 1].slots[0], next_count = lists[j + 1].count[0];
        }
        more = ScoreList(codes_.data(), ids_.data(), alive_.data(), lists[j].slots[g],
                         lists[j].count[g], next, next_count, query, &marks, &budget, &top);
      }
      if (more) ++scanned[l];
    }
  }
  // Then the neighbouring buckets of the 16-bit substrings (every descriptor within
  // (probe_radius + 1) * 16 - 1 bits is in one of them unless crowded ones are skipped). Each
  // bucket's offsets and its slots are cache misses, fetched ahead of their use.
  if (more && masks_.size() > 1 && !Certified(top, scanned, 0, 0, ratio)) {
    const size_t probes = (masks_.size() - 1) * 2;
    std::vector<const uint32_t*>& offsets_of = marks.probes;  // 4 tables' buckets, in turn
    offsets_of.assign(4 * probes, nullptr);
    auto locate = [&](int j) {  // prefetches table own_order[j]'s bucket offsets
      const int t = own_order[j];
      const int k = kLevelFirst[kLevels - 1] + t;
      const uint32_t key = Substring(query, t);
      const uint32_t** buckets = offsets_of.data() + (j % 4) * probes;
      for (size_t m = 1; m < masks_.size(); ++m) {
        for (int g = 0; g < 2; ++g) {
          const Segment& seg = *segments[g];
          const uint32_t* b = nullptr;
          if (seg.end != seg.begin) {
            b = seg.offsets.data() + seg.first[k] +
                Bucket16(key ^ masks_[m], TableBits(k, seg.bits));
            __builtin_prefetch(b);
          }
          buckets[(m - 1) * 2 + g] = b;
        }
      }
    };
    auto list_of = [&](int j, size_t p, uint32_t* size) -> const uint32_t* {
      const uint32_t* b = offsets_of[(j % 4) * probes + p];
      if (b == nullptr) return nullptr;
      *size = b[1] - b[0];
      const Segment& seg = *segments[p % 2];
      const int k = kLevelFirst[kLevels - 1] + own_order[j];
      return seg.entries.data() + static_cast<size_t>(k) * (seg.end - seg.begin) + b[0];
    };
    auto fetch_lists = [&](int j) {  // prefetches table own_order[j]'s slots
      for (size_t p = 0; p < probes; ++p) {
        uint32_t size = 0;
        const uint32_t* list = list_of(j, p, &size);
        if (list != nullptr && size > 0 &&
            (options_.max_probe_bucket == 0 || size <= options_.max_probe_bucket)) {
          __builtin_prefetch(list);
        }
      }
    };
    // Appends a table's small lists; false when a crowded one was skipped.
    auto gather = [&](int j, std::vector<uint32_t>* gathered) {
      bool whole = true;
      for (size_t p = 0; p < probes; ++p) {
        uint32_t size = 0;
        const uint32_t* list = list_of(j, p, &size);
        if (list == nullptr) continue;
        if (options_.max_probe_bucket > 0 && size > options_.max_probe_bucket) {
          whole = false;
          continue;
        }
        gathered->insert(gathered->end(), list, list + size);
      }
      return whole;
    };
    if (top.slot[1] == UINT32_MAX ||
        DecisionRadius(top, ratio) >= 16 * (options_.probe_radius + 1)) {
      // No table can certify a radius this large (a query far from every word): the budget
      // goes to the smallest lists of all tables first, where a slot is most likely a near
      // word (a small bucket is a rare substring). Offsets and slots are cache misses: all
      // fetched before they are read.
      ScoreSmallestFirst(query, &marks, &budget, &top);
    } else {
      // Table by table in the order of their own lists, so that complete tables certify the
      // outcome sooner: offsets fetched three tables ahead, slots two ahead, and the next
      // table's slots gathered before this one's are scored (prefetched across them).
      locate(0);
      locate(1);
      fetch_lists(0);
      locate(2);
      fetch_lists(1);
      std::vector<uint32_t>* slots[2] = {&marks.gathered, &marks.gathered_next};
      slots[0]->clear();
      bool whole[2] = {gather(0, slots[0]), false};
      int complete = 0;
      for (int j = 0; j < kTables && more; ++j) {
        if (Certified(top, scanned, complete, options_.probe_radius, ratio)) break;
        std::vector<uint32_t>& current = *slots[j % 2];
        std::vector<uint32_t>& next = *slots[(j + 1) % 2];
        next.clear();
        if (j + 1 < kTables) whole[(j + 1) % 2] = gather(j + 1, &next);
        if (j + 2 < kTables) fetch_lists(j + 2);
        if (j + 3 < kTables) locate(j + 3);
        more = ScoreList(codes_.data(), ids_.data(), alive_.data(), current.data(),
                         static_cast<uint32_t>(current.size()), next.data(),
                         static_cast<uint32_t>(next.size()), query, &marks, &budget, &top);
        if (more && whole[j % 2]) ++complete;
      }
    }
  }
  for (uint32_t w : marks.touched) marks.seen[w] = 0;
  marks.touched.clear();
  return top.Result();
}

void DescriptorIndex::ScoreSmallestFirst(const Code& query, descriptor_codes::Scratch* state,
                                         size_t* budget, TopTwo* top) const {
  Scratch& marks = *state;  // the thread's marks, as SearchBounded's
  const Segment* segments[2] = {&base_, &recent_};
  std::vector<const uint32_t*>& offsets_of = marks.probes;
  offsets_of.clear();
  for (int t = 0; t < kTables; ++t) {
    const int k = kLevelFirst[kLevels - 1] + t;
    const uint32_t key = Substring(query, t);
    for (size_t m = 1; m < masks_.size(); ++m) {
      for (int g = 0; g < 2; ++g) {
        const Segment& seg = *segments[g];
        if (seg.end == seg.begin) continue;
        const uint32_t* b =
            seg.offsets.data() + seg.first[k] + Bucket16(key ^ masks_[m], TableBits(k, seg.bits));
        __builtin_prefetch(b);
        offsets_of.push_back(b);
        offsets_of.push_back(seg.entries.data() + static_cast<size_t>(k) * (seg.end - seg.begin));
      }
    }
  }
  // Sizes, then a counting sort by size (crowded lists skipped, as the exhaustive search does;
  // without a limit, lists above kClasses - 1 keep their order at the end).
  constexpr uint32_t kClasses = 65;
  const uint32_t limit =
      options_.max_probe_bucket > 0 ? static_cast<uint32_t>(options_.max_probe_bucket) : UINT32_MAX;
  uint32_t count[kClasses + 1] = {};
  marks.lists.clear();
  marks.sizes.clear();
  for (size_t p = 0; p < offsets_of.size(); p += 2) {
    const uint32_t* b = offsets_of[p];
    const uint32_t size = b[1] - b[0];
    if (size == 0 || size > limit) continue;
    const uint32_t* list = offsets_of[p + 1] + b[0];
    __builtin_prefetch(list);
    marks.lists.push_back(list);
    marks.sizes.push_back(size);
    ++count[std::min(size, kClasses - 1) + 1];
  }
  for (uint32_t c = 0; c < kClasses; ++c) count[c + 1] += count[c];
  marks.by_size.resize(marks.lists.size());
  for (uint32_t i = 0; i < marks.lists.size(); ++i) {
    marks.by_size[count[std::min(marks.sizes[i], kClasses - 1)]++] = i;
  }
  // Gathered in that order a budget's worth at a time (slots seen before cost nothing, so a
  // chunk may leave budget for the next), and scored in one pass that prefetches across lists.
  std::vector<uint32_t>& gathered = marks.gathered;
  size_t next = 0;
  while (next < marks.by_size.size() && *budget > 0) {
    gathered.clear();
    while (next < marks.by_size.size() && gathered.size() < *budget) {
      const uint32_t i = marks.by_size[next++];
      gathered.insert(gathered.end(), marks.lists[i], marks.lists[i] + marks.sizes[i]);
    }
    if (!ScoreList(codes_.data(), ids_.data(), alive_.data(), gathered.data(),
                   static_cast<uint32_t>(gathered.size()), nullptr, 0, query, &marks, budget,
                   top)) {
      break;
    }
  }
}

}  // namespace evoloop::slam
