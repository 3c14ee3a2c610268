#ifndef EVOLOOP_BAG_METADATA_H_
#define EVOLOOP_BAG_METADATA_H_

#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "bag/topic.h"

namespace evoloop::bag {

constexpr const char* kMetadataFileName = "metadata.yaml";
constexpr const char* kSqliteStorageId = "sqlite3";
// The metadata.yaml layout written (rosbag2's version 7: per-file entries, custom_data,
// type_description_hash); every older version is read.
constexpr int kMetadataVersion = 7;
// rosbag2's start time of a bag without messages.
constexpr int64_t kNoStartTime = std::numeric_limits<int64_t>::max();

struct TopicWithCount {
  TopicMetadata topic;
  uint64_t message_count = 0;
};

struct FileInfo {
  std::string path;  // relative to the bag folder
  int64_t starting_time_ns = kNoStartTime;
  int64_t duration_ns = 0;
  uint64_t message_count = 0;
};

// rosbag2_bagfile_information, as in metadata.yaml.
struct BagMetadata {
  int version = kMetadataVersion;
  std::string storage_identifier = kSqliteStorageId;
  std::vector<std::string> relative_file_paths;
  int64_t duration_ns = 0;
  int64_t starting_time_ns = kNoStartTime;
  uint64_t message_count = 0;
  std::vector<TopicWithCount> topics_with_message_count;
  std::string compression_format;
  std::string compression_mode;
  std::vector<FileInfo> files;
};

std::string MetadataToYaml(const BagMetadata& metadata);
// Throws Error naming origin when the text is not rosbag2 bag metadata.
BagMetadata MetadataFromYaml(const std::string& text, const std::string& origin);

// folder/metadata.yaml. Throws Error when it cannot be read or parsed.
BagMetadata ReadMetadataFile(const std::filesystem::path& folder);
// Replaces folder/metadata.yaml atomically (a reader never sees half a file). Throws Error.
void WriteMetadataFile(const std::filesystem::path& folder, const BagMetadata& metadata);

}  // namespace evoloop::bag

#endif  // EVOLOOP_BAG_METADATA_H_
