#ifndef EVOLOOP_SLAM_LIKELIHOOD_H_
#define EVOLOOP_SLAM_LIKELIHOOD_H_

#include <map>
#include <vector>

namespace evoloop::slam {

// The id of the virtual place ("the current frame is a new place") in every id-keyed map.
inline constexpr int kVirtualPlaceId = -1;

// Rtabmap/VirtualPlaceLikelihoodRatio: how the virtual place's likelihood is made.
enum class VirtualPlaceLikelihoodMode {
  kMeanOverStdDev = 0,          // L_VP = mean/stddev + 1 (RTAB-Map's default)
  kStdDevOverMaxMinusMean = 1,  // L_VP = stddev/(max - mean) + 1
};

// Mode 0 for a ratio of 0, mode 1 for anything else, as RTAB-Map reads it.
VirtualPlaceLikelihoodMode VirtualPlaceLikelihoodModeFromRatio(int ratio);

// The statistics RTAB-Map normalizes raw scores with. mean and stddev are over the strictly
// positive scores only (stddev with an n-1 denominator, 0 below two values); max is over every
// score, zeros included (0 when there are none).
struct ScoreStatistics {
  double mean = 0.0;
  double stddev = 0.0;
  double max = 0.0;
  int positive_count = 0;
};

// Over the raw scores of the places; an entry for the virtual place is ignored.
ScoreStatistics ComputeScoreStatistics(const std::map<int, double>& raw_scores);

// One place's adjusted likelihood: above mean + stddev it grows with the score, otherwise it
// is the neutral 1 (never 0, so a place without common words keeps its prior).
double AdjustedPlaceLikelihood(double raw_score, const ScoreStatistics& stats,
                               VirtualPlaceLikelihoodMode mode);

// The virtual place's likelihood: large when the scores are homogeneous, near 1 when one place
// stands out; 2 when the statistics are degenerate.
double VirtualPlaceLikelihood(const ScoreStatistics& stats, VirtualPlaceLikelihoodMode mode);

// RTAB-Map's adjustLikelihood: raw scores of the candidate places (ids > 0; an entry for the
// virtual place may be present and is ignored) to the adjusted likelihood over the same places
// plus the virtual place. Throws std::invalid_argument for another id <= 0.
std::map<int, double> AdjustLikelihood(const std::map<int, double>& raw_scores,
                                       VirtualPlaceLikelihoodMode mode);

// The same over the raw scores of places in ascending id order (no virtual place): each
// place's adjusted likelihood in *likelihood; returns the virtual place's.
ScoreStatistics ComputeScoreStatistics(const std::vector<double>& raw_scores);
double AdjustLikelihood(const std::vector<double>& raw_scores, VirtualPlaceLikelihoodMode mode,
                        std::vector<double>* likelihood);

}  // namespace evoloop::slam

#endif  // EVOLOOP_SLAM_LIKELIHOOD_H_
