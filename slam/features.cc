#include "slam/features.h"

#include <algorithm>
#include <cstring>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

namespace evoloop::slam {
namespace {

void CheckInputs(const camera::RgbdFrame& frame, const FeatureOptions& options) {
  const camera::Intrinsics& in = frame.intrinsics;
  if (in.width <= 0 || in.height <= 0) {
    throw std::invalid_argument("ExtractFeatures: intrinsics have no image size");
  }
  const size_t pixels = static_cast<size_t>(in.width) * static_cast<size_t>(in.height);
  if (frame.rgb.size() != pixels * 3) {
    throw std::invalid_argument("ExtractFeatures: rgb holds " + std::to_string(frame.rgb.size()) +
                                " bytes, not " + std::to_string(pixels * 3) + " for " +
                                std::to_string(in.width) + "x" + std::to_string(in.height));
  }
  if (frame.has_depth() && frame.depth.size() != pixels) {
    throw std::invalid_argument("ExtractFeatures: depth holds " +
                                std::to_string(frame.depth.size()) + " pixels, not " +
                                std::to_string(pixels));
  }
  if (options.max_features < 0 || options.gftt_block_size < 1 || options.orb_levels < 1 ||
      options.orb_scale_factor <= 1.0f || options.orb_patch_size < 2 ||
      options.orb_edge_threshold < 0) {
    throw std::invalid_argument("ExtractFeatures: feature options out of range");
  }
}

// Feature2D::generateKeypoints' mask from depth: 255 where the depth (m) is valid and within
// (min_depth, max_depth].
cv::Mat DepthMask(const camera::RgbdFrame& frame, const FeatureOptions& options) {
  const int width = frame.intrinsics.width;
  const int height = frame.intrinsics.height;
  cv::Mat mask(height, width, CV_8UC1, cv::Scalar(0));
  for (int i = 0; i < width * height; ++i) {
    const uint16_t raw = frame.depth[i];
    if (raw == 0 || raw == std::numeric_limits<uint16_t>::max()) continue;
    const float metres = static_cast<float>(raw) * 0.001f;
    if (metres > options.min_depth && (options.max_depth == 0.0f || metres <= options.max_depth)) {
      mask.data[i] = 255;
    }
  }
  return mask;
}

// Feature2D::limitKeypoints(keypoints, inliers, n): the n largest |response|. RTAB-Map walks a
// multimap backwards, so among equal responses the later feature wins.
std::vector<bool> StrongestWords(const std::vector<cv::KeyPoint>& keypoints, int max_words) {
  std::vector<bool> is_word(keypoints.size(), true);
  if (max_words <= 0 || keypoints.size() <= static_cast<size_t>(max_words)) return is_word;
  std::vector<size_t> order(keypoints.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    const float ra = std::fabs(keypoints[a].response);
    const float rb = std::fabs(keypoints[b].response);
    return ra != rb ? ra > rb : a > b;
  });
  std::fill(is_word.begin(), is_word.end(), false);
  for (int k = 0; k < max_words; ++k) is_word[order[k]] = true;
  return is_word;
}

// util3d::projectDepthTo3D plus generateKeypoints3DDepth's depth limits.
Point3 PointAt(const camera::RgbdFrame& frame, const cv::KeyPoint& kp,
               const FeatureOptions& options) {
  const camera::Intrinsics& in = frame.intrinsics;
  const float depth =
      DepthAt(frame.depth, in.width, in.height, kp.pt.x, kp.pt.y, options.depth_smoothing);
  Point3 point;
  if (depth <= 0.0f) return point;
  const float cx = in.cx > 0.0 ? static_cast<float>(in.cx) : float(in.width / 2) - 0.5f;
  const float cy = in.cy > 0.0 ? static_cast<float>(in.cy) : float(in.height / 2) - 0.5f;
  const float x = (kp.pt.x - cx) * depth / static_cast<float>(in.fx);
  const float y = (kp.pt.y - cy) * depth / static_cast<float>(in.fy);
  if ((options.min_depth < 0.0f || depth > options.min_depth) &&
      (options.max_depth <= 0.0f || depth <= options.max_depth)) {
    point = {x, y, depth};
  }
  return point;
}

Keypoint ToKeypoint(const cv::KeyPoint& kp) {
  return {kp.pt.x, kp.pt.y, kp.size, kp.angle, kp.response, kp.octave};
}

}  // namespace

