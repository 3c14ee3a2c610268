#ifndef EVOLOOP_GA_VALIDATION_H_
#define EVOLOOP_GA_VALIDATION_H_

// The paper's testing phase: the evolved parameters and the default ones, N episodes each,
// compared by their mean number of loop closures (Table 3), with Welch's t-test on top.

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace evoloop::ga {

// One validation episode.
struct ValidationRun {
  int run = 0;
  uint32_t loop_closures = 0;
  bool has_ground_truth = false;
  uint32_t true_positives = 0;
  uint32_t false_positives = 0;
  std::string robot_id;
  double wall_duration_s = 0;
};

// The episodes of one parameter set.
struct ValidationSide {
  std::string label;  // where the parameters came from ("best.json", "RTAB-Map default")
  std::array<double, 18> prediction_lc{};
  std::vector<std::pair<std::string, std::string>> parameters;
  std::vector<ValidationRun> runs;
};

// NaN marks a value that cannot be computed; ValidationJson writes it as null and Table3 as
// "n/a".
struct ValidationSummary {
  double evolved_mean = 0;  // loop closures per run; NaN without runs
  double default_mean = 0;
  double improvement_pct = 0;  // 100 (evolved - default) / default; NaN when default_mean is 0
  double evolved_std = 0;      // sample standard deviation (n - 1); NaN below 2 runs
  double default_std = 0;
  // Over the runs with ground truth; NaN when no run of the side has it.
  double evolved_tp_mean = 0;
  double evolved_fp_mean = 0;
  double default_tp_mean = 0;
  double default_fp_mean = 0;
  // Welch's t-test of the loop closure counts, two-sided p from Student's t with the
  // Welch-Satterthwaite degrees of freedom ("approx" as that df is). NaN when a side has fewer
  // than 2 runs or both sides have zero variance (e.g. deterministic lockstep episodes).
  double welch_t = 0;
  double welch_df = 0;
  double p_value_approx = 0;
};

ValidationSummary Summarize(const ValidationSide& evolved, const ValidationSide& reference);

// Two-sided p-value P(|T| >= |t|) of Student's t with `df` > 0 degrees of freedom (fractional
// allowed), through the regularized incomplete beta function. NaN for NaN input or df <= 0.
double StudentTTwoSidedP(double t, double df);

// validation.json (indented): the summary's numbers, then per side its label, prediction_lc,
// parameters and per-run arrays (loop closures, true/false positives with null where a run has
// no ground truth, robot ids, wall durations).
std::string ValidationJson(const ValidationSide& evolved, const ValidationSide& reference,
                           const ValidationSummary& summary);

// The paper's Table 3 as aligned text, numbers with 2 decimals: mean loop closures, standard
// deviation, runs, mean true/false positives when any run has ground truth, improvement; then
// Welch's test and the sides' labels below the table.
std::string Table3(const ValidationSide& evolved, const ValidationSide& reference,
                   const ValidationSummary& summary);

}  // namespace evoloop::ga

#endif  // EVOLOOP_GA_VALIDATION_H_
