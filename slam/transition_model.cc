#include "slam/transition_model.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "slam/likelihood.h"

namespace evoloop::slam {
namespace {

// RTAB-Map rescales a column only when its place part is off by more than this.
constexpr double kNormTolerance = 1e-4;

[[noreturn]] void Invalid(const std::string& message) {
  throw std::invalid_argument("Bayes filter: " + message);
}

}  // namespace

double TransitionColumn::At(int row) const {
  for (const Entry& e : entries) {
    if (e.row == row) return e.p;
  }
  return others;
}

double TransitionColumn::Sum(int place_count) const {
  double sum = virtual_place + others * (place_count - static_cast<int>(entries.size()));
  for (const Entry& e : entries) sum += e.p;
  return sum;
}

TransitionModel::TransitionModel(const PredictionLc& prediction_lc, double virtual_place_prior) {
  float total = 0.0f;
  for (int i = 0; i < kPredictionLcSize; ++i) {
    const double v = prediction_lc[i];
    if (!(v >= 0.0 && v <= 1.0)) {
      Invalid("Bayes/PredictionLC value " + std::to_string(i + 1) + " (" + std::to_string(v) +
              ") outside [0, 1]");
    }
    values_[i] = static_cast<float>(v);  // RTAB-Map reads the curve with uStr2Float
    total = static_cast<float>(total + values_[i]);
  }
  total_ = total;
  epsilon_ = *std::min_element(values_.begin(), values_.end());
  if (!(virtual_place_prior >= 0.0 && virtual_place_prior <= 1.0)) {
    Invalid("Bayes/VirtualPlacePriorThr (" + std::to_string(virtual_place_prior) +
            ") outside [0, 1]");
  }
  virtual_place_prior_ = static_cast<float>(virtual_place_prior);
}

void TransitionModel::PlaceColumn(int self, const std::vector<RowMargin>& neighbors,
                                  int place_count, TransitionColumn* column) const {
  auto& entries = column->entries;
  entries.clear();
  int self_index = -1;
  for (const RowMargin& nb : neighbors) {
    if (nb.margin < 0 || nb.margin > kMaxMargin) {
      Invalid("margin " + std::to_string(nb.margin) + " outside [0, 16]");
    }
    if (nb.row == self) self_index = static_cast<int>(entries.size());
    entries.push_back({nb.row, values_[nb.margin + 1]});
  }
  if (self_index < 0) Invalid("place " + std::to_string(self) + " is not its own neighbour");
  column->others =
      NormalizeColumn(entries.data(), static_cast<int>(entries.size()), self_index, place_count);
  column->virtual_place = values_[0];
}

double TransitionModel::NormalizeColumn(TransitionColumn::Entry* entries, int count, int self_index,
                                        int place_count) const {
  double sum = 0.0;
  for (int i = 0; i < count; ++i) sum += entries[i].p;
  // Mass of the levels a place lacks (chain ends, STM, LTM) stays on the place itself.
  const double target = total_ - values_[0];
  if (sum < target) {
    entries[self_index].p += target - sum;
    sum = target;
  }
  // Only a curve summing below 1 gives non-neighbours anything: an even share of the rest.
  double others = 0.0;
  if (total_ < 1.0 && place_count > 0) {
    others = (1.0 - total_) / place_count;
    for (int i = 0; i < count; ++i) {
      if (entries[i].p == 0.0) {
        entries[i].p = others;
        sum += others;
      }
    }
    sum += others * std::max(0, place_count - count);
  }
  const double max_norm = 1.0 - values_[0];
  if ((sum < max_norm - kNormTolerance || sum > max_norm + kNormTolerance) && sum > 0.0) {
    const double scale = max_norm / sum;
    for (int i = 0; i < count; ++i) {
      const double p = entries[i].p * scale;
      entries[i].p = p < epsilon_ ? 0.0 : p;
    }
    others *= scale;
    if (others < epsilon_) others = 0.0;
  }
  return others;
}

void TransitionModel::VirtualPlaceColumn(int place_count, TransitionColumn* column) const {
  column->entries.clear();
  column->virtual_place = 1.0;
  column->others = 0.0;
  if (place_count < 1) return;
  if (virtual_place_prior_ > 0.0) {
    column->virtual_place = virtual_place_prior_;
    column->others = (1.0 - virtual_place_prior_) / place_count;
  } else {
    // RTAB-Map's test mode: every state equally likely.
    column->virtual_place = 1.0 / (place_count + 1);
    column->others = column->virtual_place;
  }
}

void TransitionMatrix::Build(const TransitionModel& model, const std::vector<int>& ids,
                             const NodeGraph& graph, NeighborSearch* search) {
  if (ids.empty() || ids[0] != kVirtualPlaceId) {
    Invalid("the states must start with the virtual place (-1)");
  }
  const int n = static_cast<int>(ids.size()) - 1;
  row_of_slot_.assign(graph.slot_count(), -1);
  // A state of the last build keeps its slot (checked in the graph's array): the hash lookup
  // of every id is a cache miss.
  std::vector<int>& slots = scratch_slots_;
  slots.assign(n + 1, -1);
  size_t j = 0;
  for (int k = 1; k <= n; ++k) {
    if (ids[k] <= ids[k - 1] || ids[k] <= 0) Invalid("place ids must be positive and ascending");
    while (j < ids_.size() && ids_[j] < ids[k]) ++j;
    int slot = -1;
    if (j < ids_.size() && ids_[j] == ids[k] && j < slot_of_row_.size()) {
      slot = slot_of_row_[j];
      if (slot < 0 || slot >= graph.slot_count() || graph.node(slot).id != ids[k]) slot = -1;
    }
    if (slot < 0) slot = graph.SlotOf(ids[k]);
    if (slot < 0) Invalid("place " + std::to_string(ids[k]) + " is not in the graph");
    if (graph.node(slot).in_stm) Invalid("place " + std::to_string(ids[k]) + " is in STM");
    if (graph.node(slot).intermediate) {
      Invalid("place " + std::to_string(ids[k]) + " is an intermediate node");
    }
    row_of_slot_[slot] = k;
    slots[k] = slot;
  }
  slot_of_row_.swap(slots);
  ids_ = ids;

  TransitionColumn column;
  model.VirtualPlaceColumn(n, &column);
  vp_vp_ = column.virtual_place;
  vp_others_ = column.others;
  place_vp_ = model.value(0);
  if (graph.intermediate_count() > 0) {
    by_columns_ = true;
    graph_uid_ = 0;  // the regions are not kept up to date meanwhile
    BuildColumns(model, graph, search);
    return;
  }
  by_columns_ = false;
  followed_ = graph_uid_ == graph.uid() && FollowChanges(graph, search) && UpdateStates();
  if (!followed_) {
    BuildRegions(graph, search);
    UpdateStates();
  }
  graph_uid_ = graph.uid();
  graph_changes_ = graph.change_count();
  NormalizeColumns(model);
}

void TransitionMatrix::BuildColumns(const TransitionModel& model, const NodeGraph& graph,
                                    NeighborSearch* search) {
  const int n = static_cast<int>(ids_.size()) - 1;
  virtual_place_.assign(n + 1, 0.0);
  others_.assign(n + 1, 0.0);
  spans_.assign(n + 1, Span{});
  entries_.clear();
  done_.assign(n + 1, 0);
  virtual_place_[0] = vp_vp_;
  others_[0] = vp_others_;
  done_[0] = 1;
  for (int k = 1; k <= n; ++k) {
    if (done_[k]) continue;
    group_.clear();
    const std::vector<NodeMargin>& found =
        search->Find(graph, slot_of_row_[k], TransitionModel::kMaxMargin);
    // Field by field: building an Entry and copying it stalls on store forwarding.
    raw_.resize(found.size());
    int count = 0;
    for (const NodeMargin& nm : found) {
      const int row = row_of_slot_[nm.slot];
      if (row < 0) continue;  // STM or otherwise not a place
      if (nm.margin == 0) group_.push_back(count);
      raw_[count].row = row;
      raw_[count].p = model.value(nm.margin + 1);
      ++count;
    }
    raw_.resize(count);
    // Places at margin 0 of each other (loop closures) share the neighbourhood, as RTAB-Map's
    // full build does. Only an intermediate node between them could make their own searches
    // differ; RTAB-Map then writes such a column twice, here the first write stands.
    for (int self_index : group_) {
      const int col = raw_[self_index].row;
      if (done_[col]) continue;
      const int begin = static_cast<int>(entries_.size());
      entries_.insert(entries_.end(), raw_.begin(), raw_.end());
      others_[col] = model.NormalizeColumn(entries_.data() + begin, count, self_index, n);
      virtual_place_[col] = place_vp_;
      spans_[col] = {begin, count};
      done_[col] = 1;
    }
  }
}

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
    if ((sum < max_norm - kNormTolerance || sum > max_norm + kNormTolerance) && sum > 0.0) {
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

void TransitionMatrix::Multiply(const std::vector<double>& x, std::vector<double>* y) const {
  const size_t size = ids_.size();
  y->assign(size, 0.0);
  if (by_columns_) {
    // Every place row gets each column's `others`; listed rows get their difference on top.
    double others = 0.0;
    for (size_t c = 0; c < size; ++c) {
      const double xc = x[c];
      if (xc == 0.0) continue;
      (*y)[0] += virtual_place_[c] * xc;
      const double background = others_[c];
      others += background * xc;
      const Span span = spans_[c];
      for (int i = span.begin; i < span.begin + span.count; ++i) {
        (*y)[entries_[i].row] += (entries_[i].p - background) * xc;
      }
    }
    for (size_t r = 1; r < size; ++r) (*y)[r] += others;
    return;
  }
  // Each column's weight at each margin, then every row gathers its region's (the other
  // nodes of a region, STM and removed ones, weigh 0).
  weights_.assign(nodes_.size() * kLevels, 0.0);
  double vp_row = vp_vp_ * x[0];
  double others = vp_others_ * x[0];
  for (size_t k = 1; k < size; ++k) {
    const double xc = x[k];
    if (xc == 0.0) continue;
    const int tid = tid_of_row_[k];
    vp_row += place_vp_ * xc;
    const double background = background_[tid];
    others += background * xc;
    const double* level = level_.data() + static_cast<size_t>(tid) * kLevels;
    double* weight = weights_.data() + static_cast<size_t>(tid) * kLevels;
    for (int m = 0; m < kLevels; ++m) weight[m] = (level[m] - background) * xc;
  }
  (*y)[0] = vp_row;
  const double* weights = weights_.data();
  for (size_t k = 1; k < size; ++k) {
    const int tid = tid_of_row_[k];
    const uint32_t* region = nodes_[tid].region.data();
    const size_t count = nodes_[tid].region.size();
    // Eight sums: one would wait on each addition (a region holds hundreds of entries).
    double sum[8] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
    size_t i = 0;
    for (; i + 8 <= count; i += 8) {
      for (int j = 0; j < 8; ++j) sum[j] += weights[region[i + j]];
    }
    for (; i < count; ++i) sum[0] += weights[region[i]];
    const double total =
        ((sum[0] + sum[1]) + (sum[2] + sum[3])) + ((sum[4] + sum[5]) + (sum[6] + sum[7]));
    (*y)[k] = total + (self_[tid] - level_[static_cast<size_t>(tid) * kLevels]) * x[k] + others;
  }
}

size_t TransitionMatrix::region_entries() const {
  if (by_columns_) return entries_.size();
  size_t total = 0;
  for (size_t k = 1; k < tid_of_row_.size(); ++k) total += nodes_[tid_of_row_[k]].region.size();
  return total;
}

int TransitionMatrix::IndexOf(int id) const {
  const auto it = std::lower_bound(ids_.begin(), ids_.end(), id);
  return it != ids_.end() && *it == id ? static_cast<int>(it - ids_.begin()) : -1;
}

double TransitionMatrix::At(int row_id, int col_id) const {
  const int row = IndexOf(row_id);
  const int col = IndexOf(col_id);
  if (row < 0 || col < 0) return 0.0;
  if (by_columns_) {
    if (row == 0) return virtual_place_[col];
    const Span span = spans_[col];
    for (int i = span.begin; i < span.begin + span.count; ++i) {
      if (entries_[i].row == row) return entries_[i].p;
    }
    return others_[col];
  }
  if (col == 0) return row == 0 ? vp_vp_ : vp_others_;
  if (row == 0) return place_vp_;
  const int tid = tid_of_row_[col];
  const int other = tid_of_row_[row];
  if (other == tid) return self_[tid];
  for (uint32_t entry : nodes_[tid].region) {
    if (static_cast<int>(entry / kLevels) == other) {
      return level_[static_cast<size_t>(tid) * kLevels + entry % kLevels];
    }
  }
  return background_[tid];
}

TransitionColumn TransitionMatrix::Column(int col_id) const {
  TransitionColumn column;
  const int col = IndexOf(col_id);
  if (col < 0) return column;
  if (by_columns_) {
    column.virtual_place = virtual_place_[col];
    column.others = others_[col];
    const Span span = spans_[col];
    for (int i = span.begin; i < span.begin + span.count; ++i) {
      column.entries.push_back({ids_[entries_[i].row], entries_[i].p});
    }
    return column;
  }
  if (col == 0) {
    column.virtual_place = vp_vp_;
    column.others = vp_others_;
    return column;
  }
  const int tid = tid_of_row_[col];
  column.virtual_place = place_vp_;
  column.others = background_[tid];
  for (uint32_t entry : nodes_[tid].region) {
    const int other = static_cast<int>(entry / kLevels);
    if (!nodes_[other].state) continue;
    const int row = row_of_slot_[nodes_[other].slot];
    column.entries.push_back(
        {ids_[row],
         other == tid ? self_[tid] : level_[static_cast<size_t>(tid) * kLevels + entry % kLevels]});
  }
  return column;
}

}  // namespace evoloop::slam
