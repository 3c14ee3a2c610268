// RTAB-Map's incremental visual vocabulary (design spec sections 2.1, 3.3-3.5; VWDictionary):
// words are ORB descriptors, each frame's descriptors are matched to the words with the
// nearest-neighbour distance ratio test and become new words when it fails, and an inverted
// index (word -> node -> count) gives the tf-idf likelihood.
#ifndef EVOLOOP_SLAM_VOCABULARY_H_
#define EVOLOOP_SLAM_VOCABULARY_H_

#include <cstddef>
#include <map>
#include <set>
#include <unordered_map>
#include <vector>

#include "slam/binary_descriptor.h"
#include "slam/descriptor_index.h"
#include "slam/features.h"

namespace evoloop::slam {

// Only the incremental dictionary (Kp/IncrementalDictionary true, the default) is provided.
struct VocabularyOptions {
  float nndr_ratio = 0.8f;                  // Kp/NndrRatio, on Hamming distances
  bool new_words_compared_together = true;  // Kp/NewWordsComparedTogether
  // Kp/NNStrategy. RTAB-Map's default kd-tree is randomised (results vary run to run); the
  // reference numbers of spec section 13 use brute force (3). Multi-index hashing is
  // deterministic and assigns nearly the same words as brute force, much faster on large
  // vocabularies.
  DescriptorIndexOptions index;
};

// Not thread-safe; the SLAM thread owns it.
class Vocabulary {
 public:
  explicit Vocabulary(const VocabularyOptions& options = {});

  // VWDictionary::addNewWords for node `node_id` (> 0): one word id per descriptor, in order.
  // A descriptor whose nearest word passes the ratio test (nearest <= ratio * second, and at
  // least two candidates) references that word, however many descriptors of the frame do;
  // otherwise it becomes a new word (ids 1, 2, ... never reused). Candidates are the words of
  // earlier frames and, with new_words_compared_together, the words this frame created so far.
  // The words of this frame join the search index at the next call (RTAB-Map's pre-update).
  std::vector<int> Quantize(const std::vector<Descriptor>& descriptors, int node_id);

  // Drops every reference of the node (it left memory) and the words no node references any
  // more. False when the node references nothing. RTAB-Map keeps such words in its database
  // and restores them when the node is retrieved from LTM; here they are gone for good.
  bool RemoveNode(int node_id);

  // The raw tf-idf score of spec 2.1 (Memory::computeLikelihood), for every candidate (VP -1
  // included if given; it stays 0):
  //   s_j = sum over unique positive w in query_word_ids of (n_wj / n_j) * log10(N / n_w)
  // with N = in_ram_nodes (WM + STM incl. the current node), n_w = nodes referencing w, n_wj =
  // its count in j, n_j = entries_per_node[j] (all of j's features, unquantised ones too;
  // candidates missing from the map count as 0 and score 0). Float arithmetic and summation
  // order as RTAB-Map's.
  std::map<int, float> RawLikelihood(const std::vector<int>& query_word_ids,
                                     const std::set<int>& candidates, size_t in_ram_nodes,
                                     const std::map<int, size_t>& entries_per_node) const;
  // The same over ascending candidates with their n_j alongside (entries[k] for
  // candidates[k]): (*scores)[k], with the same arithmetic in the same order, without maps.
  void RawLikelihood(const std::vector<int>& query_word_ids, const std::vector<int>& candidates,
                     size_t in_ram_nodes, const std::vector<size_t>& entries,
                     std::vector<float>* scores) const;

  size_t size() const { return words_.size(); }
  size_t node_count() const { return node_words_.size(); }
  int last_word_id() const { return last_word_id_; }
  bool Contains(int word_id) const { return words_.count(word_id) != 0; }
  // node -> count for a word; nullptr when the word does not exist.
  const std::map<int, int>* References(int word_id) const;
  const Descriptor* WordDescriptor(int word_id) const;
  const VocabularyOptions& options() const { return options_; }
  // The words of earlier frames (this frame's join at the next Quantize), for checks.
  const DescriptorIndex& index() const { return index_; }

 private:
  struct Word {
    Descriptor descriptor;
    std::map<int, int> references;  // node id -> count
  };

  void IndexPendingWords();
  void Reference(int word_id, int node_id);

  VocabularyOptions options_;
  std::unordered_map<int, Word> words_;
  std::unordered_map<int, std::vector<int>> node_words_;  // distinct words of each node
  std::vector<int> pending_;  // words of the last frame, not in index_ yet
  DescriptorIndex index_;
  int last_word_id_ = 0;
};

// Signature::compareTo for two nodes' word lists (negative ids = unquantised, ignored): shared
// word pairs (min of the two counts per word) over the larger count of valid words; 0 when
// either has no valid word. RTAB-Map's rehearsal similarity (spec 6.2).
float Similarity(const std::vector<int>& words_a, const std::vector<int>& words_b);

// Memory::createSignature's word list of a frame: its words quantised into `vocabulary` for
// `node_id`, followed by -1, -2, ... for the features kept for registration only.
std::vector<int> QuantizeFrame(Vocabulary& vocabulary, const FrameFeatures& features, int node_id);

}  // namespace evoloop::slam

#endif  // EVOLOOP_SLAM_VOCABULARY_H_
