#include "camera/source_checks.h"

#include <filesystem>
#include <stdexcept>
#include <system_error>

namespace evoloop::camera {

void RequireFolder(const std::string& name, const std::string& dir) {
  if (dir.empty()) throw std::runtime_error(name + ": no folder given");
  std::error_code ec;
  const auto status = std::filesystem::status(dir, ec);
  if (!std::filesystem::exists(status)) {
    throw std::runtime_error(name + ": no such folder");
  }
  if (!std::filesystem::is_directory(status)) {
    throw std::runtime_error(name + ": not a folder");
  }
}

FrameRange SelectRange(const std::string& name, size_t size, size_t start, size_t end) {
  const size_t resolved_end = end == 0 ? size : end;
  if (resolved_end > size || start >= resolved_end) {
    throw std::runtime_error(name + ": bad frame range start " + std::to_string(start) + " end " +
                             (end == 0 ? "(the end)" : std::to_string(end)) + ": the dataset has " +
                             std::to_string(size) + " frames, and start must be below end");
  }
  return FrameRange{start, resolved_end};
}

}  // namespace evoloop::camera
