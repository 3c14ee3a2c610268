#ifndef EVOLOOP_CAMERA_RGBD_FRAME_H_
#define EVOLOOP_CAMERA_RGBD_FRAME_H_

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace evoloop::camera {

// Pinhole intrinsics of a camera image, in pixels.
struct Intrinsics {
  int width = 0;
  int height = 0;
  double fx = 0.0;
  double fy = 0.0;
  double cx = 0.0;
  double cy = 0.0;
};

// A Kinect v1 as on the paper's Turtlebot 2: 640x480, fx = fy = 525, principal point at the
// image centre; depth 0.5-4.5 m.
inline Intrinsics KinectV1() { return Intrinsics{640, 480, 525.0, 525.0, 319.5, 239.5}; }

// A rigid pose: position in metres and orientation as a unit quaternion (camera or body to
// world).
struct Pose3 {
  double x = 0.0, y = 0.0, z = 0.0;
  double qx = 0.0, qy = 0.0, qz = 0.0, qw = 1.0;
};

// One RGB-D (or monocular) frame as every frame source delivers it. A value type: sources,
// the simulator and the SLAM exchange it without OpenCV in their interfaces.
struct RgbdFrame {
  int64_t stamp_ns = 0;               // capture time
  Intrinsics intrinsics;              // of both images (depth is registered to rgb)
  std::vector<uint8_t> rgb;           // rgb8, row-major, width * height * 3 bytes
  std::vector<uint16_t> depth;        // millimetres, 0 = no reading (REP 118); empty = no depth
  std::optional<Pose3> ground_truth;  // true camera pose in the world, where known
  std::string name;                   // where it came from (file name, "sim/<index>")

  bool has_depth() const { return !depth.empty(); }
};

}  // namespace evoloop::camera

#endif  // EVOLOOP_CAMERA_RGBD_FRAME_H_
