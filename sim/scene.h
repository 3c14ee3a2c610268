#ifndef EVOLOOP_SIM_SCENE_H_
#define EVOLOOP_SIM_SCENE_H_

// The built world as the renderer reads it. Internal to sim/.

#include <cstdint>
#include <vector>

#include "sim/options.h"

namespace cv {
class Mat;
}

namespace evoloop::sim {

// One mip level of an RGB texture: row-major, 3 bytes a texel.
struct TextureLevel {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> rgb;
};

// An RGB texture and its mip chain (level 0 full size, each next one half as large).
struct Texture {
  std::vector<TextureLevel> levels;
};

// An RGB image (CV_8UC3) -> texture with a Gaussian mip chain.
Texture MakeTexture(const cv::Mat& rgb);

// A vertical rectangle as seen from in front of it: s runs to the right from the origin,
// along (rx, ry); (nx, ny) is its normal on the visible side. Its texture is stored transposed: one
// row per texel of s and one column per texel down from the top, so that an image column walks
// through memory in order.
struct VerticalFace {
  double ox = 0, oy = 0;
  double rx = 0, ry = 0;
  double nx = 0, ny = 0;
  double width = 0;
  double bottom = 0, top = 0;
  int texture = -1;
};

// Box faces in the order of Box::side.
enum BoxSide { kMinusX = 0, kPlusX = 1, kMinusY = 2, kPlusY = 3 };

// An axis-aligned box of furniture. Horizontal textures have rows along y and columns along x
// from (x0, y0).
struct Box {
  double x0 = 0, x1 = 0, y0 = 0, y1 = 0, z0 = 0, z1 = 0;
  int side[4] = {-1, -1, -1, -1};  // vertical faces, stored as VerticalFace textures
  int top = -1;
  int bottom = -1;
};

// The frame of a box's side as a VerticalFace (texture not set).
VerticalFace BoxSideFace(const Box& box, int side);

// The frame of wall k: 0 is y = 0, 1 is x = length, 2 is y = width, 3 is x = 0; normals point
// into the room.
VerticalFace WallFace(const RoomOptions& room, int k);

struct Scene {
  RoomOptions room;
  double texel = 1.0 / 256;  // m per texel at level 0, every texture
  std::vector<Texture> textures;
  VerticalFace walls[4];
  int floor_texture = -1;
  int ceiling_texture = -1;
  std::vector<Box> boxes;
};

}  // namespace evoloop::sim

#endif  // EVOLOOP_SIM_SCENE_H_
