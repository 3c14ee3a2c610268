// Writing a bag and reading it back: byte for byte, in order, across split files, while it is
// being written, and after its writer was killed.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <random>
#include <thread>

#include "bag/bag_reader.h"
#include "bag/bag_writer.h"
#include "bag/errors.h"
#include "bag/metadata.h"
#include "bag/qos_profile.h"
#include "tests/support/test_files.h"

namespace evoloop::bag {
namespace {

namespace fs = std::filesystem;
using evoloop::testing::TempDir;

struct Expected {
  std::string topic;
  int64_t timestamp_ns;
  std::vector<uint8_t> data;
};

std::vector<uint8_t> Payload(std::mt19937& random, size_t size) {
  std::vector<uint8_t> data(size);
  data[0] = 0x00;
  data[1] = 0x01;
  for (size_t i = 2; i < size; ++i) data[i] = static_cast<uint8_t>(random());
  return data;
}

std::vector<Expected> ReadAll(BagReader& reader, const ReadOptions& options = {}) {
  std::vector<Expected> got;
  reader.Seek(options);
  BagMessage m;
  while (reader.Next(m)) got.push_back({reader.topics()[m.topic].name, m.timestamp_ns, m.data});
  return got;
}

TopicMetadata Topic(const std::string& name, const std::string& type) {
  TopicMetadata t;
  t.name = name;
  t.type = type;
  OfferedQos qos;
  qos.durability = OfferedQos::kTransientLocal;
  t.offered_qos_profiles = FormatOfferedQos({qos});
  return t;
}

TEST(BagRoundTrip, WrittenMessagesReadBackByteForByteInOrder) {
  TempDir dir("bag_roundtrip");
  const std::string folder = (dir / "run").string();
  std::mt19937 random(7);
  std::vector<Expected> written;
  {
    BagWriter writer({folder});
    const size_t image = writer.AddTopic(Topic("/camera/rgb/image_raw", "sensor_msgs/msg/Image"));
    const size_t clock = writer.AddTopic(Topic("/clock", "rosgraph_msgs/msg/Clock"));
    for (int i = 0; i < 30; ++i) {
      const int64_t t = 1'000'000'000 + i * 33'000'000;
      written.push_back({"/clock", t, Payload(random, 12)});
      writer.Write(clock, t, written.back().data);
      written.push_back({"/camera/rgb/image_raw", t + 1, Payload(random, 1000 + 997 * i)});
      writer.Write(image, t + 1, written.back().data);
    }
    writer.Close();
  }
  EXPECT_TRUE(fs::exists(dir / "run" / "run_0.db3"));
  EXPECT_FALSE(fs::exists(dir / "run" / "run_0.db3-wal"));  // closed cleanly: log merged

  BagReader reader(folder);
  ASSERT_EQ(reader.topics().size(), 2u);
  EXPECT_EQ(reader.topics()[0], Topic("/camera/rgb/image_raw", "sensor_msgs/msg/Image"));
  const std::vector<Expected> got = ReadAll(reader);
  ASSERT_EQ(got.size(), written.size());
  for (size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].topic, written[i].topic) << i;
    EXPECT_EQ(got[i].timestamp_ns, written[i].timestamp_ns) << i;
    EXPECT_TRUE(got[i].data == written[i].data) << "payload of message " << i;
  }

