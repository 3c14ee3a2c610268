#ifndef EVOLOOP_BAG_SQLITE_H_
#define EVOLOOP_BAG_SQLITE_H_

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

struct sqlite3;
struct sqlite3_stmt;

namespace evoloop::bag {

// One prepared statement. Bind, then Step until it returns false. Errors throw Error naming
// the database file.
class Statement {
 public:
  Statement(sqlite3* db, const std::string& file, const std::string& sql);
  ~Statement();
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  Statement& Bind(int index, int64_t value);
  Statement& Bind(int index, const std::string& value);
  // The bytes are not copied: they must outlive the next Step.
  Statement& BindBlob(int index, const uint8_t* data, size_t size);
  // True while there is a row to read.
  bool Step();
  // Runs a statement that returns no rows, then makes it ready to run again.
  void Run();
  void Reset();

  int64_t Int(int column) const;
  std::string Text(int column) const;
  void Blob(int column, std::vector<uint8_t>& out) const;

 private:
  sqlite3* db_;
  std::string file_;
  sqlite3_stmt* stmt_ = nullptr;
};

// An open SQLite database file.
class Database {
 public:
  enum class Mode {
    kCreate,     // a new file, read-write
    kReadOnly,   // an existing file that may still be written by someone else
    kImmutable,  // an existing file that nobody writes: no -shm or -wal files are made
  };
  Database(const std::string& file, Mode mode);
  ~Database();
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;

  void Execute(const std::string& sql);
  Statement Prepare(const std::string& sql) { return Statement(db_, file_, sql); }
  // A statement kept for many runs.
  std::unique_ptr<Statement> PrepareKept(const std::string& sql) {
    return std::make_unique<Statement>(db_, file_, sql);
  }
  const std::string& file() const { return file_; }

 private:
  std::string file_;
  sqlite3* db_ = nullptr;
};

// The one-line error for a failed SQLite call on file.
std::string SqliteProblem(const std::string& file, sqlite3* db, int code);

}  // namespace evoloop::bag

#endif  // EVOLOOP_BAG_SQLITE_H_
