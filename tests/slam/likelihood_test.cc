// Likelihood normalization (spec 2.2, RTAB-Map's adjustLikelihood) on the spec's worked numbers.
#include "slam/likelihood.h"

#include <gtest/gtest.h>

#include <map>
#include <stdexcept>

namespace evoloop::slam {
namespace {

constexpr auto kMode0 = VirtualPlaceLikelihoodMode::kMeanOverStdDev;
constexpr auto kMode1 = VirtualPlaceLikelihoodMode::kStdDevOverMaxMinusMean;

// Spec 12.3: five places, two without a common word.
const std::map<int, double> kSpecScores = {{1, 0.0}, {2, 0.0}, {3, 0.02}, {4, 0.03}, {5, 0.12}};

TEST(LikelihoodTest, StatisticsUseOnlyPositiveScoresWithSampleStdDev) {
  const ScoreStatistics stats = ComputeScoreStatistics(kSpecScores);
  EXPECT_EQ(stats.positive_count, 3);
  EXPECT_NEAR(stats.mean, 0.0567, 5e-5);
  EXPECT_NEAR(stats.stddev, 0.0551, 5e-5);  // n-1 denominator
  EXPECT_DOUBLE_EQ(stats.max, 0.12);
}

TEST(LikelihoodTest, SpecExampleMode0) {
  const std::map<int, double> l = AdjustLikelihood(kSpecScores, kMode0);
  ASSERT_EQ(l.size(), 6u);
  for (int id = 1; id <= 4; ++id) EXPECT_DOUBLE_EQ(l.at(id), 1.0) << id;  // neutral, not 0
  EXPECT_NEAR(l.at(5), 1.147, 1e-3);               // (0.12 - 0.0551 + 0.0001) / 0.0567
  EXPECT_NEAR(l.at(kVirtualPlaceId), 2.03, 5e-3);  // 0.0567 / 0.0551 + 1
}

TEST(LikelihoodTest, UserLogExample) {
  // rtabmap_ros#676: 31 non-zero scores out of 658, mu 0.0295, sigma 0.0234, max 0.126. The
  // log rounds mu and sigma to three figures; the spec's 3.49 is from the unrounded ones.
  ScoreStatistics stats;
  stats.mean = 0.0295;
  stats.stddev = 0.0234;
  stats.max = 0.126;
  stats.positive_count = 31;
  EXPECT_NEAR(VirtualPlaceLikelihood(stats, kMode0), 2.26, 5e-3);
  EXPECT_NEAR(AdjustedPlaceLikelihood(0.126, stats, kMode0), 3.49, 1e-2);
  EXPECT_DOUBLE_EQ(AdjustedPlaceLikelihood(0.05, stats, kMode0), 1.0);  // below mu + sigma
}

TEST(LikelihoodTest, SpecExampleMode1) {
  const std::map<int, double> l = AdjustLikelihood(kSpecScores, kMode1);
  const ScoreStatistics s = ComputeScoreStatistics(kSpecScores);
  EXPECT_DOUBLE_EQ(l.at(3), 1.0);
  EXPECT_NEAR(l.at(5), (0.12 - s.mean) / s.stddev, 1e-12);
  EXPECT_NEAR(l.at(5), 1.150, 1e-3);
  EXPECT_NEAR(l.at(kVirtualPlaceId), s.stddev / (0.12 - s.mean) + 1.0, 1e-12);
  EXPECT_NEAR(l.at(kVirtualPlaceId), 1.870, 1e-3);
}

TEST(LikelihoodTest, DegenerateScoresGiveTwoForTheVirtualPlace) {
  // No common word anywhere.
  std::map<int, double> l = AdjustLikelihood({{1, 0.0}, {2, 0.0}}, kMode0);
  EXPECT_DOUBLE_EQ(l.at(kVirtualPlaceId), 2.0);
  EXPECT_DOUBLE_EQ(l.at(1), 1.0);
  // One positive score: no standard deviation.
  l = AdjustLikelihood({{1, 0.0}, {2, 0.3}}, kMode0);
  EXPECT_DOUBLE_EQ(l.at(kVirtualPlaceId), 2.0);
  EXPECT_DOUBLE_EQ(l.at(2), 1.0);
  // Identical scores, either mode.
  l = AdjustLikelihood({{1, 0.1}, {2, 0.1}, {3, 0.1}}, kMode1);
  EXPECT_DOUBLE_EQ(l.at(kVirtualPlaceId), 2.0);
  EXPECT_DOUBLE_EQ(l.at(3), 1.0);
  // Two places can never stand out: the larger is mu + d/2, below mu + d/sqrt(2).
  l = AdjustLikelihood({{1, 0.01}, {2, 0.2}}, kMode0);
  EXPECT_DOUBLE_EQ(l.at(1), 1.0);
  EXPECT_DOUBLE_EQ(l.at(2), 1.0);
}

TEST(LikelihoodTest, VirtualPlaceEntryInInputIsReplaced) {
  std::map<int, double> raw = kSpecScores;
  raw[kVirtualPlaceId] = 123.0;
  EXPECT_EQ(AdjustLikelihood(raw, kMode0), AdjustLikelihood(kSpecScores, kMode0));
  EXPECT_EQ(ComputeScoreStatistics(raw).max, 0.12);
}

TEST(LikelihoodTest, RefusesNonPositivePlaceIds) {
  EXPECT_THROW(AdjustLikelihood({{0, 0.1}, {1, 0.2}}, kMode0), std::invalid_argument);
  EXPECT_THROW(AdjustLikelihood({{-2, 0.1}}, kMode0), std::invalid_argument);
}

TEST(LikelihoodTest, ModeFromRatio) {
  EXPECT_EQ(VirtualPlaceLikelihoodModeFromRatio(0), kMode0);
  EXPECT_EQ(VirtualPlaceLikelihoodModeFromRatio(1), kMode1);
}

}  // namespace
}  // namespace evoloop::slam