float DepthAt(const std::vector<uint16_t>& depth_mm, int width, int height, float x, float y,
              bool smoothing) {
  int u = static_cast<int>(x + 0.5f);
  int v = static_cast<int>(y + 0.5f);
  if (u == width && x < static_cast<float>(width)) u = width - 1;
  if (v == height && y < static_cast<float>(height)) v = height - 1;
  if (depth_mm.empty() || u < 0 || u >= width || v < 0 || v >= height) return 0.0f;

  auto metres = [&](int uu, int vv) {
    const uint16_t raw = depth_mm[static_cast<size_t>(vv) * width + uu];
    return raw > 0 && raw < std::numeric_limits<uint16_t>::max() ? float(raw) * 0.001f : 0.0f;
  };
  float depth = metres(u, v);
  if (!smoothing) return depth;

  // Weights 1-2-1 / 2-4-2 / 1-2-1 over neighbours within 2 % of the centre (same loop order as
  // RTAB-Map, so the float sums agree).
  const float error = 0.02f * depth;
  float sum_weights = 0.0f;
  float sum_depths = 0.0f;
  for (int uu = std::max(u - 1, 0); uu <= std::min(u + 1, width - 1); ++uu) {
    for (int vv = std::max(v - 1, 0); vv <= std::min(v + 1, height - 1); ++vv) {
      if (uu == u && vv == v) continue;
      float d = metres(uu, vv);
      if (d != 0.0f && std::fabs(d - depth) < error) {
        if (uu == u || vv == v) {
          sum_weights += 2.0f;
          d *= 2.0f;
        } else {
          sum_weights += 1.0f;
        }
        sum_depths += d;
      }
    }
  }
  depth *= 4.0f;
  sum_weights += 4.0f;
  return (depth + sum_depths) / sum_weights;
}

FrameFeatures ExtractFeatures(const camera::RgbdFrame& frame, const FeatureOptions& options) {
  CheckInputs(frame, options);
  FrameFeatures out;
  out.intrinsics = frame.intrinsics;
  if (options.max_words < 0) return out;  // Kp/MaxFeatures < 0: no features at all

  const camera::Intrinsics& in = frame.intrinsics;
  cv::Mat rgb(in.height, in.width, CV_8UC3, const_cast<uint8_t*>(frame.rgb.data()));
  cv::Mat grey;
  cv::cvtColor(rgb, grey, cv::COLOR_RGB2GRAY);  // RTAB-Map: BGR2GRAY on its BGR images
  cv::Mat mask;
  if (options.depth_as_mask && frame.has_depth()) mask = DepthMask(frame, options);

  // Memory::createSignature raises the detector's budget to Vis/MaxFeatures for registration.
  int budget = options.max_words;
  if (options.keep_registration_features && options.max_words > 0 &&
      options.max_words < options.max_features) {
    budget = options.max_features;
  }
  cv::Ptr<cv::GFTTDetector> gftt =
      cv::GFTTDetector::create(budget, options.gftt_quality_level, options.gftt_min_distance,
                               options.gftt_block_size, options.gftt_use_harris, options.gftt_k);
  std::vector<cv::KeyPoint> keypoints;
  gftt->detect(grey, keypoints, mask);  // at most `budget`, strongest first

  // ORB drops features within EdgeThreshold of the border; the rest keep their order.
  cv::Ptr<cv::ORB> orb = cv::ORB::create(budget > 0 ? budget : 500, options.orb_scale_factor,
                                         options.orb_levels, options.orb_edge_threshold,
                                         /*firstLevel=*/0, /*WTA_K=*/2, cv::ORB::HARRIS_SCORE,
                                         options.orb_patch_size, /*fastThreshold=*/20);
  cv::Mat descriptors;
  if (!keypoints.empty()) orb->compute(grey, keypoints, descriptors);
  if (keypoints.empty() || descriptors.rows != static_cast<int>(keypoints.size())) return out;

  const std::vector<bool> is_word = StrongestWords(keypoints, options.max_words);
  out.keypoints.reserve(keypoints.size());
  out.descriptors.reserve(keypoints.size());
  out.points.reserve(keypoints.size());
  for (bool words_pass : {true, false}) {  // words first, each group in detector order
    for (size_t i = 0; i < keypoints.size(); ++i) {
      if (is_word[i] != words_pass) continue;
      out.keypoints.push_back(ToKeypoint(keypoints[i]));
      Descriptor d;
      std::memcpy(d.data(), descriptors.ptr<uint8_t>(static_cast<int>(i)), d.size());
      out.descriptors.push_back(d);
      out.points.push_back(frame.has_depth() ? PointAt(frame, keypoints[i], options) : Point3{});
      if (words_pass) ++out.word_count;
    }
  }
  return out;
}

}  // namespace evoloop::slam
