#include "slam/descriptor_index.h"

#include <cstring>
#include <stdexcept>
#include <string>

#include "slam/descriptor_codes.h"

namespace evoloop::slam {
namespace descriptor_codes {

EVOLOOP_POPCOUNT_CLONES
void ScanSlots(const Code* codes, const int* ids, const uint8_t* alive, size_t begin, size_t end,
               const Code& query, TopTwo* top) {
  for (size_t s = begin; s < end; ++s) {
    const int d = Distance(codes[s], query);
    if (d > top->distance[1] || !alive[s]) continue;
    top->Offer(d, ids[s], static_cast<uint32_t>(s));
  }
}

}  // namespace descriptor_codes

using descriptor_codes::Code;
using descriptor_codes::Distance;
using descriptor_codes::ScanSlots;
using descriptor_codes::Substring;
using descriptor_codes::TopTwo;

namespace {

// The hash-table candidates of one query. Gathering them first lets the scoring loop prefetch
// descriptors ahead: at hundreds of thousands of words each one is a cache miss.
void GatherCandidates(const uint32_t* offsets, const uint32_t* entries, size_t built,
                      const uint16_t* masks, size_t mask_count, int tables, size_t buckets,
                      size_t max_probe_bucket, const Code& query,
                      std::vector<uint32_t>* candidates) {
  candidates->clear();
  uint32_t bucket[1024];
  for (int t = 0; t < tables; ++t) {
    const uint32_t* table_offsets = offsets + t * (buckets + 1);
    const uint32_t* table_entries = entries + t * built;
    const uint32_t key = Substring(query, t);
    for (size_t m = 0; m < mask_count; ++m) {
      bucket[m] = key ^ masks[m];
      __builtin_prefetch(table_offsets + bucket[m]);
    }
    for (size_t m = 0; m < mask_count; ++m) {
      const uint32_t begin = table_offsets[bucket[m]];
      const uint32_t end = table_offsets[bucket[m] + 1];
      // masks[0] is the query's own bucket: always searched, so every descriptor within 15 bits
      // is still found. A crowded probe bucket (clustered real descriptors) costs much and
      // rarely holds the nearest word.
      if (m > 0 && max_probe_bucket > 0 && end - begin > max_probe_bucket) continue;
      candidates->insert(candidates->end(), table_entries + begin, table_entries + end);
    }
  }
}

EVOLOOP_POPCOUNT_CLONES
void ScoreCandidates(const Code* codes, const int* ids, const uint8_t* alive,
                     const std::vector<uint32_t>& candidates, const Code& query, TopTwo* top) {
  constexpr size_t kAhead = 8;
  const size_t n = candidates.size();
  for (size_t i = 0; i < n; ++i) {
    if (i + kAhead < n) __builtin_prefetch(codes + candidates[i + kAhead]);
    const uint32_t s = candidates[i];
    const int d = Distance(codes[s], query);
    if (d > top->distance[1] || top->Seen(s) || !alive[s]) continue;
    top->Offer(d, ids[s], s);
  }
}

}  // namespace

EVOLOOP_POPCOUNT_CLONES
int HammingDistance(const Descriptor& a, const Descriptor& b) {
  Code x, y;
  std::memcpy(x.data(), a.data(), sizeof(x));
  std::memcpy(y.data(), b.data(), sizeof(y));
  return Distance(x, y);
}

DescriptorIndex::DescriptorIndex(const DescriptorIndexOptions& options) : options_(options) {
  if (options_.probe_radius < 0 || options_.probe_radius > 3) {
    throw std::invalid_argument("DescriptorIndex: probe_radius must be 0..3, not " +
                                std::to_string(options_.probe_radius));
  }
  if (options_.strategy != SearchStrategy::kMultiIndexHashing) return;
  for (int bits = 0; bits <= options_.probe_radius; ++bits) {
    for (uint32_t v = 0; v < kBuckets; ++v) {
      if (__builtin_popcount(v) == bits) masks_.push_back(static_cast<uint16_t>(v));
    }
  }
}

void DescriptorIndex::Add(int id, const Descriptor& descriptor) {
  if (!slot_of_.emplace(id, static_cast<uint32_t>(codes_.size())).second) {
    throw std::invalid_argument("DescriptorIndex: id " + std::to_string(id) + " already stored");
  }
  Code code;
  std::memcpy(code.data(), descriptor.data(), sizeof(code));
  codes_.push_back(code);
  ids_.push_back(id);
  alive_.push_back(1);
  if (options_.strategy != SearchStrategy::kMultiIndexHashing) return;
  // Rebuilding costs O(size): wait for a quarter of the size (at least 1024), but not for more
  // than max_unindexed, whose linear scan every search pays.
  const size_t unindexed = codes_.size() - built_;
  size_t limit = built_ / 4 > 1024 ? built_ / 4 : 1024;
  if (limit > options_.max_unindexed) limit = options_.max_unindexed;
  if (unindexed <= limit) return;
  if (bounded()) {
    IndexTail();
  } else {
    Rebuild();
  }
}

bool DescriptorIndex::Remove(int id) {
  auto it = slot_of_.find(id);
  if (it == slot_of_.end()) return false;
  alive_[it->second] = 0;
  slot_of_.erase(it);
  ++dead_;
  if (dead_ > 1024 && dead_ > codes_.size() / 4) {
    if (options_.strategy == SearchStrategy::kMultiIndexHashing) {
      Rebuild();
    } else {
      Compact();
    }
  }
  return true;
}

void DescriptorIndex::Compact() {
  size_t out = 0;
  for (size_t s = 0; s < codes_.size(); ++s) {
    if (!alive_[s]) continue;
    codes_[out] = codes_[s];
    ids_[out] = ids_[s];
    alive_[out] = 1;
    slot_of_[ids_[out]] = static_cast<uint32_t>(out);
    ++out;
  }
  codes_.resize(out);
  ids_.resize(out);
  alive_.resize(out);
  dead_ = 0;
  built_ = 0;
  base_ = Segment{};
  recent_ = Segment{};
}

void DescriptorIndex::Rebuild() {
  Compact();
  const size_t n = codes_.size();
  if (bounded()) {
    BuildSegment(0, static_cast<uint32_t>(n), &base_);
    recent_ = Segment{};
    recent_.begin = recent_.end = static_cast<uint32_t>(n);
    built_ = n;
    return;
  }
  offsets_.assign(kTables * (kBuckets + 1), 0);
  entries_.resize(kTables * n);
  for (int t = 0; t < kTables; ++t) {
    uint32_t* table_offsets = offsets_.data() + t * (kBuckets + 1);
    for (size_t s = 0; s < n; ++s) ++table_offsets[Substring(codes_[s], t) + 1];
    for (size_t b = 0; b < kBuckets; ++b) table_offsets[b + 1] += table_offsets[b];
    // A moving write position per bucket, starting at its offset.
    std::vector<uint32_t> cursor(table_offsets, table_offsets + kBuckets);
    uint32_t* table_entries = entries_.data() + t * n;
    for (size_t s = 0; s < n; ++s) {
      table_entries[cursor[Substring(codes_[s], t)]++] = static_cast<uint32_t>(s);
    }
  }
  built_ = n;
}

NearestTwo DescriptorIndex::Search(const Descriptor& query) const {
  return Search(query, NearestTwo{}, 0.0f);
}

std::vector<NearestTwo> DescriptorIndex::Search(const std::vector<Descriptor>& queries) const {
  std::vector<NearestTwo> results;
  results.reserve(queries.size());
  std::vector<uint32_t> candidates;
  Code code;
  for (const Descriptor& q : queries) {
    std::memcpy(code.data(), q.data(), sizeof(code));
    results.push_back(bounded() ? SearchBounded(code, NearestTwo{}, 0.0f, options_.max_candidates)
                                : SearchExhaustive(code, NearestTwo{}, &candidates));
  }
  return results;
}

NearestTwo DescriptorIndex::Search(const Descriptor& query, const NearestTwo& seeds,
                                   float ratio) const {
  Code code;
  std::memcpy(code.data(), query.data(), sizeof(code));
  if (bounded()) return SearchBounded(code, seeds, ratio, options_.max_candidates);
  std::vector<uint32_t> candidates;
  return SearchExhaustive(code, seeds, &candidates);
}

NearestTwo DescriptorIndex::SearchWithBudget(const Descriptor& query, const NearestTwo& seeds,
                                             float ratio, size_t max_candidates) const {
  if (!bounded() || max_candidates == 0) return Search(query, seeds, ratio);
  Code code;
  std::memcpy(code.data(), query.data(), sizeof(code));
  return SearchBounded(code, seeds, ratio, max_candidates);
}

NearestTwo DescriptorIndex::SearchAll(const Descriptor& query) const {
  Code code;
  std::memcpy(code.data(), query.data(), sizeof(code));
  TopTwo top;
  ScanSlots(codes_.data(), ids_.data(), alive_.data(), 0, codes_.size(), code, &top);
  return top.Result();
}

NearestTwo DescriptorIndex::SearchExhaustive(const Code& code, const NearestTwo& seeds,
                                             std::vector<uint32_t>* candidates) const {
  TopTwo top;
  top.Seed(seeds);
  size_t linear_from = 0;
  if (options_.strategy == SearchStrategy::kMultiIndexHashing && built_ > 0) {
    GatherCandidates(offsets_.data(), entries_.data(), built_, masks_.data(), masks_.size(),
                     kTables, kBuckets, options_.max_probe_bucket, code, candidates);
    ScoreCandidates(codes_.data(), ids_.data(), alive_.data(), *candidates, code, &top);
    linear_from = built_;
  }
  ScanSlots(codes_.data(), ids_.data(), alive_.data(), linear_from, codes_.size(), code, &top);
  return top.Result();
}

}  // namespace evoloop::slam
