#include "ga/validation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include <nlohmann/json.hpp>

namespace evoloop::ga {
namespace {

using Json = nlohmann::ordered_json;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---- Statistics -----------------------------------------------------------------------------

struct Sample {
  double mean = kNaN;
  double variance = kNaN;  // sample variance (n - 1)
  size_t n = 0;
};

Sample Describe(const std::vector<double>& values) {
  Sample s;
  s.n = values.size();
  if (s.n == 0) return s;
  double sum = 0;
  for (double v : values) sum += v;
  s.mean = sum / static_cast<double>(s.n);
  if (s.n < 2) return s;
  double squares = 0;
  for (double v : values) squares += (v - s.mean) * (v - s.mean);
  s.variance = squares / static_cast<double>(s.n - 1);
  return s;
}

std::vector<double> LoopClosures(const ValidationSide& side) {
  std::vector<double> values;
  for (const ValidationRun& run : side.runs) values.push_back(run.loop_closures);
  return values;
}

// Mean of a count over the runs that have ground truth; NaN when none has.
double GroundTruthMean(const ValidationSide& side, uint32_t ValidationRun::*count) {
  std::vector<double> values;
  for (const ValidationRun& run : side.runs) {
    if (run.has_ground_truth) values.push_back(run.*count);
  }
  return Describe(values).mean;
}

// Continued fraction of the incomplete beta function, modified Lentz's method (Numerical
// Recipes, betacf).
double BetaContinuedFraction(double a, double b, double x) {
  constexpr int kMaxIterations = 500;
  constexpr double kEpsilon = 1e-15;
  constexpr double kTiny = 1e-300;
  const auto guard = [](double v) { return std::abs(v) < kTiny ? kTiny : v; };
  double c = 1;
  double d = 1 / guard(1 - (a + b) * x / (a + 1));
  double h = d;
  for (int m = 1; m <= kMaxIterations; ++m) {
    const double even = m * (b - m) * x / ((a + 2 * m - 1) * (a + 2 * m));
    d = 1 / guard(1 + even * d);
    c = guard(1 + even / c);
    h *= d * c;
    const double odd = -(a + m) * (a + b + m) * x / ((a + 2 * m) * (a + 2 * m + 1));
    d = 1 / guard(1 + odd * d);
    c = guard(1 + odd / c);
    const double step = d * c;
    h *= step;
    if (std::abs(step - 1) < kEpsilon) break;
  }
  return h;
}

// I_x(a, b); the fraction converges fast for x below (a + 1) / (a + b + 2), so above it the
// symmetry I_x(a, b) = 1 - I_(1-x)(b, a) is used.
double RegularizedIncompleteBeta(double a, double b, double x) {
  if (x <= 0) return 0;
  if (x >= 1) return 1;
  const double front = std::exp(std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) +
                                a * std::log(x) + b * std::log1p(-x));
  if (x < (a + 1) / (a + b + 2)) return front * BetaContinuedFraction(a, b, x) / a;
  return 1 - front * BetaContinuedFraction(b, a, 1 - x) / b;
}

struct Welch {
  double t = kNaN;
  double df = kNaN;
  double p = kNaN;
};

Welch WelchTest(const Sample& a, const Sample& b) {
  Welch w;
  if (a.n < 2 || b.n < 2) return w;
  const double va = a.variance / static_cast<double>(a.n);
  const double vb = b.variance / static_cast<double>(b.n);
  const double se2 = va + vb;
  if (!(se2 > 0)) return w;
  w.t = (a.mean - b.mean) / std::sqrt(se2);
  w.df =
      se2 * se2 / (va * va / static_cast<double>(a.n - 1) + vb * vb / static_cast<double>(b.n - 1));
  w.p = StudentTTwoSidedP(w.t, w.df);
  return w;
}

// ---- JSON -----------------------------------------------------------------------------------

// nlohmann writes NaN as null already; being explicit keeps the file's meaning obvious here.
Json Number(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

Json CurveJson(const std::array<double, 18>& curve) {
  Json array = Json::array();
  for (double v : curve) array.push_back(v);
  return array;
}

Json ParametersJson(const std::vector<std::pair<std::string, std::string>>& parameters) {
  Json object = Json::object();
  for (const auto& [name, value] : parameters) object[name] = value;
  return object;
}

// One JSON array of a per-run field; `value` maps a run to its JSON value.
template <typename Value>
Json PerRun(const ValidationSide& side, Value value) {
  Json array = Json::array();
  for (const ValidationRun& run : side.runs) array.push_back(value(run));
  return array;
}

// `prefix`_runs, _true_positives, ... for one side.
void AddSide(const std::string& prefix, const ValidationSide& side, Json& json) {
  const auto ground_truth = [](uint32_t ValidationRun::*count) {
    return [count](const ValidationRun& r) { return r.has_ground_truth ? Json(r.*count) : Json(); };
  };
  json[prefix + "_label"] = side.label;
  json[prefix + "_prediction_lc"] = CurveJson(side.prediction_lc);
  json[prefix + "_parameters"] = ParametersJson(side.parameters);
  json[prefix + "_run_numbers"] = PerRun(side, [](const ValidationRun& r) { return Json(r.run); });
  json[prefix + "_runs"] =
      PerRun(side, [](const ValidationRun& r) { return Json(r.loop_closures); });
  json[prefix + "_true_positives"] = PerRun(side, ground_truth(&ValidationRun::true_positives));
  json[prefix + "_false_positives"] = PerRun(side, ground_truth(&ValidationRun::false_positives));
  json[prefix + "_robot_ids"] =
      PerRun(side, [](const ValidationRun& r) { return Json(r.robot_id); });
  json[prefix + "_wall_duration_s"] =
      PerRun(side, [](const ValidationRun& r) { return Number(r.wall_duration_s); });
}

// ---- Table 3 --------------------------------------------------------------------------------

std::string Fixed2(double v) {
  if (!std::isfinite(v)) return "n/a";
  char text[64];
  std::snprintf(text, sizeof(text), "%.2f", v);
  return text;
}

using Row = std::array<std::string, 3>;

bool AnyGroundTruth(const ValidationSide& side) {
  return std::any_of(side.runs.begin(), side.runs.end(),
                     [](const ValidationRun& r) { return r.has_ground_truth; });
}

std::vector<Row> TableRows(const ValidationSide& evolved, const ValidationSide& reference,
                           const ValidationSummary& s) {
  std::vector<Row> rows = {
      {"Average no. of loop closure detection", "Evolved Bayes filter", "Default Bayes filter"},
      {"Mean", Fixed2(s.evolved_mean), Fixed2(s.default_mean)},
      {"Standard deviation", Fixed2(s.evolved_std), Fixed2(s.default_std)},
      {"Runs", std::to_string(evolved.runs.size()), std::to_string(reference.runs.size())}};
  if (AnyGroundTruth(evolved) || AnyGroundTruth(reference)) {
    rows.push_back({"True positives (mean)", Fixed2(s.evolved_tp_mean), Fixed2(s.default_tp_mean)});
    rows.push_back(
        {"False positives (mean)", Fixed2(s.evolved_fp_mean), Fixed2(s.default_fp_mean)});
  }
  const std::string improvement = Fixed2(s.improvement_pct);
  rows.push_back({"Improvement", improvement == "n/a" ? improvement : improvement + " %", ""});
  return rows;
}

std::string Padded(const std::string& text, size_t width, bool right) {
  const std::string pad(width > text.size() ? width - text.size() : 0, ' ');
  return right ? pad + text : text + pad;
}

std::string RightTrimmed(std::string line) {
  line.erase(line.find_last_not_of(' ') + 1);
  return line;
}

// First column left-aligned, the numbers right-aligned, a rule under the header.
std::string AlignedTable(const std::vector<Row>& rows) {
  std::array<size_t, 3> width{};
  for (const Row& row : rows) {
    for (size_t c = 0; c < row.size(); ++c) width[c] = std::max(width[c], row[c].size());
  }
  std::string text;
  for (size_t r = 0; r < rows.size(); ++r) {
    text += RightTrimmed(Padded(rows[r][0], width[0], false) + " | " +
                         Padded(rows[r][1], width[1], true) + " | " +
                         Padded(rows[r][2], width[2], true)) +
            "\n";
    if (r == 0) {
      text += std::string(width[0] + 1, '-') + "+" + std::string(width[1] + 2, '-') + "+" +
              std::string(width[2] + 1, '-') + "\n";
    }
  }
  return text;
}

std::string WelchLine(const ValidationSummary& s) {
  if (!std::isfinite(s.p_value_approx)) {
    return "Welch's t-test: n/a (needs 2 runs per side and a non-zero variance)\n";
  }
  char text[160];
  std::snprintf(text, sizeof(text), "Welch's t-test: t = %.2f, df = %.2f, two-sided p = %.4g\n",
                s.welch_t, s.welch_df, s.p_value_approx);
  return text;
}

}  // namespace

double StudentTTwoSidedP(double t, double df) {
  if (std::isnan(t) || !(df > 0)) return kNaN;
  if (std::isinf(t)) return 0;
  return RegularizedIncompleteBeta(df / 2, 0.5, df / (df + t * t));
}

ValidationSummary Summarize(const ValidationSide& evolved, const ValidationSide& reference) {
  const Sample e = Describe(LoopClosures(evolved));
  const Sample d = Describe(LoopClosures(reference));
  ValidationSummary s;
  s.evolved_mean = e.mean;
  s.default_mean = d.mean;
  s.improvement_pct = d.mean != 0 ? 100 * (e.mean - d.mean) / d.mean : kNaN;
  s.evolved_std = std::sqrt(e.variance);
  s.default_std = std::sqrt(d.variance);
  s.evolved_tp_mean = GroundTruthMean(evolved, &ValidationRun::true_positives);
  s.evolved_fp_mean = GroundTruthMean(evolved, &ValidationRun::false_positives);
  s.default_tp_mean = GroundTruthMean(reference, &ValidationRun::true_positives);
  s.default_fp_mean = GroundTruthMean(reference, &ValidationRun::false_positives);
  const Welch w = WelchTest(e, d);
  s.welch_t = w.t;
  s.welch_df = w.df;
  s.p_value_approx = w.p;
  return s;
}

std::string ValidationJson(const ValidationSide& evolved, const ValidationSide& reference,
                           const ValidationSummary& s) {
  Json json{{"evolved_mean", Number(s.evolved_mean)},
            {"default_mean", Number(s.default_mean)},
            {"improvement_pct", Number(s.improvement_pct)},
            {"evolved_std", Number(s.evolved_std)},
            {"default_std", Number(s.default_std)},
            {"evolved_tp_mean", Number(s.evolved_tp_mean)},
            {"evolved_fp_mean", Number(s.evolved_fp_mean)},
            {"default_tp_mean", Number(s.default_tp_mean)},
            {"default_fp_mean", Number(s.default_fp_mean)},
            {"welch_t", Number(s.welch_t)},
            {"welch_df", Number(s.welch_df)},
            {"p_value_approx", Number(s.p_value_approx)}};
  AddSide("evolved", evolved, json);
  AddSide("default", reference, json);
  return json.dump(2) + "\n";
}

std::string Table3(const ValidationSide& evolved, const ValidationSide& reference,
                   const ValidationSummary& summary) {
  std::string text = AlignedTable(TableRows(evolved, reference, summary)) + "\n";
  text += WelchLine(summary);
  if (!evolved.label.empty()) text += "Evolved: " + evolved.label + "\n";
  if (!reference.label.empty()) text += "Default: " + reference.label + "\n";
  return text;
}

}  // namespace evoloop::ga
