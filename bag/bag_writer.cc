#include "bag/bag_writer.h"

#include <algorithm>

#include "bag/errors.h"

namespace evoloop::bag {
namespace {

namespace fs = std::filesystem;

// What a row costs besides its payload (ids, stamp, index entry), for the file size limit.
constexpr uint64_t kRowOverheadBytes = 64;

fs::path CreateFolder(const std::string& folder) {
  if (folder.empty()) throw Error("no bag folder given");
  fs::path path = fs::path(folder).lexically_normal();
  if (!path.has_filename()) path = path.parent_path();
  std::error_code ec;
  if (fs::exists(path, ec)) {
    if (!fs::is_directory(path, ec)) throw Error(path.string() + " exists and is not a folder");
    if (!fs::is_empty(path, ec)) throw Error("bag folder " + path.string() + " already exists");
  }
  fs::create_directories(path, ec);
  if (ec) throw Error("cannot create bag folder " + path.string() + ": " + ec.message());
  return path;
}

void Extend(int64_t timestamp_ns, int64_t& start_ns, int64_t& duration_ns) {
  if (start_ns == kNoStartTime) {
    start_ns = timestamp_ns;
    duration_ns = 0;
    return;
  }
  const int64_t end = std::max(start_ns + duration_ns, timestamp_ns);
  start_ns = std::min(start_ns, timestamp_ns);
  duration_ns = end - start_ns;
}

}  // namespace

BagWriter::BagWriter(BagWriterOptions options)
    : options_(std::move(options)), folder_(CreateFolder(options_.folder)) {
  base_name_ = folder_.filename().string();
  OpenFile();
  SaveMetadata();
}

BagWriter::~BagWriter() {
  try {
    Close();
  } catch (const Error&) {
    // Close() explicitly to see the error; what was committed stays readable.
  }
}

size_t BagWriter::AddTopic(const TopicMetadata& topic) {
  if (!file_) throw Error("bag " + folder_.string() + " is closed");
  topics_.push_back(topic);
  file_topic_ids_.push_back(file_->AddTopic(topic));
  file_->Commit();  // readers of a live recording see the topic at once
  metadata_.topics_with_message_count.push_back({topic, 0});
  metadata_dirty_ = true;
  return topics_.size() - 1;
}

void BagWriter::Write(size_t topic, int64_t timestamp_ns, const uint8_t* data, size_t size) {
  if (!file_) throw Error("bag " + folder_.string() + " is closed");
  if (topic >= topics_.size()) throw Error("no topic " + std::to_string(topic) + " in the bag");
  if (FileIsFull(timestamp_ns)) {
    CloseFile();
    OpenFile();
    SaveMetadata();
  }
  if (!file_->InTransaction()) transaction_start_ = std::chrono::steady_clock::now();
  file_->Write(file_topic_ids_[topic], timestamp_ns, data, size);
  file_bytes_ += size + kRowOverheadBytes;

  FileInfo& file = metadata_.files.back();
  Extend(timestamp_ns, file.starting_time_ns, file.duration_ns);
  ++file.message_count;
  Extend(timestamp_ns, metadata_.starting_time_ns, metadata_.duration_ns);
  ++metadata_.message_count;
  ++metadata_.topics_with_message_count[topic].message_count;
  metadata_dirty_ = true;
  Poll();
}

void BagWriter::Poll() {
  if (!file_) return;
  const auto now = std::chrono::steady_clock::now();
  if (file_->InTransaction() && now - transaction_start_ >= options_.commit_interval) {
    file_->Commit();
  }
  if (metadata_dirty_ && now - last_metadata_ >= options_.metadata_interval) {
    // What metadata.yaml counts must be in the files already.
    file_->Commit();
    SaveMetadata();
  }
}

void BagWriter::Close() {
  if (!file_) return;
  CloseFile();
  SaveMetadata();
}

bool BagWriter::FileIsFull(int64_t timestamp_ns) const {
  const FileInfo& file = metadata_.files.back();
  if (file.message_count == 0) return false;
  if (options_.max_file_bytes > 0 && file_bytes_ >= options_.max_file_bytes) return true;
  return options_.max_file_duration_ns > 0 &&
         timestamp_ns - file.starting_time_ns >= options_.max_file_duration_ns;
}

void BagWriter::OpenFile() {
  const std::string name = base_name_ + "_" + std::to_string(metadata_.files.size()) + ".db3";
  file_ = std::make_unique<Db3Writer>((folder_ / name).string());
  file_bytes_ = 0;
  file_topic_ids_.clear();
  for (const TopicMetadata& topic : topics_) file_topic_ids_.push_back(file_->AddTopic(topic));
  file_->Commit();
  metadata_.relative_file_paths.push_back(name);
  FileInfo info;
  info.path = name;
  metadata_.files.push_back(info);
}

void BagWriter::CloseFile() {
  file_->WriteMetadata(MetadataToYaml(metadata_));
  file_->Commit();
  file_.reset();
}

void BagWriter::SaveMetadata() {
  WriteMetadataFile(folder_, metadata_);
  last_metadata_ = std::chrono::steady_clock::now();
  metadata_dirty_ = false;
}

}  // namespace evoloop::bag
