#include "ga/config.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <stdexcept>
#include <string>

namespace evoloop::ga {
namespace {

const std::string kConfigDir = std::string(EVOLOOP_SOURCE_DIR) + "/ga/config/";

// The message of the exception ParseConfig throws for `yaml`.
std::string ParseError(const std::string& yaml) {
  try {
    ParseConfig(yaml, "test.yaml");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no exception)";
}

// The error names the file and the key on one line.
void ExpectError(const std::string& yaml, const std::string& key) {
  const std::string message = ParseError(yaml);
  EXPECT_EQ(message.rfind("test.yaml:", 0), 0u) << message;
  EXPECT_NE(message.find(key), std::string::npos) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
}

TEST(GaConfig, DefaultsAreThePaper) {
  const GaConfig config = DefaultConfig();
  EXPECT_EQ(config.ga.population, 3);
  EXPECT_EQ(config.ga.generations, 10);
  EXPECT_EQ(config.ga.tournament_size, 2);
  EXPECT_EQ(config.ga.crossover_probability, 0.9);
  EXPECT_EQ(config.ga.mutation_probability, 0.01);
  // GAlib's GASimpleGA, which the paper used, turns elitism on in its constructor.
  EXPECT_EQ(config.ga.elitism, Elitism::kReplaceWorst);
  EXPECT_FALSE(config.ga.seed_with_defaults);
  EXPECT_EQ(config.ga.seed, 1u);
  EXPECT_EQ(config.curve, CurveKind::kPaper);
  // The paper accepts a loop closure at 8 matched features (its Figure 8).
  ASSERT_EQ(config.fixed_parameters.size(), 1u);
  EXPECT_EQ(config.fixed_parameters[0], (FixedParameter{"Vis/MinInliers", "8"}));
  EXPECT_EQ(config.evaluation.start_headings_deg, std::vector<double>{0.0});
  EXPECT_EQ(config.fitness.judge, JudgeKind::kAuto);
  EXPECT_EQ(EpisodesTotal(config), 30);
  EXPECT_FALSE(config.extended);
  EXPECT_EQ(config.extended_genes, DefaultExtendedGenes());
  ASSERT_EQ(config.extended_genes.size(), 5u);
  EXPECT_EQ(config.extended_genes[0], (GeneRange{"Rtabmap/LoopThr", 0.02, 0.5, false, 16}));
  EXPECT_EQ(config.extended_genes[1], (GeneRange{"Mem/STMSize", 2, 20, true, 16}));
  EXPECT_EQ(config.extended_genes[2], (GeneRange{"Vis/MinInliers", 6, 40, true, 16}));
  EXPECT_EQ(config.extended_genes[3], (GeneRange{"Mem/RehearsalSimilarity", 0.2, 0.9, false, 16}));
  EXPECT_EQ(config.extended_genes[4], (GeneRange{"Kp/MaxFeatures", 100, 1000, true, 16}));
  EXPECT_EQ(config.fitness.kind, FitnessKind::kLoopClosures);
  EXPECT_EQ(config.fitness.false_positive_penalty, 2.0);
  EXPECT_EQ(config.evaluation.timeout_s, 120.0);
  EXPECT_EQ(config.evaluation.max_attempts, 3);
  EXPECT_FALSE(config.evaluation.same_noise);
  EXPECT_NO_THROW(Validate(config));
  EXPECT_EQ(ParseConfig("", "empty.yaml"), config);
  EXPECT_EQ(ParseConfig("# only a comment\n", "comment.yaml"), config);
}

TEST(GaConfig, ExampleFilesLoad) {
  EXPECT_EQ(LoadConfig(kConfigDir + "paper.yaml"), DefaultConfig());
  GaConfig extended = DefaultConfig();
  extended.mode = "paper-extended";
  extended.extended = true;
  extended.fixed_parameters.clear();  // Vis/MinInliers is a gene there
  extended.fitness.kind = FitnessKind::kPrecisionAware;
  EXPECT_EQ(LoadConfig(kConfigDir + "extended.yaml"), extended);
  EXPECT_EQ(LoadConfig(kConfigDir + "evoloop.yaml"), EvoloopConfig(true));
  EXPECT_EQ(LoadConfig(kConfigDir + "evoloop_portable.yaml"), EvoloopConfig(false));
}

TEST(GaConfig, EvoloopSpendsTheRobotsBudget) {
  for (const bool extensions : {false, true}) {
    const GaConfig config = EvoloopConfig(extensions);
    EXPECT_NO_THROW(Validate(config));
    // 30 episodes on one robot, as the paper's 30 evaluations: 15 candidates x 2 episodes.
    EXPECT_EQ(EvaluationsTotal(config.ga), 15);
    EXPECT_EQ(EpisodesTotal(config), 30);
    bool icp = false;
    for (const GeneRange& gene : config.extended_genes) {
      icp = icp || gene.name.rfind("Evoloop/", 0) == 0;
      if (gene.name == "Rtabmap/LoopThr") {
        EXPECT_EQ(gene.min, 0.11);  // never looser than RTAB-Map
      }
    }
    EXPECT_EQ(icp, extensions);
  }
}

TEST(GaConfig, YamlRoundTripOfEveryField) {
  const std::vector<std::function<void(GaConfig&)>> edits = {
      [](GaConfig& c) { c.ga.population = 20; },
      [](GaConfig& c) { c.ga.generations = 30; },
      [](GaConfig& c) { c.ga.tournament_size = 3; },
      [](GaConfig& c) { c.ga.crossover_probability = 0.1 + 0.2; },
      [](GaConfig& c) { c.ga.mutation_probability = 1.0 / 272; },
      [](GaConfig& c) { c.ga.elitism = Elitism::kKeep; },
      [](GaConfig& c) { c.ga.elitism = Elitism::kNone; },
      [](GaConfig& c) { c.ga.seed_with_defaults = true; },
      [](GaConfig& c) { c.mode = "my-run_2"; },
      [](GaConfig& c) { c.curve = CurveKind::kGaussian; },
      [](GaConfig& c) {
        c.curve = CurveKind::kDefault;
        c.extended = true;
        c.fixed_parameters.clear();  // Vis/MinInliers is a gene then
      },
      [](GaConfig& c) { c.fixed_parameters.clear(); },
      [](GaConfig& c) {
        c.fixed_parameters.push_back({"Evoloop/IcpVerification", "true"});
      },
      [](GaConfig& c) { c.fitness.judge = JudgeKind::kOdometry; },
      [](GaConfig& c) {
        c.evaluation.start_headings_deg = {0, 189, -45.5};
      },
      [](GaConfig& c) { c.extended_genes[0].decimals = 3; },
      [](GaConfig& c) { c.ga.seed = 18446744073709551615ull; },
      [](GaConfig& c) {
        c.extended = true;
        c.fixed_parameters = {{"Rtabmap/LoopRatio", "0.5"}};
      },
      [](GaConfig& c) { c.extended_genes.clear(); },
      [](GaConfig& c) { c.extended_genes[1].name = "RGBD/LinearUpdate"; },
      [](GaConfig& c) { c.extended_genes[0].min = 1e-300; },
      [](GaConfig& c) { c.extended_genes[0].max = 1 - 1e-16; },
      [](GaConfig& c) { c.extended_genes[3].integer = true; },
      [](GaConfig& c) { c.extended_genes[4].bits = 32; },
      [](GaConfig& c) {
        c.extended_genes.push_back({"RGBD/LinearUpdate", 0, 0.5, false, 8});
      },
      [](GaConfig& c) { c.fitness.kind = FitnessKind::kPrecisionAware; },
      [](GaConfig& c) { c.fitness.false_positive_penalty = 0.25; },
      [](GaConfig& c) { c.evaluation.timeout_s = 33.5; },
      [](GaConfig& c) { c.evaluation.max_attempts = 1; },
      [](GaConfig& c) { c.evaluation.same_noise = true; },
      [](GaConfig& c) {
        c.extended = true;
        c.fixed_parameters.clear();
        c.seed_individuals = {{{"Mem/STMSize", "5"}, {"Vis/MinInliers", "6"}},
                              {{"Rtabmap/LoopThr", "0.3"}}};
      },
  };
  for (size_t i = 0; i < edits.size(); ++i) {
    GaConfig config = DefaultConfig();
    config.ga.population = 4;  // so tournament_size 3 is valid with the default
    edits[i](config);
    ASSERT_NE(config == DefaultConfig(), true) << i;
    const std::string yaml = ToYaml(config);
    EXPECT_EQ(ParseConfig(yaml, "roundtrip.yaml"), config) << i << "\n" << yaml;
  }
}

TEST(GaConfig, ReadsHandWrittenValues) {
  const GaConfig config = ParseConfig(R"(
ga:
  population: 8
  seed: 42
  elitism: yes
extended: true
extended_genes:
  - name: Rtabmap/LoopThr
    min: 0.05
    max: 0.3
  - {name: Mem/STMSize, min: 5, max: 15, integer: true, bits: 4}
fitness: {kind: precision_aware, false_positive_penalty: 1}
evaluation: {timeout_s: 60, same_noise: true}
)",
                                      "hand.yaml");
  EXPECT_EQ(config.ga.population, 8);
  EXPECT_EQ(config.ga.generations, 10);  // default kept
  EXPECT_EQ(config.ga.seed, 42u);
  EXPECT_EQ(config.ga.elitism, Elitism::kReevaluate);  // the older spelling of true
  EXPECT_TRUE(config.extended);
  ASSERT_EQ(config.extended_genes.size(), 2u);  // the list replaces the defaults
  EXPECT_EQ(config.extended_genes[0], (GeneRange{"Rtabmap/LoopThr", 0.05, 0.3, false, 16}));
  EXPECT_EQ(config.extended_genes[1], (GeneRange{"Mem/STMSize", 5, 15, true, 4}));
  EXPECT_EQ(config.fitness.kind, FitnessKind::kPrecisionAware);
  EXPECT_EQ(config.fitness.false_positive_penalty, 1.0);
  EXPECT_EQ(config.evaluation.timeout_s, 60.0);
  EXPECT_EQ(config.evaluation.max_attempts, 3);
  EXPECT_TRUE(config.evaluation.same_noise);
}

TEST(GaConfig, InvalidValuesNameTheKey) {
  ExpectError("ga: {population: 0}", "ga.population must be at least 2 (got 0)");
  ExpectError("ga: {population: 1}", "ga.population");
  ExpectError("ga: {generations: 0}", "ga.generations");
  ExpectError("ga: {tournament_size: 4}", "ga.tournament_size");
  ExpectError("ga: {tournament_size: 0}", "ga.tournament_size");
  ExpectError("ga: {crossover_probability: 1.5}", "ga.crossover_probability must be in [0, 1]");
  ExpectError("ga: {mutation_probability: -0.1}", "ga.mutation_probability");
  ExpectError("ga: {crossover_probability: .nan}", "ga.crossover_probability");
  ExpectError("ga: {mutation_probability: nan}", "ga.mutation_probability");
  ExpectError("ga: {mutation_probability: .inf}", "ga.mutation_probability");
  ExpectError("fitness: {kind: loops}", "fitness.kind");
  ExpectError("fitness: {false_positive_penalty: -1}", "fitness.false_positive_penalty");
  ExpectError("evaluation: {timeout_s: 0}", "evaluation.timeout_s");
  ExpectError("evaluation: {max_attempts: 0}", "evaluation.max_attempts");
  ExpectError("evaluation: {same_noise: sometimes}", "evaluation.same_noise");
  ExpectError("extended_genes: [{name: A, min: 1, max: 1}]", "extended_genes[0].min");
  ExpectError("extended_genes: [{name: A, min: 2, max: 1}]", "extended_genes[0].min");
  ExpectError(
      "extended_genes: [{name: Rtabmap/LoopThr, min: 0, max: 1}, {name: Mem/STMSize, min: 0, "
      "max: .inf}]",
      "extended_genes[1].max");
  ExpectError("extended_genes: [{name: Rtabmap/LoopThr, min: 0, max: 1, bits: 0}]",
              "extended_genes[0].bits");
  ExpectError("extended_genes: [{name: '', min: 0, max: 1}]", "extended_genes[0].name");
  ExpectError(
      "extended_genes: [{name: Vis/MinInliers, min: 6, max: 9, integer: true},"
      " {name: Vis/MinInliers, min: 6, max: 20, integer: true}]",
      "extended_genes[1].name");
  // Genes and fixed parameters are checked against the SLAM's vocabulary at start.
  ExpectError("extended_genes: [{name: Rtabmap/LoopThrr, min: 0, max: 1}]",
              "extended_genes[0] (Rtabmap/LoopThrr): not a parameter");
  ExpectError("extended_genes: [{name: Rtabmap/LoopThr, min: 0, max: 2}]",
              "extended_genes[0] (Rtabmap/LoopThr): the range [0, 2] leaves");
  ExpectError("extended_genes: [{name: Vis/MinInliers, min: 6, max: 30}]",
              "extended_genes[0] (Vis/MinInliers): an integer parameter needs integer: true");
  ExpectError("extended_genes: [{name: Evoloop/IcpVerification, min: 0, max: 1, integer: true}]",
              "extended_genes[0] (Evoloop/IcpVerification): a bool parameter is one");
  ExpectError("extended_genes: [{name: Bayes/PredictionLC, min: 0, max: 1}]",
              "extended_genes[0] (Bayes/PredictionLC)");
  ExpectError("extended_genes: [{name: Rtabmap/LoopThr, min: 0, max: 1, decimals: 13}]",
              "extended_genes[0].decimals");
  ExpectError("fixed_parameters: {Vis/MinInliers: eight}", "fixed_parameters.Vis/MinInliers");
  ExpectError("fixed_parameters: {Vis/MinInlier: 8}", "fixed_parameters.Vis/MinInlier");
  ExpectError("fixed_parameters: {Bayes/PredictionLC: '0.1 0.36'}",
              "fixed_parameters.Bayes/PredictionLC");
  ExpectError("extended: true\nfixed_parameters: {Mem/STMSize: 5}",
              "fixed_parameters.Mem/STMSize: also a gene");
  ExpectError("evaluation: {start_headings_deg: []}", "evaluation.start_headings_deg");
  ExpectError("evaluation: {start_headings_deg: [0, 400]}", "evaluation.start_headings_deg[1]");
  ExpectError("evaluation: {start_headings_deg: [0, .nan]}", "evaluation.start_headings_deg[1]");
  ExpectError("curve: spline", "curve");
  ExpectError("ga: {elitism: keep, population: 2}", "ga.population must exceed ga.elites");
  ExpectError("ga: {elitism: keep, population: 6, elites: 6}", "ga.elites must be in 1..");
  ExpectError("ga: {elitism: always}", "ga.elitism");
  ExpectError("fitness: {judge: oracle}", "fitness.judge");
  ExpectError("mode: 'my run'", "mode");
  ExpectError("extended_genes: [{name: A, max: 1}]", "extended_genes[0].min");
  // A seed individual names parameter genes, within their ranges, and fits the population.
  const std::string genes =
      "extended: true\nfixed_parameters: {}\nextended_genes: [{name: Vis/MinInliers, min: 6, "
      "max: 20, integer: true, bits: 4}]\n";
  ExpectError(genes + "seed_individuals: [{Vis/MinInliers: 40}]",
              "seed_individuals[0].Vis/MinInliers: 40 lies outside its gene's range [6, 20]");
  ExpectError(genes + "seed_individuals: [{Vis/MinInliers: 8}, {Mem/STMSize: 5}]",
              "seed_individuals[1].Mem/STMSize: not a parameter gene");
  ExpectError(genes + "seed_individuals: [{Vis/MinInliers: eight}]",
              "seed_individuals[0].Vis/MinInliers: 'eight' is not a number");
  ExpectError(genes + "seed_individuals: [{Vis/MinInliers: 8, Vis/MinInliers: 9}]",
              "seed_individuals[0].Vis/MinInliers");
  ExpectError(genes + "seed_individuals: {Vis/MinInliers: 8}", "seed_individuals");
  ExpectError(genes +
                  "ga: {population: 2, seed_with_defaults: true}\nseed_individuals: "
                  "[{Vis/MinInliers: 8}, {Vis/MinInliers: 9}]",
              "seed_individuals: 3 individuals seeded (with the defaults), more than "
              "ga.population 2");
  // Validation errors carry the key's line.
  EXPECT_EQ(ParseError("ga:\n  seed: 3\n  population: 0\n"),
            "test.yaml:3: ga.population must be at least 2 (got 0)");
}

TEST(GaConfig, WrongTypesNameTheKey) {
  ExpectError("ga: {population: three}", "ga.population: expected an integer");
  ExpectError("ga: {population: 2.5}", "ga.population");
  ExpectError("ga: {population: 99999999999}", "ga.population");
  ExpectError("ga: {population: }", "ga.population");
  ExpectError("ga: {seed: -1}", "ga.seed");
  ExpectError("ga: {elitism: maybe}", "ga.elitism");
  ExpectError("ga: {crossover_probability: high}", "ga.crossover_probability");
  ExpectError("ga: [1, 2]", "ga");
  ExpectError("extended: 3", "extended");
  ExpectError("extended_genes: {name: A}", "extended_genes");
  ExpectError("extended_genes: [{name: A, min: 0, max: 1, integer: 2}]",
              "extended_genes[0].integer");
  ExpectError("fitness: {kind: [a]}", "fitness.kind");
  ExpectError("just text", "top level");
  ExpectError("ga: {population: [3", "test.yaml:1");  // YAML syntax error
}

TEST(GaConfig, UnknownAndDuplicateKeysAreErrors) {
  ExpectError("ga: {populaton: 5}", "ga.populaton: unknown key");
  ExpectError("gaa: {population: 5}", "gaa: unknown key");
  ExpectError("fitness: {kind: loop_closures, penalty: 1}", "fitness.penalty");
  ExpectError("evaluation: {timeout: 5}", "evaluation.timeout");
  ExpectError("extended_genes: [{name: A, min: 0, max: 1, integr: true}]",
              "extended_genes[0].integr");
  ExpectError("ga:\n  population: 4\n  population: 5\n", "ga.population: key given twice");
  EXPECT_EQ(ParseError("ga:\n  seed: 3\n  populaton: 5\n").rfind("test.yaml:3: ga.populaton", 0),
            0u);
}

TEST(GaConfig, LoadConfigNamesTheFile) {
  try {
    LoadConfig("/nonexistent/ga.yaml");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/ga.yaml"), std::string::npos);
  }
  const std::string path = testing::TempDir() + "ga_config_test.yaml";
  {
    std::ofstream file(path);
    file << "ga:\n  population: 0\n";
  }
  try {
    LoadConfig(path);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), path + ":2: ga.population must be at least 2 (got 0)");
  }
}

TEST(GaConfig, ValidateDirectly) {
  GaConfig config = DefaultConfig();
  config.ga.crossover_probability = std::nan("");
  try {
    Validate(config);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "ga.crossover_probability must be in [0, 1] (got nan)");
  }
  config = DefaultConfig();
  config.ga.population = 100000;
  config.ga.generations = 100000;
  EXPECT_THROW(Validate(config), std::invalid_argument);
}

}  // namespace
}  // namespace evoloop::ga
