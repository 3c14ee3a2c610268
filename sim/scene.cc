#include "sim/scene.h"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace evoloop::sim {

Texture MakeTexture(const cv::Mat& rgb) {
  CV_Assert(rgb.type() == CV_8UC3);
  Texture texture;
  cv::Mat level = rgb;
  while (true) {
    TextureLevel out;
    out.width = level.cols;
    out.height = level.rows;
    const cv::Mat packed = level.isContinuous() ? level : level.clone();
    out.rgb.assign(packed.data, packed.data + packed.total() * 3);
    texture.levels.push_back(std::move(out));
    if (level.cols < 8 || level.rows < 8 || texture.levels.size() >= 10) break;
    cv::Mat next;
    cv::pyrDown(level, next);
    level = next;
  }
  return texture;
}

VerticalFace BoxSideFace(const Box& b, int side) {
  VerticalFace f;
  switch (side) {
    case kMinusX:
      f = {b.x0, b.y1, 0, -1, -1, 0, b.y1 - b.y0, b.z0, b.z1, -1};
      break;
    case kPlusX:
      f = {b.x1, b.y0, 0, 1, 1, 0, b.y1 - b.y0, b.z0, b.z1, -1};
      break;
    case kMinusY:
      f = {b.x0, b.y0, 1, 0, 0, -1, b.x1 - b.x0, b.z0, b.z1, -1};
      break;
    default:
      f = {b.x1, b.y1, -1, 0, 0, 1, b.x1 - b.x0, b.z0, b.z1, -1};
      break;
  }
  return f;
}

VerticalFace WallFace(const RoomOptions& r, int k) {
  switch (k) {
    case 0:
      return {r.length, 0, -1, 0, 0, 1, r.length, 0, r.height, -1};
    case 1:
      return {r.length, r.width, 0, -1, -1, 0, r.width, 0, r.height, -1};
    case 2:
      return {0, r.width, 1, 0, 0, -1, r.length, 0, r.height, -1};
    default:
      return {0, 0, 0, 1, 1, 0, r.width, 0, r.height, -1};
  }
}

}  // namespace evoloop::sim
