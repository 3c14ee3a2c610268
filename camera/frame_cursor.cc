#include "camera/frame_cursor.h"

#include <spdlog/spdlog.h>

namespace evoloop::camera {

std::optional<size_t> FrameCursor::Take() {
  while (next_ < bad_.size()) {
    const size_t index = next_++;
    if (!bad_[index]) return index;
  }
  return std::nullopt;
}

void FrameCursor::Drop(size_t index, const std::string& problem) {
  if (index >= bad_.size() || bad_[index]) return;
  bad_[index] = true;
  ++dropped_;
  spdlog::warn("{}; frame skipped", problem);
}

}  // namespace evoloop::camera
