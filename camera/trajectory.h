// A stamped pose track (e.g. motion-capture ground truth) queried at arbitrary times.
#ifndef EVOLOOP_CAMERA_TRAJECTORY_H_
#define EVOLOOP_CAMERA_TRAJECTORY_H_

#include <cstdint>
#include <optional>
#include <vector>

#include "camera/rgbd_frame.h"

namespace evoloop::camera {

struct StampedPose {
  int64_t stamp_ns = 0;
  Pose3 pose;
};

class Trajectory {
 public:
  // `poses` in increasing stamp order (equal stamps: the first is used).
  explicit Trajectory(std::vector<StampedPose> poses) : poses_(std::move(poses)) {}

  // The pose at `stamp_ns`: linear in position, slerp in rotation between the neighbouring
  // samples; nullopt outside the trajectory's time span (no extrapolation).
  std::optional<Pose3> At(int64_t stamp_ns) const;

  bool empty() const { return poses_.empty(); }

 private:
  std::vector<StampedPose> poses_;
};

// Spherical linear interpolation of two poses' rotations (shortest arc, unit result) and linear
// interpolation of their positions, at t in [0, 1].
Pose3 Interpolate(const Pose3& a, const Pose3& b, double t);

}  // namespace evoloop::camera

#endif  // EVOLOOP_CAMERA_TRAJECTORY_H_
