#include "ga/config.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <climits>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

namespace evoloop::ga {
namespace {

const std::vector<std::string> kTopKeys = {"mode",
                                           "ga",
                                           "curve",
                                           "extended",
                                           "extended_genes",
                                           "fixed_parameters",
                                           "seed_individuals",
                                           "fitness",
                                           "evaluation"};
const std::vector<std::string> kGaKeys = {"population",
                                          "generations",
                                          "tournament_size",
                                          "crossover_probability",
                                          "mutation_probability",
                                          "elitism",
                                          "elites",
                                          "seed_with_defaults",
                                          "seed"};
const std::vector<std::string> kGeneKeys = {"name", "min", "max", "integer", "bits", "decimals"};
const std::vector<std::string> kFitnessKeys = {"kind", "false_positive_penalty", "judge"};
const std::vector<std::string> kEvaluationKeys = {"timeout_s", "max_attempts", "same_noise",
                                                  "start_headings_deg"};
// More is a configuration mistake rather than a plan: each heading costs a whole episode.
constexpr size_t kMaxHeadings = 16;

std::string Join(const std::vector<std::string>& words) {
  std::string text;
  for (const std::string& w : words) text += (text.empty() ? "" : ", ") + w;
  return text;
}

// Reads typed values out of a YAML tree, naming the file, line and key in every error and
// remembering each key's line for errors found later by Validate.
class YamlReader {
 public:
  explicit YamlReader(std::string origin) : origin_(std::move(origin)) {}

  [[noreturn]] void Fail(const YAML::Node& node, const std::string& key,
                         const std::string& what) const {
    throw std::invalid_argument(Where(node) + key + ": " + what);
  }

  // Throws for a node that is not a mapping, for duplicate keys and for keys not in `known`.
  void CheckMap(const YAML::Node& map, const std::string& path,
                const std::vector<std::string>& known) {
    if (!map.IsMap()) {
      Fail(map, path.empty() ? "top level" : path, "expected a mapping with keys " + Join(known));
    }
    std::set<std::string> seen;
    for (const auto& entry : map) {
      const YAML::Node key_node = entry.first;  // a copy: the iterator's value is a temporary
      if (!key_node.IsScalar()) Fail(key_node, path, "keys must be plain names");
      const std::string& name = key_node.Scalar();
      const std::string key = path.empty() ? name : path + "." + name;
      bool is_known = false;
      for (const std::string& k : known) is_known = is_known || k == name;
      if (!is_known) Fail(key_node, key, "unknown key (known: " + Join(known) + ")");
      if (!seen.insert(name).second) Fail(key_node, key, "key given twice");
      lines_[key] = key_node.Mark().line + 1;
    }
  }

  int Int(const YAML::Node& node, const std::string& key) const {
    const std::string text = ScalarText(node, key, "an integer");
    long long value = 0;
    if (!ParseWhole(text, &value) || value < INT_MIN || value > INT_MAX) {
      Fail(node, key, "expected an integer, got '" + text + "'");
    }
    return static_cast<int>(value);
  }

  uint64_t Uint64(const YAML::Node& node, const std::string& key) const {
    const std::string text = ScalarText(node, key, "an unsigned integer");
    uint64_t value = 0;
    if (!ParseWhole(text, &value)) {
      Fail(node, key, "expected an unsigned 64-bit integer, got '" + text + "'");
    }
    return value;
  }

  double Double(const YAML::Node& node, const std::string& key) const {
    const std::string text = ScalarText(node, key, "a number");
    // YAML's spellings of the special values; Validate then names the key.
    if (text == ".nan" || text == ".NaN" || text == ".NAN") return std::nan("");
    for (const char* inf : {".inf", ".Inf", ".INF"}) {
      if (text == inf || text == std::string("+") + inf) return HUGE_VAL;
      if (text == std::string("-") + inf) return -HUGE_VAL;
    }
    double value = 0;
    if (!ParseWhole(text, &value)) Fail(node, key, "expected a number, got '" + text + "'");
    return value;
  }

