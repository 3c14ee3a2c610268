#ifndef EVOLOOP_BAG_DB3_WRITER_H_
#define EVOLOOP_BAG_DB3_WRITER_H_

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "bag/sqlite.h"
#include "bag/topic.h"

namespace evoloop::bag {

// One .db3 file in rosbag2's sqlite3 layout (schema version 4, as the ROS 2 bags in
// ../shared/data/rosbag2 have). Writes go into a transaction that Commit() ends; the file is in
// WAL mode, so a committed transaction survives a kill -9 of the writer and stays readable
// while the file is being written.
class Db3Writer {
 public:
  // Throws Error when the file exists or cannot be created.
  explicit Db3Writer(const std::string& path);
  ~Db3Writer();  // commits
  Db3Writer(const Db3Writer&) = delete;
  Db3Writer& operator=(const Db3Writer&) = delete;

  // The topic's id in this file.
  int64_t AddTopic(const TopicMetadata& topic);
  void Write(int64_t topic_id, int64_t timestamp_ns, const uint8_t* data, size_t size);
  // Ends the open transaction, if there is one.
  void Commit();
  bool InTransaction() const { return in_transaction_; }
  // rosbag2 also keeps the bag's metadata.yaml text inside each file.
  void WriteMetadata(const std::string& yaml);

  const std::string& path() const { return db_.file(); }

 private:
  void Begin();

  Database db_;
  std::unique_ptr<Statement> insert_message_;
  bool in_transaction_ = false;
};

}  // namespace evoloop::bag

#endif  // EVOLOOP_BAG_DB3_WRITER_H_
