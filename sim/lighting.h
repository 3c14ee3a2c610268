#ifndef EVOLOOP_SIM_LIGHTING_H_
#define EVOLOOP_SIM_LIGHTING_H_

// Static lighting baked into the textures. Internal to sim/.

#include <cstdint>
#include <vector>

#include "sim/options.h"
#include "sim/scene.h"

namespace evoloop::sim {

// Ambient light plus a grid of downward-facing ceiling lamps, with soft contact shadows
// (ambient occlusion) where surfaces meet and under furniture. No cast shadows.
class Lighting {
 public:
  struct Lamp {
    double x, y, strength;
  };

  Lighting(const RoomOptions& room, const LightingOptions& options, uint64_t seed,
           std::vector<Box> furniture);

  // Irradiance at a point on a surface with unit normal n; 1 is the floor's in mid-room.
  double At(double x, double y, double z, double nx, double ny, double nz) const;

  // Multiplies an image of a vertical face (rows down from its top, columns along s) by it.
  void LightVertical(cv::Mat& image, const VerticalFace& face, double texel) const;
  // The same for a horizontal face at height z (rows along y, columns along x from x0, y0).
  void LightHorizontal(cv::Mat& image, double x0, double y0, double z, bool facing_up,
                       double texel) const;

  const std::vector<Lamp>& lamps() const { return lamps_; }

 private:
  double Direct(double x, double y, double z, double nx, double ny, double nz) const;

  RoomOptions room_;
  LightingOptions options_;
  std::vector<Lamp> lamps_;
  std::vector<Box> furniture_;
  double norm_ = 1.0;
};

}  // namespace evoloop::sim

#endif  // EVOLOOP_SIM_LIGHTING_H_
