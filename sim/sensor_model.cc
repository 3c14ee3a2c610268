#include "sim/sensor_model.h"

#include <algorithm>
#include <cmath>

#include "sim/random.h"

namespace evoloop::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Kinect v1: IR focal length 580 px, baseline 7.5 cm, disparity in 1/8 pixel.
constexpr double kDisparityScale = 580.0 * 0.075 * 8.0;
constexpr int kNormalBits = 12;
enum FrameStream : uint64_t { kImageNoise = 1, kDepthNoise = 2 };

// Inverse of the standard normal CDF by bisection: for the table only.
double NormalQuantile(double p) {
  double lo = -8, hi = 8;
  for (int i = 0; i < 80; ++i) {
    const double mid = 0.5 * (lo + hi);
    (0.5 * std::erfc(-mid / std::sqrt(2.0)) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

inline uint8_t Level(float v) { return static_cast<uint8_t>(std::clamp(v + 0.5f, 0.0f, 255.0f)); }

}  // namespace

SensorModel::SensorModel(const WorldOptions& options, uint64_t noise_seed, int width, int height,
                         double fx)
    : options_(options), noise_seed_(noise_seed), width_(width), height_(height), fx_(fx) {
  const int n = 1 << kNormalBits;
  normal_.resize(n);
  for (int i = 0; i < n; ++i) normal_[i] = static_cast<float>(NormalQuantile((i + 0.5) / n));
  sigma_.resize(512);
  for (int v = 0; v < 512; ++v) {
    const double var = options.noise.read * options.noise.read + options.noise.shot * v;
    sigma_[v] = static_cast<float>(std::sqrt(var));
  }
  // (1 - k x^2)(1 - k y^2) loses `vignetting` in the corners (x = y = 1).
  const double k = 1.0 - std::sqrt(1.0 - options.camera.vignetting);
  const auto falloff = [k](int i, int size) {
    const double x = (i + 0.5 - size / 2.0) / (size / 2.0);
    return static_cast<float>(1.0 - k * x * x);
  };
  for (int u = 0; u < width; ++u) vignette_u_.push_back(falloff(u, width));
  for (int v = 0; v < height; ++v) vignette_v_.push_back(falloff(v, height));
  Random rng(MixSeed(noise_seed, 0xd41f7));
  for (double& phase : drift_phase_) phase = rng.Uniform(0, 2 * kPi);
}

double SensorModel::Gain(double view_mean, uint64_t frame_index) const {
  const ExposureOptions& e = options_.exposure;
  const double f = static_cast<double>(frame_index);
  // Three incommensurate periods: a slow wander that never quite repeats.
  const double p = e.drift_period;
  const double drift = e.drift * (0.6 * std::sin(2 * kPi * f / p + drift_phase_[0]) +
                                  0.3 * std::sin(2 * kPi * f / (p / 2.71) + drift_phase_[1]) +
                                  0.1 * std::sin(2 * kPi * f / (p / 7.33) + drift_phase_[2]));
  const double follow = std::pow(e.target * 255.0 / std::max(1.0, view_mean), e.response);
  return std::clamp(follow * (1.0 + drift), 1.0 - e.range, 1.0 + e.range);
}

double SensorModel::BlurLength(double angular_speed) const {
  if (!options_.camera.motion_blur) return 0.0;
  return std::abs(angular_speed) * options_.camera.exposure_time * fx_;
}

double SensorModel::DepthSigma(double z) const {
  return 1.425e-3 * z * z * options_.noise.depth_scale;
}

double SensorModel::DepthStep(double z) { return z * z / kDisparityScale; }

void SensorModel::Image(const std::vector<uint16_t>& radiance, double blur_px, double gain,
                        uint64_t frame_index, std::vector<uint8_t>& rgb) const {
  const int w = width_, h = height_;
  rgb.resize(static_cast<size_t>(w) * h * 3);
  NoiseStream rng(MixSeed(MixSeed(noise_seed_, frame_index), kImageNoise));
  // Box blur over blur_px pixels: 2R - 1 full taps and two end taps of weight e.
  const bool blur = blur_px > 1.0;
  const int r = blur ? static_cast<int>(std::ceil((blur_px - 1.0) / 2.0)) : 0;
  const float end = blur ? static_cast<float>((blur_px - 2 * r + 1) / 2.0) : 0.0f;
  const float norm = blur ? static_cast<float>(1.0 / (256.0 * blur_px)) : 1.0f / 256.0f;
  std::vector<uint32_t> prefix(static_cast<size_t>(w + 2 * r + 1) * 3);
  std::vector<float> row(static_cast<size_t>(w) * 3);
  const uint32_t mask = (1u << kNormalBits) - 1;
  for (int v = 0; v < h; ++v) {
    const uint16_t* in = &radiance[static_cast<size_t>(v) * w * 3];
    if (blur) {
      // prefix[k] = sum of the first k pixels of the row extended by r copies of its ends.
      for (int c = 0; c < 3; ++c) prefix[c] = 0;
      for (int k = 0; k < w + 2 * r; ++k) {
        const int u = std::clamp(k - r, 0, w - 1);
        for (int c = 0; c < 3; ++c) prefix[(k + 1) * 3 + c] = prefix[k * 3 + c] + in[u * 3 + c];
      }
      for (int u = 0; u < w; ++u) {
        const int lo = std::max(u - r, 0), hi = std::min(u + r, w - 1);
        for (int c = 0; c < 3; ++c) {
          const uint32_t inner = prefix[(u + 2 * r) * 3 + c] - prefix[(u + 1) * 3 + c];
          row[u * 3 + c] = (inner + end * (in[lo * 3 + c] + in[hi * 3 + c])) * norm;
        }
      }
    } else {
      for (int i = 0; i < w * 3; ++i) row[i] = in[i] * norm;
    }
    uint8_t* out = &rgb[static_cast<size_t>(v) * w * 3];
    const float gv = static_cast<float>(gain) * vignette_v_[v];
    uint64_t bits = 0;
    int left = 0;
    for (int u = 0; u < w; ++u) {
      const float g = gv * vignette_u_[u];
      for (int c = 0; c < 3; ++c) {
        if (left == 0) bits = rng.Next(), left = 5;  // five 12-bit draws from each 64-bit one
        const float n = normal_[bits & mask];
        bits >>= kNormalBits;
        --left;
        const float x = row[u * 3 + c] * g;
        out[u * 3 + c] = Level(x + sigma_[std::min(511, static_cast<int>(x))] * n);
      }
    }
  }
}

void SensorModel::Depth(const std::vector<float>& z, uint64_t frame_index,
                        std::vector<uint16_t>& depth) const {
  const int w = width_, h = height_;
  const NoiseOptions& n = options_.noise;
  const float lo = static_cast<float>(options_.camera.min_depth);
  const float hi = static_cast<float>(options_.camera.max_depth);
  const float edge = static_cast<float>(n.depth_edge_threshold);
  const uint32_t edge_p = static_cast<uint32_t>(n.depth_edge_dropout * 65536.0);
  const uint32_t any_p = static_cast<uint32_t>(n.depth_dropout * 65536.0);
  const float sigma = static_cast<float>(1.425e-3 * n.depth_scale);
  const float k = static_cast<float>(kDisparityScale);
  depth.assign(static_cast<size_t>(w) * h, 0);
  NoiseStream rng(MixSeed(MixSeed(noise_seed_, frame_index), kDepthNoise));
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const size_t i = static_cast<size_t>(v) * w + u;
      const uint64_t bits = rng.Next();  // one draw a pixel, used or not, keeps pixels independent
      const float zt = z[i];
      if (!(zt >= lo && zt <= hi)) continue;
      // Depth discontinuities: the projector's pattern is broken there.
      const bool on_edge = (u > 0 && std::abs(z[i - 1] - zt) > edge) ||
                           (u + 1 < w && std::abs(z[i + 1] - zt) > edge) ||
                           (v > 0 && std::abs(z[i - w] - zt) > edge) ||
                           (v + 1 < h && std::abs(z[i + w] - zt) > edge);
      if (on_edge && ((bits >> 16) & 0xffff) < edge_p) continue;
      if (((bits >> 32) & 0xffff) < any_p) continue;
      float zn = zt + sigma * zt * zt * normal_[bits & ((1u << kNormalBits) - 1)];
      if (n.depth_quantization && zn > 0)
        zn = k / static_cast<float>(static_cast<int>(k / zn + 0.5f));
      if (!(zn >= lo && zn <= hi)) continue;
      depth[i] = static_cast<uint16_t>(zn * 1000.0f + 0.5f);
    }
  }
}

}  // namespace evoloop::sim