  bool Bool(const YAML::Node& node, const std::string& key) const {
    const std::string text = ScalarText(node, key, "true or false");
    bool value = false;
    if (!YAML::convert<bool>::decode(node, value)) {
      Fail(node, key, "expected true or false, got '" + text + "'");
    }
    return value;
  }

  std::string String(const YAML::Node& node, const std::string& key) const {
    return ScalarText(node, key, "a string");
  }

  // "origin:line: " for the key, when its line is known.
  std::string WhereKey(const std::string& key) const {
    const auto it = lines_.find(key);
    return it == lines_.end() ? origin_ + ": " : origin_ + ":" + std::to_string(it->second) + ": ";
  }

 private:
  std::string Where(const YAML::Node& node) const {
    const YAML::Mark mark = node.Mark();
    if (mark.is_null()) return origin_ + ": ";
    return origin_ + ":" + std::to_string(mark.line + 1) + ": ";
  }

  std::string ScalarText(const YAML::Node& node, const std::string& key,
                         const std::string& expected) const {
    if (!node.IsScalar()) {
      Fail(node, key,
           "expected " + expected + ", got " + (node.IsNull() ? "nothing" : "a list or mapping"));
    }
    return node.Scalar();
  }

  template <typename T>
  static bool ParseWhole(const std::string& text, T* value) {
    const char* begin = text.data();
    const char* end = begin + text.size();
    if (begin != end && *begin == '+') ++begin;  // YAML allows an explicit sign
    const auto result = std::from_chars(begin, end, *value);
    return result.ec == std::errc() && result.ptr == end && begin != end;
  }

