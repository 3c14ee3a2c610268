#ifndef EVOLOOP_GA_FITNESS_H_
#define EVOLOOP_GA_FITNESS_H_

#include <cstdint>
#include <string>

namespace evoloop::ga {

// kLoopClosures is the paper's fitness: the number of loop closures detected in the episode.
// kPrecisionAware needs ground truth and charges each false positive, since the paper's count
// rewards wrong closures as much as right ones.
enum class FitnessKind { kLoopClosures, kPrecisionAware };

struct FitnessOptions {
  FitnessKind kind = FitnessKind::kLoopClosures;
  double false_positive_penalty = 2.0;  // kPrecisionAware: fitness = TP - penalty * FP
};

// "loop_closures" or "precision_aware".
std::string FitnessName(FitnessKind kind);
// The inverse of FitnessName; throws std::invalid_argument naming the text for anything else.
FitnessKind ParseFitness(const std::string& name);

// What one evaluation episode reports (the fields of evoloop_msgs/EvaluationResult it needs).
struct EvaluationOutcome {
  uint32_t loop_closures = 0;
  bool has_ground_truth = false;
  uint32_t true_positives = 0;
  uint32_t false_positives = 0;
};

// Higher is better. Throws std::invalid_argument for kPrecisionAware without ground truth.
double Fitness(const FitnessOptions& options, const EvaluationOutcome& outcome);

}  // namespace evoloop::ga

#endif  // EVOLOOP_GA_FITNESS_H_
