#ifndef EVOLOOP_SIM_WORLD_LAYOUT_H_
#define EVOLOOP_SIM_WORLD_LAYOUT_H_

// Where everything goes in the room, before anything is drawn. Internal to sim/.

#include <opencv2/core.hpp>

#include <cstdint>
#include <vector>

#include "sim/options.h"

namespace evoloop::sim {

// A rectangle on wall k (see WallFace): s along the wall from its left end, z up.
struct WallRect {
  int wall = 0;
  double s0 = 0, s1 = 0, z0 = 0, z1 = 0;
};

struct PosterDesign {
  bool photo = false;
  double width = 0, height = 0;  // m
  int image = -1;                // index into the texture folder's images; -1 = procedural
  uint64_t seed = 0;
};

struct PosterPlacement {
  WallRect rect;
  int design = 0;
};

struct FixturePlacement {
  int wall = 0;
  double s = 0, z = 0;
  bool socket = true;  // else a light switch
};

struct FurnitureDesign {
  bool desk = false;
  double width = 0, depth = 0, height = 0;  // m; along the wall, out from it, up
  int style = 0;                            // paint::CabinetFront style
  bool pedestal = false;                    // desks: a drawer unit underneath
  cv::Scalar color;
  uint64_t seed = 0;
};

// A piece of furniture with its back against wall `wall`, from s0 to s0 + width.
struct FurniturePlacement {
  int design = 0;
  int wall = 0;
  double s0 = 0;
};

struct Layout {
  std::vector<WallRect> doors;
  std::vector<FixturePlacement> fixtures;
  std::vector<FurnitureDesign> furniture_designs;
  std::vector<FurniturePlacement> furniture;
  std::vector<PosterDesign> poster_designs;
  std::vector<PosterPlacement> posters;
};

// image_aspects: height / width of each image of the texture folder; empty = procedural.
Layout PlanLayout(const WorldOptions& options, uint64_t seed,
                  const std::vector<double>& image_aspects);

// The floor footprint of a rectangle given in a wall's frame (s along it, q out from it).
cv::Rect2d WallFootprint(const RoomOptions& room, int wall, double s0, double s1, double q0,
                         double q1);

}  // namespace evoloop::sim

#endif  // EVOLOOP_SIM_WORLD_LAYOUT_H_