  std::string origin_;
  std::map<std::string, int> lines_;
};

void ReadGa(YamlReader& reader, const YAML::Node& node, GaOptions* ga) {
  reader.CheckMap(node, "ga", kGaKeys);
  if (node["population"]) ga->population = reader.Int(node["population"], "ga.population");
  if (node["generations"]) ga->generations = reader.Int(node["generations"], "ga.generations");
  if (node["tournament_size"]) {
    ga->tournament_size = reader.Int(node["tournament_size"], "ga.tournament_size");
  }
  if (node["crossover_probability"]) {
    ga->crossover_probability =
        reader.Double(node["crossover_probability"], "ga.crossover_probability");
  }
  if (node["mutation_probability"]) {
    ga->mutation_probability =
        reader.Double(node["mutation_probability"], "ga.mutation_probability");
  }
  if (node["elitism"]) {
    const std::string text = reader.String(node["elitism"], "ga.elitism");
    bool old_spelling = false;  // YAML's true/false (yes, on, ...), before the elitism kinds
    try {
      ga->elitism = YAML::convert<bool>::decode(node["elitism"], old_spelling)
                        ? (old_spelling ? Elitism::kReevaluate : Elitism::kNone)
                        : ParseElitism(text);
    } catch (const std::invalid_argument& e) {
      reader.Fail(node["elitism"], "ga.elitism", e.what());
    }
  }
  if (node["elites"]) ga->elites = reader.Int(node["elites"], "ga.elites");
  if (node["seed_with_defaults"]) {
    ga->seed_with_defaults = reader.Bool(node["seed_with_defaults"], "ga.seed_with_defaults");
  }
  if (node["seed"]) ga->seed = reader.Uint64(node["seed"], "ga.seed");
}

// A given list replaces the default genes as a whole, so genes can be dropped as well as added.
std::vector<GeneRange> ReadGenes(YamlReader& reader, const YAML::Node& node) {
  if (!node.IsSequence() && !node.IsNull()) {
    reader.Fail(node, "extended_genes", "expected a list of {name, min, max, integer, bits}");
  }
  std::vector<GeneRange> genes;
  for (size_t i = 0; node.IsSequence() && i < node.size(); ++i) {
    const std::string key = "extended_genes[" + std::to_string(i) + "]";
    const YAML::Node item = node[i];
    reader.CheckMap(item, key, kGeneKeys);
    for (const char* required : {"name", "min", "max"}) {
      if (!item[required]) reader.Fail(item, key + "." + required, "missing");
    }
    GeneRange gene;
    gene.name = reader.String(item["name"], key + ".name");
    gene.min = reader.Double(item["min"], key + ".min");
    gene.max = reader.Double(item["max"], key + ".max");
    if (item["integer"]) gene.integer = reader.Bool(item["integer"], key + ".integer");
    if (item["bits"]) gene.bits = reader.Int(item["bits"], key + ".bits");
    if (item["decimals"]) gene.decimals = reader.Int(item["decimals"], key + ".decimals");
    genes.push_back(gene);
  }
  return genes;
}

std::vector<FixedParameter> ReadFixedParameters(YamlReader& reader, const YAML::Node& node) {
  if (node.IsNull()) return {};
  if (!node.IsMap()) {
    reader.Fail(node, "fixed_parameters", "expected a mapping of parameter names to values");
  }
  std::vector<FixedParameter> fixed;
  for (const auto& entry : node) {
    const YAML::Node key_node = entry.first;
    const YAML::Node value_node = entry.second;
    const std::string name = reader.String(key_node, "fixed_parameters");
    const std::string key = "fixed_parameters." + name;
    for (const FixedParameter& f : fixed) {
      if (f.name == name) reader.Fail(key_node, key, "key given twice");
    }
    fixed.push_back({name, reader.String(value_node, key)});
  }
  return fixed;
}

std::vector<params::KeyValues> ReadSeedIndividuals(YamlReader& reader, const YAML::Node& node) {
  if (node.IsNull()) return {};
  if (!node.IsSequence()) {
    reader.Fail(node, "seed_individuals", "expected a list of mappings of gene names to values");
  }
  std::vector<params::KeyValues> seeds;
  for (size_t i = 0; i < node.size(); ++i) {
    const std::string where = "seed_individuals[" + std::to_string(i) + "]";
    const YAML::Node item = node[i];
    if (!item.IsMap()) reader.Fail(item, where, "expected a mapping of gene names to values");
    params::KeyValues values;
    for (const auto& entry : item) {
      const std::string name = reader.String(entry.first, where);
      for (const params::KeyValue& kv : values) {
        if (kv.key == name) reader.Fail(entry.first, where + "." + name, "key given twice");
      }
      values.push_back({name, reader.String(entry.second, where + "." + name)});
    }
    seeds.push_back(std::move(values));
  }
  return seeds;
}

void ReadFitness(YamlReader& reader, const YAML::Node& node, FitnessOptions* fitness) {
  reader.CheckMap(node, "fitness", kFitnessKeys);
  if (node["kind"]) {
    const std::string name = reader.String(node["kind"], "fitness.kind");
    try {
      fitness->kind = ParseFitness(name);
    } catch (const std::invalid_argument& e) {
      reader.Fail(node["kind"], "fitness.kind", e.what());
    }
  }
  if (node["false_positive_penalty"]) {
    fitness->false_positive_penalty =
        reader.Double(node["false_positive_penalty"], "fitness.false_positive_penalty");
  }
  if (node["judge"]) {
    const std::string name = reader.String(node["judge"], "fitness.judge");
    try {
      fitness->judge = ParseJudge(name);
    } catch (const std::invalid_argument& e) {
      reader.Fail(node["judge"], "fitness.judge", e.what());
    }
  }
}

void ReadEvaluation(YamlReader& reader, const YAML::Node& node, EvaluationOptions* evaluation) {
  reader.CheckMap(node, "evaluation", kEvaluationKeys);
  if (node["timeout_s"]) {
    evaluation->timeout_s = reader.Double(node["timeout_s"], "evaluation.timeout_s");
  }
  if (node["max_attempts"]) {
    evaluation->max_attempts = reader.Int(node["max_attempts"], "evaluation.max_attempts");
  }
  if (node["same_noise"]) {
    evaluation->same_noise = reader.Bool(node["same_noise"], "evaluation.same_noise");
  }
  if (const YAML::Node headings = node["start_headings_deg"]) {
    const std::string key = "evaluation.start_headings_deg";
    if (!headings.IsSequence()) reader.Fail(headings, key, "expected a list of degrees");
    evaluation->start_headings_deg.clear();
    for (size_t i = 0; i < headings.size(); ++i) {
      evaluation->start_headings_deg.push_back(
          reader.Double(headings[i], key + "[" + std::to_string(i) + "]"));
    }
  }
}

std::string Got(double v) { return " (got " + FormatDouble(v) + ")"; }
std::string Got(long long v) { return " (got " + std::to_string(v) + ")"; }
std::string Got(int v) { return Got(static_cast<long long>(v)); }

void CheckProbability(double p, const std::string& key) {
  if (!(p >= 0.0 && p <= 1.0)) throw std::invalid_argument(key + " must be in [0, 1]" + Got(p));
}

std::string Quoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

// Mode names are written into file names and reports.
bool IsPlainName(const std::string& text) {
  if (text.empty() || text.size() > 32) return false;
  for (char c : text) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-') return false;
  }
  return true;
}

}  // namespace

