#ifndef EVOLOOP_SIM_SENSOR_MODEL_H_
#define EVOLOOP_SIM_SENSOR_MODEL_H_

#include <cstdint>
#include <vector>

#include "sim/options.h"

namespace evoloop::sim {

// What the camera does to the light that reaches it: auto exposure, motion blur, vignetting
// and noise for the colour image; Kinect v1 noise, quantisation and missing readings for the
// depth image. Stateless: every random draw comes from (noise seed, frame index).
class SensorModel {
 public:
  SensorModel(const WorldOptions& options, uint64_t noise_seed, int width, int height, double fx);

  // Gain for a view whose mean level (0..255, before gain) is view_mean, at this frame.
  double Gain(double view_mean, uint64_t frame_index) const;

  // Horizontal blur length in pixels when turning at angular_speed (rad/s).
  double BlurLength(double angular_speed) const;

  // radiance: width * height * 3, in 1/256 levels. -> rgb8.
  void Image(const std::vector<uint16_t>& radiance, double blur_px, double gain,
             uint64_t frame_index, std::vector<uint8_t>& rgb) const;

  // z: optical depth (m) per pixel, exact. -> millimetres, 0 = no reading.
  void Depth(const std::vector<float>& z, uint64_t frame_index, std::vector<uint16_t>& depth) const;

  // Kinect v1 depth noise, sigma(z) = 1.425e-3 z^2 m, times noise.depth_scale.
  double DepthSigma(double z) const;
  // The depth step between neighbouring disparities (1/8 pixel) at z.
  static double DepthStep(double z);

 private:
  WorldOptions options_;
  uint64_t noise_seed_;
  int width_, height_;
  double fx_;
  std::vector<float> normal_;      // 4096 quantiles of N(0, 1)
  std::vector<float> sigma_;       // image noise sigma by level 0..511
  std::vector<float> vignette_u_;  // separable vignetting
  std::vector<float> vignette_v_;
  double drift_phase_[3];
};

}  // namespace evoloop::sim

#endif  // EVOLOOP_SIM_SENSOR_MODEL_H_
