#include "sim/lighting.h"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <functional>

#include "sim/random.h"

namespace evoloop::sim {
namespace {

constexpr int kStep = 8;  // texels between computed samples; the light is smooth

// Multiplies image by light(col, row) sampled every kStep texels and interpolated.
void Multiply(cv::Mat& image, const std::function<double(double, double)>& light) {
  const int gw = image.cols / kStep + 2, gh = image.rows / kStep + 2;
  cv::Mat grid(gh, gw, CV_32F);
  for (int r = 0; r < gh; ++r) {
    for (int c = 0; c < gw; ++c) {
      grid.at<float>(r, c) = static_cast<float>(light(c * kStep, r * kStep));
    }
  }
  // Grid sample (c, r) sits on texel (c * kStep, r * kStep); scale with warpAffine so they
  // line up exactly.
  cv::Mat full;
  const cv::Matx23d to_grid(1.0 / kStep, 0, 0, 0, 1.0 / kStep, 0);
  cv::warpAffine(grid, full, to_grid, image.size(), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP,
                 cv::BORDER_REPLICATE);
  for (int r = 0; r < image.rows; ++r) {
    uint8_t* p = image.ptr<uint8_t>(r);
    const float* k = full.ptr<float>(r);
    for (int c = 0; c < image.cols; ++c) {
      for (int ch = 0; ch < 3; ++ch) {
        p[3 * c + ch] = static_cast<uint8_t>(std::min(255.0f, p[3 * c + ch] * k[c] + 0.5f));
      }
    }
  }
}

// 2-D distance from (x, y) to a box's footprint.
double FootprintDistance(const Box& b, double x, double y) {
  const double dx = std::max({b.x0 - x, 0.0, x - b.x1});
  const double dy = std::max({b.y0 - y, 0.0, y - b.y1});
  return std::hypot(dx, dy);
}

}  // namespace

Lighting::Lighting(const RoomOptions& room, const LightingOptions& options, uint64_t seed,
                   std::vector<Box> furniture)
    : room_(room), options_(options), furniture_(std::move(furniture)) {
  Random rng(seed);
  // A lamp about every 2 m, as in a lab's suspended ceiling.
  const int nx = std::max(1, static_cast<int>(std::lround(room.length / 2.2)));
  const int ny = std::max(1, static_cast<int>(std::lround(room.width / 2.2)));
  for (int i = 0; i < nx; ++i) {
    for (int j = 0; j < ny; ++j) {
      const double k = 1.0 + options.lamp_variation * rng.Uniform(-1, 1);
      lamps_.push_back({room.length * (i + 0.5) / nx, room.width * (j + 0.5) / ny, k});
    }
  }
  norm_ = std::max(1e-9, Direct(room.length / 2, room.width / 2, 0, 0, 0, 1));
}

double Lighting::Direct(double x, double y, double z, double nx, double ny, double nz) const {
  const double h = room_.height;
  double sum = 0;
  for (const Lamp& l : lamps_) {
    const double vx = l.x - x, vy = l.y - y, vz = h - z;
    const double d2 = vx * vx + vy * vy + vz * vz + 0.05;  // lamps are panels, not points
    const double d = std::sqrt(d2);
    const double cos_s = (nx * vx + ny * vy + nz * vz) / d;
    const double cos_l = vz / d;
    if (cos_s > 0 && cos_l > 0) sum += l.strength * cos_s * cos_l * h * h / d2;
  }
  return sum;
}

double Lighting::At(double x, double y, double z, double nx, double ny, double nz) const {
  double light = options_.ambient + options_.lamps * Direct(x, y, z, nx, ny, nz) / norm_;
  // Contact shadows where the room's planes meet the surface.
  const auto occlude = [&](double distance, bool parallel) {
    if (!parallel) light *= 1.0 - 0.15 * std::exp(-std::max(0.0, distance) / 0.2);
  };
  occlude(z, std::abs(nz) > 0.5);
  occlude(room_.height - z, std::abs(nz) > 0.5);
  occlude(x, std::abs(nx) > 0.5);
  occlude(room_.length - x, std::abs(nx) > 0.5);
  occlude(y, std::abs(ny) > 0.5);
  occlude(room_.width - y, std::abs(ny) > 0.5);
  for (const Box& b : furniture_) {
    if (b.z0 > z + 0.01) {
      // Under a desk: its top blocks most of the lamps, less so farther out and lower down.
      const double reach = 0.1 + 0.4 * (b.z0 - z);
      light *= 1.0 - 0.4 * std::max(0.0, 1.0 - FootprintDistance(b, x, y) / reach);
    } else if (nz > 0.5 && z < b.z0 + 0.01) {
      light *= 1.0 - 0.3 * std::exp(-FootprintDistance(b, x, y) / 0.08);
    }
  }
  return std::clamp(light, 0.0, 1.6);
}

void Lighting::LightVertical(cv::Mat& image, const VerticalFace& f, double texel) const {
  Multiply(image, [&](double col, double row) {
    const double s = (col + 0.5) * texel, z = f.top - (row + 0.5) * texel;
    return At(f.ox + s * f.rx, f.oy + s * f.ry, z, f.nx, f.ny, 0);
  });
}

void Lighting::LightHorizontal(cv::Mat& image, double x0, double y0, double z, bool facing_up,
                               double texel) const {
  Multiply(image, [&](double col, double row) {
    return At(x0 + (col + 0.5) * texel, y0 + (row + 0.5) * texel, z, 0, 0, facing_up ? 1 : -1);
  });
}

}  // namespace evoloop::sim
