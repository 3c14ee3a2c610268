#include "bag/db3_writer.h"

#include <filesystem>

#include "bag/errors.h"
#include "bag/metadata.h"

namespace evoloop::bag {
namespace {

constexpr int kSchemaVersion = 4;
constexpr const char* kRosDistro = "rolling";  // the QoS text layout of rosbag2's current one

// rosbag2_storage_sqlite3's tables, column for column.
constexpr const char* kSchema =
    "CREATE TABLE schema(schema_version INTEGER PRIMARY KEY,ros_distro TEXT NOT NULL);"
    "CREATE TABLE metadata(id INTEGER PRIMARY KEY,metadata_version INTEGER NOT NULL,"
    "metadata TEXT NOT NULL);"
    "CREATE TABLE topics(id INTEGER PRIMARY KEY,name TEXT NOT NULL,type TEXT NOT NULL,"
    "serialization_format TEXT NOT NULL,offered_qos_profiles TEXT NOT NULL,"
    "type_description_hash TEXT NOT NULL);"
    "CREATE TABLE message_definitions(id INTEGER PRIMARY KEY,topic_type TEXT NOT NULL,"
    "encoding TEXT NOT NULL,encoded_message_definition TEXT NOT NULL,"
    "type_description_hash TEXT NOT NULL);"
    "CREATE TABLE messages(id INTEGER PRIMARY KEY,topic_id INTEGER NOT NULL,"
    "timestamp INTEGER NOT NULL, data BLOB NOT NULL);"
    "CREATE INDEX timestamp_idx ON messages (timestamp ASC);";

const std::string& CheckNew(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::exists(path, ec)) throw Error("bag file " + path + " already exists");
  return path;
}

}  // namespace

Db3Writer::Db3Writer(const std::string& path) : db_(CheckNew(path), Database::Mode::kCreate) {
  // WAL: a commit is one append to the -wal file, readers see every committed transaction, and
  // a killed writer leaves a file that opens with all of them. NORMAL sync: durable across a
  // crash of the process (not of the machine), without an fsync per commit.
  db_.Execute("PRAGMA journal_mode=WAL;PRAGMA synchronous=NORMAL;");
  db_.Execute(kSchema);
  db_.Prepare("INSERT INTO schema(schema_version, ros_distro) VALUES(?1, ?2)")
      .Bind(1, int64_t{kSchemaVersion})
      .Bind(2, std::string(kRosDistro))
      .Run();
  insert_message_ =
      db_.PrepareKept("INSERT INTO messages(topic_id, timestamp, data) VALUES(?1, ?2, ?3)");
}

Db3Writer::~Db3Writer() {
  try {
    Commit();
  } catch (const Error&) {
    // Nothing to report to from a destructor; what was committed before stays readable.
  }
}

void Db3Writer::Begin() {
  if (in_transaction_) return;
  db_.Execute("BEGIN");
  in_transaction_ = true;
}

void Db3Writer::Commit() {
  if (!in_transaction_) return;
  db_.Execute("COMMIT");
  in_transaction_ = false;
}

int64_t Db3Writer::AddTopic(const TopicMetadata& topic) {
  Begin();
  auto insert = db_.Prepare(
      "INSERT INTO topics(name, type, serialization_format, offered_qos_profiles,"
      " type_description_hash) VALUES(?1, ?2, ?3, ?4, ?5) RETURNING id");
  insert.Bind(1, topic.name)
      .Bind(2, topic.type)
      .Bind(3, topic.serialization_format)
      .Bind(4, topic.offered_qos_profiles)
      .Bind(5, topic.type_description_hash);
  if (!insert.Step()) throw Error(path() + ": no id for topic " + topic.name);
  const int64_t id = insert.Int(0);
  while (insert.Step()) {
  }
  // The message definition is unknown to a recorder without the types: rosbag2 writes that
  // as encoding "unknown".
  db_.Prepare(
         "INSERT INTO message_definitions(topic_type, encoding, encoded_message_definition,"
         " type_description_hash) SELECT ?1, 'unknown', '', ?2 WHERE NOT EXISTS"
         " (SELECT 1 FROM message_definitions WHERE topic_type = ?1)")
      .Bind(1, topic.type)
      .Bind(2, topic.type_description_hash)
      .Run();
  return id;
}

void Db3Writer::Write(int64_t topic_id, int64_t timestamp_ns, const uint8_t* data, size_t size) {
  Begin();
  insert_message_->Bind(1, topic_id).Bind(2, timestamp_ns).BindBlob(3, data, size);
  insert_message_->Run();
}

void Db3Writer::WriteMetadata(const std::string& yaml) {
  Begin();
  db_.Prepare("INSERT INTO metadata(metadata_version, metadata) VALUES(?1, ?2)")
      .Bind(1, int64_t{kMetadataVersion})
      .Bind(2, yaml)
      .Run();
}

}  // namespace evoloop::bag
