// evoloop-ga as a separate process against a scripted robot played by the test: the faults of
// the evaluation protocol (late, duplicate and unknown answers, a robot that never answers) and
// the outcome that nothing is lost or counted twice. Run inside a private network namespace.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "evoloop_msgsPubSubTypes.h"
#include "ga/run_files.h"
#include "participants/common/options.h"
#include "participants/common/participant.h"
#include "participants/common/reader.h"
#include "participants/common/ros_time.h"
#include "participants/common/topic_names.h"
#include "participants/common/writer.h"
#include "tests/support/process.h"
#include "tests/support/test_files.h"

namespace evoloop {
namespace {

namespace em = evoloop_msgs::msg;
namespace fs = std::filesystem;
using evoloop::testing::Process;
using std::chrono::milliseconds;

// The fitness the scripted robot reports: a function of the curve, so the test can check that
// each logged fitness belongs to its own genome.
uint32_t ScriptedClosures(const em::EvaluationRequest& r) {
  return static_cast<uint32_t>(std::lround(100.0 * r.prediction_lc()[1]));
}

struct Script {
  bool answer = true;           // false: never answer (a dead SLAM)
  bool answer_twice = false;    // every result sent twice
  std::string late_evaluation;  // its first attempt is answered only after the timeout
  bool send_unknown = false;    // a result for an evaluation nobody asked for
};

// A robot that announces itself and answers requests as scripted, with results that carry
// ground truth (true positives = count - 1, one false positive).
class ScriptedRobot {
 public:
  ScriptedRobot(dds::Participant& p, const std::string& id, Script script)
      : id_(id),
        script_(std::move(script)),
        status_(p, EVOLOOP_TOPIC_ROBOT_STATUS, dds::QosPreset::kLatestState),
        results_(p, EVOLOOP_TOPIC_EVALUATION_RESULT, dds::QosPreset::kDurableResult),
        requests_(
            p, EVOLOOP_TOPIC_EVALUATION_REQUEST, dds::QosPreset::kCommand,
            {[this](const em::EvaluationRequest& r, const dds::WriterId&) { OnRequest(r); }, {}}) {
    worker_ = std::thread([this] { Loop(); });
  }
  ~ScriptedRobot() {
    stop_ = true;
    worker_.join();
  }
  std::vector<em::EvaluationRequest> requests() {
    std::lock_guard<std::mutex> lock(mutex_);
    return seen_;
  }

 private:
  void OnRequest(const em::EvaluationRequest& r) {
    if (r.target_robot() != id_) return;
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& s : seen_) {
      if (s.evaluation_id() == r.evaluation_id() && s.attempt() == r.attempt()) return;
    }
    seen_.push_back(r);
    if (!script_.answer) return;
    const bool late = r.evaluation_id() == script_.late_evaluation && r.attempt() == 1;
    due_.push_back({std::chrono::steady_clock::now() + milliseconds(late ? 3500 : 50), r});
  }
  void Answer(const em::EvaluationRequest& r) {
    em::EvaluationResult result;
    result.run_id(r.run_id());
    result.evaluation_id(r.evaluation_id());
    result.attempt(r.attempt());
    result.robot_id(id_);
    result.status(em::EVALUATION_OK);
    const uint32_t n = ScriptedClosures(r);
    result.loop_closures(n);
    result.has_ground_truth(true);
    result.true_positives(n > 0 ? n - 1 : 0);
    result.false_positives(n > 0 ? 1 : 0);
    result.frames_processed(60);
    results_.Write(result);
    if (script_.answer_twice) results_.Write(result);
    if (script_.send_unknown && !sent_unknown_) {
      result.evaluation_id("g99-i9");
      results_.Write(result);
      sent_unknown_ = true;
    }
  }
  void Loop() {
    while (!stop_) {
      em::RobotStatus s;
      s.robot_id(id_);
      s.backend("scripted");
      {
        std::lock_guard<std::mutex> lock(mutex_);
        const auto now = std::chrono::steady_clock::now();
        for (auto it = due_.begin(); it != due_.end();) {
          if (it->first <= now) {
            Answer(it->second);
            it = due_.erase(it);
          } else {
            ++it;
          }
        }
        s.state(em::ROBOT_IDLE);  // one at a time is the coordinator's job
      }
      status_.Write(s);
      std::this_thread::sleep_for(milliseconds(50));
    }
  }

