#include "ga/validation.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace evoloop::ga {
namespace {

constexpr double kPi = 3.14159265358979323846;

ValidationSide Side(const std::string& label, const std::vector<uint32_t>& counts) {
  ValidationSide side;
  side.label = label;
  side.prediction_lc.fill(0.01);
  for (size_t i = 0; i < counts.size(); ++i) {
    ValidationRun run;
    run.run = static_cast<int>(i);
    run.loop_closures = counts[i];
    run.robot_id = "robot-1";
    run.wall_duration_s = 100.5;
    side.runs.push_back(run);
  }
  return side;
}

void AddGroundTruth(ValidationSide& side, const std::vector<uint32_t>& tp,
                    const std::vector<uint32_t>& fp) {
  for (size_t i = 0; i < tp.size(); ++i) {
    side.runs[i].has_ground_truth = true;
    side.runs[i].true_positives = tp[i];
    side.runs[i].false_positives = fp[i];
  }
}

// ---- Student's t ----------------------------------------------------------------------------

TEST(StudentTTwoSidedP, MatchesClosedFormsForOneAndTwoDegrees) {
  for (double t : {0.0, 0.3, 1.0, 2.5, 12.706, 100.0}) {
    EXPECT_NEAR(StudentTTwoSidedP(t, 1), 1 - 2 / kPi * std::atan(t), 1e-12) << t;
    EXPECT_NEAR(StudentTTwoSidedP(-t, 2), 1 - t / std::sqrt(2 + t * t), 1e-12) << t;
  }
}

TEST(StudentTTwoSidedP, MatchesTableCriticalValues) {
  EXPECT_NEAR(StudentTTwoSidedP(12.706, 1), 0.05, 1e-4);
  EXPECT_NEAR(StudentTTwoSidedP(2.776, 4), 0.05, 1e-4);
  EXPECT_NEAR(StudentTTwoSidedP(2.228, 10), 0.05, 1e-4);
  EXPECT_NEAR(StudentTTwoSidedP(3.169, 10), 0.01, 1e-4);
  EXPECT_NEAR(StudentTTwoSidedP(2.042, 30), 0.05, 1e-4);
  EXPECT_NEAR(StudentTTwoSidedP(1.959964, 1e7), 0.05, 1e-5);  // the normal limit
}

TEST(StudentTTwoSidedP, FractionalDegreesLieBetweenIntegers) {
  const double p2 = StudentTTwoSidedP(3, 2);
  const double p25 = StudentTTwoSidedP(3, 2.5);
  const double p3 = StudentTTwoSidedP(3, 3);
  EXPECT_GT(p2, p25);
  EXPECT_GT(p25, p3);
}

TEST(StudentTTwoSidedP, EdgeCases) {
  EXPECT_DOUBLE_EQ(StudentTTwoSidedP(0, 5), 1);
  EXPECT_EQ(StudentTTwoSidedP(INFINITY, 5), 0);
  EXPECT_TRUE(std::isnan(StudentTTwoSidedP(NAN, 5)));
  EXPECT_TRUE(std::isnan(StudentTTwoSidedP(1, 0)));
}

// ---- Summarize ------------------------------------------------------------------------------

TEST(Summarize, ThePapersKindOfNumbers) {
  const ValidationSummary s =
      Summarize(Side("best.json", {26, 27, 27}), Side("default", {12, 14, 16}));
  EXPECT_NEAR(s.evolved_mean, 26.6666667, 1e-6);
  EXPECT_DOUBLE_EQ(s.default_mean, 14);
  EXPECT_NEAR(s.improvement_pct, 90.4761905, 1e-6);
  EXPECT_NEAR(s.evolved_std, std::sqrt(1.0 / 3.0), 1e-12);
  EXPECT_DOUBLE_EQ(s.default_std, 2);
  // Welch: se^2 = (1/3)/3 + 4/3 = 13/9, t = (38/3) / sqrt(13/9), df = (13/9)^2 / ((1/9)^2/2 +
  // (4/3)^2/2).
  const double se2 = 13.0 / 9.0;
  EXPECT_NEAR(s.welch_t, (38.0 / 3.0) / std::sqrt(se2), 1e-12);
  const double df = se2 * se2 / ((1.0 / 81.0) / 2 + (16.0 / 9.0) / 2);
  EXPECT_NEAR(s.welch_df, df, 1e-12);
  EXPECT_NEAR(s.p_value_approx, StudentTTwoSidedP(s.welch_t, df), 1e-15);
  EXPECT_GT(s.p_value_approx, 0.001);
  EXPECT_LT(s.p_value_approx, 0.01);
  // Without ground truth the true/false positive means are not numbers.
  EXPECT_TRUE(std::isnan(s.evolved_tp_mean));
  EXPECT_TRUE(std::isnan(s.default_fp_mean));
}

// Equal sizes and variances give df = 2 (n - 1), where the p-value has a closed form.
TEST(Summarize, WelchWithEqualVariancesHasKnownDegrees) {
  const ValidationSummary s = Summarize(Side("e", {10, 12}), Side("d", {5, 7}));
  EXPECT_NEAR(s.welch_t, 5 / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(s.welch_df, 2, 1e-12);
  const double t = s.welch_t;
  EXPECT_NEAR(s.p_value_approx, 1 - t / std::sqrt(2 + t * t), 1e-12);
}

TEST(Summarize, DefaultMeanZeroHasNoImprovement) {
  const ValidationSummary s = Summarize(Side("e", {3, 5}), Side("d", {0, 0}));
  EXPECT_DOUBLE_EQ(s.evolved_mean, 4);
  EXPECT_DOUBLE_EQ(s.default_mean, 0);
  EXPECT_TRUE(std::isnan(s.improvement_pct));
  EXPECT_FALSE(std::isnan(s.p_value_approx));  // one side's variance is enough
}

TEST(Summarize, IdenticalDeterministicRunsHaveNoTest) {
  const ValidationSummary s = Summarize(Side("e", {20, 20, 20}), Side("d", {14, 14, 14}));
  EXPECT_DOUBLE_EQ(s.evolved_std, 0);
  EXPECT_TRUE(std::isnan(s.welch_t));
  EXPECT_TRUE(std::isnan(s.p_value_approx));
}

TEST(Summarize, FewRunsGiveNaNWhereUndefined) {
  const ValidationSummary one = Summarize(Side("e", {20}), Side("d", {10}));
  EXPECT_DOUBLE_EQ(one.improvement_pct, 100);
  EXPECT_TRUE(std::isnan(one.evolved_std));
  EXPECT_TRUE(std::isnan(one.p_value_approx));
  const ValidationSummary none = Summarize(Side("e", {}), Side("d", {}));
  EXPECT_TRUE(std::isnan(none.evolved_mean));
  EXPECT_TRUE(std::isnan(none.improvement_pct));
}

TEST(Summarize, GroundTruthMeansUseOnlyRunsThatHaveIt) {
  ValidationSide evolved = Side("e", {26, 27, 27});
  AddGroundTruth(evolved, {24, 26}, {2, 1});  // the third run has none
  ValidationSide reference = Side("d", {12, 14, 16});
  AddGroundTruth(reference, {10, 12, 15}, {2, 2, 1});
  const ValidationSummary s = Summarize(evolved, reference);
  EXPECT_DOUBLE_EQ(s.evolved_tp_mean, 25);
  EXPECT_DOUBLE_EQ(s.evolved_fp_mean, 1.5);
  EXPECT_NEAR(s.default_tp_mean, 37.0 / 3.0, 1e-12);
  EXPECT_NEAR(s.default_fp_mean, 5.0 / 3.0, 1e-12);
}

// ---- validation.json ------------------------------------------------------------------------

TEST(ValidationJson, HasTheSummaryAndPerRunArrays) {
  ValidationSide evolved = Side("best.json", {26, 27, 27});
  evolved.prediction_lc[1] = 0.7;
  evolved.parameters = {{"Mem/STMSize", "12"}};
  AddGroundTruth(evolved, {24, 26}, {2, 1});
  const ValidationSide reference = Side("RTAB-Map default", {12, 14, 16});
  const nlohmann::json json =
      nlohmann::json::parse(ValidationJson(evolved, reference, Summarize(evolved, reference)));
  for (const char* key : {"evolved_mean",
                          "default_mean",
                          "improvement_pct",
                          "evolved_std",
                          "default_std",
                          "evolved_tp_mean",
                          "evolved_fp_mean",
                          "default_tp_mean",
                          "default_fp_mean",
                          "welch_t",
                          "welch_df",
                          "p_value_approx",
                          "evolved_label",
                          "evolved_prediction_lc",
                          "evolved_parameters",
                          "evolved_run_numbers",
                          "evolved_runs",
                          "evolved_true_positives",
                          "evolved_false_positives",
                          "evolved_robot_ids",
                          "evolved_wall_duration_s",
                          "default_label",
                          "default_prediction_lc",
                          "default_runs",
                          "default_true_positives"}) {
    EXPECT_TRUE(json.contains(key)) << key;
  }
  EXPECT_NEAR(json["evolved_mean"].get<double>(), 26.6666667, 1e-6);
  EXPECT_NEAR(json["improvement_pct"].get<double>(), 90.4761905, 1e-6);
  EXPECT_EQ(json["evolved_runs"], nlohmann::json({26, 27, 27}));
  EXPECT_EQ(json["default_runs"], nlohmann::json({12, 14, 16}));
  EXPECT_EQ(json["evolved_true_positives"].dump(), "[24,26,null]");
  EXPECT_EQ(json["default_true_positives"].dump(), "[null,null,null]");
  EXPECT_TRUE(json["default_tp_mean"].is_null());
  EXPECT_EQ(json["evolved_prediction_lc"].size(), 18u);
  EXPECT_EQ(json["evolved_prediction_lc"][1], 0.7);
  EXPECT_EQ(json["evolved_parameters"]["Mem/STMSize"], "12");
  EXPECT_EQ(json["default_label"], "RTAB-Map default");
}

TEST(ValidationJson, NoImprovementIsNull) {
  const ValidationSide evolved = Side("e", {3, 5});
  const ValidationSide reference = Side("d", {0, 0});
  const nlohmann::json json =
      nlohmann::json::parse(ValidationJson(evolved, reference, Summarize(evolved, reference)));
  EXPECT_TRUE(json["improvement_pct"].is_null());
  EXPECT_EQ(json["default_mean"], 0.0);
}

// ---- Table 3 --------------------------------------------------------------------------------

TEST(Table3, ExactTextWithoutGroundTruth) {
  const ValidationSide evolved = Side("best.json", {26, 27, 27});
  const ValidationSide reference = Side("RTAB-Map default", {12, 14, 16});
  const ValidationSummary s = Summarize(evolved, reference);
  char welch[128];
  std::snprintf(welch, sizeof(welch), "Welch's t-test: t = %.2f, df = %.2f, two-sided p = %.4g\n",
                s.welch_t, s.welch_df, s.p_value_approx);
  EXPECT_EQ(Table3(evolved, reference, s),
            "Average no. of loop closure detection | Evolved Bayes filter | Default Bayes filter\n"
            "--------------------------------------+----------------------+---------------------\n"
            "Mean                                  |                26.67 |                14.00\n"
            "Standard deviation                    |                 0.58 |                 2.00\n"
            "Runs                                  |                    3 |                    3\n"
            "Improvement                           |              90.48 % |\n"
            "\n" +
                std::string(welch) +
                "Evolved: best.json\n"
                "Default: RTAB-Map default\n");
}

TEST(Table3, GroundTruthRowsAppearWhenAnyRunHasIt) {
  ValidationSide evolved = Side("", {26, 27, 27});
  AddGroundTruth(evolved, {24, 26, 25}, {2, 1, 2});
  const ValidationSide reference = Side("", {12, 14, 16});
  const std::string table = Table3(evolved, reference, Summarize(evolved, reference));
  EXPECT_NE(
      table.find(
          "True positives (mean)                 |                25.00 |                  n/a\n"),
      std::string::npos)
      << table;
  EXPECT_NE(
      table.find(
          "False positives (mean)                |                 1.67 |                  n/a\n"),
      std::string::npos)
      << table;
  EXPECT_EQ(table.find("Evolved:"), std::string::npos);
}

TEST(Table3, DefaultMeanZeroShowsNotAvailable) {
  const ValidationSide evolved = Side("", {20, 20});
  const ValidationSide reference = Side("", {0, 0});
  const std::string table = Table3(evolved, reference, Summarize(evolved, reference));
  EXPECT_NE(table.find("Improvement                           |                  n/a |\n"),
            std::string::npos)
      << table;
  EXPECT_NE(table.find("Welch's t-test: n/a"), std::string::npos) << table;
}

}  // namespace
}  // namespace evoloop::ga
