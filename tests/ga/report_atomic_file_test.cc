#include "ga/atomic_file.h"

#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "tests/support/test_files.h"

namespace evoloop::ga {
namespace {

namespace fs = std::filesystem;
using evoloop::testing::TempDir;

std::string ReadText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

int CountEntries(const std::string& folder) {
  return static_cast<int>(std::distance(fs::directory_iterator(folder), {}));
}

TEST(WriteFileAtomically, WritesTheContent) {
  TempDir dir("ga_atomic");
  const std::string path = (dir / "best.json").string();
  WriteFileAtomically(path, "{\"a\": 1}\n");
  EXPECT_EQ(ReadText(path), "{\"a\": 1}\n");
  EXPECT_EQ(CountEntries(dir.str()), 1);  // no temporary file left
}

TEST(WriteFileAtomically, ReplacesAnExistingFileWhole) {
  TempDir dir("ga_atomic");
  const std::string path = (dir / "generations.csv").string();
  WriteFileAtomically(path, std::string(10000, 'x'));
  WriteFileAtomically(path, "short");
  EXPECT_EQ(ReadText(path), "short");
  EXPECT_EQ(CountEntries(dir.str()), 1);
}

TEST(WriteFileAtomically, WritesEmptyAndBinaryContent) {
  TempDir dir("ga_atomic");
  const std::string path = (dir / "empty").string();
  WriteFileAtomically(path, "");
  EXPECT_TRUE(fs::exists(path));
  EXPECT_EQ(fs::file_size(path), 0u);
  const std::string binary("a\0b\xff", 4);
  WriteFileAtomically(path, binary);
  EXPECT_EQ(ReadText(path), binary);
}

TEST(WriteFileAtomically, MissingFolderThrowsWithThePath) {
  TempDir dir("ga_atomic");
  const std::string path = (dir / "no_such_folder" / "best.json").string();
  try {
    WriteFileAtomically(path, "x");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(path), std::string::npos) << message;
    EXPECT_NE(message.find("No such file or directory"), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

// Writing over a folder fails at the rename, after the temporary file exists: it must go.
TEST(WriteFileAtomically, FailedRenameLeavesNoTemporaryFile) {
  TempDir dir("ga_atomic");
  const fs::path target = dir / "plots";
  fs::create_directories(target / "inside");
  EXPECT_THROW(WriteFileAtomically(target.string(), "x"), std::runtime_error);
  EXPECT_EQ(CountEntries(dir.str()), 1);
  EXPECT_TRUE(fs::is_directory(target));
}

TEST(AppendDurably, AppendsAndCreates) {
  TempDir dir("ga_atomic");
  const std::string path = (dir / "log.jsonl").string();
  AppendDurably(path, "one\n");
  AppendDurably(path, "two\n");
  EXPECT_EQ(ReadText(path), "one\ntwo\n");
  EXPECT_THROW(AppendDurably((dir / "missing" / "x").string(), "y"), std::runtime_error);
}

}  // namespace
}  // namespace evoloop::ga
