// A live Kinect v1 through libfreenect's synchronous API: rgb and depth registered to it, in
// millimetres, published as they come (30 Hz). Built only where libfreenect is installed.
#include <libfreenect.h>
#include <libfreenect_sync.h>
#include <spdlog/spdlog.h>

#include <cstring>

#include "participants/common/ros_time.h"
#include "participants/sensor/camera_publisher.h"
#include "participants/sensor/drivers.h"

namespace evoloop {

int RunFreenect(dds::Participant& participant, int device, uint64_t max_frames,
                ShutdownSignal& shutdown) {
  CameraPublisher camera(participant, false);
  camera::RgbdFrame frame;
  frame.intrinsics = camera::KinectV1();
  const size_t pixels = static_cast<size_t>(frame.intrinsics.width) * frame.intrinsics.height;
  frame.rgb.resize(pixels * 3);
  frame.depth.resize(pixels);
  uint64_t published = 0;
  while (!shutdown.Requested() && (max_frames == 0 || published < max_frames)) {
    void* rgb = nullptr;
    void* depth = nullptr;
    uint32_t rgb_stamp = 0, depth_stamp = 0;
    // FREENECT_DEPTH_REGISTERED: depth in mm, aligned to the rgb camera (REP 118's 16UC1).
    if (freenect_sync_get_video(&rgb, &rgb_stamp, device, FREENECT_VIDEO_RGB) != 0 ||
        freenect_sync_get_depth(&depth, &depth_stamp, device, FREENECT_DEPTH_REGISTERED) != 0) {
      spdlog::error("Kinect {} does not answer (is it plugged in and powered?)", device);
      freenect_sync_stop();
      return 1;
    }
    std::memcpy(frame.rgb.data(), rgb, frame.rgb.size());
    std::memcpy(frame.depth.data(), depth, frame.depth.size() * sizeof(uint16_t));
    frame.name = "freenect/" + std::to_string(published);
    camera.Publish(frame, WallNowNs());
    ++published;
  }
  freenect_sync_stop();
  return 0;
}

}  // namespace evoloop
