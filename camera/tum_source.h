// A TUM RGB-D dataset folder (rgb.txt, depth.txt, groundtruth.txt) as a frame source.
#ifndef EVOLOOP_CAMERA_TUM_SOURCE_H_
#define EVOLOOP_CAMERA_TUM_SOURCE_H_

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "camera/frame_cursor.h"
#include "camera/frame_source.h"
#include "camera/sequence_geometry.h"

namespace evoloop::camera {

// Frames are the rgb/depth pairs associated as TUM's associate.py does (nearest stamps closer
// than 0.02 s, each image used once); a folder without depth.txt is monocular. Depth (16-bit
// PNG, 5000 units per metre) is delivered in millimetres. Ground truth from groundtruth.txt is
// interpolated at each rgb stamp inside its time span. Intrinsics: options.intrinsics, else
// TUM's calibration chosen by the folder name (fr1/fr2/fr3), else the ROS default. A frame's
// name is its rgb path as rgb.txt lists it ("rgb/1305031102.175304.png").
class TumSource : public FrameSource {
 public:
  static constexpr double kDepthUnitsPerMetre = 5000.0;
  static constexpr int64_t kMaxDifferenceNs = 20'000'000;  // associate.py's 0.02 s

  // Reads the lists and ground truth (images are read by Next()). Throws std::runtime_error
  // with one line for a missing folder or rgb.txt, an empty dataset or a bad range.
  explicit TumSource(const std::string& dir, const SourceOptions& options = {});

  std::optional<RgbdFrame> Next() override;
  void Rewind() override { cursor_.Rewind(); }
  size_t size() const override { return cursor_.size(); }
  size_t dropped() const override { return cursor_.dropped(); }
  bool has_depth() const override { return has_depth_; }
  bool has_ground_truth() const override { return has_ground_truth_; }

 private:
  struct Entry {
    int64_t stamp_ns = 0;
    std::string rgb;    // relative to the folder, as listed
    std::string depth;  // empty when monocular
    std::optional<Pose3> ground_truth;
  };

  std::optional<RgbdFrame> Load(const Entry& entry, std::string* problem);

  std::string dir_;
  std::vector<Entry> entries_;  // the selected range
  bool has_depth_ = false;
  bool has_ground_truth_ = false;
  SequenceGeometry geometry_;
  FrameCursor cursor_;
};

}  // namespace evoloop::camera

#endif  // EVOLOOP_CAMERA_TUM_SOURCE_H_
