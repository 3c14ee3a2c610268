// The incremental vocabulary (VWDictionary) and its descriptor index: the ratio-test rule on
// made-up descriptors, then the 84 corridor images of rtabmap_samples (../shared/data):
// determinism, hashing against brute force, the tf-idf likelihood against samples_GT.bmp, and
// node removal.
#include "slam/vocabulary.h"

#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "camera/image_io.h"
#include "slam/descriptor_index.h"
#include "slam/features.h"
#include "tests/slam/vision_test_frames.h"
#include "tests/support/shared_data.h"

namespace evoloop::slam {
namespace {

using vision_test::CorridorDir;
using vision_test::FolderFrames;
using vision_test::TumDeskFrame;
using vision_test::TumPairDir;

// A descriptor with the first `ones` bits set.
Descriptor Bits(int ones, int offset = 0) {
  Descriptor d{};
  for (int b = offset; b < offset + ones; ++b) d[(b % 256) / 8] |= uint8_t(1u << (b % 8));
  return d;
}

Descriptor Flip(Descriptor d, std::initializer_list<int> bits) {
  for (int b : bits) d[b / 8] ^= uint8_t(1u << (b % 8));
  return d;
}

Descriptor Random(std::mt19937_64& rng) {
  Descriptor d;
  for (auto& byte : d) byte = static_cast<uint8_t>(rng());
  return d;
}

VocabularyOptions BruteForce() {
  VocabularyOptions options;
  options.index.strategy = SearchStrategy::kBruteForce;
  return options;
}

// Random descriptors are about 128 bits apart: no two pass the ratio test together.
std::vector<Descriptor> Distinct(int n) {
  std::mt19937_64 rng(11);
  std::vector<Descriptor> out;
  for (int i = 0; i < n; ++i) out.push_back(Random(rng));
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) EXPECT_GT(HammingDistance(out[i], out[j]), 100);
  }
  return out;
}

TEST(Vocabulary, RatioTestOnHammingDistances) {
  VocabularyOptions apart = BruteForce();
  apart.new_words_compared_together = false;
  Vocabulary v(apart);
  const Descriptor a = Bits(0);         // all zeros
  const Descriptor b = Bits(100);       // 100 bits from a
  const Descriptor c = Bits(100, 128);  // 100 from a, 200 from b
  EXPECT_EQ(v.Quantize({a, b, c}, 1), (std::vector<int>{1, 2, 3}));
  // 10 bits from a, >= 90 from the others: 10 <= 0.8 * 90, a match.
  EXPECT_EQ(v.Quantize({Flip(a, {1, 2, 3, 4, 5, 6, 7, 8, 9, 10})}, 2), (std::vector<int>{1}));
  // 50 bits from a and from b: 50 > 0.8 * 50, a new word.
  const Descriptor middle = Bits(50);
  EXPECT_EQ(v.Quantize({middle}, 3), (std::vector<int>{4}));
  EXPECT_EQ(v.size(), 4u);
  EXPECT_EQ(v.last_word_id(), 4);
}

TEST(Vocabulary, FirstFrameComparesItsNewWordsTogether) {
  Vocabulary v(BruteForce());
  const Descriptor a = Bits(0);
  // The second copy has one candidate (the first) and fails the test (two are needed); the
  // third has two at distance 0 and takes the lower id.
  EXPECT_EQ(v.Quantize({a, a, a}, 1), (std::vector<int>{1, 2, 1}));
  EXPECT_EQ(v.References(1)->at(1), 2);  // several descriptors of one frame on one word
  EXPECT_EQ(v.References(2)->at(1), 1);

  VocabularyOptions apart = BruteForce();
  apart.new_words_compared_together = false;
  Vocabulary w(apart);
  EXPECT_EQ(w.Quantize({a, a, a}, 1), (std::vector<int>{1, 2, 3}));
}

TEST(Vocabulary, NewWordsJoinTheIndexAfterTheirFrame) {
  VocabularyOptions apart = BruteForce();
  apart.new_words_compared_together = false;
  Vocabulary v(apart);
  const std::vector<Descriptor> words = Distinct(3);
  const Descriptor &a = words[0], &b = words[1], &c = words[2];
  v.Quantize({a, b, c}, 1);
  // The same descriptors in the next frame match the indexed words.
  EXPECT_EQ(v.Quantize({c, a, b}, 2), (std::vector<int>{3, 1, 2}));
  EXPECT_EQ(v.size(), 3u);
  EXPECT_EQ(*v.References(1), (std::map<int, int>{{1, 1}, {2, 1}}));
}

