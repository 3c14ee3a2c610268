// TransitionMatrix by regions (graphs without intermediate nodes): every node's neighbourhood
// within margin 16, built once and then brought up to date from the graph's change log, and
// the column values per margin that the product gathers.
#include <algorithm>
#include <vector>

#include "slam/transition_model.h"

namespace evoloop::slam {

void TransitionMatrix::BuildRegions(const NodeGraph& graph, NeighborSearch* search) {
  nodes_.clear();
  removed_ = 0;
  tid_of_slot_.assign(graph.slot_count(), -1);
  for (int slot = 0; slot < graph.slot_count(); ++slot) {
    if (graph.node(slot).id == 0) continue;  // a free slot
    tid_of_slot_[slot] = static_cast<int>(nodes_.size());
    nodes_.emplace_back();
    nodes_.back().slot = slot;
  }
  for (int tid = 0; tid < static_cast<int>(nodes_.size()); ++tid) WalkRegion(tid, graph, search);
}

bool TransitionMatrix::WalkRegion(int tid, const NodeGraph& graph, NeighborSearch* search) {
  Node& node = nodes_[tid];
  node.region.clear();
  node.states.fill(0);
  for (const NodeMargin& nm : search->Find(graph, node.slot, TransitionModel::kMaxMargin)) {
    const int other = nm.slot < static_cast<int>(tid_of_slot_.size()) ? tid_of_slot_[nm.slot] : -1;
    if (other < 0) return false;
    node.region.push_back(static_cast<uint32_t>(other * kLevels + nm.margin));
    if (nodes_[other].state) ++node.states[nm.margin];
  }
  return true;
}

void TransitionMatrix::AttachLeaf(int leaf, int anchor, int weight) {
  // The leaf's only link is to the anchor: it is one link further from everything than the
  // anchor, and no path between two other nodes goes through it.
  nodes_[leaf].region.assign(1, static_cast<uint32_t>(leaf * kLevels));
  nodes_[leaf].states.fill(0);
  if (nodes_[leaf].state) nodes_[leaf].states[0] = 1;
  const size_t size = nodes_[anchor].region.size();
  for (size_t i = 0; i < size; ++i) {
    const uint32_t entry = nodes_[anchor].region[i];
    const int other = static_cast<int>(entry / kLevels);
    const int margin = static_cast<int>(entry % kLevels) + weight;
    if (margin > TransitionModel::kMaxMargin || other == leaf) continue;
    Node& node = nodes_[other];
    if (node.slot < 0) continue;
    nodes_[leaf].region.push_back(static_cast<uint32_t>(other * kLevels + margin));
    node.region.push_back(static_cast<uint32_t>(leaf * kLevels + margin));
    if (node.state) ++nodes_[leaf].states[margin];
    if (nodes_[leaf].state) ++node.states[margin];
  }
}

bool TransitionMatrix::FollowChanges(const NodeGraph& graph, NeighborSearch* search) {
  const GraphChange* begin = nullptr;
  const GraphChange* end = nullptr;
  if (!graph.ChangesSince(graph_changes_, &begin, &end)) return false;
  auto tid_of = [this](int slot) {
    return slot >= 0 && slot < static_cast<int>(tid_of_slot_.size()) ? tid_of_slot_[slot] : -1;
  };
  std::vector<int> linked;  // both ends of links that are not a new leaf's
  for (const GraphChange* c = begin; c != end; ++c) {
    switch (c->kind) {
      case GraphChange::Kind::kNodeAdded: {
        if (c->a >= static_cast<int>(tid_of_slot_.size())) tid_of_slot_.resize(c->a + 1, -1);
        if (tid_of_slot_[c->a] >= 0) return false;
        tid_of_slot_[c->a] = static_cast<int>(nodes_.size());
        nodes_.emplace_back();
        nodes_.back().slot = c->a;
        nodes_.back().region.assign(1, static_cast<uint32_t>(tid_of_slot_[c->a] * kLevels));
        break;
      }
      case GraphChange::Kind::kLinkAdded: {
        if (c->type == GraphLinkType::kLocalSpaceClosure) break;  // not a path
        const int a = tid_of(c->a);
        const int b = tid_of(c->b);
        if (a < 0 || b < 0) return false;
        const int weight = c->type == GraphLinkType::kNeighbor ? 1 : 0;
        if (c->leaf == c->b) {
          AttachLeaf(b, a, weight);
        } else if (c->leaf == c->a) {
          AttachLeaf(a, b, weight);
        } else {
          linked.push_back(a);
          linked.push_back(b);
        }
        break;
      }
      case GraphChange::Kind::kNodeRemoved: {
        const int tid = tid_of(c->a);
        if (tid < 0 || c->degree > 1) return false;  // distances between others may grow
        SetState(tid, false);
        nodes_[tid].slot = -1;
        nodes_[tid].region.clear();
        tid_of_slot_[c->a] = -1;
        ++removed_;
        break;
      }
      case GraphChange::Kind::kOther:
        return false;
    }
  }
  if (removed_ > 1024 && removed_ * 2 > nodes_.size()) return false;  // mostly stale entries
  if (linked.empty()) return true;
  // A new link shortens only paths through it: every node whose region changes is within
  // margin 16 of an end (before the link, and distances only shrank), so in its region.
  if (stamp_.size() < nodes_.size()) stamp_.resize(nodes_.size(), 0);
  if (++stamp_value_ == 0) {
    std::fill(stamp_.begin(), stamp_.end(), 0);
    stamp_value_ = 1;
  }
  std::vector<int> changed;
  for (int end_tid : linked) {
    if (nodes_[end_tid].slot < 0) return false;
    for (uint32_t entry : nodes_[end_tid].region) {
      const int tid = static_cast<int>(entry / kLevels);
      if (stamp_[tid] == stamp_value_ || nodes_[tid].slot < 0) continue;
      stamp_[tid] = stamp_value_;
      changed.push_back(tid);
    }
  }
  for (int tid : changed) {
    if (!WalkRegion(tid, graph, search)) return false;
  }
  return true;
}

void TransitionMatrix::SetState(int tid, bool state) {
  Node& node = nodes_[tid];
  if (node.state == state) return;
  node.state = state;
  const int delta = state ? 1 : -1;
  for (uint32_t entry : node.region) {
    nodes_[entry / kLevels].states[entry % kLevels] += delta;
  }
}

bool TransitionMatrix::UpdateStates() {
  const int n = static_cast<int>(ids_.size()) - 1;
  tid_of_row_.assign(n + 1, -1);
  for (int k = 1; k <= n; ++k) {
    const int slot = slot_of_row_[k];
    const int tid = slot < static_cast<int>(tid_of_slot_.size()) ? tid_of_slot_[slot] : -1;
    if (tid < 0 || nodes_[tid].slot != slot) return false;
    tid_of_row_[k] = tid;
  }
  for (int tid = 0; tid < static_cast<int>(nodes_.size()); ++tid) {
    const int slot = nodes_[tid].slot;
    SetState(tid, slot >= 0 && row_of_slot_[slot] > 0);
  }
  return true;
}

void TransitionMatrix::NormalizeColumns(const TransitionModel& model) {
  // TransitionModel::NormalizeColumn's rules, with every entry at one margin taken at once.
  const int n = static_cast<int>(ids_.size()) - 1;
  level_.assign(nodes_.size() * kLevels, 0.0);
  self_.assign(nodes_.size(), 0.0);
  background_.assign(nodes_.size(), 0.0);
  const double target = model.total() - model.value(0);
  const double max_norm = 1.0 - model.value(0);
  const double spread = model.total() < 1.0 && n > 0 ? (1.0 - model.total()) / n : 0.0;
  for (int k = 1; k <= n; ++k) {
    const int tid = tid_of_row_[k];
    const std::array<int, kLevels>& states = nodes_[tid].states;
    double sum = 0.0;
    int count = 0;
    for (int m = 0; m < kLevels; ++m) {
      sum += states[m] * model.value(m + 1);
      count += states[m];
    }
    // Mass of the levels a place lacks (chain ends, STM, LTM) stays on the place itself.
    double self = model.value(1);
    if (sum < target) {
      self += target - sum;
      sum = target;
    }
    // Only a curve summing below 1 gives the entries without a value, and the places beyond
    // margin 16, an even share of the rest.
    if (spread > 0.0) {
      int zeros = self == 0.0 ? 1 : 0;
      for (int m = 0; m < kLevels; ++m) {
        if (model.value(m + 1) == 0.0) zeros += states[m] - (m == 0 ? 1 : 0);
      }
      sum += spread * zeros + spread * std::max(0, n - count);
    }
    double scale = 1.0;
    if ((sum < max_norm - TransitionModel::kNormTolerance ||
         sum > max_norm + TransitionModel::kNormTolerance) &&
        sum > 0.0) {
      scale = max_norm / sum;
    }
    auto scaled = [&](double p) {
      if (scale == 1.0) return p;
      const double q = p * scale;
      return q < model.epsilon() ? 0.0 : q;
    };
    double* level = level_.data() + static_cast<size_t>(tid) * kLevels;
    for (int m = 0; m < kLevels; ++m) {
      const double value = model.value(m + 1);
      level[m] = scaled(value == 0.0 ? spread : value);
    }
    self_[tid] = scaled(self == 0.0 ? spread : self);
    background_[tid] = scaled(spread);
  }
}

}  // namespace evoloop::slam