  // metadata.yaml says the same.
  const BagMetadata m = ReadMetadataFile(folder);
  EXPECT_EQ(m.version, kMetadataVersion);
  EXPECT_EQ(m.storage_identifier, "sqlite3");
  EXPECT_EQ(m.message_count, 60u);
  EXPECT_EQ(m.starting_time_ns, 1'000'000'000);
  EXPECT_EQ(m.duration_ns, 29 * 33'000'000 + 1);
  ASSERT_EQ(m.relative_file_paths, std::vector<std::string>{"run_0.db3"});
  ASSERT_EQ(m.topics_with_message_count.size(), 2u);
  EXPECT_EQ(m.topics_with_message_count[1].topic.name, "/clock");
  EXPECT_EQ(m.topics_with_message_count[1].message_count, 30u);
  ASSERT_EQ(m.files.size(), 1u);
  EXPECT_EQ(m.files[0].message_count, 60u);

  // Reading from a start time and of one topic.
  ReadOptions options;
  options.start_ns = 1'000'000'000 + 20 * 33'000'000;
  options.topics = {"/clock"};
  const std::vector<Expected> tail = ReadAll(reader, options);
  ASSERT_EQ(tail.size(), 10u);
  EXPECT_EQ(tail.front().timestamp_ns, options.start_ns);
  EXPECT_TRUE(tail.front().data == written[40].data);
  options.topics = {"/nope"};
  EXPECT_THROW(reader.Seek(options), Error);

  const BagSummary summary = reader.Summary();
  EXPECT_EQ(summary.message_count, 60u);
  EXPECT_EQ(summary.start_ns, 1'000'000'000);
  EXPECT_EQ(summary.end_ns, 1'000'000'000 + 29 * 33'000'000 + 1);
  EXPECT_TRUE(summary.has_metadata_file);
}

TEST(BagRoundTrip, SplitsBySizeAndDurationIntoFilesReadAsOne) {
  TempDir dir("bag_split");
  std::mt19937 random(3);
  std::vector<std::vector<uint8_t>> written;
  BagWriterOptions options;
  options.folder = (dir / "split").string();
  options.max_file_bytes = 50'000;
  {
    BagWriter writer(options);
    const size_t t = writer.AddTopic(Topic("/data", "std_msgs/msg/String"));
    for (int i = 0; i < 20; ++i) {
      written.push_back(Payload(random, 10'000));
      writer.Write(t, 100 + i, written.back());
    }
  }  // the destructor closes
  const BagMetadata m = ReadMetadataFile(options.folder);
  ASSERT_EQ(m.files.size(), 4u);  // 5 messages of 10 kB per 50 kB file
  EXPECT_EQ(m.relative_file_paths[3], "split_3.db3");
  EXPECT_EQ(m.files[1].message_count, 5u);
  EXPECT_EQ(m.files[1].starting_time_ns, 105);
  BagReader reader(options.folder);
  const std::vector<Expected> got = ReadAll(reader);
  ASSERT_EQ(got.size(), 20u);
  for (size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].timestamp_ns, static_cast<int64_t>(100 + i));
    EXPECT_TRUE(got[i].data == written[i]);
  }

  BagWriterOptions by_time;
  by_time.folder = (dir / "timed").string();
  by_time.max_file_duration_ns = 1'000'000'000;
  {
    BagWriter writer(by_time);
    const size_t t = writer.AddTopic(Topic("/data", "std_msgs/msg/String"));
    for (int i = 0; i < 10; ++i) writer.Write(t, i * 300'000'000LL, Payload(random, 20));
  }
  // 0, 0.3, 0.6, 0.9 | 1.2, 1.5, 1.8, 2.1 | 2.4, 2.7
  EXPECT_EQ(ReadMetadataFile(by_time.folder).files.size(), 3u);
}

TEST(BagRoundTrip, ALiveRecordingIsReadableUpToItsLastCommit) {
  TempDir dir("bag_live");
  BagWriterOptions options;
  options.folder = (dir / "live").string();
  options.commit_interval = std::chrono::milliseconds(0);  // every write commits
  BagWriter writer(options);
  const size_t t = writer.AddTopic(Topic("/data", "std_msgs/msg/String"));
  std::mt19937 random(5);
  for (int i = 0; i < 3; ++i) writer.Write(t, i, Payload(random, 100));
  BagReader reader(options.folder);
  EXPECT_EQ(ReadAll(reader).size(), 3u);
  writer.Write(t, 3, Payload(random, 100));
  BagReader again(options.folder);
  EXPECT_EQ(ReadAll(again).size(), 4u);
}

TEST(BagRoundTrip, AKilledRecorderLeavesEveryCommittedMessage) {
  TempDir dir("bag_killed");
  const std::string folder = (dir / "killed").string();
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    BagWriterOptions options;
    options.folder = folder;
    options.commit_interval = std::chrono::milliseconds(100);
    options.metadata_interval = std::chrono::hours(1);  // metadata.yaml only from the start
    BagWriter writer(options);
    const size_t t = writer.AddTopic(Topic("/data", "std_msgs/msg/String"));
    std::vector<uint8_t> data(1000, 0x5a);
    data[0] = 0;
    data[1] = 1;
    for (int i = 0; i < 50; ++i) {
      writer.Write(t, i, data);
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    writer.Poll();
    std::this_thread::sleep_for(std::chrono::milliseconds(150));
    writer.Poll();  // commits: the transaction is older than 100 ms
    raise(SIGKILL);
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_TRUE(fs::exists(dir / "killed" / "killed_0.db3-wal"));
  BagReader reader(folder);
  const std::vector<Expected> got = ReadAll(reader);
  ASSERT_EQ(got.size(), 50u);
  EXPECT_EQ(got.back().data.size(), 1000u);
  // metadata.yaml is behind (written when the recording started); info counts the files.
  EXPECT_EQ(ReadMetadataFile(folder).message_count, 0u);
  EXPECT_EQ(reader.Summary().message_count, 50u);
  // Without metadata.yaml the .db3 files alone are the bag.
  fs::remove(dir / "killed" / "metadata.yaml");
  BagReader bare(folder);
  EXPECT_FALSE(bare.Summary().has_metadata_file);
  EXPECT_EQ(ReadAll(bare).size(), 50u);
}

TEST(BagRoundTrip, MetadataYamlRoundTrips) {
  BagMetadata m;
  m.relative_file_paths = {"a_0.db3", "a_1.db3"};
  m.starting_time_ns = 1586406456763032325;
  m.duration_ns = 151137181;
  m.message_count = 7;
  m.topics_with_message_count.push_back({Topic("/array_topic", "test_msgs/msg/Arrays"), 4});
  m.files.push_back({"a_0.db3", 1586406456763032325, 100, 5});
  m.files.push_back({"a_1.db3", 1586406456863032325, 51137181, 2});
  const BagMetadata back = MetadataFromYaml(MetadataToYaml(m), "test");
  EXPECT_EQ(back.relative_file_paths, m.relative_file_paths);
  EXPECT_EQ(back.starting_time_ns, m.starting_time_ns);
  EXPECT_EQ(back.duration_ns, m.duration_ns);
  EXPECT_EQ(back.message_count, 7u);
  ASSERT_EQ(back.topics_with_message_count.size(), 1u);
  EXPECT_EQ(back.topics_with_message_count[0].topic, m.topics_with_message_count[0].topic);
  ASSERT_EQ(back.files.size(), 2u);
  EXPECT_EQ(back.files[1].duration_ns, 51137181);
  EXPECT_EQ(back.files[1].message_count, 2u);
}

TEST(BagRoundTrip, OfferedQosRoundTripsAndDecidesCompatibleQos) {
  OfferedQos reliable;
  OfferedQos best_effort;
  best_effort.reliability = OfferedQos::kBestEffort;
  best_effort.deadline = {2147483647, 4294967295};
  const std::vector<OfferedQos> back = ParseOfferedQos(FormatOfferedQos({reliable, best_effort}));
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[1].reliability, OfferedQos::kBestEffort);
  EXPECT_EQ(back[1].deadline.nsec, 4294967295);
  EXPECT_FALSE(CompatibleWith(back).reliable);
  EXPECT_TRUE(CompatibleWith({reliable}).reliable);
  OfferedQos latched;
  latched.durability = OfferedQos::kTransientLocal;
  EXPECT_TRUE(CompatibleWith({latched}).transient_local);
  EXPECT_FALSE(CompatibleWith({latched, reliable}).transient_local);
  EXPECT_TRUE(ParseOfferedQos("not: [valid").empty());
}

}  // namespace
}  // namespace evoloop::bag
