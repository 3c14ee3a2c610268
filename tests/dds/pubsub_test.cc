// The typed writer/reader helpers and the QoS presets, over real DDS discovery between two
// participants (run inside a private network namespace by ctest).
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "evoloop_msgsPubSubTypes.h"
#include "participants/common/options.h"
#include "participants/common/participant.h"
#include "participants/common/reader.h"
#include "participants/common/writer.h"
#include "std_msgsPubSubTypes.h"

namespace evoloop::dds {
namespace {

using std::chrono::milliseconds;
using StringType = std_msgs::msg::StringPubSubType;
using ResultType = evoloop_msgs::msg::EvaluationResultPubSubType;

ParticipantOptions Options(const std::string& name) {
  return ResolveParticipantOptions(DdsFlags{}, name);  // domain from ROS_DOMAIN_ID (set by ctest)
}

std_msgs::msg::String Text(const std::string& text) {
  std_msgs::msg::String s;
  s.data(text);
  return s;
}

// Polls until pred() holds or the timeout passes.
template <class Pred>
bool Eventually(Pred pred, milliseconds timeout = milliseconds(10000)) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!pred()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(milliseconds(5));
  }
  return true;
}

TEST(PubSubTest, CallbackReaderReceivesEverySampleInOrder) {
  Participant sender(Options("sender"));
  Participant receiver(Options("receiver"));
  std::mutex mutex;
  std::vector<std::string> got;
  ReaderCallbacks<std_msgs::msg::String> callbacks;
  callbacks.on_sample = [&](const std_msgs::msg::String& s, const WriterId&) {
    std::lock_guard<std::mutex> lock(mutex);
    got.push_back(s.data());
  };
  Reader<StringType> reader(receiver, "rt/test/chatter", QosPreset::kCommand, callbacks);
  Writer<StringType> writer(sender, "rt/test/chatter", QosPreset::kCommand);
  ASSERT_TRUE(writer.WaitForReaders(1, milliseconds(10000)));
  ASSERT_TRUE(reader.WaitForWriters(1, milliseconds(10000)));
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(writer.Write(Text("m" + std::to_string(i))));
  ASSERT_TRUE(Eventually([&] {
    std::lock_guard<std::mutex> lock(mutex);
    return got.size() == 5;
  }));
  std::lock_guard<std::mutex> lock(mutex);
  EXPECT_EQ(got, (std::vector<std::string>{"m0", "m1", "m2", "m3", "m4"}));
}

TEST(PubSubTest, LatestStateReachesALateJoinerOnce) {
  Participant sender(Options("sender"));
  Writer<StringType> writer(sender, "rt/test/state", QosPreset::kLatestState);
  ASSERT_TRUE(writer.Write(Text("old")));
  ASSERT_TRUE(writer.Write(Text("current")));
  Participant late(Options("late"));
  Reader<StringType> reader(late, "rt/test/state", QosPreset::kLatestState);
  ASSERT_TRUE(reader.WaitForSample(milliseconds(10000)));
  auto sample = reader.Take();
  ASSERT_TRUE(sample.has_value());
  EXPECT_EQ(sample->data(), "current");  // keep last 1: only the newest state
  EXPECT_FALSE(reader.WaitForSample(milliseconds(300)));
}

TEST(PubSubTest, DurableResultsReachACoordinatorThatStartsLate) {
  Participant robot(Options("robot"));
  Writer<ResultType> writer(robot, "rt/test/result", QosPreset::kDurableResult);
  for (int i = 0; i < 20; ++i) {
    evoloop_msgs::msg::EvaluationResult r;
    r.evaluation_id("e" + std::to_string(i));
    r.loop_closures(static_cast<uint32_t>(i));
    ASSERT_TRUE(writer.Write(r));
  }
  Participant coordinator(Options("coordinator"));
  Reader<ResultType> reader(coordinator, "rt/test/result", QosPreset::kDurableResult);
  std::vector<uint32_t> counts;
  ASSERT_TRUE(Eventually([&] {
    while (auto r = reader.Take()) counts.push_back(r->loop_closures());
    return counts.size() >= 20;
  }));
  ASSERT_EQ(counts.size(), 20u);
  for (uint32_t i = 0; i < 20; ++i) EXPECT_EQ(counts[i], i);
}

TEST(PubSubTest, LivelinessTellsWhichWriterDisappeared) {
  Participant base(Options("base"));
  std::mutex mutex;
  int alive = -1;
  std::optional<WriterId> sender;
  std::optional<WriterId> lost;
  ReaderCallbacks<std_msgs::msg::String> callbacks;
  callbacks.on_sample = [&](const std_msgs::msg::String&, const WriterId& from) {
    std::lock_guard<std::mutex> lock(mutex);
    sender = from;
  };
  callbacks.on_liveliness_changed = [&](const LivelinessChange& c) {
    std::lock_guard<std::mutex> lock(mutex);
    alive = c.alive;
    if (c.lost) lost = c.writer;
  };
  Reader<StringType> reader(base, "rt/test/command", QosPreset::kCommand, callbacks);
  auto locked = [&](auto pred) {
    return [&, pred] {
      std::lock_guard<std::mutex> lock(mutex);
      return pred();
    };
  };
  {
    Participant commander(Options("commander"));
    Writer<StringType> writer(commander, "rt/test/command", QosPreset::kCommand);
    ASSERT_TRUE(writer.WaitForReaders(1, milliseconds(10000)));
    ASSERT_TRUE(writer.Write(Text("start")));
    ASSERT_TRUE(Eventually(locked([&] { return alive == 1 && sender.has_value(); })));
  }
  ASSERT_TRUE(Eventually(locked([&] { return alive == 0 && lost.has_value(); })));
  std::lock_guard<std::mutex> lock(mutex);
  EXPECT_EQ(*lost, *sender);  // the lost writer is the one the sample came from
}

TEST(PubSubTest, OneTopicNameCannotCarryTwoTypes) {
  Participant p(Options("p"));
  Writer<StringType> writer(p, "rt/test/typed", QosPreset::kCommand);
  EXPECT_THROW(Writer<ResultType>(p, "rt/test/typed", QosPreset::kCommand), Error);
}

}  // namespace
}  // namespace evoloop::dds
