// The whole system on one machine, as the demo runs it: the simulated robot in lockstep (base,
// camera, SLAM as separate processes) and evoloop-ga. A small run writes every output file; a
// second run with the same seed, killed mid-generation and resumed, ends with the same
// evaluations, none repeated or lost. Run inside a private network namespace by ctest.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <thread>

#include <nlohmann/json.hpp>

#include "ga/run_files.h"
#include "tests/support/process.h"
#include "tests/support/test_files.h"

namespace evoloop {
namespace {

namespace fs = std::filesystem;
using evoloop::testing::LinesIn;
using evoloop::testing::Process;
using std::chrono::milliseconds;

struct Outcome {
  double fitness;
  uint32_t loop_closures, true_positives, false_positives;
  bool operator==(const Outcome& o) const {
    return fitness == o.fitness && loop_closures == o.loop_closures &&
           true_positives == o.true_positives && false_positives == o.false_positives;
  }
};

std::map<std::string, Outcome> ByEvaluation(const std::vector<ga::EvaluationRecord>& records) {
  std::map<std::string, Outcome> out;
  for (const auto& r : records) {
    EXPECT_TRUE(out.emplace(r.evaluation_id, Outcome{r.fitness, r.loop_closures, r.true_positives,
                                                     r.false_positives})
                    .second)
        << r.evaluation_id << " logged twice";
  }
  return out;
}

// One simulated robot in lockstep, as the demo starts it: base, camera and SLAM processes.
struct SimRobot {
  SimRobot(const std::string& preset, const std::string& room)
      : base("evoloop-base", {"--robot-id", "r1", "--time", "sim", "--log-level", "warn"}),
        sensor("evoloop-sensor", {"--backend", "sim", "--time", "lockstep", "--rate", "1",
                                  "--preset", preset, "--seed", room, "--log-level", "warn"}),
        slam("evoloop-slam",
             {"--robot-id", "r1", "--lockstep", "--backend", "sim", "--log-level", "warn"}) {}
  Process base, sensor, slam;
};

std::vector<std::string> GaArgs(const fs::path& out) {
  return {"evolve", "--out", out.string(), "--population",    "3",           "--generations", "2",
          "--seed", "5",     "--fitness",  "precision_aware", "--log-level", "warn"};
}

TEST(GaRunTest, ARunWritesEveryOutputAndAResumedRunEndsTheSame) {
  evoloop::testing::TempDir dir("ga_run");
  const SimRobot robot("lab", "7");

  const fs::path whole = dir / "whole";
  {
    Process ga("evoloop-ga", GaArgs(whole));
    ASSERT_EQ(ga.Wait(milliseconds(240000)), 0);
  }
  const auto records = ga::EvaluationLog::Read((whole / "evaluations.jsonl").string());
  ASSERT_EQ(records.size(), 6u);
  for (const auto& r : records) {
    EXPECT_TRUE(r.has_ground_truth) << r.evaluation_id;
    EXPECT_EQ(r.true_positives + r.false_positives, r.loop_closures) << r.evaluation_id;
    EXPECT_GT(r.frames_processed, 50u) << "3 turns at 18 deg per frame: about 60 frames";
    EXPECT_EQ(r.fitness, static_cast<double>(r.true_positives) - 2.0 * r.false_positives);
  }
  for (const char* f : {"evaluations.jsonl", "generations.csv", "checkpoint.json", "best.json",
                        "best_rtabmap.ini", "fitness.png", "curve.png", "config.yaml"}) {
    EXPECT_TRUE(fs::exists(whole / f)) << f;
  }
  EXPECT_EQ(LinesIn(whole / "generations.csv"), 3u);
  const ga::BestResult best = ga::LoadParameterFile((whole / "best_rtabmap.ini").string());
  EXPECT_DOUBLE_EQ(best.prediction_lc[0], 0.1);  // VP fixed, as in the paper

  // The same run, killed in the middle of its first generation, then resumed.
  const fs::path broken = dir / "broken";
  {
    Process ga("evoloop-ga", GaArgs(broken));
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    while (LinesIn(broken / "evaluations.jsonl") < 2 &&
           std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(milliseconds(20));
    }
    ASSERT_EQ(LinesIn(broken / "evaluations.jsonl"), 2u);
    ga.Signal(SIGKILL);
    ga.Wait(milliseconds(5000));
  }
  {
    Process ga("evoloop-ga", {"evolve", "--resume", broken.string(), "--log-level", "warn"});
    ASSERT_EQ(ga.Wait(milliseconds(240000)), 0);
  }
  const auto resumed = ga::EvaluationLog::Read((broken / "evaluations.jsonl").string());
  EXPECT_EQ(resumed.size(), 6u);
  EXPECT_EQ(ByEvaluation(resumed), ByEvaluation(records))
      << "same seed, deterministic simulator: the same evaluations";
  std::ifstream a(whole / "best.json"), b(broken / "best.json");
  const std::string best_a((std::istreambuf_iterator<char>(a)), {});
  const std::string best_b((std::istreambuf_iterator<char>(b)), {});
  EXPECT_EQ(ga::BestFromJson(best_a).prediction_lc, ga::BestFromJson(best_b).prediction_lc);
  EXPECT_EQ(ga::BestFromJson(best_a).fitness, ga::BestFromJson(best_b).fitness);

  // The testing phase: evolved against default, two paired episodes each.
  {
    Process validate("evoloop-ga",
                     {"validate", "--params", (whole / "best.json").string(), "--runs", "2",
                      "--out", (dir / "validate").string(), "--log-level", "warn"});
    ASSERT_EQ(validate.Wait(milliseconds(240000)), 0);
  }
  std::ifstream in(dir / "validate/validation.json");
  ASSERT_TRUE(in) << "no validation.json";
  const nlohmann::json v = nlohmann::json::parse(in);
  for (const char* key : {"evolved_mean", "default_mean", "improvement_pct", "evolved", "default",
                          "evolved_true_positives", "default_true_positives",
                          "evolved_false_positives", "default_false_positives", "rooms"}) {
    EXPECT_TRUE(v.contains(key)) << key;
  }
  ASSERT_EQ(v["evolved"]["runs"].size(), 2u);
  ASSERT_EQ(v["default"]["runs"].size(), 2u);
  const nlohmann::json& d = v["default"]["runs"];
  const double mean =
      (d[0]["loop_closures"].get<double>() + d[1]["loop_closures"].get<double>()) / 2;
  EXPECT_EQ(v["default_true_positives"].get<int>(),
            d[0]["true_positives"].get<int>() + d[1]["true_positives"].get<int>());
  EXPECT_DOUBLE_EQ(v["default_mean"].get<double>(), mean);
}

// Generation 0 is RTAB-Map's defaults, then the config's seed individuals, then random ones
// (evoloop's method seeds the loosest corner second: docs/ga.md).
TEST(GaRunTest, GenerationZeroHoldsTheDefaultsThenTheSeedIndividuals) {
  evoloop::testing::TempDir dir("ga_seeded");
  const SimRobot robot("hard", "3");
  const fs::path config = dir / "seeded.yaml";
  std::ofstream(config) << R"(mode: seeded
ga: {population: 3, generations: 1, seed_with_defaults: true, seed: 2}
curve: gaussian
extended: true
extended_genes:
  - {name: Vis/MinInliers, min: 6, max: 20, integer: true, bits: 4}
  - {name: Mem/STMSize, min: 5, max: 10, integer: true, bits: 3}
fixed_parameters: {}
seed_individuals: [{Vis/MinInliers: 6, Mem/STMSize: 5}]
fitness: {kind: precision_aware}
)";
  const fs::path out = dir / "run";
  {
    Process ga("evoloop-ga", {"evolve", "--config", config.string(), "--out", out.string(),
                              "--log-level", "warn"});
    ASSERT_EQ(ga.Wait(milliseconds(240000)), 0);
  }
  using Values = std::map<std::string, std::string>;
  std::map<int, Values> parameters;  // by index in generation 0
  for (const auto& r : ga::EvaluationLog::Read((out / "evaluations.jsonl").string())) {
    EXPECT_EQ(r.generation, 0) << r.evaluation_id;
    parameters[r.index].insert(r.parameters.begin(), r.parameters.end());
  }
  ASSERT_EQ(parameters.size(), 3u);
  EXPECT_EQ(parameters[0], (Values{{"Vis/MinInliers", "20"}, {"Mem/STMSize", "10"}}));
  EXPECT_EQ(parameters[1], (Values{{"Vis/MinInliers", "6"}, {"Mem/STMSize", "5"}}));
  EXPECT_EQ(parameters[2].size(), 2u);  // a random one
  std::ifstream written(out / "config.yaml");
  const std::string yaml((std::istreambuf_iterator<char>(written)), {});
  EXPECT_NE(yaml.find("seed_individuals:\n  - {\"Vis/MinInliers\": \"6\", \"Mem/STMSize\": \"5\"}"),
            std::string::npos)
      << yaml;
}

}  // namespace
}  // namespace evoloop
