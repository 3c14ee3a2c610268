// The robot's side of the evaluation protocol in evoloop-slam, driven by the test as the
// coordinator: invalid parameters are refused with RTAB-Map's reason, a second request while
// busy is refused, a robot without a base fails the evaluation instead of hanging, and the
// robot announces itself. Run inside a private network namespace by ctest.
#include <gtest/gtest.h>

#include <map>
#include <mutex>
#include <optional>

#include "evoloop_msgsPubSubTypes.h"
#include "participants/common/options.h"
#include "participants/common/participant.h"
#include "participants/common/reader.h"
#include "participants/common/topic_names.h"
#include "participants/common/writer.h"
#include "tests/support/process.h"

namespace evoloop {
namespace {

namespace em = evoloop_msgs::msg;
using evoloop::testing::kDiscoveryTimeout;
using evoloop::testing::Process;
using std::chrono::milliseconds;

class Coordinator {
 public:
  explicit Coordinator(dds::Participant& p)
      : requests_(p, EVOLOOP_TOPIC_EVALUATION_REQUEST, dds::QosPreset::kCommand),
        results_(p, EVOLOOP_TOPIC_EVALUATION_RESULT, dds::QosPreset::kDurableResult,
                 {[this](const em::EvaluationResult& r, const dds::WriterId&) {
                    std::lock_guard<std::mutex> lock(mutex_);
                    results_by_id_[r.evaluation_id()] = r;
                  },
                  {}}),
        status_(p, EVOLOOP_TOPIC_ROBOT_STATUS, dds::QosPreset::kLatestState,
                {[this](const em::RobotStatus& s, const dds::WriterId&) {
                   std::lock_guard<std::mutex> lock(mutex_);
                   last_status_ = s;
                 },
                 {}}) {}

  void Request(const std::string& id, double lc) {
    em::EvaluationRequest r;
    r.run_id("test");
    r.evaluation_id(id);
    r.attempt(1);
    r.target_robot("r1");
    const double curve[18] = {0.1,     lc,       0.3,     0.16,    0.062,   0.0151,
                              0.00255, 0.000324, 2.5e-05, 1.3e-06, 4.8e-08, 1.2e-09,
                              1.9e-11, 2.2e-13,  1.7e-15, 8.5e-18, 2.9e-20, 6.9e-23};
    for (int i = 0; i < 18; ++i) r.prediction_lc()[i] = curve[i];
    r.plan().turns(3);
    r.plan().angular_speed(0.314);
    r.timeout(120);
    requests_.Write(r);
  }
  std::optional<em::EvaluationResult> WaitForResult(const std::string& id, milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (auto it = results_by_id_.find(id); it != results_by_id_.end()) return it->second;
      }
      std::this_thread::sleep_for(milliseconds(20));
    }
    return std::nullopt;
  }
  std::optional<em::RobotStatus> WaitForStatus(em::RobotState state, milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (last_status_ && last_status_->state() == state) return last_status_;
      }
      std::this_thread::sleep_for(milliseconds(20));
    }
    return std::nullopt;
  }
  dds::Writer<em::EvaluationRequestPubSubType>& requests() { return requests_; }

 private:
  std::mutex mutex_;
  std::map<std::string, em::EvaluationResult> results_by_id_;
  std::optional<em::RobotStatus> last_status_;
  dds::Writer<em::EvaluationRequestPubSubType> requests_;
  dds::Reader<em::EvaluationResultPubSubType> results_;
  dds::Reader<em::RobotStatusPubSubType> status_;
};

TEST(RobotEvaluationTest, RefusesInvalidAndBusyAndFailsWithoutABase) {
  Process slam("evoloop-slam", {"--robot-id", "r1", "--backend", "sim", "--log-level", "error"});
  dds::Participant p(dds::ResolveParticipantOptions({}, "test-coordinator"));
  Coordinator coordinator(p);
  const auto idle = coordinator.WaitForStatus(em::ROBOT_IDLE, kDiscoveryTimeout);
  ASSERT_TRUE(idle.has_value()) << "the robot announces itself";
  EXPECT_EQ(idle->robot_id(), "r1");
  EXPECT_EQ(idle->backend(), "sim");
  ASSERT_TRUE(coordinator.requests().WaitForReaders(1, kDiscoveryTimeout));

  // LC = 1.5 is outside [0, 1]: refused with the parameter's name, nothing runs.
  coordinator.Request("bad", 1.5);
  auto bad = coordinator.WaitForResult("bad", milliseconds(10000));
  ASSERT_TRUE(bad.has_value());
  EXPECT_EQ(bad->status(), em::EVALUATION_REFUSED);
  EXPECT_NE(bad->reason().find("Bayes/PredictionLC"), std::string::npos) << bad->reason();
  EXPECT_EQ(bad->loop_closures(), 0u);

  // A valid one starts (the robot says busy); a second one meanwhile is refused.
  coordinator.Request("first", 0.36);
  ASSERT_TRUE(coordinator.WaitForStatus(em::ROBOT_BUSY, milliseconds(10000)).has_value());
  coordinator.Request("second", 0.36);
  auto second = coordinator.WaitForResult("second", milliseconds(10000));
  ASSERT_TRUE(second.has_value());
  EXPECT_EQ(second->status(), em::EVALUATION_REFUSED);
  EXPECT_NE(second->reason().find("busy with first"), std::string::npos) << second->reason();

  // No base on this domain: the first fails after the robot's start timeout, never hangs.
  auto first = coordinator.WaitForResult("first", milliseconds(30000));
  ASSERT_TRUE(first.has_value());
  EXPECT_EQ(first->status(), em::EVALUATION_FAILED);
  EXPECT_NE(first->reason().find("no base took the episode"), std::string::npos) << first->reason();
  EXPECT_TRUE(coordinator.WaitForStatus(em::ROBOT_IDLE, milliseconds(5000)).has_value());
  // A resend of an answered request is not run again.
  coordinator.Request("first", 0.36);
  std::this_thread::sleep_for(milliseconds(1500));
  EXPECT_TRUE(coordinator.WaitForStatus(em::ROBOT_IDLE, milliseconds(100)).has_value());
}

}  // namespace
}  // namespace evoloop
