#ifndef EVOLOOP_GA_CONFIG_H_
#define EVOLOOP_GA_CONFIG_H_

#include <cstdint>
#include <string>
#include <vector>

#include "ga/fitness.h"
#include "ga/genome.h"

namespace evoloop::ga {

// What happens to the best individual between generations.
//  - kNone: generational replacement, the offspring replace the whole population (the paper's
//    words, "all produced offspring will form a new population").
//  - kReplaceWorst: GAlib's GASimpleGA, which the paper used and whose constructor turns
//    elitism on: once a generation is evaluated, the previous generation's best replaces its
//    worst, score and all, when it is better than the new best (so the best never drops, as in
//    the paper's Figure 7). Every child is still evaluated.
//  - kReevaluate: the best is copied into the next generation and evaluated again (fitness is
//    noisy: a lucky score must not live forever).
//  - kKeep: the `elites` best are carried into the next generation with their scores and not
//    evaluated again; for candidates all scored on the same episodes
//    (evaluation.start_headings_deg), where a second evaluation would repeat the first. Each
//    later generation then costs population - elites evaluations.
enum class Elitism { kNone, kReplaceWorst, kReevaluate, kKeep };
// "none", "galib", "reevaluate", "keep"; ParseElitism also takes false (none) and true
// (reevaluate), the older spelling. Throws std::invalid_argument naming the text.
std::string ElitismName(Elitism elitism);
Elitism ParseElitism(const std::string& text);

// The GA's settings; the defaults are the paper's (Table 1).
struct GaOptions {
  int population = 3;
  int generations = 10;
  int tournament_size = 2;                   // drawn uniformly with replacement; best wins
  double crossover_probability = 0.9;        // two-point crossover of a pair of parents
  double mutation_probability = 0.01;        // per bit
  Elitism elitism = Elitism::kReplaceWorst;  // GAlib's default, which the paper ran
  int elites = 1;  // kKeep and kReevaluate: how many of the best go on to the next generation
  // The first individual of generation 0 is RTAB-Map's defaults (the chromosome's nearest
  // codes), the others random: a search that starts where a user stands.
  bool seed_with_defaults = false;
  uint64_t seed = 1;
};
// Evaluations (individuals scored) of a whole run: population x generations, fewer with
// Elitism::kKeep (population + (generations - 1) x (population - elites)).
int EvaluationsTotal(const GaOptions& options);

// How the coordinator runs one evaluation.
struct EvaluationOptions {
  double timeout_s = 120;  // robot time an episode may take
  int max_attempts = 3;    // tries of one individual before the run stops
  // false: every evaluation gets its own simulator noise, as every run of a real robot differs.
  // true: all of them get the same noise, so every candidate sees the same episode (common
  // random numbers, and what an evaluation from one recorded episode gives).
  bool same_noise = false;
  // One episode per entry for every candidate, starting at that heading (deg, simulated robots;
  // a real robot starts where it stands and each of its episodes differs by itself). The
  // candidate's fitness is the mean over them, so that one lucky episode cannot win. Episode k
  // of every candidate has the same heading and noise: candidates are compared on the same
  // episodes.
  std::vector<double> start_headings_deg = {0.0};
};

// A parameter sent with every candidate and with the reference it is validated against, e.g.
// the paper's Vis/MinInliers 8 (its Figure 8).
struct FixedParameter {
  std::string name;
  std::string value;
};
bool operator==(const FixedParameter& a, const FixedParameter& b);

struct GaConfig {
  std::string mode = "paper";  // a name for the method, written into the run's files
  GaOptions ga;
  CurveKind curve = CurveKind::kPaper;
  bool extended = false;  // append extended_genes after the curve's variables
  std::vector<GeneRange> extended_genes = DefaultExtendedGenes();
  std::vector<FixedParameter> fixed_parameters;
  // More individuals of generation 0 (after RTAB-Map's defaults with ga.seed_with_defaults),
  // each the defaults with some parameter genes set, e.g. where a user stands today, or the
  // loosest corner of evoloop's ranges. Each name must be a gene and each value in its range.
  std::vector<params::KeyValues> seed_individuals;
  FitnessOptions fitness;
  EvaluationOptions evaluation;
};

// The episodes of a whole run: evaluations times the episodes of each.
int EpisodesTotal(const GaConfig& config);

bool operator==(const GaOptions& a, const GaOptions& b);
bool operator==(const FitnessOptions& a, const FitnessOptions& b);
bool operator==(const EvaluationOptions& a, const EvaluationOptions& b);
bool operator==(const GaConfig& a, const GaConfig& b);
inline bool operator!=(const GaConfig& a, const GaConfig& b) { return !(a == b); }

// The paper's settings with the extended genes' defaults (extended off).
GaConfig DefaultConfig();
// The paper's GA, faithful (ga/config/paper.yaml): Table 1 and 2, GAlib's elitism, Vis/MinInliers
// 8 for every candidate and for the default it is compared with.
GaConfig PaperConfig();
// evoloop's method (ga/config/evoloop.yaml): see docs/ga.md. `extensions` false keeps to
// RTAB-Map's own parameters, so that the result pastes into RTAB-Map; true adds evoloop's
// (Evoloop/IcpVerification and its thresholds).
GaConfig EvoloopConfig(bool extensions);

// Missing keys keep DefaultConfig()'s values; an unknown key, a duplicate key, a value of the
// wrong type or an invalid setting throws std::invalid_argument with one line that starts with
// `origin` (and the line number, when known) and names the key, e.g.
// "run.yaml:3: ga.populaton: unknown key (known: population, generations, ...)".
GaConfig ParseConfig(const std::string& yaml_text, const std::string& origin);
// ParseConfig of the file's text with the path as origin; an unreadable file throws too.
GaConfig LoadConfig(const std::string& yaml_path);
// The config as YAML with every key, which ParseConfig reads back to an equal config.
std::string ToYaml(const GaConfig& config);

// Throw std::invalid_argument with one line naming the first bad key and its value, e.g.
// "ga.population must be at least 2 (got 0)". A GA needs two individuals to select between.
void Validate(const GaOptions& options);
void Validate(const GaConfig& config);

}  // namespace evoloop::ga

#endif  // EVOLOOP_GA_CONFIG_H_
