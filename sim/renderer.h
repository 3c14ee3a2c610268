#ifndef EVOLOOP_SIM_RENDERER_H_
#define EVOLOOP_SIM_RENDERER_H_

#include <cstdint>
#include <memory>

#include "camera/rgbd_frame.h"
#include "sim/options.h"
#include "sim/world.h"

namespace evoloop::sim {

class SensorModel;

// What the Kinect sees from the robot's true pose: RGB and registered depth, with the
// camera's exposure, blur and noise. Render is const and keeps no state, so frames can be
// rendered in any order and from several threads at once.
class Renderer {
 public:
  Renderer(const World& world, camera::Intrinsics intrinsics = camera::KinectV1(),
           CameraMount mount = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;
  Renderer(Renderer&&) noexcept;
  Renderer& operator=(Renderer&&) noexcept;

  // Deterministic: the same world (seed), pose, angular speed (rad/s, blur only) and
  // frame_index give the same frame bit for bit. The frame is named "sim/<frame_index>",
  // carries CameraPose(pose) as ground truth and stamp_ns 0 (the caller sets it). Throws
  // std::invalid_argument when the camera is not inside the room.
  camera::RgbdFrame Render(const RobotPose& pose, double angular_speed, uint64_t frame_index) const;

  // The camera's optical frame (x right, y down, z forward) in the world.
  camera::Pose3 CameraPose(const RobotPose& pose) const;

  // Motion blur length in pixels at an angular speed (0 when blur is off).
  double BlurLength(double angular_speed) const;

  const World& world() const { return world_; }
  const camera::Intrinsics& intrinsics() const { return intrinsics_; }
  const CameraMount& mount() const { return mount_; }

 private:
  World world_;
  camera::Intrinsics intrinsics_;
  CameraMount mount_;
  std::unique_ptr<SensorModel> sensor_;
};

// A frame index for Render that depends on the pose alone: frames rendered from the same pose
// (an episode started again from the same start) get the same sensor noise, whatever ran
// before. The cost: a camera standing still sees the same noise in every frame.
uint64_t PoseNoiseIndex(const RobotPose& pose, double angular_speed);

}  // namespace evoloop::sim

#endif  // EVOLOOP_SIM_RENDERER_H_
