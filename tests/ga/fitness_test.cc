#include "ga/fitness.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace evoloop::ga {
namespace {

TEST(GaFitness, LoopClosuresIsTheCount) {
  EvaluationOutcome outcome;
  outcome.loop_closures = 17;
  outcome.true_positives = 3;
  outcome.false_positives = 14;
  EXPECT_EQ(Fitness(FitnessOptions{}, outcome), 17.0);  // ground truth is not needed
}

TEST(GaFitness, PrecisionAwareChargesFalsePositives) {
  FitnessOptions options;
  options.kind = FitnessKind::kPrecisionAware;
  EvaluationOutcome outcome;
  outcome.loop_closures = 12;
  outcome.has_ground_truth = true;
  outcome.true_positives = 10;
  outcome.false_positives = 2;
  EXPECT_EQ(Fitness(options, outcome), 10 - 2.0 * 2);
  options.false_positive_penalty = 0.5;
  EXPECT_EQ(Fitness(options, outcome), 9.0);
  outcome.has_ground_truth = false;
  EXPECT_THROW(Fitness(options, outcome), std::invalid_argument);
}

TEST(GaFitness, NamesRoundTrip) {
  EXPECT_EQ(FitnessName(FitnessKind::kLoopClosures), "loop_closures");
  EXPECT_EQ(FitnessName(FitnessKind::kPrecisionAware), "precision_aware");
  EXPECT_EQ(ParseFitness("loop_closures"), FitnessKind::kLoopClosures);
  EXPECT_EQ(ParseFitness("precision_aware"), FitnessKind::kPrecisionAware);
  EXPECT_THROW(ParseFitness("precision"), std::invalid_argument);
  EXPECT_THROW(ParseFitness(""), std::invalid_argument);
}

}  // namespace
}  // namespace evoloop::ga
