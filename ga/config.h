#ifndef EVOLOOP_GA_CONFIG_H_
#define EVOLOOP_GA_CONFIG_H_

#include <cstdint>
#include <string>
#include <vector>

#include "ga/fitness.h"
#include "ga/genome.h"

namespace evoloop::ga {

// The GA's settings; the defaults are the paper's (Table 1).
struct GaOptions {
  int population = 3;
  int generations = 10;
  int tournament_size = 2;             // drawn uniformly with replacement; best wins
  double crossover_probability = 0.9;  // two-point crossover of a pair of parents
  double mutation_probability = 0.01;  // per bit
  // Off is the paper (generational replacement). On copies the previous generation's best
  // into the next one, where it is evaluated again because fitness is noisy.
  bool elitism = false;
  uint64_t seed = 1;
};

// How the coordinator runs one evaluation.
struct EvaluationOptions {
  double timeout_s = 120;  // robot time an episode may take
  int max_attempts = 3;    // tries of one individual before the run stops
  // false: every evaluation gets its own simulator noise, as every run of a real robot differs.
  // true: all of them get the same noise, so every candidate sees the same episode (common
  // random numbers, and what an evaluation from one recorded episode gives).
  bool same_noise = false;
};

struct GaConfig {
  GaOptions ga;
  bool extended = false;  // append extended_genes after the 17 curve variables
  std::vector<GeneRange> extended_genes = DefaultExtendedGenes();
  FitnessOptions fitness;
  EvaluationOptions evaluation;
};

bool operator==(const GaOptions& a, const GaOptions& b);
bool operator==(const FitnessOptions& a, const FitnessOptions& b);
bool operator==(const EvaluationOptions& a, const EvaluationOptions& b);
bool operator==(const GaConfig& a, const GaConfig& b);
inline bool operator!=(const GaConfig& a, const GaConfig& b) { return !(a == b); }

// The paper's settings with the extended genes' defaults (extended off).
GaConfig DefaultConfig();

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
