#ifndef EVOLOOP_SLAM_TRANSITION_MODEL_H_
#define EVOLOOP_SLAM_TRANSITION_MODEL_H_

#include <vector>

#include "slam/neighbors.h"
#include "slam/parameters.h"

namespace evoloop::slam {

// A place reached from a column's place: its row (an id or an index, as the caller keys its
// places) and its graph margin, 0..16.
struct RowMargin {
  int row;
  int margin;
};

// One column of the transition matrix: p(S_t = r | S_t-1 = this column's state).
struct TransitionColumn {
  double virtual_place = 0.0;  // the VP row
  double others = 0.0;         // every place row not in entries
  struct Entry {
    int row;
    double p;
  };
  std::vector<Entry> entries;

  // p for a place row.
  double At(int row) const;
  // The column's total over VP and place_count place rows.
  double Sum(int place_count) const;
};

// RTAB-Map's transition kernel from Bayes/PredictionLC (spec 4.3): one column per previous
// state. Values, the VP prior, their total T and smallest value are taken in float precision,
// as RTAB-Map parses and sums them, so that the decisions they drive (T < 1, which values fall
// below the smallest) are RTAB-Map's; the column arithmetic itself is in double.
class TransitionModel {
 public:
  static constexpr int kMaxMargin = kPredictionLcSize - 2;  // 16

  // Throws std::invalid_argument when a value is outside [0, 1] or not a number.
  TransitionModel(const PredictionLc& prediction_lc, double virtual_place_prior);

  // The column of place `self` among place_count places. neighbors: the places within
  // kMaxMargin of it, each once, itself at margin 0. Throws std::invalid_argument when self is
  // not among them. `column` is reused so that a caller building many columns allocates once.
  void PlaceColumn(int self, const std::vector<RowMargin>& neighbors, int place_count,
                   TransitionColumn* column) const;
  // The column of the virtual place.
  void VirtualPlaceColumn(int place_count, TransitionColumn* column) const;

  // PlaceColumn's rules in place, for builders: entries[0..count) hold each neighbour's raw
  // curve value, entries[self_index] the place itself. Returns the column's `others`.
  double NormalizeColumn(TransitionColumn::Entry* entries, int count, int self_index,
                         int place_count) const;

  double value(int index) const { return values_[index]; }  // PredictionLC[index]
  double total() const { return total_; }                   // T
  double epsilon() const { return epsilon_; }               // smallest value
  double virtual_place_prior() const { return virtual_place_prior_; }

 private:
  PredictionLc values_{};
  double total_ = 0.0;
  double epsilon_ = 0.0;
  double virtual_place_prior_ = 0.0;
};

// The transition matrix over {VP} + places in sparse columns: the columns of places reach
// about 2x16 + 1 places, every other row holds the column's `others` value (0 unless T < 1),
// so memory and the product grow linearly with the number of places.
class TransitionMatrix {
 public:
  // ids: the states, ascending, VP (-1) first, then the candidate places, every one a WM
  // node of the graph that is not intermediate. Nodes joined at margin 0 share one search, as
  // in RTAB-Map's full build. Throws std::invalid_argument when ids break these rules.
  void Build(const TransitionModel& model, const std::vector<int>& ids, const NodeGraph& graph,
             NeighborSearch* search);

  // y = P x, both indexed like ids.
  void Multiply(const std::vector<double>& x, std::vector<double>* y) const;

  const std::vector<int>& ids() const { return ids_; }
  // P[row][col] by id; 0 for an id that is not a state.
  double At(int row_id, int col_id) const;
  // A column by id, place rows keyed by id.
  TransitionColumn Column(int col_id) const;

 private:
  int IndexOf(int id) const;  // -1 when absent

  struct Span {
    int begin = 0;
    int count = 0;
  };
  std::vector<int> ids_;
  std::vector<double> virtual_place_;             // per column
  std::vector<double> others_;                    // per column
  std::vector<Span> spans_;                       // per column, into entries_
  std::vector<TransitionColumn::Entry> entries_;  // rows are indices into ids_

  // Scratch kept between builds.
  std::vector<int> row_of_slot_;
  std::vector<int> slot_of_row_;
  std::vector<char> done_;
  std::vector<TransitionColumn::Entry> raw_;  // a neighbourhood's curve values
  std::vector<int> group_;                    // indices into raw_ of its margin-0 places
  TransitionColumn column_;
};

}  // namespace evoloop::slam

#endif  // EVOLOOP_SLAM_TRANSITION_MODEL_H_
