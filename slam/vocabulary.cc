#include "slam/vocabulary.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "slam/descriptor_index.h"

namespace evoloop::slam {

Vocabulary::Vocabulary(const VocabularyOptions& options)
    : options_(options), index_(options.index) {}

void Vocabulary::IndexPendingWords() {
  for (int id : pending_) {
    auto it = words_.find(id);
    if (it != words_.end()) index_.Add(id, it->second.descriptor);
  }
  pending_.clear();
}

void Vocabulary::Reference(int word_id, int node_id) {
  auto [it, inserted] = words_.at(word_id).references.emplace(node_id, 0);
  ++it->second;
  if (inserted) node_words_[node_id].push_back(word_id);
}

std::vector<int> Vocabulary::Quantize(const std::vector<Descriptor>& descriptors, int node_id) {
  if (node_id <= 0) {
    throw std::invalid_argument("Vocabulary::Quantize: node id must be > 0, not " +
                                std::to_string(node_id));
  }
  IndexPendingWords();  // the previous frame's words, as RTAB-Map's pre-update does
  // RTAB-Map's brute-force search needs two indexed words (its k); FLANN only a built index.
  const size_t min_indexed =
      options_.index.strategy == SearchStrategy::kBruteForce ? size_t{2} : size_t{1};
  const bool search_index = index_.size() >= min_indexed;

  // This frame's new words so far, searched by brute force (k = 2, or 1 when only one).
  DescriptorIndex frame_words(DescriptorIndexOptions{SearchStrategy::kBruteForce});

  std::vector<int> word_ids;
  word_ids.reserve(descriptors.size());
  for (size_t i = 0; i < descriptors.size(); ++i) {
    const Descriptor& descriptor = descriptors[i];
    // RTAB-Map merges both lists in a multimap keyed by distance, index results first; those
    // have lower ids than this frame's words, so (distance, id) is the same order. The index
    // starts from this frame's two, which lets a bounded search stop sooner.
    NearestTwo candidates;
    if (options_.new_words_compared_together && frame_words.size() > 0) {
      candidates = frame_words.Search(descriptor);
    }
    if (search_index) candidates = index_.Search(descriptor, candidates, options_.nndr_ratio);
    const int count = candidates.count;
    const Neighbor& nearest = candidates.neighbors[0];
    const bool accepted =
        count >= 2 && !(static_cast<float>(nearest.distance) >
                        options_.nndr_ratio * static_cast<float>(candidates.neighbors[1].distance));
    if (accepted) {
      Reference(nearest.id, node_id);
      word_ids.push_back(nearest.id);
      continue;
    }
    const int id = ++last_word_id_;
    words_.emplace(id, Word{descriptor, {{node_id, 1}}});
    node_words_[node_id].push_back(id);
    pending_.push_back(id);
    if (options_.new_words_compared_together) frame_words.Add(id, descriptor);
    word_ids.push_back(id);
  }
  return word_ids;
}

bool Vocabulary::RemoveNode(int node_id) {
  auto node = node_words_.find(node_id);
  if (node == node_words_.end()) return false;
  for (int word_id : node->second) {
    auto word = words_.find(word_id);
    if (word == words_.end()) continue;
    word->second.references.erase(node_id);
    if (!word->second.references.empty()) continue;
    words_.erase(word);
    if (!index_.Remove(word_id)) {
      pending_.erase(std::remove(pending_.begin(), pending_.end(), word_id), pending_.end());
    }
  }
  node_words_.erase(node);
  return true;
}

std::map<int, float> Vocabulary::RawLikelihood(
    const std::vector<int>& query_word_ids, const std::set<int>& candidates, size_t in_ram_nodes,
    const std::map<int, size_t>& entries_per_node) const {
  // The same scores as the array version, by node id.
  const std::vector<int> ids(candidates.begin(), candidates.end());
  std::vector<size_t> entries(ids.size(), 0);
  for (size_t k = 0; k < ids.size(); ++k) {
    if (auto e = entries_per_node.find(ids[k]); e != entries_per_node.end()) entries[k] = e->second;
  }
  std::vector<float> scores;
  RawLikelihood(query_word_ids, ids, in_ram_nodes, entries, &scores);
  std::map<int, float> likelihood;
  for (size_t k = 0; k < ids.size(); ++k)
    likelihood.emplace_hint(likelihood.end(), ids[k], scores[k]);
  return likelihood;
}

void Vocabulary::RawLikelihood(const std::vector<int>& query_word_ids,
                               const std::vector<int>& candidates, size_t in_ram_nodes,
                               const std::vector<size_t>& entries,
                               std::vector<float>* scores) const {
  scores->assign(candidates.size(), 0.0f);
  if (in_ram_nodes == 0) return;
  std::vector<int> words;
  words.reserve(query_word_ids.size());
  for (int id : query_word_ids) {
    if (id > 0) words.push_back(id);
  }
  std::sort(words.begin(), words.end());
  words.erase(std::unique(words.begin(), words.end()), words.end());

  const float n_total = static_cast<float>(in_ram_nodes);
  for (int word_id : words) {
    auto word = words_.find(word_id);
    if (word == words_.end()) continue;
    const std::map<int, int>& refs = word->second.references;
    const float n_w = static_cast<float>(refs.size());
    if (n_w == 0.0f) continue;
    const float idf = std::log10(n_total / n_w);
    if (idf == 0.0f) continue;
    // Both ascending: a moving lower bound finds each referencing node among the candidates.
    auto from = candidates.begin();
    for (const auto& [node, count] : refs) {
      from = std::lower_bound(from, candidates.end(), node);
      if (from == candidates.end()) break;
      if (*from != node) continue;
      const size_t k = static_cast<size_t>(from - candidates.begin());
      if (entries[k] == 0) continue;
      (*scores)[k] += (static_cast<float>(count) * idf) / static_cast<float>(entries[k]);
    }
  }
}

const std::map<int, int>* Vocabulary::References(int word_id) const {
  auto it = words_.find(word_id);
  return it == words_.end() ? nullptr : &it->second.references;
}

const Descriptor* Vocabulary::WordDescriptor(int word_id) const {
  auto it = words_.find(word_id);
  return it == words_.end() ? nullptr : &it->second.descriptor;
}

float Similarity(const std::vector<int>& words_a, const std::vector<int>& words_b) {
  std::map<int, int> count_a;
  std::map<int, int> count_b;
  int valid_a = 0;
  int valid_b = 0;
  for (int id : words_a) {
    if (id > 0) ++count_a[id], ++valid_a;
  }
  for (int id : words_b) {
    if (id > 0) ++count_b[id], ++valid_b;
  }
  if (valid_a == 0 || valid_b == 0) return 0.0f;  // a bad signature
  int pairs = 0;
  for (const auto& [id, a] : count_a) {
    auto b = count_b.find(id);
    if (b != count_b.end()) pairs += std::min(a, b->second);
  }
  return static_cast<float>(pairs) / static_cast<float>(std::max(valid_a, valid_b));
}

std::vector<int> QuantizeFrame(Vocabulary& vocabulary, const FrameFeatures& features, int node_id) {
  std::vector<Descriptor> words(features.descriptors.begin(),
                                features.descriptors.begin() + features.word_count);
  std::vector<int> ids = vocabulary.Quantize(words, node_id);
  int negative = -1;
  for (size_t i = features.word_count; i < features.size(); ++i) ids.push_back(negative--);
  return ids;
}

}  // namespace evoloop::slam
