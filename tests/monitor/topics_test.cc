// evoloop-monitor (Cyclone DDS, C) against Fast DDS writers with evoloop's QoS presets on all four
// topics: latched GA progress, robot status and evaluation results reach a monitor started after
// they were written; robot status is shown once per change; SLAM info comes on the namespaced
// topic, its loop closures counted and restarted with each evaluation.
#include <gtest/gtest.h>

#include <stdio.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "evoloop_msgsPubSubTypes.h"
#include "participants/common/options.h"
#include "participants/common/participant.h"
#include "participants/common/topic_names.h"
#include "participants/common/writer.h"
#include "tests/support/process.h"

namespace evoloop {
namespace {

using evoloop::testing::BinDir;
using evoloop::testing::kDiscoveryTimeout;
namespace em = evoloop_msgs::msg;

// The monitor as a child whose stdout (and stderr) the test reads line by line.
class Monitor {
 public:
  explicit Monitor(const std::string& args) {
    const std::string command = "exec " + BinDir() + "/evoloop-monitor " + args + " 2>&1";
    pipe_ = popen(command.c_str(), "r");
    if (pipe_ == nullptr) throw std::runtime_error("cannot start " + command);
    reader_ = std::thread([this] {
      char buffer[1024];
      while (fgets(buffer, sizeof buffer, pipe_) != nullptr) {
        std::string line(buffer);
        if (!line.empty() && line.back() == '\n') line.pop_back();
        std::printf("monitor| %s\n", line.c_str());
        std::lock_guard<std::mutex> lock(mutex_);
        lines_.push_back(line);
      }
    });
  }
  ~Monitor() { Close(); }

  // The exit code once its output ended.
  int Close() {
    if (pipe_ == nullptr) return code_;
    reader_.join();
    const int status = pclose(pipe_);
    pipe_ = nullptr;
    code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    return code_;
  }

  std::vector<std::string> Lines(const std::string& prefix) {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<std::string> out;
    for (const auto& l : lines_) {
      if (l.compare(0, prefix.size(), prefix) == 0) out.push_back(l);
    }
    return out;
  }

