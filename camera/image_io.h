// Reading image files into plain buffers. OpenCV stays inside image_io.cc.
#ifndef EVOLOOP_CAMERA_IMAGE_IO_H_
#define EVOLOOP_CAMERA_IMAGE_IO_H_

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace evoloop::camera {

struct Rgb8Image {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> pixels;  // rgb8, row-major
};

struct DepthImage {
  int width = 0;
  int height = 0;
  std::vector<uint16_t> millimetres;  // 0 = no reading
};

// Any 8- or 16-bit grey, colour or colour+alpha image as rgb8 (grey replicated, 16 bits scaled
// to 8, alpha dropped). nullopt with `problem` ("FILE: reason") when it cannot be read.
std::optional<Rgb8Image> ReadRgb8(const std::string& path, std::string* problem);

// A 16-bit single-channel depth image stored at `units_per_metre` (TUM: 5000), in millimetres,
// rounded to the nearest. nullopt with `problem` when unreadable or not 16-bit single-channel.
std::optional<DepthImage> ReadDepthMillimetres(const std::string& path, double units_per_metre,
                                               std::string* problem);

}  // namespace evoloop::camera

#endif  // EVOLOOP_CAMERA_IMAGE_IO_H_
