// Vision benchmarks: feature extraction on a real 640x480 RGB-D frame, and the quantisation of
// one frame's 500 words into vocabularies of 10k, 100k and 300k words.
//   build/bin/evoloop_vision_bench [--benchmark_filter=Quantize]
// The frame comes from ../shared/data/tum_fr1_desk_pair (a synthetic texture when absent).
// Large vocabularies are filled with uniformly random descriptors: every query word is then a
// new word, and the hash tables are as full as with real words.
#include <cstdint>
#include <cstdio>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "camera/image_io.h"
#include "camera/rgbd_frame.h"
#include "slam/descriptor_index.h"
#include "slam/features.h"
#include "slam/vocabulary.h"
#include "tests/support/shared_data.h"

namespace evoloop::slam {
namespace {

camera::RgbdFrame SyntheticFrame() {
  camera::RgbdFrame frame;
  frame.intrinsics = {640, 480, 517.3, 516.5, 318.6, 255.3};
  std::mt19937 rng(7);
  frame.rgb.resize(640 * 480 * 3);
  for (int y = 0; y < 480; ++y) {
    for (int x = 0; x < 640; ++x) {
      const uint8_t v =
          static_cast<uint8_t>((((x / 12) * 37 + (y / 12) * 91) ^ (rng() & 15)) & 255);
      for (int c = 0; c < 3; ++c) frame.rgb[(y * 640 + x) * 3 + c] = v;
    }
  }
  frame.depth.assign(640 * 480, 1500);
  return frame;
}

// The first TUM fr1 frame with its depth, or a synthetic one.
const camera::RgbdFrame& BenchFrame() {
  static const camera::RgbdFrame frame = [] {
    const std::string dir = testing::SharedDataPath("tum_fr1_desk_pair/");
    std::string problem;
    auto rgb = camera::ReadRgb8(dir + "1.png", &problem);
    auto depth = camera::ReadDepthMillimetres(dir + "1_depth.png", 5000.0, &problem);
    if (!rgb || !depth) {
      std::fprintf(stderr, "shared data not found (%s): synthetic frame\n", problem.c_str());
      return SyntheticFrame();
    }
    camera::RgbdFrame f;
    f.intrinsics = {rgb->width, rgb->height, 517.3, 516.5, 318.6, 255.3};
    f.rgb = rgb->pixels;
    f.depth = depth->millimetres;
    return f;
  }();
  return frame;
}

void BM_ExtractFeatures(benchmark::State& state) {
  const camera::RgbdFrame& frame = BenchFrame();
  size_t features = 0;
  for (auto _ : state) {
    FrameFeatures f = ExtractFeatures(frame);
    features = f.size();
    benchmark::DoNotOptimize(f);
  }
  state.counters["features"] = static_cast<double>(features);
}
BENCHMARK(BM_ExtractFeatures)->Unit(benchmark::kMillisecond);

std::vector<Descriptor> RandomDescriptors(size_t n, uint32_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<Descriptor> out(n);
  for (Descriptor& d : out) {
    for (size_t i = 0; i < d.size(); i += 8) {
      const uint64_t bits = rng();
      for (size_t b = 0; b < 8; ++b) d[i + b] = static_cast<uint8_t>(bits >> (8 * b));
    }
  }
  return out;
}

// The 500 word descriptors of the real frame.
const std::vector<Descriptor>& QueryWords() {
  static const std::vector<Descriptor> words = [] {
    const FrameFeatures f = ExtractFeatures(BenchFrame());
    return std::vector<Descriptor>(f.descriptors.begin(), f.descriptors.begin() + f.word_count);
  }();
  return words;
}

// A vocabulary of `size` random words, built frame by frame (500 words each) as the SLAM does.
std::unique_ptr<Vocabulary> FilledVocabulary(size_t size, SearchStrategy strategy, int* next_node) {
  VocabularyOptions options;
  options.index.strategy = strategy;
  auto vocabulary = std::make_unique<Vocabulary>(options);
  uint32_t seed = 1;
  int node = 1;
  while (vocabulary->size() < size) {
    vocabulary->Quantize(
        RandomDescriptors(std::min<size_t>(500, size - vocabulary->size()), seed++), node++);
  }
  vocabulary->Quantize({}, node++);  // indexes the last frame's words
  *next_node = node;
  return vocabulary;
}

// Vocabulary::Quantize of one frame (multi-index hashing, the default); the frame's node is
// removed again outside the timing, so the vocabulary keeps its size.
void BM_Quantize(benchmark::State& state) {
  const size_t size = static_cast<size_t>(state.range(0));
  static std::map<size_t, std::pair<std::unique_ptr<Vocabulary>, int>> cache;
  auto& entry = cache[size];
  if (!entry.first)
    entry.first = FilledVocabulary(size, SearchStrategy::kMultiIndexHashing, &entry.second);
  Vocabulary& vocabulary = *entry.first;
  const std::vector<Descriptor>& words = QueryWords();
  size_t new_words = 0;
  for (auto _ : state) {
    const size_t before = vocabulary.size();
    std::vector<int> ids = vocabulary.Quantize(words, entry.second);
    new_words = vocabulary.size() - before;
    state.PauseTiming();
    vocabulary.RemoveNode(entry.second);
    state.ResumeTiming();
  }
  state.counters["words"] = static_cast<double>(vocabulary.size());
  state.counters["new_words"] = static_cast<double>(new_words);
}
BENCHMARK(BM_Quantize)->Arg(10000)->Arg(100000)->Arg(300000)->Unit(benchmark::kMillisecond);

// The nearest-two search behind quantisation, 500 queries: brute force (0) and multi-index
// hashing with probe radius 1 and 2.
void BM_Search500(benchmark::State& state) {
  const size_t size = static_cast<size_t>(state.range(0));
  const SearchStrategy strategy =
      state.range(1) == 0 ? SearchStrategy::kBruteForce : SearchStrategy::kMultiIndexHashing;
  DescriptorIndexOptions options;
  options.strategy = strategy;
  if (state.range(1) > 0) options.probe_radius = static_cast<int>(state.range(1));
  DescriptorIndex index(options);
  const std::vector<Descriptor> words = RandomDescriptors(size, 99);
  for (size_t i = 0; i < words.size(); ++i) index.Add(static_cast<int>(i + 1), words[i]);
  const std::vector<Descriptor>& queries = QueryWords();
  for (auto _ : state) {
    for (const Descriptor& q : queries) benchmark::DoNotOptimize(index.Search(q));
  }
  state.SetLabel(strategy == SearchStrategy::kBruteForce
                     ? "brute force"
                     : "hashing, probe radius " + std::to_string(options.probe_radius));
}
BENCHMARK(BM_Search500)
    ->ArgsProduct({{10000, 100000, 300000}, {0, 1, 2}})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace evoloop::slam

BENCHMARK_MAIN();
