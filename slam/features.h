// Feature extraction as RTAB-Map 0.23.8 does it without OpenCV's non-free modules
// (Kp/DetectorStrategy 8, GFTT/ORB; design spec section 3.1-3.2): GFTT corners described by ORB,
// up to Vis/MaxFeatures for registration, of which the Kp/MaxFeatures strongest become visual
// words, and a 3D point per feature from the registered depth. OpenCV stays in features.cc.
// Not reproduced (all off by default in RTAB-Map): Kp/RoiRatios, Kp/GridRows/Cols, Kp/SSC,
// Kp/SubPixIterations, image decimation, undistortion of unrectified images, and reusing the
// odometry's features (Mem/UseOdomFeatures, which needs an odometry).
#ifndef EVOLOOP_SLAM_FEATURES_H_
#define EVOLOOP_SLAM_FEATURES_H_

#include <cmath>
#include <cstddef>
#include <vector>

#include "camera/rgbd_frame.h"
#include "slam/binary_descriptor.h"

namespace evoloop::slam {

// RTAB-Map parameter names in the comments; defaults are RTAB-Map's.
struct FeatureOptions {
  int max_words = 500;      // Kp/MaxFeatures: words per frame; 0 = all; < 0 = no features
  int max_features = 1000;  // Vis/MaxFeatures: features kept for registration
  // Extract max_features (when above max_words) so registration has more than the words.
  // RTAB-Map does so when the frame has a pose, i.e. in RGB-D mapping; rtabmap-console's
  // appearance-only mode extracts max_words only (false here).
  bool keep_registration_features = true;
  bool depth_as_mask = true;  // Mem/DepthAsMask: detect only where depth is valid
  float min_depth = 0.0f;     // Kp/MinDepth (m): mask and 3D points need depth above it
  float max_depth = 0.0f;     // Kp/MaxDepth (m); 0 = no limit
  // 3D points from the 3x3 weighted mean of the depths within 2 % of the centre depth, as
  // RTAB-Map's util3d::projectDepthTo3D(smoothing = true); false = the centre pixel alone.
  bool depth_smoothing = true;

  double gftt_quality_level = 0.001;  // GFTT/QualityLevel
  double gftt_min_distance = 7.0;     // GFTT/MinDistance (px)
  int gftt_block_size = 3;            // GFTT/BlockSize
  bool gftt_use_harris = false;       // GFTT/UseHarrisDetector
  double gftt_k = 0.04;               // GFTT/K

  float orb_scale_factor = 2.0f;  // ORB/ScaleFactor
  int orb_levels = 3;             // ORB/NLevels
  int orb_edge_threshold = 19;    // ORB/EdgeThreshold: features closer to the border are dropped
  int orb_patch_size = 31;        // ORB/PatchSize
  // ORB/WTA_K is fixed at 2: the vocabulary compares descriptors by plain Hamming distance.
};

struct Keypoint {
  float x = 0.0f;  // pixels, image coordinates
  float y = 0.0f;
  float size = 0.0f;
  float angle = -1.0f;
  float response = 0.0f;  // GFTT corner quality (minimum eigenvalue)
  int octave = 0;
};

// Camera coordinates in metres: x right, y down, z along the optical axis. NaN when the
// feature has no valid depth.
struct Point3 {
  float x = NAN;
  float y = NAN;
  float z = NAN;
  bool valid() const { return std::isfinite(z); }
};

// One frame's features. keypoints, descriptors and points have one entry per feature. The
// first word_count features are the words (the strongest by response); the rest serve
// registration only. Within each group the detector's order is kept, so quantising the words
// in order gives the word ids RTAB-Map gives (it keeps one list and marks the words).
struct FrameFeatures {
  std::vector<Keypoint> keypoints;
  std::vector<Descriptor> descriptors;
  std::vector<Point3> points;
  size_t word_count = 0;
  camera::Intrinsics intrinsics;  // of the image the features come from

  size_t size() const { return keypoints.size(); }
};

// Throws std::invalid_argument when the image buffers do not match the intrinsics' size or the
// options are out of range.
FrameFeatures ExtractFeatures(const camera::RgbdFrame& frame, const FeatureOptions& options = {});

// RTAB-Map's util2d::getDepth: the depth (m) at pixel (x, y) rounded to the nearest, 0 when
// invalid; with `smoothing`, the 1-2-1 weighted 3x3 mean of the neighbours within 2 %.
float DepthAt(const std::vector<uint16_t>& depth_mm, int width, int height, float x, float y,
              bool smoothing);

}  // namespace evoloop::slam

#endif  // EVOLOOP_SLAM_FEATURES_H_
