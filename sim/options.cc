#include "sim/options.h"

#include <stdexcept>

namespace evoloop::sim {
namespace {

// Posters and photos everywhere, fixed exposure, a short exposure time, little noise.
WorldOptions Easy() {
  WorldOptions o;
  o.walls.poster_coverage = 0.35;
  o.walls.poster_designs = 0;
  o.walls.photo_fraction = 0.4;
  o.walls.poster_bottom = 0.45;
  o.walls.plain_contrast = 0.03;
  o.walls.fixtures = 6;
  o.furniture.count = 5;
  o.furniture.designs = 5;
  o.furniture.bookshelves = 2;
  o.floor.contrast = 0.07;
  o.exposure.response = 0.0;
  o.exposure.drift = 0.0;
  o.exposure.range = 0.0;
  o.camera.exposure_time = 0.01;
  o.noise.read = 1.0;
  o.noise.shot = 0.02;
  o.noise.depth_scale = 0.5;
  o.noise.depth_edge_dropout = 0.3;
  o.noise.depth_dropout = 0.0005;
  return o;
}

// Sparse texture, identical furniture, strong exposure swings, long exposure, strong noise.
WorldOptions Hard() {
  WorldOptions o;
  o.walls.poster_coverage = 0.012;
  o.walls.poster_designs = 1;
  o.walls.photo_fraction = 0.5;
  o.walls.poster_bottom = 1.1;
  o.walls.plain_contrast = 0.012;
  o.walls.fixtures = 6;
  o.furniture.count = 6;
  o.furniture.designs = 1;
  o.furniture.desk_fraction = 0.0;
  o.floor.contrast = 0.04;
  o.lighting.lamp_variation = 0.2;
  o.exposure.response = 0.8;
  o.exposure.drift = 0.15;
  o.exposure.range = 0.3;
  o.exposure.drift_period = 150;
  o.camera.exposure_time = 0.05;
  o.camera.vignetting = 0.3;
  o.noise.read = 3.5;
  o.noise.shot = 0.12;
  o.noise.depth_scale = 2.0;
  o.noise.depth_edge_dropout = 0.7;
  o.noise.depth_dropout = 0.01;
  return o;
}

}  // namespace

std::vector<std::string> WorldPresetNames() { return {"easy", "lab", "hard"}; }

WorldOptions WorldPreset(const std::string& name) {
  if (name == "easy") return Easy();
  if (name == "lab") return WorldOptions{};
  if (name == "hard") return Hard();
  throw std::invalid_argument("unknown world preset '" + name + "' (valid: easy, lab, hard)");
}

}  // namespace evoloop::sim
