// The two real bags recorded by ROS 2's rosbag2 (../shared/data/rosbag2): read through the
// folder, through metadata.yaml, and through the .db3 alone. Read-only: nothing may be written
// into the shared data folder.
#include <gtest/gtest.h>

#include <filesystem>

#include "bag/bag_reader.h"
#include "bag/cdr.h"
#include "bag/info.h"
#include "bag/metadata.h"
#include "bag/qos_profile.h"
#include "tests/support/shared_data.h"
#include "tests/support/test_files.h"

namespace evoloop::bag {
namespace {

namespace fs = std::filesystem;
using evoloop::testing::SharedDataPath;

std::set<std::string> FolderListing(const std::string& folder) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(folder)) names.insert(e.path().filename().string());
  return names;
}

TEST(Ros2Bags, TalkerBagHasTenHelloWorldStrings) {
  const std::string bag = SharedDataPath("rosbag2/talker");
  EVOLOOP_REQUIRE_SHARED_DATA_OR_SKIP(bag);
  {
    BagReader reader(bag);
    const BagSummary summary = reader.Summary();
    EXPECT_EQ(summary.files, std::vector<std::string>{"talker.db3"});
    EXPECT_EQ(summary.message_count, 20u);
    EXPECT_EQ(summary.start_ns, 1585866235112411371);
    EXPECT_EQ(summary.end_ns - summary.start_ns, 4531096768);  // metadata.yaml's duration
    ASSERT_EQ(summary.topics.size(), 3u);
    std::map<std::string, std::pair<std::string, uint64_t>> topics;
    for (const TopicSummary& t : summary.topics) {
      topics[t.topic.name] = {t.topic.type, t.message_count};
      EXPECT_EQ(t.topic.serialization_format, "cdr");
    }
    EXPECT_EQ(topics["/topic"], std::make_pair(std::string("std_msgs/msg/String"), uint64_t{10}));
    EXPECT_EQ(topics["/rosout"],
              std::make_pair(std::string("rcl_interfaces/msg/Log"), uint64_t{10}));
    EXPECT_EQ(topics["/parameter_events"],
              std::make_pair(std::string("rcl_interfaces/msg/ParameterEvent"), uint64_t{0}));

    ReadOptions options;
    options.topics = {"/topic"};
    reader.Seek(options);
    BagMessage m;
    std::vector<std::string> texts;
    int64_t previous = 0;
    while (reader.Next(m)) {
      EXPECT_GT(m.timestamp_ns, previous);
      previous = m.timestamp_ns;
      const std::optional<std::string> text = DecodeString(m.data);
      ASSERT_TRUE(text.has_value());
      texts.push_back(*text);
    }
    ASSERT_EQ(texts.size(), 10u);
    for (int i = 0; i < 10; ++i) EXPECT_EQ(texts[i], "Hello, world! " + std::to_string(i));

    // The recorded QoS of /topic: reliable, volatile.
    const TopicMetadata& topic = reader.topics()[*reader.FindTopic("/topic")];
    const std::vector<OfferedQos> offers = ParseOfferedQos(topic.offered_qos_profiles);
    ASSERT_EQ(offers.size(), 1u);
    EXPECT_EQ(offers[0].reliability, OfferedQos::kReliable);
    EXPECT_EQ(offers[0].durability, OfferedQos::kVolatile);
    EXPECT_EQ(offers[0].deadline.sec, 2147483647);

    const std::string info = FormatInfo(summary);
    EXPECT_NE(info.find("Messages:          20"), std::string::npos) << info;
    EXPECT_NE(info.find("Topic: /topic | Type: std_msgs/msg/String | Count: 10"), std::string::npos)
        << info;
    EXPECT_NE(info.find("Duration:          4.531096768s"), std::string::npos) << info;
    EXPECT_NE(info.find("2020-04-02 22:23:55.112411371 UTC"), std::string::npos) << info;
  }
}

