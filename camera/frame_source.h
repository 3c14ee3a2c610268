// Recorded frame sequences (datasets, image folders) behind one interface, for the sensor
// participant's replay backends and the SLAM's offline mode. No DDS, no OpenCV here.
#ifndef EVOLOOP_CAMERA_FRAME_SOURCE_H_
#define EVOLOOP_CAMERA_FRAME_SOURCE_H_

#include <cstddef>
#include <memory>
#include <optional>
#include <string>

#include "camera/rgbd_frame.h"

namespace evoloop::camera {

// A finite, rewindable sequence of frames. Bad frames (missing or unreadable files, mismatched
// depth) are logged once, skipped and counted; they never end the sequence early.
class FrameSource {
 public:
  virtual ~FrameSource() = default;

  // The next good frame; std::nullopt at the end.
  virtual std::optional<RgbdFrame> Next() = 0;
  // Back to the first frame (for --loop). Frames found bad are then skipped without a new warning.
  virtual void Rewind() = 0;
  // Frames in the selected range, bad ones included.
  virtual size_t size() const = 0;
  // Distinct bad frames skipped so far.
  virtual size_t dropped() const = 0;
  virtual bool has_depth() const = 0;
  // True when at least one frame of the range has a ground-truth pose.
  virtual bool has_ground_truth() const = 0;
};

struct SourceOptions {
  size_t start = 0;  // first frame of the range (index into the dataset's frame list)
  size_t end = 0;    // one past the last frame; 0 = to the end
  // Overrides the backend's intrinsics; width/height 0 = take the first image's.
  std::optional<Intrinsics> intrinsics;
  // Image folders have no stamps: the i-th image of the folder (from 0) is stamped
  // (i + 1) / frame_rate_hz seconds. 1 Hz is RTAB-Map's detection rate.
  double frame_rate_hz = 1.0;
};

// Opens "tum:DIR" (TUM RGB-D folder) or "images:DIR" (monocular image folder). Throws
// std::runtime_error with a one-line message for a missing folder, an unknown backend, an empty
// dataset or a bad range.
std::unique_ptr<FrameSource> OpenSource(const std::string& spec, const SourceOptions& options = {});

}  // namespace evoloop::camera

#endif  // EVOLOOP_CAMERA_FRAME_SOURCE_H_
