#ifndef EVOLOOP_SLAM_NEIGHBORS_H_
#define EVOLOOP_SLAM_NEIGHBORS_H_

#include <cstdint>
#include <map>
#include <unordered_map>
#include <vector>

namespace evoloop::slam {

// How a link counts in the graph distance of the transition model (spec 4.2).
enum class GraphLinkType {
  kNeighbor,           // consecutive nodes (RTAB-Map kNeighbor, kNeighborMerged): margin + 1
  kLoopClosure,        // global/user closure, proximity by time, merge, virtual: same margin
  kLocalSpaceClosure,  // proximity by space: not walked by the transition model
};

struct GraphEdge {
  int slot;  // the other node
  GraphLinkType type;
};

// A node in RAM. Intermediate nodes (RTAB-Map weight -1) are never places: a graph walk goes
// through them without counting them.
struct GraphNode {
  int id = 0;  // 0 marks a free slot
  bool in_stm = false;
  bool intermediate = false;
  std::vector<GraphEdge> edges;
};

// One change to a NodeGraph's nodes or links (not to STM flags), for readers that keep graph
// distances up to date instead of walking the whole graph again (TransitionMatrix).
struct GraphChange {
  enum class Kind {
    kNodeAdded,    // slot a, no links yet
    kLinkAdded,    // slots a and b; `leaf`: the one that had no link before, or -1
    kNodeRemoved,  // slot a with its links; `degree` links, the only one to slot b
    kOther,        // anything else (a removed link, an intermediate flag): start afresh
  };
  Kind kind = Kind::kOther;
  int a = -1;
  int b = -1;
  GraphLinkType type = GraphLinkType::kNeighbor;
  int leaf = -1;
  int degree = 0;
};

// The nodes in RAM (short-term and working memory) and the links between them. A node in
// long-term memory is simply absent, and so are its links: RTAB-Map's graph walks stop at the
// LTM boundary. Nodes live in slots, stable while the node is in the graph, so that walks index
// arrays instead of hashing ids.
class NodeGraph {
 public:
  NodeGraph();
  // A copy has its own identity: readers that followed the original start afresh on it.
  NodeGraph(const NodeGraph& other);
  NodeGraph& operator=(const NodeGraph& other);

  // Throws std::invalid_argument when id <= 0 or already present.
  void AddNode(int id, bool in_stm = false, bool intermediate = false);
  // Removes the node and every link to it (transfer to LTM, deletion). Throws when absent.
  void RemoveNode(int id);
  void SetInStm(int id, bool in_stm);
  void SetIntermediate(int id, bool intermediate);
  // A symmetric link; both nodes must be present. Adding the same link twice changes nothing.
  void AddLink(int a, int b, GraphLinkType type);
  // Removes every link between a and b.
  void RemoveLink(int a, int b);

  bool Contains(int id) const { return SlotOf(id) >= 0; }
  int size() const { return static_cast<int>(slot_of_.size()); }
  std::vector<int> Ids() const;  // ascending
  // The nodes the Bayes filter takes as places: in WM, not intermediate. Ascending.
  std::vector<int> CandidateIds() const;

  // Slot access for graph walks. SlotOf is -1 for an absent id.
  int SlotOf(int id) const;
  int slot_count() const { return static_cast<int>(nodes_.size()); }
  const GraphNode& node(int slot) const { return nodes_[slot]; }
  const GraphNode& NodeOf(int id) const;  // throws when absent
  int intermediate_count() const { return intermediate_count_; }

  // The change log: `uid` tells graphs (and copies) apart, `change_count` counts every change
  // since construction. ChangesSince gives the changes after the first `count`, false when the
  // log no longer holds them all (it keeps the latest few thousand).
  uint64_t uid() const { return uid_; }
  uint64_t change_count() const { return log_first_ + log_.size(); }
  bool ChangesSince(uint64_t count, const GraphChange** begin, const GraphChange** end) const;

 private:
  GraphNode& Mutable(int id);
  static void Unlink(GraphNode& node, int slot);
  void Log(const GraphChange& change);

  std::vector<GraphNode> nodes_;
  std::unordered_map<int, int> slot_of_;
  std::vector<int> free_slots_;
  int intermediate_count_ = 0;
  uint64_t uid_ = 0;
  uint64_t log_first_ = 0;  // changes dropped from the front of log_
  std::vector<GraphChange> log_;
};

struct NodeMargin {
  int slot;
  int margin;
};

// RTAB-Map's neighbour search for the transition model (Memory::getNeighborsId with the
// arguments the Bayes filter passes): breadth-first by graph distance from a node. Neighbour
// links add 1, loop-closure links 0, proximity-by-space links are not walked; an intermediate
// node is walked without taking depth and never reported. STM nodes are walked and reported like
// WM nodes (the caller keeps only its candidates). Keeps its buffers between calls.
class NeighborSearch {
 public:
  // Every non-intermediate node within max_margin of start_slot, each once at its smallest
  // margin, the start node first at margin 0 (unless intermediate). Valid until the next call.
  const std::vector<NodeMargin>& Find(const NodeGraph& graph, int start_slot, int max_margin);

 private:
  std::vector<uint32_t> visited_;  // == stamp_: visited by the current search
  uint32_t stamp_ = 0;
  std::vector<int> current_;
  std::vector<int> next_;
  std::vector<NodeMargin> found_;
};

// Convenience: id -> margin from `id`, like RTAB-Map's getNeighborsId (STM nodes included).
std::map<int, int> GraphMargins(const NodeGraph& graph, int id, int max_margin);

}  // namespace evoloop::slam

#endif  // EVOLOOP_SLAM_NEIGHBORS_H_