TEST(Ros2Bags, ReadingAFinishedBagWritesNothingBesideIt) {
  // The talker .db3 is in WAL mode: a plain read-only open would make -shm and -wal files.
  // Checked on a copy: other tests read the shared folder at the same time.
  const std::string bag = SharedDataPath("rosbag2/talker");
  EVOLOOP_REQUIRE_SHARED_DATA_OR_SKIP(bag);
  evoloop::testing::TempDir dir("talker_untouched");
  for (const char* f : {"metadata.yaml", "talker.db3"}) fs::copy_file(fs::path(bag) / f, dir / f);
  const std::set<std::string> before = FolderListing(dir.str());
  {
    BagReader reader(dir.str());
    EXPECT_EQ(reader.Summary().message_count, 20u);
    reader.Seek({});
    BagMessage m;
    while (reader.Next(m)) {
    }
  }
  EXPECT_EQ(FolderListing(dir.str()), before);
}

TEST(Ros2Bags, TalkerMetadataYamlVersion4) {
  const std::string bag = SharedDataPath("rosbag2/talker");
  EVOLOOP_REQUIRE_SHARED_DATA_OR_SKIP(bag);
  const BagMetadata m = ReadMetadataFile(bag);
  EXPECT_EQ(m.version, 4);
  EXPECT_EQ(m.storage_identifier, "sqlite3");
  EXPECT_EQ(m.relative_file_paths, std::vector<std::string>{"talker.db3"});
  EXPECT_EQ(m.duration_ns, 4531096768);
  EXPECT_EQ(m.starting_time_ns, 1585866235112411371);
  EXPECT_EQ(m.message_count, 20u);
  ASSERT_EQ(m.topics_with_message_count.size(), 3u);
  EXPECT_EQ(m.topics_with_message_count[0].topic.name, "/topic");
  EXPECT_EQ(m.topics_with_message_count[0].message_count, 10u);
  EXPECT_TRUE(m.files.empty());  // version 4 has no per-file entries
}

TEST(Ros2Bags, CdrTestBagVersion7WithMetadataAndWithout) {
  const std::string bag = SharedDataPath("rosbag2/cdr_test");
  EVOLOOP_REQUIRE_SHARED_DATA_OR_SKIP(bag);
  const BagMetadata m = ReadMetadataFile(bag);
  EXPECT_EQ(m.version, 7);
  ASSERT_EQ(m.files.size(), 1u);
  EXPECT_EQ(m.files[0].path, "cdr_test_0.db3");
  EXPECT_EQ(m.files[0].message_count, 7u);

  BagReader reader(bag);
  BagSummary summary = reader.Summary();
  EXPECT_EQ(summary.message_count, 7u);
  EXPECT_EQ(summary.start_ns, m.starting_time_ns);
  EXPECT_EQ(summary.end_ns - summary.start_ns, m.duration_ns);
  std::map<std::string, uint64_t> counts;
  for (const TopicSummary& t : summary.topics) counts[t.topic.type] = t.message_count;
  EXPECT_EQ(counts["test_msgs/msg/BasicTypes"], 3u);
  EXPECT_EQ(counts["test_msgs/msg/Arrays"], 4u);
  reader.Seek({});
  BagMessage msg;
  size_t n = 0;
  while (reader.Next(msg)) {
    ++n;
    EXPECT_EQ(msg.data[1], 0x01) << "little-endian CDR";
    EXPECT_EQ(msg.data.size(), reader.topics()[msg.topic].name == "/test_topic" ? 52u : 696u);
  }
  EXPECT_EQ(n, 7u);

  // The same .db3 without its metadata.yaml (copied: the shared folder stays as it is).
  evoloop::testing::TempDir dir("cdr_test_bare");
  fs::copy_file(fs::path(bag) / "cdr_test_0.db3", dir / "cdr_test_0.db3");
  BagReader bare(dir.str());
  summary = bare.Summary();
  EXPECT_FALSE(summary.has_metadata_file);
  EXPECT_EQ(summary.message_count, 7u);
  EXPECT_EQ(summary.topics.size(), 2u);
}

}  // namespace
}  // namespace evoloop::bag
