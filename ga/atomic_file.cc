#include "ga/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace evoloop::ga {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void FailWriting(const std::string& path, int error) {
  throw std::runtime_error("cannot write " + path + ": " + std::strerror(error));
}

// A name in the target's folder that no other writer uses: hidden, with pid and a counter.
std::string TemporaryPathFor(const std::string& path) {
  static std::atomic<unsigned> counter{0};
  const fs::path target(path);
  const std::string name = "." + target.filename().string() + ".tmp-" + std::to_string(::getpid()) +
                           "-" + std::to_string(counter++);
  return (target.parent_path() / name).string();
}

// Makes a new directory entry (rename, creation) durable. Best effort: some file systems refuse
// fsync on folders, and the data itself is already synced.
void SyncFolderOf(const std::string& path) {
  std::string folder = fs::path(path).parent_path().string();
  if (folder.empty()) folder = ".";
  const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

// Writes all of `size` bytes, retrying short writes and EINTR; false with errno set on failure.
bool WriteAll(int fd, const char* data, size_t size) {
  while (size > 0) {
    const ssize_t written = ::write(fd, data, size);
    if (written < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    data += written;
    size -= static_cast<size_t>(written);
  }
  return true;
}

// Writes `content` to the open `fd`, syncs and closes it; returns 0 or the first errno.
int WriteSyncClose(int fd, const std::string& content) {
  int error = 0;
  if (!WriteAll(fd, content.data(), content.size()) || ::fsync(fd) != 0) error = errno;
  if (::close(fd) != 0 && error == 0) error = errno;
  return error;
}

// 0666 under the umask, as a plain open() would create the target.
constexpr mode_t kNewFileMode = 0666;

}  // namespace

void WriteFileAtomically(const std::string& path, const std::string& content) {
  const std::string temporary = TemporaryPathFor(path);
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, kNewFileMode);
  if (fd < 0) FailWriting(path, errno);
  int error = WriteSyncClose(fd, content);
  if (error == 0 && ::rename(temporary.c_str(), path.c_str()) != 0) error = errno;
  if (error != 0) {
    ::unlink(temporary.c_str());
    FailWriting(path, error);
  }
  SyncFolderOf(path);
}

void AppendDurably(const std::string& path, const std::string& content) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, kNewFileMode);
  if (fd < 0) FailWriting(path, errno);
  const int error = WriteSyncClose(fd, content);
  if (error != 0) FailWriting(path, error);
  SyncFolderOf(path);  // the first append creates the file
}

}  // namespace evoloop::ga
