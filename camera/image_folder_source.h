// A folder of monocular images (.jpg, .jpeg, .png) as a frame source.
#ifndef EVOLOOP_CAMERA_IMAGE_FOLDER_SOURCE_H_
#define EVOLOOP_CAMERA_IMAGE_FOLDER_SOURCE_H_

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "camera/frame_cursor.h"
#include "camera/frame_source.h"
#include "camera/sequence_geometry.h"

namespace evoloop::camera {

// Every .jpg/.jpeg/.png (any case) directly in the folder, in natural name order (2.png before
// 10.png), without depth or ground truth. The i-th image of the folder is stamped
// (i + 1) / options.frame_rate_hz s, whatever range is selected. Intrinsics: options.intrinsics,
// else UncalibratedIntrinsics() of the first image.
class ImageFolderSource : public FrameSource {
 public:
  // Lists the folder (images are read by Next()). Throws std::runtime_error with one line for
  // a missing folder, a folder without images, a bad range or a frame rate <= 0.
  explicit ImageFolderSource(const std::string& dir, const SourceOptions& options = {});

  std::optional<RgbdFrame> Next() override;
  void Rewind() override { cursor_.Rewind(); }
  size_t size() const override { return cursor_.size(); }
  size_t dropped() const override { return cursor_.dropped(); }
  bool has_depth() const override { return false; }
  bool has_ground_truth() const override { return false; }

 private:
  struct Entry {
    int64_t stamp_ns = 0;
    std::string file;  // name inside the folder
  };

  std::optional<RgbdFrame> Load(const Entry& entry, std::string* problem);

  std::string dir_;
  std::vector<Entry> entries_;  // the selected range
  SequenceGeometry geometry_;
  FrameCursor cursor_;
};

}  // namespace evoloop::camera

#endif  // EVOLOOP_CAMERA_IMAGE_FOLDER_SOURCE_H_
