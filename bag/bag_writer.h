#ifndef EVOLOOP_BAG_BAG_WRITER_H_
#define EVOLOOP_BAG_BAG_WRITER_H_

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "bag/db3_writer.h"
#include "bag/metadata.h"
#include "bag/topic.h"

namespace evoloop::bag {

struct BagWriterOptions {
  std::string folder;
  uint64_t max_file_bytes = 0;       // start a new .db3 once a file holds this much; 0: never
  int64_t max_file_duration_ns = 0;  // start a new .db3 once a file spans this long; 0: never
  // A transaction is committed at most this long after its first message: a killed recorder
  // loses no more than that.
  std::chrono::milliseconds commit_interval{500};
  // metadata.yaml is rewritten this often while recording, and at every split and at the end.
  std::chrono::milliseconds metadata_interval{2000};
};

// Writes a bag folder: NAME_0.db3, NAME_1.db3, ... (NAME = the folder's name) and
// metadata.yaml, as rosbag2's sqlite3 storage does. Not thread-safe: one thread writes.
class BagWriter {
 public:
  // Creates the folder, which must not exist or be empty, and its first file. Throws Error.
  explicit BagWriter(BagWriterOptions options);
  ~BagWriter();
  BagWriter(const BagWriter&) = delete;
  BagWriter& operator=(const BagWriter&) = delete;

  // The topic's index for Write.
  size_t AddTopic(const TopicMetadata& topic);
  void Write(size_t topic, int64_t timestamp_ns, const uint8_t* data, size_t size);
  void Write(size_t topic, int64_t timestamp_ns, const std::vector<uint8_t>& data) {
    Write(topic, timestamp_ns, data.data(), data.size());
  }
  // Commits and rewrites metadata.yaml when their time has come; call it often.
  void Poll();
  // Commits, writes the final metadata and closes the file. Further writes are errors.
  void Close();

  const BagMetadata& metadata() const { return metadata_; }
  const std::filesystem::path& folder() const { return folder_; }

 private:
  void OpenFile();
  void CloseFile();
  bool FileIsFull(int64_t timestamp_ns) const;
  void SaveMetadata();

  BagWriterOptions options_;
  std::filesystem::path folder_;
  std::string base_name_;
  BagMetadata metadata_;
  std::vector<TopicMetadata> topics_;
  std::vector<int64_t> file_topic_ids_;  // by topic index, in the open file
  std::unique_ptr<Db3Writer> file_;
  uint64_t file_bytes_ = 0;
  std::chrono::steady_clock::time_point transaction_start_;
  std::chrono::steady_clock::time_point last_metadata_;
  bool metadata_dirty_ = false;
};

}  // namespace evoloop::bag

#endif  // EVOLOOP_BAG_BAG_WRITER_H_
