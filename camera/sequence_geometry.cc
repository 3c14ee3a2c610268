#include "camera/sequence_geometry.h"

namespace evoloop::camera {

Intrinsics UncalibratedIntrinsics(int width, int height) {
  // Pixel centres run 0..width-1, so the centre is at (width - 1) / 2 (as KinectV1()).
  return Intrinsics{width,
                    height,
                    static_cast<double>(width),
                    static_cast<double>(width),
                    (width - 1) / 2.0,
                    (height - 1) / 2.0};
}

std::optional<Intrinsics> SequenceGeometry::Fit(int width, int height, std::string* problem) {
  if (!fixed_) {
    if (!intrinsics_) {
      intrinsics_ = UncalibratedIntrinsics(width, height);
    } else if (intrinsics_->width <= 0 || intrinsics_->height <= 0) {
      intrinsics_->width = width;
      intrinsics_->height = height;
    }
    fixed_ = true;
  }
  if (width != intrinsics_->width || height != intrinsics_->height) {
    *problem = "image is " + std::to_string(width) + "x" + std::to_string(height) +
               ", the sequence's are " + std::to_string(intrinsics_->width) + "x" +
               std::to_string(intrinsics_->height);
    return std::nullopt;
  }
  return intrinsics_;
}

}  // namespace evoloop::camera