  std::string id_;
  Script script_;
  std::mutex mutex_;
  std::vector<em::EvaluationRequest> seen_;
  std::vector<std::pair<std::chrono::steady_clock::time_point, em::EvaluationRequest>> due_;
  bool sent_unknown_ = false;
  std::atomic<bool> stop_{false};
  dds::Writer<em::RobotStatusPubSubType> status_;
  dds::Writer<em::EvaluationResultPubSubType> results_;
  dds::Reader<em::EvaluationRequestPubSubType> requests_;
  std::thread worker_;
};

std::string WriteConfig(const fs::path& dir, double timeout_s, int max_attempts) {
  const fs::path path = dir / "ga.yaml";
  std::ofstream(path) << "ga:\n  population: 3\n  generations: 2\n  seed: 11\n"
                      << "fitness:\n  kind: precision_aware\n  false_positive_penalty: 2\n"
                      << "evaluation:\n  timeout_s: " << timeout_s
                      << "\n  max_attempts: " << max_attempts << "\n";
  return path.string();
}

TEST(CoordinatorTest, EveryEvaluationIsCountedOnceDespiteLateDuplicateAndUnknownAnswers) {
  evoloop::testing::TempDir dir("ga_faults");
  dds::Participant p(dds::ResolveParticipantOptions({}, "scripted-robot"));
  ScriptedRobot robot(p, "r1", Script{true, true, "g0-i1", true});
  Process ga("evoloop-ga", {"evolve", "--out", (dir / "run").string(), "--config",
                            WriteConfig(fs::path(dir.str()), 2.0, 3), "--log-level", "warn"});
  ASSERT_EQ(ga.Wait(milliseconds(60000)), 0);

  std::vector<std::string> warnings;
  const auto records = ga::EvaluationLog::Read((dir / "run/evaluations.jsonl").string(), &warnings);
  ASSERT_EQ(records.size(), 6u);
  std::set<std::string> ids;
  for (const auto& r : records) {
    EXPECT_TRUE(ids.insert(r.evaluation_id).second) << r.evaluation_id << " logged twice";
    const uint32_t n = static_cast<uint32_t>(std::lround(100.0 * r.prediction_lc[1]));
    EXPECT_EQ(r.loop_closures, n) << r.evaluation_id;
    // precision_aware: (n - 1) true positives minus 2 per false one.
    EXPECT_DOUBLE_EQ(r.fitness, n > 0 ? static_cast<double>(n - 1) - 2.0 : 0.0);
    EXPECT_EQ(r.robot_id, "r1");
  }
  // The late one was retried on a second attempt and counted once, from whichever came first.
  int late_attempts = 0;
  for (const auto& q : robot.requests()) late_attempts += q.evaluation_id() == "g0-i1";
  EXPECT_EQ(late_attempts, 2);
  for (const char* f : {"best.json", "best_rtabmap.ini", "generations.csv", "checkpoint.json",
                        "fitness.png", "curve.png", "config.yaml"}) {
    EXPECT_TRUE(fs::exists(dir / "run" / f)) << f;
  }
  std::ifstream csv(dir / "run/generations.csv");
  int lines = 0;
  for (std::string line; std::getline(csv, line);) ++lines;
  EXPECT_EQ(lines, 3);  // header + 2 generations
  const ga::BestResult best = ga::LoadParameterFile((dir / "run/best_rtabmap.ini").string());
  double best_fitness = -1e9;
  for (const auto& r : records) best_fitness = std::max(best_fitness, r.fitness);
  std::ifstream best_json(dir / "run/best.json");
  const std::string text((std::istreambuf_iterator<char>(best_json)), {});
  EXPECT_EQ(ga::BestFromJson(text).fitness, best_fitness);
  EXPECT_EQ(ga::BestFromJson(text).prediction_lc, best.prediction_lc);
}

TEST(CoordinatorTest, ARobotThatNeverAnswersStopsTheRunAndResumeFinishesIt) {
  evoloop::testing::TempDir dir("ga_silent");
  const std::string config = WriteConfig(fs::path(dir.str()), 1.0, 2);
  {
    dds::Participant p(dds::ResolveParticipantOptions({}, "silent-robot"));
    ScriptedRobot silent(p, "r1", Script{false, false, "", false});
    Process ga("evoloop-ga", {"evolve", "--out", (dir / "run").string(), "--config", config,
                              "--log-level", "error"});
    EXPECT_EQ(ga.Wait(milliseconds(60000)), 1) << "a failed evaluation must stop the run";
    int attempts = 0;
    for (const auto& q : silent.requests()) attempts += q.evaluation_id() == "g0-i0";
    EXPECT_EQ(attempts, 2) << "the first evaluation, tried max_attempts times";
  }
  // Nothing was counted as a fitness: no evaluation is logged, the checkpoint is resumable.
  EXPECT_TRUE(ga::EvaluationLog::Read((dir / "run/evaluations.jsonl").string()).empty());
  ASSERT_TRUE(fs::exists(dir / "run/checkpoint.json"));

  dds::Participant p(dds::ResolveParticipantOptions({}, "good-robot"));
  ScriptedRobot robot(p, "r2", Script{});
  Process resumed("evoloop-ga",
                  {"evolve", "--resume", (dir / "run").string(), "--log-level", "warn"});
  ASSERT_EQ(resumed.Wait(milliseconds(60000)), 0);
  const auto records = ga::EvaluationLog::Read((dir / "run/evaluations.jsonl").string());
  ASSERT_EQ(records.size(), 6u);
  for (const auto& r : records) EXPECT_EQ(r.robot_id, "r2");
}

}  // namespace
}  // namespace evoloop