std::string ElitismName(Elitism elitism) {
  switch (elitism) {
    case Elitism::kNone:
      return "none";
    case Elitism::kReplaceWorst:
      return "galib";
    case Elitism::kReevaluate:
      return "reevaluate";
    case Elitism::kKeep:
      return "keep";
  }
  return "?";
}

Elitism ParseElitism(const std::string& text) {
  if (text == "false") return Elitism::kNone;
  if (text == "true") return Elitism::kReevaluate;
  for (Elitism e : {Elitism::kNone, Elitism::kReplaceWorst, Elitism::kReevaluate, Elitism::kKeep}) {
    if (ElitismName(e) == text) return e;
  }
  throw std::invalid_argument("unknown elitism '" + text +
                              "' (valid: none, galib, reevaluate, keep)");
}

int EvaluationsTotal(const GaOptions& options) {
  const long long later =
      options.elitism == Elitism::kKeep ? options.population - options.elites : options.population;
  const long long total = options.population + later * (options.generations - 1);
  return static_cast<int>(std::min<long long>(total, INT_MAX));
}

int EpisodesTotal(const GaConfig& config) {
  const long long total = static_cast<long long>(EvaluationsTotal(config.ga)) *
                          static_cast<long long>(config.evaluation.start_headings_deg.size());
  return static_cast<int>(std::min<long long>(total, INT_MAX));
}

bool operator==(const GaOptions& a, const GaOptions& b) {
  return a.population == b.population && a.generations == b.generations &&
         a.tournament_size == b.tournament_size &&
         a.crossover_probability == b.crossover_probability &&
         a.mutation_probability == b.mutation_probability && a.elitism == b.elitism &&
         a.elites == b.elites && a.seed_with_defaults == b.seed_with_defaults && a.seed == b.seed;
}

bool operator==(const FitnessOptions& a, const FitnessOptions& b) {
  return a.kind == b.kind && a.false_positive_penalty == b.false_positive_penalty &&
         a.judge == b.judge;
}

bool operator==(const EvaluationOptions& a, const EvaluationOptions& b) {
  return a.timeout_s == b.timeout_s && a.max_attempts == b.max_attempts &&
         a.same_noise == b.same_noise && a.start_headings_deg == b.start_headings_deg;
}

bool operator==(const FixedParameter& a, const FixedParameter& b) {
  return a.name == b.name && a.value == b.value;
}

bool operator==(const GaConfig& a, const GaConfig& b) {
  return a.mode == b.mode && a.ga == b.ga && a.curve == b.curve && a.extended == b.extended &&
         a.extended_genes == b.extended_genes && a.fixed_parameters == b.fixed_parameters &&
         a.seed_individuals == b.seed_individuals && a.fitness == b.fitness &&
         a.evaluation == b.evaluation;
}

GaConfig DefaultConfig() { return PaperConfig(); }

GaConfig PaperConfig() {
  GaConfig config;
  config.fixed_parameters = {{"Vis/MinInliers", "8"}};
  return config;
}