  bool WaitFor(const std::string& prefix, const std::string& part) {
    const auto deadline = std::chrono::steady_clock::now() + kDiscoveryTimeout;
    while (std::chrono::steady_clock::now() < deadline) {
      for (const auto& l : Lines(prefix)) {
        if (l.find(part) != std::string::npos) return true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
  }

 private:
  FILE* pipe_ = nullptr;
  std::thread reader_;
  std::mutex mutex_;
  std::vector<std::string> lines_;
  int code_ = -1;
};

em::RobotStatus Status(em::RobotState state, const std::string& evaluation) {
  em::RobotStatus s;
  s.robot_id("r7");
  s.state(state);
  s.evaluation_id(evaluation);
  s.backend("sim");
  s.has_ground_truth(true);
  s.detail("real time");
  return s;
}

em::SlamInfo Info(uint32_t frame, const std::string& evaluation, int32_t loop_closure_id) {
  em::SlamInfo info;
  info.robot_id("r7");
  info.evaluation_id(evaluation);
  info.frame_index(frame);
  info.ref_id(static_cast<int32_t>(frame));
  info.loop_closure_id(loop_closure_id);
  info.highest_hypothesis_value(0.5f);
  info.rejection(loop_closure_id != 0 ? em::REJECTION_NONE : em::REJECTION_NO_CANDIDATES);
  info.rejection_detail("detail text");
  info.wm_size(frame);
  info.timings().total_ms(20.0f);
  info.posterior_keys({1, 2});  // sequences after the fields shown: the whole sample decodes
  info.posterior_values({0.25f, 0.75f});
  return info;
}

TEST(MonitorTopicsTest, FastDdsWritersReachTheCycloneMonitor) {
  dds::DdsFlags flags;
  flags.topic_namespace = "r7";
  dds::Participant p(dds::ResolveParticipantOptions(flags, "test"));
  dds::Participant plain(dds::ResolveParticipantOptions({}, "test-plain"));
  dds::Writer<em::GaProgressPubSubType> ga(p, EVOLOOP_TOPIC_GA_PROGRESS,
                                           dds::QosPreset::kLatestState);
  dds::Writer<em::RobotStatusPubSubType> status(p, EVOLOOP_TOPIC_ROBOT_STATUS,
                                                dds::QosPreset::kLatestState);
  dds::Writer<em::EvaluationResultPubSubType> results(p, EVOLOOP_TOPIC_EVALUATION_RESULT,
                                                      dds::QosPreset::kDurableResult);
  dds::Writer<em::SlamInfoPubSubType> info(p, EVOLOOP_TOPIC_SLAM_INFO,  // rt/r7/slam/info
                                           dds::QosPreset::kFrameRecord);
  dds::Writer<em::SlamInfoPubSubType> other_info(plain, EVOLOOP_TOPIC_SLAM_INFO,
                                                 dds::QosPreset::kFrameRecord);

  // Written before the monitor exists: it must get them from the writers' history.
  em::GaProgress progress;
  progress.run_id("run-1");
  progress.fitness("loop_closures");
  progress.generation(2);
  progress.generations(5);
  progress.evaluations_done(11);
  progress.evaluations_total(30);
  progress.evaluations_running(1);
  progress.best_fitness(7);
  progress.mean_fitness(3.5);
  progress.elapsed(83);
  progress.remaining(250);
  ASSERT_TRUE(ga.Write(progress));
  ASSERT_TRUE(status.Write(Status(em::ROBOT_IDLE, "")));
  em::EvaluationResult result;
  result.run_id("run-1");
  result.evaluation_id("e0");
  result.attempt(1);
  result.robot_id("r7");
  result.status(em::EVALUATION_OK);
  result.loop_closures(5);
  result.has_ground_truth(true);
  result.true_positives(4);
  result.false_positives(1);
  result.frames_processed(60);
  result.episode_duration(60);
  ASSERT_TRUE(results.Write(result));

  Monitor monitor("--namespace r7 --count 4 --timeout 60");
  ASSERT_TRUE(monitor.WaitFor("ga ", "gen=3/5 evals=11/30 running=1 best=7.000"));
  ASSERT_TRUE(monitor.WaitFor("robot ", "state=idle"));
  ASSERT_TRUE(monitor.WaitFor("result ", "eval=e0 attempt=1 status=ok loops=5 tp=4 fp=1"));

  // The once-a-second repetition prints nothing; the change does.
  ASSERT_TRUE(status.Write(Status(em::ROBOT_IDLE, "")));
  ASSERT_TRUE(status.Write(Status(em::ROBOT_BUSY, "e1")));
  ASSERT_TRUE(monitor.WaitFor("robot ", "state=busy eval=e1"));
  EXPECT_EQ(monitor.Lines("robot ").size(), 2u);

  // SLAM info is volatile: write once the monitor's reader matched.
  ASSERT_TRUE(info.WaitForReaders(1, kDiscoveryTimeout));
  EXPECT_EQ(other_info.MatchedReaders(), 0);  // rt/slam/info is not the monitor's topic now
  ASSERT_TRUE(other_info.Write(Info(99, "", 0)));
  ASSERT_TRUE(info.Write(Info(1, "e1", 0)));
  ASSERT_TRUE(info.Write(Info(2, "e1", 1)));
  ASSERT_TRUE(info.Write(Info(3, "e1", 2)));
  ASSERT_TRUE(info.Write(Info(1, "e2", 3)));  // a new evaluation: its count starts again
  ASSERT_EQ(monitor.Close(), 0);

  const auto slam = monitor.Lines("slam ");
  ASSERT_EQ(slam.size(), 4u);
  EXPECT_EQ(slam[0],
            "slam robot=r7 frame=1 ref=1 loops=0 hyp=0.500 rejection=no_candidates wm=1 "
            "total_ms=20.0 eval=e1");
  EXPECT_EQ(slam[1],
            "slam robot=r7 frame=2 ref=2 loops=1 hyp=0.500 rejection=none wm=2 total_ms=20.0 "
            "closure=1 eval=e1");
  EXPECT_NE(slam[2].find("frame=3 ref=3 loops=2"), std::string::npos) << slam[2];
  EXPECT_NE(slam[3].find("frame=1 ref=1 loops=1"), std::string::npos) << slam[3];
  EXPECT_NE(slam[3].find("eval=e2"), std::string::npos) << slam[3];
}

TEST(MonitorTopicsTest, OnceShowsTheLatchedStateAndExits) {
  dds::Participant p(dds::ResolveParticipantOptions({}, "test"));
  dds::Writer<em::GaProgressPubSubType> ga(p, EVOLOOP_TOPIC_GA_PROGRESS,
                                           dds::QosPreset::kLatestState);
  dds::Writer<em::RobotStatusPubSubType> status(p, EVOLOOP_TOPIC_ROBOT_STATUS,
                                                dds::QosPreset::kLatestState);
  em::GaProgress progress;
  progress.run_id("run-2");
  progress.generation(4);
  progress.generations(5);
  progress.finished(true);
  ASSERT_TRUE(ga.Write(progress));
  ASSERT_TRUE(status.Write(Status(em::ROBOT_UNAVAILABLE, "")));
  Monitor monitor("--once --timeout 30");
  ASSERT_EQ(monitor.Close(), 0);
  const auto ga_lines = monitor.Lines("ga ");
  ASSERT_EQ(ga_lines.size(), 1u);
  EXPECT_NE(ga_lines[0].find("run=run-2 fitness=- gen=5/5"), std::string::npos) << ga_lines[0];
  EXPECT_NE(ga_lines[0].find(" finished"), std::string::npos) << ga_lines[0];
  const auto robot_lines = monitor.Lines("robot ");
  ASSERT_EQ(robot_lines.size(), 1u);
  EXPECT_NE(robot_lines[0].find("robot=r7 state=unavailable"), std::string::npos);
}

TEST(MonitorTopicsTest, TimesOutWithOneErrorLineWhenNothingArrives) {
  Monitor monitor("--count 1 --timeout 1");
  EXPECT_EQ(monitor.Close(), 1);
  const auto lines = monitor.Lines("");
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0],
            "evoloop-monitor: error: no SLAM info sample on rt/slam/info for 1.0 s (0 of 1)");
}

}  // namespace
}  // namespace evoloop
