// Walks the selected range of a frame list and keeps the record of bad frames, so that every
// source skips, logs and counts them the same way.
#ifndef EVOLOOP_CAMERA_FRAME_CURSOR_H_
#define EVOLOOP_CAMERA_FRAME_CURSOR_H_

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "camera/rgbd_frame.h"

namespace evoloop::camera {

class FrameCursor {
 public:
  explicit FrameCursor(size_t size) : bad_(size, false) {}

  // The next frame index not known to be bad, or nullopt at the end.
  std::optional<size_t> Take();
  // Records `index` as bad: logs `problem` once as a warning and counts it.
  void Drop(size_t index, const std::string& problem);
  void Rewind() { next_ = 0; }

  // The next frame that loads: load(index, &problem) gives the frame, or nothing and the reason
  // (the frame is then dropped as above and the next one tried).
  template <class Load>
  std::optional<RgbdFrame> NextGood(Load&& load) {
    while (const auto index = Take()) {
      std::string problem;
      if (auto frame = load(*index, &problem)) return frame;
      Drop(*index, problem);
    }
    return std::nullopt;
  }

  size_t size() const { return bad_.size(); }
  size_t dropped() const { return dropped_; }

 private:
  std::vector<bool> bad_;  // known bad frames stay skipped (and unlogged) after a rewind
  size_t next_ = 0;
  size_t dropped_ = 0;
};

}  // namespace evoloop::camera

#endif  // EVOLOOP_CAMERA_FRAME_CURSOR_H_