GaConfig EvoloopConfig(bool extensions) {
  GaConfig config;
  config.mode = extensions ? "evoloop" : "evoloop-portable";
  config.ga.population = 6;
  config.ga.generations = 4;
  config.ga.tournament_size = 2;
  config.ga.crossover_probability = 0.9;
  config.ga.mutation_probability = 0.03;
  config.ga.elitism = Elitism::kKeep;
  config.ga.elites = 3;
  config.ga.seed_with_defaults = true;
  config.curve = CurveKind::kGaussian;
  config.extended = true;
  config.extended_genes = EvoloopGenes(extensions);
  // The loosest corner: every range at its end away from the default, Rtabmap/LoopThr (whose
  // range only goes stricter) at the default. With RTAB-Map's defaults it brackets the
  // trade-off the fitness weighs; their children try subsets of the loosened genes.
  params::KeyValues loosest = {
      {"Vis/MinInliers", "6"},    {"Vis/MaxFeatures", "2000"},     {"Vis/PnPReprojError", "5"},
      {"Kp/MaxFeatures", "1000"}, {"GFTT/QualityLevel", "0.0003"}, {"GFTT/MinDistance", "6"},
      {"Mem/STMSize", "5"}};
  if (extensions) {
    loosest.push_back({"Evoloop/IcpVerification", "true"});
    loosest.push_back({"Evoloop/IcpMinOverlap", "0.3"});
    loosest.push_back({"Evoloop/IcpMaxFitness", "0.04"});
  }
  config.seed_individuals = {loosest};
  config.fitness.kind = FitnessKind::kPrecisionAware;
  config.evaluation.start_headings_deg = {0.0, 189.0};
  return config;
}

void Validate(const GaOptions& options) {
  if (options.population < 2) {
    throw std::invalid_argument("ga.population must be at least 2" + Got(options.population));
  }
  if (options.generations < 1) {
    throw std::invalid_argument("ga.generations must be at least 1" + Got(options.generations));
  }
  const long long total = static_cast<long long>(options.population) * options.generations;
  if (total > INT_MAX) {
    throw std::invalid_argument("ga.population * ga.generations must be at most " +
                                std::to_string(INT_MAX) + Got(total));
  }
  const bool carries = options.elitism == Elitism::kKeep || options.elitism == Elitism::kReevaluate;
  if (carries && (options.elites < 1 || options.elites >= options.population)) {
    throw std::invalid_argument("ga.elites must be in 1..ga.population - 1 (" +
                                std::to_string(options.population - 1) + ")" + Got(options.elites));
  }
  if (options.elitism == Elitism::kKeep && options.generations > 1 &&
      options.population - options.elites < 2) {
    throw std::invalid_argument(
        "ga.population must exceed ga.elites by at least 2 with ga.elitism keep (fewer new "
        "individuals than a pair of children cannot be bred)" +
        Got(options.population));
  }
  if (options.tournament_size < 1 || options.tournament_size > options.population) {
    throw std::invalid_argument("ga.tournament_size must be in 1..ga.population (" +
                                std::to_string(options.population) + ")" +
                                Got(options.tournament_size));
  }
  CheckProbability(options.crossover_probability, "ga.crossover_probability");
  CheckProbability(options.mutation_probability, "ga.mutation_probability");
}

