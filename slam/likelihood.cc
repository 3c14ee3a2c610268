#include "slam/likelihood.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace evoloop::slam {
namespace {

// RTAB-Map's epsilon: added to place likelihoods, and the smallest stddev that is not degenerate.
constexpr double kEpsilon = 1e-4;

}  // namespace

VirtualPlaceLikelihoodMode VirtualPlaceLikelihoodModeFromRatio(int ratio) {
  return ratio == 0 ? VirtualPlaceLikelihoodMode::kMeanOverStdDev
                    : VirtualPlaceLikelihoodMode::kStdDevOverMaxMinusMean;
}

ScoreStatistics ComputeScoreStatistics(const std::map<int, double>& raw_scores) {
  std::vector<double> places;  // ascending id, the virtual place left out
  places.reserve(raw_scores.size());
  for (const auto& [id, score] : raw_scores) {
    if (id != kVirtualPlaceId) places.push_back(score);
  }
  return ComputeScoreStatistics(places);
}

ScoreStatistics ComputeScoreStatistics(const std::vector<double>& raw_scores) {
  ScoreStatistics stats;
  double sum = 0.0;
  for (double score : raw_scores) {
    if (score > stats.max) stats.max = score;
    if (score > 0.0) {
      sum += score;
      ++stats.positive_count;
    }
  }
  if (stats.positive_count == 0) return stats;
  stats.mean = sum / stats.positive_count;
  if (stats.positive_count < 2) return stats;
  double squares = 0.0;
  for (double score : raw_scores) {
    if (score > 0.0) squares += (score - stats.mean) * (score - stats.mean);
  }
  stats.stddev = std::sqrt(squares / (stats.positive_count - 1));
  return stats;
}

double AdjustedPlaceLikelihood(double raw_score, const ScoreStatistics& stats,
                               VirtualPlaceLikelihoodMode mode) {
  if (!(raw_score > stats.mean + stats.stddev)) return 1.0;
  if (mode == VirtualPlaceLikelihoodMode::kMeanOverStdDev) {
    if (stats.mean != 0.0) return (raw_score - stats.stddev + kEpsilon) / stats.mean;
  } else if (stats.stddev != 0.0) {
    return (raw_score - stats.mean) / stats.stddev;
  }
  return 1.0;
}

double VirtualPlaceLikelihood(const ScoreStatistics& stats, VirtualPlaceLikelihoodMode mode) {
  if (mode == VirtualPlaceLikelihoodMode::kMeanOverStdDev) {
    if (stats.stddev > kEpsilon && stats.max != 0.0) return stats.mean / stats.stddev + 1.0;
  } else if (stats.max > stats.mean) {
    return stats.stddev / (stats.max - stats.mean) + 1.0;
  }
  return 2.0;
}

std::map<int, double> AdjustLikelihood(const std::map<int, double>& raw_scores,
                                       VirtualPlaceLikelihoodMode mode) {
  const ScoreStatistics stats = ComputeScoreStatistics(raw_scores);
  std::map<int, double> likelihood;
  likelihood.emplace(kVirtualPlaceId, VirtualPlaceLikelihood(stats, mode));
  for (const auto& [id, score] : raw_scores) {
    if (id == kVirtualPlaceId) continue;
    if (id <= 0) {
      throw std::invalid_argument("likelihood: place id " + std::to_string(id) +
                                  " is not positive");
    }
    likelihood.emplace_hint(likelihood.end(), id, AdjustedPlaceLikelihood(score, stats, mode));
  }
  return likelihood;
}

double AdjustLikelihood(const std::vector<double>& raw_scores, VirtualPlaceLikelihoodMode mode,
                        std::vector<double>* likelihood) {
  const ScoreStatistics stats = ComputeScoreStatistics(raw_scores);
  likelihood->resize(raw_scores.size());
  for (size_t k = 0; k < raw_scores.size(); ++k) {
    (*likelihood)[k] = AdjustedPlaceLikelihood(raw_scores[k], stats, mode);
  }
  return VirtualPlaceLikelihood(stats, mode);
}

}  // namespace evoloop::slam
