#include "ga/fitness.h"

#include <stdexcept>

namespace evoloop::ga {

std::string FitnessName(FitnessKind kind) {
  switch (kind) {
    case FitnessKind::kLoopClosures:
      return "loop_closures";
    case FitnessKind::kPrecisionAware:
      return "precision_aware";
  }
  throw std::invalid_argument("unknown fitness kind " + std::to_string(static_cast<int>(kind)));
}

FitnessKind ParseFitness(const std::string& name) {
  if (name == "loop_closures") return FitnessKind::kLoopClosures;
  if (name == "precision_aware") return FitnessKind::kPrecisionAware;
  throw std::invalid_argument("unknown fitness '" + name +
                              "' (expected loop_closures or precision_aware)");
}

double Fitness(const FitnessOptions& options, const EvaluationOutcome& outcome) {
  switch (options.kind) {
    case FitnessKind::kLoopClosures:
      return static_cast<double>(outcome.loop_closures);
    case FitnessKind::kPrecisionAware:
      if (!outcome.has_ground_truth) {
        throw std::invalid_argument(
            "fitness precision_aware needs ground truth, and the evaluation has none");
      }
      return static_cast<double>(outcome.true_positives) -
             options.false_positive_penalty * static_cast<double>(outcome.false_positives);
  }
  throw std::invalid_argument("unknown fitness kind " +
                              std::to_string(static_cast<int>(options.kind)));
}

}  // namespace evoloop::ga