void Validate(const GaConfig& config) {
  if (!IsPlainName(config.mode)) {
    throw std::invalid_argument("mode must be 1-32 letters, digits, '_' or '-' (got '" +
                                config.mode + "')");
  }
  Validate(config.ga);
  // Throws naming extended_genes[i]; an unknown parameter or a range outside its own is
  // refused here, at start, rather than by the robot at the first evaluation.
  ChromosomeLayout::Make(config.curve, config.extended_genes);  // even when not extended
  const ChromosomeLayout layout = ChromosomeLayout::FromConfig(config);
  if (layout.bits() < 3) {
    throw std::invalid_argument("extended_genes: the chromosome needs at least 3 bits (got " +
                                std::to_string(layout.bits()) + ")");
  }
  params::KeyValues fixed;
  for (const FixedParameter& f : config.fixed_parameters) {
    const std::string key = "fixed_parameters." + f.name;
    try {
      params::CheckValue(f.name, f.value);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(key + ": " + e.what());
    }
    if (f.name == "Bayes/PredictionLC") {
      throw std::invalid_argument(key + ": the curve is set by curve:, not as a fixed parameter");
    }
    for (size_t i = layout.curve_variables(); i < layout.genes().size(); ++i) {
      if (layout.genes()[i].name == f.name) {
        throw std::invalid_argument(key + ": also a gene (extended_genes); fix it or evolve it");
      }
    }
    fixed.push_back({f.name, f.value});
  }
  try {
    params::WithValues(params::Parameters{}, fixed);  // together they must make a valid set
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("fixed_parameters: ") + e.what());
  }
  const size_t seeded = config.seed_individuals.size() + (config.ga.seed_with_defaults ? 1 : 0);
  if (seeded > static_cast<size_t>(config.ga.population)) {
    throw std::invalid_argument(
        "seed_individuals: " + std::to_string(seeded) +
        " individuals seeded (with the defaults), more than ga.population " +
        std::to_string(config.ga.population));
  }
  for (size_t i = 0; i < config.seed_individuals.size(); ++i) {
    try {
      SeedVariables(layout, config.seed_individuals[i]);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("seed_individuals[" + std::to_string(i) + "]." + e.what());
    }
  }
  const auto& headings = config.evaluation.start_headings_deg;
  if (headings.empty() || headings.size() > kMaxHeadings) {
    throw std::invalid_argument("evaluation.start_headings_deg must list 1 to " +
                                std::to_string(kMaxHeadings) + " headings (got " +
                                std::to_string(headings.size()) + ")");
  }
  for (size_t i = 0; i < headings.size(); ++i) {
    if (!(std::isfinite(headings[i]) && std::fabs(headings[i]) <= 360.0)) {
      throw std::invalid_argument("evaluation.start_headings_deg[" + std::to_string(i) +
                                  "] must be within +-360" + Got(headings[i]));
    }
  }
  try {
    FitnessName(config.fitness.kind);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("fitness.kind: ") + e.what());
  }
  const double penalty = config.fitness.false_positive_penalty;
  if (!(std::isfinite(penalty) && penalty >= 0)) {
    throw std::invalid_argument("fitness.false_positive_penalty must be finite and >= 0" +
                                Got(penalty));
  }
  const double timeout = config.evaluation.timeout_s;
  if (!(std::isfinite(timeout) && timeout > 0)) {
    throw std::invalid_argument("evaluation.timeout_s must be finite and > 0" + Got(timeout));
  }
  if (config.evaluation.max_attempts < 1) {
    throw std::invalid_argument("evaluation.max_attempts must be at least 1" +
                                Got(config.evaluation.max_attempts));
  }
}

GaConfig ParseConfig(const std::string& yaml_text, const std::string& origin) {
  YamlReader reader(origin);
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    const std::string line = e.mark.is_null() ? "" : ":" + std::to_string(e.mark.line + 1);
    throw std::invalid_argument(origin + line + ": " + e.msg);
  }
  GaConfig config = DefaultConfig();
  if (root.IsNull()) {
    Validate(config);
    return config;
  }
  reader.CheckMap(root, "", kTopKeys);
  if (root["mode"]) config.mode = reader.String(root["mode"], "mode");
  if (root["ga"]) ReadGa(reader, root["ga"], &config.ga);
  if (root["curve"]) {
    const std::string name = reader.String(root["curve"], "curve");
    try {
      config.curve = ParseCurveKind(name);
    } catch (const std::invalid_argument& e) {
      reader.Fail(root["curve"], "curve", e.what());
    }
  }
  if (root["extended"]) config.extended = reader.Bool(root["extended"], "extended");
  if (root["extended_genes"]) config.extended_genes = ReadGenes(reader, root["extended_genes"]);
  if (root["fixed_parameters"]) {
    config.fixed_parameters = ReadFixedParameters(reader, root["fixed_parameters"]);
  }
  if (root["seed_individuals"]) {
    config.seed_individuals = ReadSeedIndividuals(reader, root["seed_individuals"]);
  }
  if (root["fitness"]) ReadFitness(reader, root["fitness"], &config.fitness);
  if (root["evaluation"]) ReadEvaluation(reader, root["evaluation"], &config.evaluation);
  try {
    Validate(config);
  } catch (const std::invalid_argument& e) {
    const std::string message = e.what();
    const std::string key = message.substr(0, message.find_first_of(" :"));
    throw std::invalid_argument(reader.WhereKey(key) + message);
  }
  return config;
}

