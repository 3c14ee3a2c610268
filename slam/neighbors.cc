#include "slam/neighbors.h"

#include <algorithm>
#include <atomic>
#include <stdexcept>
#include <string>

namespace evoloop::slam {
namespace {

[[noreturn]] void Absent(int id) {
  throw std::invalid_argument("graph: node " + std::to_string(id) + " is not in the graph");
}

constexpr size_t kLogLimit = 4096;  // changes kept; a reader further behind starts afresh

uint64_t NextUid() {
  static std::atomic<uint64_t> next{1};
  return next++;
}

}  // namespace

NodeGraph::NodeGraph() : uid_(NextUid()) {}

NodeGraph::NodeGraph(const NodeGraph& other)
    : nodes_(other.nodes_),
      slot_of_(other.slot_of_),
      free_slots_(other.free_slots_),
      intermediate_count_(other.intermediate_count_),
      uid_(NextUid()) {}

NodeGraph& NodeGraph::operator=(const NodeGraph& other) {
  if (this == &other) return *this;
  nodes_ = other.nodes_;
  slot_of_ = other.slot_of_;
  free_slots_ = other.free_slots_;
  intermediate_count_ = other.intermediate_count_;
  uid_ = NextUid();
  log_first_ = 0;
  log_.clear();
  return *this;
}

void NodeGraph::Log(const GraphChange& change) {
  if (log_.size() >= kLogLimit) {
    log_.erase(log_.begin(), log_.begin() + kLogLimit / 2);
    log_first_ += kLogLimit / 2;
  }
  log_.push_back(change);
}

bool NodeGraph::ChangesSince(uint64_t count, const GraphChange** begin,
                             const GraphChange** end) const {
  if (count < log_first_ || count > change_count()) return false;
  *begin = log_.data() + (count - log_first_);
  *end = log_.data() + log_.size();
  return true;
}

void NodeGraph::AddNode(int id, bool in_stm, bool intermediate) {
  if (id <= 0) throw std::invalid_argument("graph: node id " + std::to_string(id) + " <= 0");
  if (Contains(id)) {
    throw std::invalid_argument("graph: node " + std::to_string(id) + " is already present");
  }
  int slot = 0;
  if (free_slots_.empty()) {
    slot = static_cast<int>(nodes_.size());
    nodes_.emplace_back();
  } else {
    slot = free_slots_.back();
    free_slots_.pop_back();
  }
  GraphNode& node = nodes_[slot];
  node.id = id;
  node.in_stm = in_stm;
  node.intermediate = intermediate;
  node.edges.clear();
  slot_of_.emplace(id, slot);
  intermediate_count_ += intermediate ? 1 : 0;
  GraphChange change;
  change.kind = GraphChange::Kind::kNodeAdded;
  change.a = slot;
  Log(change);
}

void NodeGraph::RemoveNode(int id) {
  const int slot = SlotOf(id);
  if (slot < 0) Absent(id);
  GraphChange change;
  change.kind = GraphChange::Kind::kNodeRemoved;
  change.a = slot;
  change.degree = static_cast<int>(nodes_[slot].edges.size());
  if (change.degree == 1) change.b = nodes_[slot].edges[0].slot;
  Log(change);
  intermediate_count_ -= nodes_[slot].intermediate ? 1 : 0;
  for (const GraphEdge& edge : nodes_[slot].edges) Unlink(nodes_[edge.slot], slot);
  nodes_[slot] = GraphNode{};
  slot_of_.erase(id);
  free_slots_.push_back(slot);
}

void NodeGraph::SetInStm(int id, bool in_stm) { Mutable(id).in_stm = in_stm; }

void NodeGraph::SetIntermediate(int id, bool intermediate) {
  GraphNode& node = Mutable(id);
  if (node.intermediate == intermediate) return;
  intermediate_count_ += intermediate ? 1 : -1;
  node.intermediate = intermediate;
  Log(GraphChange{});  // walks through the node change: start afresh
}

void NodeGraph::AddLink(int a, int b, GraphLinkType type) {
  const int slot_a = SlotOf(a);
  const int slot_b = SlotOf(b);
  if (slot_a < 0) Absent(a);
  if (slot_b < 0) Absent(b);
  if (a == b)
    throw std::invalid_argument("graph: link from node " + std::to_string(a) + " to itself");
  auto& edges = nodes_[slot_a].edges;
  const bool present = std::any_of(edges.begin(), edges.end(), [&](const GraphEdge& e) {
    return e.slot == slot_b && e.type == type;
  });
  if (present) return;
  GraphChange change;
  change.kind = GraphChange::Kind::kLinkAdded;
  change.a = slot_a;
  change.b = slot_b;
  change.type = type;
  if (nodes_[slot_b].edges.empty()) {
    change.leaf = slot_b;
  } else if (edges.empty()) {
    change.leaf = slot_a;
  }
  Log(change);
  edges.push_back({slot_b, type});
  nodes_[slot_b].edges.push_back({slot_a, type});
}

void NodeGraph::RemoveLink(int a, int b) {
  const int slot_a = SlotOf(a);
  const int slot_b = SlotOf(b);
  if (slot_a < 0) Absent(a);
  if (slot_b < 0) Absent(b);
  Unlink(nodes_[slot_a], slot_b);
  Unlink(nodes_[slot_b], slot_a);
  Log(GraphChange{});  // distances may grow: start afresh
}

std::vector<int> NodeGraph::Ids() const {
  std::vector<int> ids;
  ids.reserve(slot_of_.size());
  for (const auto& [id, slot] : slot_of_) ids.push_back(id);
  std::sort(ids.begin(), ids.end());
  return ids;
}

std::vector<int> NodeGraph::CandidateIds() const {
  std::vector<int> ids;
  for (const auto& [id, slot] : slot_of_) {
    if (!nodes_[slot].in_stm && !nodes_[slot].intermediate) ids.push_back(id);
  }
  std::sort(ids.begin(), ids.end());
  return ids;
}

int NodeGraph::SlotOf(int id) const {
  const auto it = slot_of_.find(id);
  return it == slot_of_.end() ? -1 : it->second;
}

const GraphNode& NodeGraph::NodeOf(int id) const {
  const int slot = SlotOf(id);
  if (slot < 0) Absent(id);
  return nodes_[slot];
}

GraphNode& NodeGraph::Mutable(int id) {
  const int slot = SlotOf(id);
  if (slot < 0) Absent(id);
  return nodes_[slot];
}

void NodeGraph::Unlink(GraphNode& node, int slot) {
  auto& edges = node.edges;
  edges.erase(std::remove_if(edges.begin(), edges.end(),
                             [slot](const GraphEdge& e) { return e.slot == slot; }),
              edges.end());
}

const std::vector<NodeMargin>& NeighborSearch::Find(const NodeGraph& graph, int start_slot,
                                                    int max_margin) {
  found_.clear();
  if (visited_.size() < static_cast<size_t>(graph.slot_count())) {
    visited_.resize(graph.slot_count(), 0);
  }
  if (++stamp_ == 0) {  // wrapped: forget every old stamp
    std::fill(visited_.begin(), visited_.end(), 0);
    stamp_ = 1;
  }
  // Locals, so that the compiler need not reload them after every push.
  uint32_t* const visited = visited_.data();
  const uint32_t stamp = stamp_;
  current_.assign(1, start_slot);
  for (int margin = 0; margin <= max_margin && !current_.empty(); ++margin) {
    next_.clear();
    // current_ grows while it is walked: loop-closure links stay on this margin.
    for (size_t i = 0; i < current_.size(); ++i) {
      const int slot = current_[i];
      if (visited[slot] == stamp) continue;
      visited[slot] = stamp;
      const GraphNode& node = graph.node(slot);
      if (!node.intermediate) {
        found_.emplace_back();  // field by field: avoids a store-forwarding stall
        found_.back().slot = slot;
        found_.back().margin = margin;
      }
      for (const GraphEdge& edge : node.edges) {
        if (visited[edge.slot] == stamp || edge.type == GraphLinkType::kLocalSpaceClosure) {
          continue;
        }
        // An intermediate node's neighbours are on its own margin: it takes no depth.
        if (edge.type == GraphLinkType::kNeighbor && !node.intermediate) {
          next_.push_back(edge.slot);
        } else {
          current_.push_back(edge.slot);
        }
      }
    }
    current_.swap(next_);
  }
  return found_;
}

std::map<int, int> GraphMargins(const NodeGraph& graph, int id, int max_margin) {
  const int slot = graph.SlotOf(id);
  if (slot < 0) Absent(id);
  NeighborSearch search;
  std::map<int, int> margins;
  for (const NodeMargin& nm : search.Find(graph, slot, max_margin)) {
    margins.emplace(graph.node(nm.slot).id, nm.margin);
  }
  return margins;
}

}  // namespace evoloop::slam
