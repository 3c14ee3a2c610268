// The intrinsics of a recorded sequence whose image size is known only once an image is read.
#ifndef EVOLOOP_CAMERA_SEQUENCE_GEOMETRY_H_
#define EVOLOOP_CAMERA_SEQUENCE_GEOMETRY_H_

#include <optional>
#include <string>

#include "camera/rgbd_frame.h"

namespace evoloop::camera {

// A default for cameras nobody calibrated: fx = fy = width (a 53 deg horizontal field of
// view), principal point at the image centre.
Intrinsics UncalibratedIntrinsics(int width, int height);

// Fixes the sequence's image size at its first good image and holds later images to it, so
// every delivered frame matches the intrinsics it carries.
class SequenceGeometry {
 public:
  // `intrinsics`: the camera's; a width or height of 0 takes the first image's size.
  // nullopt: UncalibratedIntrinsics() of the first image.
  explicit SequenceGeometry(std::optional<Intrinsics> intrinsics)
      : intrinsics_(std::move(intrinsics)) {}

  // The intrinsics for an image of this size; nullopt, with the reason, when the size differs
  // from the sequence's. The first call fixes the size.
  std::optional<Intrinsics> Fit(int width, int height, std::string* problem);

 private:
  std::optional<Intrinsics> intrinsics_;
  bool fixed_ = false;
};

}  // namespace evoloop::camera

#endif  // EVOLOOP_CAMERA_SEQUENCE_GEOMETRY_H_