GaConfig LoadConfig(const std::string& yaml_path) {
  std::ifstream file(yaml_path);
  if (!file) throw std::invalid_argument(yaml_path + ": cannot open the GA config file");
  std::ostringstream text;
  text << file.rdbuf();
  if (file.bad()) throw std::invalid_argument(yaml_path + ": cannot read the GA config file");
  return ParseConfig(text.str(), yaml_path);
}

std::string ToYaml(const GaConfig& config) {
  const GaOptions& ga = config.ga;
  std::ostringstream out;
  out.imbue(std::locale::classic());
  out << "mode: " << config.mode << "\n"
      << "ga:\n"
      << "  population: " << ga.population << "\n"
      << "  generations: " << ga.generations << "\n"
      << "  tournament_size: " << ga.tournament_size << "\n"
      << "  crossover_probability: " << FormatDouble(ga.crossover_probability) << "\n"
      << "  mutation_probability: " << FormatDouble(ga.mutation_probability) << "\n"
      << "  elitism: " << ElitismName(ga.elitism) << "\n"
      << "  elites: " << ga.elites << "\n"
      << "  seed_with_defaults: " << (ga.seed_with_defaults ? "true" : "false") << "\n"
      << "  seed: " << ga.seed << "\n"
      << "curve: " << CurveKindName(config.curve) << "\n"
      << "extended: " << (config.extended ? "true" : "false") << "\n"
      << "extended_genes:" << (config.extended_genes.empty() ? " []" : "") << "\n";
  for (const GeneRange& gene : config.extended_genes) {
    out << "  - {name: " << Quoted(gene.name) << ", min: " << FormatDouble(gene.min)
        << ", max: " << FormatDouble(gene.max) << ", integer: " << (gene.integer ? "true" : "false")
        << ", bits: " << gene.bits << ", decimals: " << gene.decimals << "}\n";
  }
  out << "fixed_parameters:" << (config.fixed_parameters.empty() ? " {}" : "") << "\n";
  for (const FixedParameter& f : config.fixed_parameters) {
    out << "  " << Quoted(f.name) << ": " << Quoted(f.value) << "\n";
  }
  out << "seed_individuals:" << (config.seed_individuals.empty() ? " []" : "") << "\n";
  for (const params::KeyValues& seed : config.seed_individuals) {
    out << "  - {";
    for (size_t i = 0; i < seed.size(); ++i) {
      out << (i ? ", " : "") << Quoted(seed[i].key) << ": " << Quoted(seed[i].value);
    }
    out << "}\n";
  }
  out << "fitness:\n"
      << "  kind: " << FitnessName(config.fitness.kind) << "\n"
      << "  false_positive_penalty: " << FormatDouble(config.fitness.false_positive_penalty) << "\n"
      << "  judge: " << JudgeName(config.fitness.judge) << "\n"
      << "evaluation:\n"
      << "  timeout_s: " << FormatDouble(config.evaluation.timeout_s) << "\n"
      << "  max_attempts: " << config.evaluation.max_attempts << "\n"
      << "  same_noise: " << (config.evaluation.same_noise ? "true" : "false") << "\n"
      << "  start_headings_deg: [";
  for (size_t i = 0; i < config.evaluation.start_headings_deg.size(); ++i) {
    out << (i ? ", " : "") << FormatDouble(config.evaluation.start_headings_deg[i]);
  }
  out << "]\n";
  return out.str();
}

}  // namespace evoloop::ga
