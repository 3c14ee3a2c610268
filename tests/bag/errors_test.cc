// Bags that cannot be read give one clear line naming the file and the problem.
#include <gtest/gtest.h>

#include <sqlite3.h>

#include <filesystem>
#include <fstream>

#include "bag/bag_reader.h"
#include "bag/bag_writer.h"
#include "bag/errors.h"
#include "tests/support/shared_data.h"
#include "tests/support/test_files.h"

namespace evoloop::bag {
namespace {

namespace fs = std::filesystem;
using evoloop::testing::SharedDataPath;
using evoloop::testing::TempDir;

// The message of the Error that reading the whole bag throws.
std::string ReadError(const std::string& folder) {
  try {
    BagReader reader(folder);
    reader.Summary();
    reader.Seek({});
    BagMessage m;
    while (reader.Next(m)) {
    }
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

void ExpectOneLine(const std::string& message, const std::string& part) {
  EXPECT_NE(message.find(part), std::string::npos) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
}

// A copy of the talker bag in dir, writable.
std::string CopyTalker(const TempDir& dir) {
  const fs::path bag = SharedDataPath("rosbag2/talker");
  fs::create_directories(dir / "talker");
  for (const char* f : {"metadata.yaml", "talker.db3"}) {
    fs::copy_file(bag / f, dir / "talker" / f);
    fs::permissions(dir / "talker" / f, fs::perms::owner_write, fs::perm_options::add);
  }
  return (dir / "talker").string();
}

TEST(BagErrors, MissingFolder) {
  ExpectOneLine(ReadError("/no/such/bag"), "no bag folder /no/such/bag");
}

TEST(BagErrors, AFileIsNotABag) {
  TempDir dir("bag_file");
  std::ofstream(dir / "x.db3") << "x";
  ExpectOneLine(ReadError((dir / "x.db3").string()), "is not a folder");
}

TEST(BagErrors, EmptyFolder) {
  TempDir dir("bag_empty");
  ExpectOneLine(ReadError(dir.str()), "has no .db3 file");
}

TEST(BagErrors, TruncatedDb3) {
  EVOLOOP_REQUIRE_SHARED_DATA_OR_SKIP(SharedDataPath("rosbag2/talker"));
  TempDir dir("bag_truncated");
  const std::string bag = CopyTalker(dir);
  fs::resize_file(fs::path(bag) / "talker.db3", 20000);
  ExpectOneLine(ReadError(bag), "talker.db3 is truncated (20000 of 28672 bytes)");
  fs::resize_file(fs::path(bag) / "talker.db3", 50);
  ExpectOneLine(ReadError(bag), "talker.db3 is truncated");
  fs::resize_file(fs::path(bag) / "talker.db3", 0);
  ExpectOneLine(ReadError(bag), "talker.db3 is empty");
}

TEST(BagErrors, CorruptDb3) {
  EVOLOOP_REQUIRE_SHARED_DATA_OR_SKIP(SharedDataPath("rosbag2/talker"));
  TempDir dir("bag_corrupt");
  const std::string bag = CopyTalker(dir);
  const fs::path db3 = fs::path(bag) / "talker.db3";
  {
    // Garbage over every page after the first (the schema survives, the tables do not).
    std::fstream f(db3, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(4096);
    const std::string garbage(fs::file_size(db3) - 4096, '\x5a');
    f.write(garbage.data(), static_cast<std::streamsize>(garbage.size()));
  }
  ExpectOneLine(ReadError(bag), "talker.db3 is corrupt or not a bag file");
  { std::ofstream(db3, std::ios::trunc) << std::string(8192, 'x'); }
  ExpectOneLine(ReadError(bag), "talker.db3 is not an SQLite file");
}

TEST(BagErrors, AnSqliteFileThatIsNotABag) {
  TempDir dir("bag_foreign");
  fs::create_directories(dir / "b");
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open((dir / "b" / "b_0.db3").c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "CREATE TABLE foo(x INTEGER)", nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(db);
  ExpectOneLine(ReadError((dir / "b").string()),
                "b_0.db3 is not a rosbag2 file (no messages table");
}

TEST(BagErrors, UnknownStorageAndCompression) {
  TempDir dir("bag_storage");
  fs::create_directories(dir / "mcap");
  std::ofstream(dir / "mcap" / "metadata.yaml")
      << "rosbag2_bagfile_information:\n  version: 5\n  storage_identifier: mcap\n"
         "  relative_file_paths:\n    - mcap_0.mcap\n";
  ExpectOneLine(ReadError((dir / "mcap").string()),
                "has storage 'mcap'; evoloop-bag reads sqlite3 bags only");
  fs::create_directories(dir / "zstd");
  std::ofstream(dir / "zstd" / "metadata.yaml")
      << "rosbag2_bagfile_information:\n  version: 5\n  storage_identifier: sqlite3\n"
         "  compression_format: zstd\n  compression_mode: FILE\n";
  ExpectOneLine(ReadError((dir / "zstd").string()), "is compressed (zstd FILE)");
}

TEST(BagErrors, BadMetadata) {
  TempDir dir("bag_metadata");
  fs::create_directories(dir / "a");
  std::ofstream(dir / "a" / "metadata.yaml") << "rosbag2_bagfile_information: [1, 2\n";
  ExpectOneLine(ReadError((dir / "a").string()), "metadata.yaml is not valid rosbag2 metadata");
  fs::create_directories(dir / "b");
  std::ofstream(dir / "b" / "metadata.yaml") << "something: else\n";
  ExpectOneLine(ReadError((dir / "b").string()), "is not rosbag2 metadata");
  fs::create_directories(dir / "c");
  std::ofstream(dir / "c" / "metadata.yaml")
      << "rosbag2_bagfile_information:\n  version: 5\n  storage_identifier: sqlite3\n"
         "  relative_file_paths:\n    - c_0.db3\n";
  ExpectOneLine(ReadError((dir / "c").string()),
                "lists c_0.db3 in metadata.yaml, which is missing");
}

TEST(BagErrors, WritingOverAnExistingBag) {
  TempDir dir("bag_exists");
  { BagWriter writer({(dir / "b").string()}); }
  try {
    BagWriter again({(dir / "b").string()});
    FAIL() << "wrote over an existing bag";
  } catch (const Error& e) {
    ExpectOneLine(e.what(), "bag folder " + (dir / "b").string() + " already exists");
  }
}

}  // namespace
}  // namespace evoloop::bag
