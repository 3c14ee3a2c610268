#include "bag/sqlite.h"

#include <sqlite3.h>

#include "bag/errors.h"

namespace evoloop::bag {
namespace {

// A file name as the path of a file: URI ('?', '#' and '%' escaped).
std::string UriPath(const std::string& file) {
  std::string out;
  for (char c : file) {
    if (c == '?') {
      out += "%3f";
    } else if (c == '#') {
      out += "%23";
    } else if (c == '%') {
      out += "%25";
    } else {
      out += c;
    }
  }
  return out;
}

}  // namespace

std::string SqliteProblem(const std::string& file, sqlite3* db, int code) {
  const int primary = code & 0xff;
  const char* detail = db != nullptr ? sqlite3_errmsg(db) : sqlite3_errstr(code);
  if (primary == SQLITE_CORRUPT || primary == SQLITE_NOTADB) {
    return file + " is corrupt or not a bag file (" + detail + ")";
  }
  return file + ": " + detail;
}

Statement::Statement(sqlite3* db, const std::string& file, const std::string& sql)
    : db_(db), file_(file) {
  const int rc = sqlite3_prepare_v2(db_, sql.c_str(), -1, &stmt_, nullptr);
  if (rc != SQLITE_OK) throw Error(SqliteProblem(file_, db_, rc));
}

Statement::~Statement() { sqlite3_finalize(stmt_); }

Statement& Statement::Bind(int index, int64_t value) {
  sqlite3_bind_int64(stmt_, index, value);
  return *this;
}

Statement& Statement::Bind(int index, const std::string& value) {
  sqlite3_bind_text(stmt_, index, value.c_str(), static_cast<int>(value.size()), SQLITE_TRANSIENT);
  return *this;
}

Statement& Statement::BindBlob(int index, const uint8_t* data, size_t size) {
  sqlite3_bind_blob64(stmt_, index, data, size, SQLITE_STATIC);
  return *this;
}

bool Statement::Step() {
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  throw Error(SqliteProblem(file_, db_, rc));
}

void Statement::Run() {
  while (Step()) {
  }
  Reset();
}

void Statement::Reset() {
  sqlite3_reset(stmt_);
  sqlite3_clear_bindings(stmt_);
}

int64_t Statement::Int(int column) const { return sqlite3_column_int64(stmt_, column); }

std::string Statement::Text(int column) const {
  const auto* text = sqlite3_column_text(stmt_, column);
  return text != nullptr ? std::string(reinterpret_cast<const char*>(text),
                                       static_cast<size_t>(sqlite3_column_bytes(stmt_, column)))
                         : std::string();
}

void Statement::Blob(int column, std::vector<uint8_t>& out) const {
  const auto* data = static_cast<const uint8_t*>(sqlite3_column_blob(stmt_, column));
  const int size = sqlite3_column_bytes(stmt_, column);
  out.assign(data, data + (data != nullptr ? size : 0));
}

Database::Database(const std::string& file, Mode mode) : file_(file) {
  std::string uri = "file:" + UriPath(file);
  int flags = SQLITE_OPEN_URI | SQLITE_OPEN_NOMUTEX;
  switch (mode) {
    case Mode::kCreate:
      flags |= SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE;
      break;
    case Mode::kReadOnly:
      flags |= SQLITE_OPEN_READONLY;
      break;
    case Mode::kImmutable:
      flags |= SQLITE_OPEN_READONLY;
      uri += "?immutable=1";
      break;
  }
  const int rc = sqlite3_open_v2(uri.c_str(), &db_, flags, nullptr);
  if (rc != SQLITE_OK) {
    const std::string problem = SqliteProblem(file_, db_, rc);
    sqlite3_close(db_);
    throw Error(problem);
  }
  sqlite3_extended_result_codes(db_, 1);
  sqlite3_busy_timeout(db_, 2000);  // a recorder's commit holds the WAL lock for moments
}

Database::~Database() { sqlite3_close(db_); }

void Database::Execute(const std::string& sql) {
  char* message = nullptr;
  const int rc = sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &message);
  if (rc != SQLITE_OK) {
    const std::string detail = message != nullptr ? message : sqlite3_errstr(rc);
    sqlite3_free(message);
    if ((rc & 0xff) == SQLITE_CORRUPT || (rc & 0xff) == SQLITE_NOTADB) {
      throw Error(file_ + " is corrupt or not a bag file (" + detail + ")");
    }
    throw Error(file_ + ": " + detail);
  }
}

}  // namespace evoloop::bag