TEST(Vocabulary, RemovingANodeDropsItsReferencesAndItsOwnWords) {
  Vocabulary v(BruteForce());
  const std::vector<Descriptor> words = Distinct(4);
  const Descriptor &a = words[0], &b = words[1], &c = words[2], &d = words[3];
  EXPECT_EQ(v.Quantize({a, b, c}, 1), (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(v.Quantize({a, d}, 2), (std::vector<int>{1, 4}));  // a matches word 1
  ASSERT_EQ(v.size(), 4u);
  EXPECT_TRUE(v.RemoveNode(1));
  EXPECT_FALSE(v.RemoveNode(1));
  EXPECT_EQ(v.size(), 2u);  // words 2 and 3 had no other node
  EXPECT_TRUE(v.Contains(1));
  EXPECT_TRUE(v.Contains(4));
  EXPECT_FALSE(v.Contains(2));
  EXPECT_EQ(*v.References(1), (std::map<int, int>{{2, 1}}));
  // A dropped word's descriptor now makes a new word, with a new id.
  EXPECT_EQ(v.Quantize({b}, 3), (std::vector<int>{5}));
  // Words of a frame not indexed yet are dropped as well.
  EXPECT_TRUE(v.RemoveNode(3));
  EXPECT_FALSE(v.Contains(5));
  EXPECT_EQ(v.Quantize({b}, 4), (std::vector<int>{6}));
  EXPECT_THROW(v.Quantize({a}, 0), std::invalid_argument);
}

TEST(Vocabulary, RawLikelihoodIsTfIdfThroughTheInvertedIndex) {
  Vocabulary v(BruteForce());
  const std::vector<Descriptor> words = Distinct(4);
  const Descriptor &a = words[0], &b = words[1], &c = words[2], &d = words[3];
  // Node 1: words 1 (a), 2 (b), 3 (c). Node 2: a, a, d -> words 1 (twice) and 4.
  EXPECT_EQ(v.Quantize({a, b, c}, 1), (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(v.Quantize({a, a, d}, 2), (std::vector<int>{1, 1, 4}));
  // The query (node 3) holds words 1 and 4, with word 1 twice and an unquantised -1.
  EXPECT_EQ(v.Quantize({a, d}, 3), (std::vector<int>{1, 4}));
  const std::map<int, size_t> entries = {{1, 3}, {2, 5}, {3, 2}};  // node 2: 2 unquantised
  const auto scores = v.RawLikelihood({1, 1, 4, -1}, {-1, 1, 2}, 3, entries);
  // Word 1: n_w = 3 nodes = N, idf 0, skipped. Word 4: n_w = 2 (nodes 2, 3), idf log10(3/2),
  // node 2 holds it once among 5 entries.
  const float idf4 = std::log10(3.0f / 2.0f);
  EXPECT_EQ(scores.size(), 3u);
  EXPECT_EQ(scores.at(-1), 0.0f);
  EXPECT_EQ(scores.at(1), 0.0f);
  EXPECT_FLOAT_EQ(scores.at(2), idf4 / 5.0f);

  // With 6 nodes in RAM word 1 counts as well: node 2 holds it twice.
  const auto more = v.RawLikelihood({4, 1}, {1, 2}, 6, entries);
  const float idf1 = std::log10(6.0f / 3.0f);
  EXPECT_FLOAT_EQ(more.at(1), idf1 / 3.0f);
  EXPECT_FLOAT_EQ(more.at(2), 2.0f * idf1 / 5.0f + std::log10(6.0f / 2.0f) / 5.0f);
  // A candidate without an entry count scores 0.
  EXPECT_EQ(v.RawLikelihood({1}, {1}, 6, {}).at(1), 0.0f);
}

TEST(Vocabulary, SimilarityCountsSharedWordPairs) {
  // Shared pairs: word 1 min(2, 1) = 1, word 3 min(1, 2) = 1 -> 2 over max(4, 4) valid words.
  EXPECT_FLOAT_EQ(Similarity({1, 1, 2, 3, -1}, {1, 3, 3, 5, -1, -2}), 2.0f / 4.0f);
  EXPECT_FLOAT_EQ(Similarity({1, 2}, {1, 2}), 1.0f);
  EXPECT_EQ(Similarity({-1, -2}, {1, 2}), 0.0f);  // a bad signature
  EXPECT_EQ(Similarity({}, {}), 0.0f);
}

TEST(Vocabulary, QuantizeFrameNumbersTheRegistrationFeaturesNegatively) {
  FrameFeatures f;
  f.descriptors = {Bits(0), Bits(100), Bits(50, 60), Bits(10, 200)};
  f.keypoints.resize(4);
  f.points.resize(4);
  f.word_count = 2;
  Vocabulary v;
  EXPECT_EQ(QuantizeFrame(v, f, 1), (std::vector<int>{1, 2, -1, -2}));
  EXPECT_EQ(v.size(), 2u);
}

TEST(DescriptorIndex, HashingIsExactWithinItsGuaranteedRadius) {
  std::mt19937_64 rng(3);
  // Bounded (the default) and exhaustive (max_candidates 0) searches.
  for (size_t max_candidates : {size_t{2048}, size_t{0}}) {
    for (int radius : {0, 1, 2}) {
      DescriptorIndexOptions hashing;
      hashing.probe_radius = radius;
      hashing.max_unindexed = 256;  // rebuild often, to test the tables and the linear tail
      hashing.max_candidates = max_candidates;
      DescriptorIndex index(hashing);
      DescriptorIndex exact(DescriptorIndexOptions{SearchStrategy::kBruteForce});
      std::vector<Descriptor> stored;
      for (int i = 1; i <= 5000; ++i) {
        stored.push_back(Random(rng));
        index.Add(i, stored.back());
        exact.Add(i, stored.back());
      }
      for (int i = 1; i <= 5000; i += 2) {
        ASSERT_TRUE(index.Remove(i));
        exact.Remove(i);
      }
      EXPECT_FALSE(index.Remove(1));
      EXPECT_EQ(index.size(), 2500u);
      const int guaranteed = (radius + 1) * 16 - 1;
      std::uniform_int_distribution<int> bit(0, 255);
      for (int q = 0; q < 300; ++q) {
        Descriptor query = stored[2 * (q % 2500) + 1];  // an even id, still stored
        std::set<int> flipped;
        while (static_cast<int>(flipped.size()) < guaranteed) flipped.insert(bit(rng));
        for (int b : flipped) query[b / 8] ^= uint8_t(1u << (b % 8));
        const NearestTwo got = index.Search(query);
        const NearestTwo want = exact.Search(query);
        ASSERT_GE(got.count, 1);
        EXPECT_EQ(got.neighbors[0].id, want.neighbors[0].id);
        EXPECT_EQ(got.neighbors[0].distance, guaranteed);
      }
    }
  }
  EXPECT_THROW(DescriptorIndex(DescriptorIndexOptions{SearchStrategy::kMultiIndexHashing, 4}),
               std::invalid_argument);
  DescriptorIndex index;
  index.Add(7, Bits(3));
  EXPECT_THROW(index.Add(7, Bits(4)), std::invalid_argument);
}

// A descriptor `bits` random bits away from `d`.
Descriptor Near(const Descriptor& d, int bits, std::mt19937_64& rng) {
  std::set<int> flipped;
  std::uniform_int_distribution<int> bit(0, 255);
  while (static_cast<int>(flipped.size()) < bits) flipped.insert(bit(rng));
  Descriptor out = d;
  for (int b : flipped) out[b / 8] ^= uint8_t(1u << (b % 8));
  return out;
}

// The ratio test's outcome as Vocabulary::Quantize takes it: the nearest id, or 0 (a new word).
int Outcome(const NearestTwo& found, float ratio) {
  const bool accepted =
      found.count >= 2 && !(static_cast<float>(found.neighbors[0].distance) >
                            ratio * static_cast<float>(found.neighbors[1].distance));
  return accepted ? found.neighbors[0].id : 0;
}

// Real ORB words crowd round a few patterns: here 20000 words 16 bits from one pattern, so
// that each 16-bit substring of a query near it is shared by thousands. The bounded search
// finds the planted neighbours through the 64- and 32-bit substrings and certifies the ratio
// test's outcome, with a small budget; so does the exhaustive one, scoring the whole crowd.
TEST(DescriptorIndex, BoundedSearchDecidesTheRatioTestInACrowd) {
  std::mt19937_64 rng(5);
  const Descriptor pattern = Random(rng);
  DescriptorIndexOptions small_budget;
  small_budget.max_candidates = 512;
  DescriptorIndexOptions exhaustive;
  exhaustive.max_candidates = 0;
  DescriptorIndex bounded(small_budget), full(exhaustive);
  DescriptorIndex exact(DescriptorIndexOptions{SearchStrategy::kBruteForce});
  int id = 0;
  auto add = [&](const Descriptor& d) {
    ++id;
    bounded.Add(id, d);
    full.Add(id, d);
    exact.Add(id, d);
  };
  for (int i = 0; i < 20000; ++i) add(Near(pattern, 16, rng));
  std::vector<Descriptor> queries;
  for (int q = 0; q < 200; ++q) {
    queries.push_back(Near(pattern, 14, rng));
    // Two planted neighbours, 1..3 bits away and as far or one bit farther: rejected by the
    // ratio test when as far, accepted otherwise.
    const int nearest = 1 + q % 3;
    add(Near(queries.back(), nearest, rng));
    add(Near(queries.back(), nearest + (q / 3) % 2, rng));
  }
  for (int i = 0; i < 5000; ++i) add(Random(rng));  // and unrelated words
  int accepted = 0;
  for (const Descriptor& query : queries) {
    const int want = Outcome(exact.Search(query), 0.8f);
    EXPECT_EQ(Outcome(bounded.Search(query, NearestTwo{}, 0.8f), 0.8f), want);
    EXPECT_EQ(Outcome(full.Search(query, NearestTwo{}, 0.8f), 0.8f), want);
    accepted += want != 0;
  }
  EXPECT_GT(accepted, 50);  // both outcomes occur
  EXPECT_LT(accepted, 150);
}

// Seeds (this frame's words, not indexed yet) take part as candidates, ties to the lower id.
TEST(DescriptorIndex, SeedsJoinTheCandidates) {
  std::mt19937_64 rng(9);
  for (size_t max_candidates : {size_t{2048}, size_t{0}}) {
    DescriptorIndexOptions options;
    options.max_candidates = max_candidates;
    DescriptorIndex index(options);
    const Descriptor a = Random(rng);
    for (int i = 1; i <= 3000; ++i) index.Add(i, i == 7 ? Near(a, 5, rng) : Random(rng));
    NearestTwo seeds;
    seeds.neighbors[0] = {5001, 2};
    seeds.neighbors[1] = {5002, 5};
    seeds.count = 2;
    // Without a ratio: the exact two (a ratio may stop once the outcome is certain).
    const NearestTwo found = index.Search(a, seeds, 0.0f);
    ASSERT_EQ(found.count, 2);
    EXPECT_EQ(found.neighbors[0].id, 5001);
    EXPECT_EQ(found.neighbors[0].distance, 2);
    EXPECT_EQ(found.neighbors[1].id, 7);  // 5 bits, as the seed, and the lower id
    EXPECT_EQ(found.neighbors[1].distance, 5);
    EXPECT_EQ(Outcome(index.Search(a, seeds, 0.8f), 0.8f), 5001);
    NearestTwo one;
    one.neighbors[0] = {5001, 9};
    one.count = 1;
    const NearestTwo merged = index.Search(a, one, 0.8f);
    EXPECT_EQ(merged.neighbors[0].id, 7);
    EXPECT_EQ(merged.neighbors[1].id, 5001);
  }
}

// The corridor frames' words, extracted once per test process.
const std::vector<FrameFeatures>& CorridorWords() {
  static const std::vector<FrameFeatures> frames = [] {
    FeatureOptions appearance;  // rtabmap-console: appearance only, 500 words per frame
    appearance.keep_registration_features = false;
    std::vector<FrameFeatures> out;
    for (const camera::RgbdFrame& frame : FolderFrames(CorridorDir())) {
      out.push_back(ExtractFeatures(frame, appearance));
    }
    return out;
  }();
  return frames;
}

// Word ids of every frame, quantised in order as nodes 1..84.
std::vector<std::vector<int>> BuildCorridorVocabulary(Vocabulary& v) {
  std::vector<std::vector<int>> ids;
  int node = 1;
  for (const FrameFeatures& f : CorridorWords()) ids.push_back(QuantizeFrame(v, f, node++));
  return ids;
}

TEST(VocabularyOnRealImages, SameImageTwiceGivesTheSameWords) {
  EVOLOOP_REQUIRE_SHARED_DATA_OR_SKIP(TumPairDir());
  const FrameFeatures f = ExtractFeatures(TumDeskFrame(1));
  ASSERT_EQ(f.word_count, 500u);
  {
    VocabularyOptions apart;
    apart.new_words_compared_together = false;
    Vocabulary v(apart);
    const std::vector<int> first = QuantizeFrame(v, f, 1);
    EXPECT_EQ(v.size(), 500u);
    EXPECT_EQ(QuantizeFrame(v, f, 2), first);  // every word matched, none new
    EXPECT_EQ(v.size(), 500u);
  }
  // By default a frame's repeated patterns share words (measured: 76 of the 500 descriptors
  // match a word created earlier in the same frame, 424 words). The second time, each
  // descriptor that made a word gets it back; a repeat may now find a closer second candidate
  // and fail the ratio test (measured: 39 new words, all from repeats).
  Vocabulary v;
  const std::vector<int> first = QuantizeFrame(v, f, 1);
  const size_t words = v.size();
  EXPECT_EQ(words, 424u);
  const std::vector<int> second = QuantizeFrame(v, f, 2);
  std::set<int> seen;
  size_t repeats = 0;
  for (size_t i = 0; i < f.word_count; ++i) {
    if (seen.insert(first[i]).second) {
      EXPECT_EQ(second[i], first[i]) << i;
    } else {
      ++repeats;
    }
  }
  EXPECT_EQ(repeats, 500u - words);
  EXPECT_LE(v.size() - words, repeats);
}

TEST(VocabularyOnRealImages, CorridorVocabularyIsDeterministic) {
  EVOLOOP_REQUIRE_SHARED_DATA_OR_SKIP(CorridorDir());
  ASSERT_EQ(CorridorWords().size(), 84u);
  for (SearchStrategy strategy :
       {SearchStrategy::kMultiIndexHashing, SearchStrategy::kBruteForce}) {
    VocabularyOptions options;
    options.index.strategy = strategy;
    Vocabulary a(options), b(options);
    const auto ids_a = BuildCorridorVocabulary(a);
    const auto ids_b = BuildCorridorVocabulary(b);
    EXPECT_EQ(ids_a, ids_b);
    EXPECT_EQ(a.size(), b.size());
    EXPECT_EQ(a.last_word_id(), b.last_word_id());
    // Measured: 26756 words with brute force, 26723 with hashing (26720 exhaustive).
    EXPECT_GT(a.size(), 25000u);
    EXPECT_LT(a.size(), 28000u);
  }
}

// Names each word by the (frame, feature) that created it, so assignments can be compared
// across vocabularies whose ids drift apart after the first difference.
std::map<int, std::pair<size_t, size_t>> Origins(const std::vector<std::vector<int>>& ids) {
  std::map<int, std::pair<size_t, size_t>> origin;
  for (size_t f = 0; f < ids.size(); ++f) {
    for (size_t k = 0; k < ids[f].size(); ++k) {
      if (ids[f][k] > 0) origin.emplace(ids[f][k], std::make_pair(f, k));
    }
  }
  return origin;
}

// The share of (frame, feature) assignments equal to brute force's, and the vocabulary size.
std::pair<double, size_t> AgreementWithBruteForce(const VocabularyOptions& options) {
  Vocabulary exact(BruteForce());
  Vocabulary hashed(options);
  const auto ids_exact = BuildCorridorVocabulary(exact);
  const auto ids_hashed = BuildCorridorVocabulary(hashed);
  const auto origin_exact = Origins(ids_exact);
  const auto origin_hashed = Origins(ids_hashed);
  size_t same = 0, total = 0;
  for (size_t f = 0; f < ids_exact.size(); ++f) {
    for (size_t k = 0; k < ids_exact[f].size(); ++k) {
      ++total;
      same += origin_exact.at(ids_exact[f][k]) == origin_hashed.at(ids_hashed[f][k]);
    }
  }
  return {double(same) / double(total), hashed.size()};
}

TEST(VocabularyOnRealImages, HashingAssignsNearlyTheSameWordsAsBruteForce) {
  EVOLOOP_REQUIRE_SHARED_DATA_OR_SKIP(CorridorDir());
  const size_t exact_size = [] {
    Vocabulary exact(BruteForce());
    BuildCorridorVocabulary(exact);
    return exact.size();
  }();
  // The bounded search (the default) and the exhaustive one (max_candidates 0).
  for (size_t max_candidates : {size_t{2048}, size_t{0}}) {
    VocabularyOptions options;
    options.index.max_candidates = max_candidates;
    const auto [agreement, size] = AgreementWithBruteForce(options);
    std::printf("max_candidates %zu: %.4f of the assignments as brute force, %zu words (%zu)\n",
                max_candidates, agreement, size, exact_size);
    EXPECT_GE(agreement, 0.99);  // measured 0.9979 (bounded), 0.9978 (exhaustive)
    EXPECT_NEAR(double(size), double(exact_size), 0.01 * exact_size);
  }
}

TEST(VocabularyOnRealImages, TfIdfFindsTheFirstLapOnTheSecond) {
  EVOLOOP_REQUIRE_SHARED_DATA_OR_SKIP(CorridorDir());
  std::string problem;
  // Row i, column j white: image i+1 may close a loop on image j+1.
  const auto truth = camera::ReadRgb8(CorridorDir() + "/samples_GT.bmp", &problem);
  ASSERT_TRUE(truth.has_value()) << problem;
  ASSERT_EQ(truth->width, 84);
  auto allowed = [&](int query, int match) {
    return truth->pixels[((query - 1) * 84 + (match - 1)) * 3] > 127;
  };
  Vocabulary v;
  std::map<int, size_t> entries;
  int node = 1;
  int correct = 0, revisits = 0;
  for (const FrameFeatures& f : CorridorWords()) {
    const std::vector<int> ids = QuantizeFrame(v, f, node);
    entries[node] = ids.size();
    if (node >= 41) {  // the second lap; candidates at least 10 frames older (beyond STM)
      std::set<int> candidates;
      for (int j = 1; j <= node - 10; ++j) candidates.insert(j);
      const auto scores = v.RawLikelihood(ids, candidates, node, entries);
      int best = 0;
      float best_score = -1.0f;
      for (const auto& [j, s] : scores) {
        if (s > best_score) best = j, best_score = s;
      }
      ++revisits;
      correct += allowed(node, best);
    }
    ++node;
  }
  EXPECT_EQ(revisits, 44);
  EXPECT_GE(correct, 40) << correct << "/44";  // measured 42/44
}

TEST(VocabularyOnRealImages, RemovingNodesDropsTheWordsNoOneElseUses) {
  EVOLOOP_REQUIRE_SHARED_DATA_OR_SKIP(CorridorDir());
  Vocabulary v;
  const auto ids = BuildCorridorVocabulary(v);
  const size_t before = v.size();
  std::set<int> exclusive;  // words referenced by nodes 1..10 only
  for (int node = 1; node <= 10; ++node) {
    for (int id : ids[node - 1]) {
      if (id <= 0) continue;
      bool other = false;
      for (const auto& [n, count] : *v.References(id)) other |= n > 10;
      if (!other) exclusive.insert(id);
    }
  }
  ASSERT_GT(exclusive.size(), 1000u);
  for (int node = 1; node <= 10; ++node) EXPECT_TRUE(v.RemoveNode(node));
  EXPECT_EQ(v.size(), before - exclusive.size());
  EXPECT_EQ(v.node_count(), 74u);
  for (int id : exclusive) EXPECT_FALSE(v.Contains(id));
  for (int node = 11; node <= 84; ++node) {
    for (int id : ids[node - 1]) {
      if (id <= 0) continue;
      ASSERT_TRUE(v.Contains(id));
      for (const auto& [n, count] : *v.References(id)) EXPECT_GT(n, 10);
    }
  }
  // The first image again: its own words are gone, so it makes new ones above the old ids.
  const int last = v.last_word_id();
  const std::vector<int> again = QuantizeFrame(v, CorridorWords()[0], 85);
  size_t fresh = 0;
  for (int id : again) fresh += id > last;
  EXPECT_GT(fresh, 0u);
}

}  // namespace
}  // namespace evoloop::slam
