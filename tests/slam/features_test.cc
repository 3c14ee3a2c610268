// GFTT/ORB feature extraction on real frames (../shared/data): budgets, word selection, the
// depth mask and the 3D points, as RTAB-Map's Memory::createSignature makes them.
#include "slam/features.h"

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "tests/slam/vision_test_frames.h"
#include "tests/support/shared_data.h"

namespace evoloop::slam {
namespace {

using vision_test::CorridorDir;
using vision_test::FolderFrames;
using vision_test::TumDeskFrame;
using vision_test::TumPairDir;

uint16_t DepthAtPixel(const camera::RgbdFrame& frame, const Keypoint& kp) {
  const int u = static_cast<int>(kp.x + 0.5f);
  const int v = static_cast<int>(kp.y + 0.5f);
  return frame.depth[static_cast<size_t>(v) * frame.intrinsics.width + u];
}

TEST(Features, TumFrameHasFiveHundredWordsAmongAtMostAThousandFeatures) {
  EVOLOOP_REQUIRE_SHARED_DATA_OR_SKIP(TumPairDir());
  const camera::RgbdFrame frame = TumDeskFrame(1);
  const FrameFeatures f = ExtractFeatures(frame);
  // 1000 GFTT corners, of which ORB drops those within 19 px of the border (measured: 975).
  EXPECT_LE(f.size(), 1000u);
  EXPECT_GE(f.size(), 950u);
  EXPECT_EQ(f.word_count, 500u);
  EXPECT_EQ(f.descriptors.size(), f.size());
  EXPECT_EQ(f.points.size(), f.size());
  EXPECT_EQ(f.intrinsics.fx, 517.3);
  for (const Keypoint& kp : f.keypoints) {
    EXPECT_GE(kp.x, 19.0f);
    EXPECT_LT(kp.x, 640.0f - 19.0f);
    EXPECT_GE(kp.y, 19.0f);
    EXPECT_LT(kp.y, 480.0f - 19.0f);
  }
}

TEST(Features, WordsAreTheStrongestAndEachGroupKeepsTheDetectorOrder) {
  EVOLOOP_REQUIRE_SHARED_DATA_OR_SKIP(TumPairDir());
  const FrameFeatures f = ExtractFeatures(TumDeskFrame(1));
  ASSERT_GT(f.size(), f.word_count);
  float weakest_word = 1e9f;
  for (size_t i = 0; i < f.word_count; ++i) {
    weakest_word = std::min(weakest_word, f.keypoints[i].response);
  }
  for (size_t i = f.word_count; i < f.size(); ++i) {
    EXPECT_LE(f.keypoints[i].response, weakest_word) << i;
  }
  // GFTT returns corners by decreasing quality; each group keeps that order.
  for (size_t i = 1; i < f.size(); ++i) {
    if (i == f.word_count) continue;
    EXPECT_GE(f.keypoints[i - 1].response, f.keypoints[i].response) << i;
  }
  EXPECT_GT(f.keypoints[0].response, 0.1f);  // measured 0.1407
}

TEST(Features, DepthMaskKeepsFeaturesWhereDepthIsValid) {
  EVOLOOP_REQUIRE_SHARED_DATA_OR_SKIP(TumPairDir());
  const camera::RgbdFrame frame = TumDeskFrame(1);
  const FrameFeatures masked = ExtractFeatures(frame);
  for (size_t i = 0; i < masked.size(); ++i) {
    EXPECT_GT(DepthAtPixel(frame, masked.keypoints[i]), 0) << i;
    EXPECT_TRUE(masked.points[i].valid()) << i;
  }

  FeatureOptions no_mask;
  no_mask.depth_as_mask = false;
  const FrameFeatures unmasked = ExtractFeatures(frame, no_mask);
  size_t without_depth = 0;
  for (size_t i = 0; i < unmasked.size(); ++i) {
    if (DepthAtPixel(frame, unmasked.keypoints[i]) == 0) {
      ++without_depth;
      EXPECT_FALSE(unmasked.points[i].valid()) << i;
    }
  }
  EXPECT_GT(without_depth, 100u);  // measured: 258 of 882 corners fall on missing depth
}

TEST(Features, PointsComeFromTheDepthAtTheRoundedPixel) {
  EVOLOOP_REQUIRE_SHARED_DATA_OR_SKIP(TumPairDir());
  const camera::RgbdFrame frame = TumDeskFrame(1);
  const camera::Intrinsics& k = frame.intrinsics;
  FeatureOptions centre_only;
  centre_only.depth_smoothing = false;
  const FrameFeatures exact = ExtractFeatures(frame, centre_only);
  ASSERT_GT(exact.size(), 900u);
  for (size_t i = 0; i < exact.size(); ++i) {
    const Keypoint& kp = exact.keypoints[i];
    const Point3& p = exact.points[i];
    const float z = static_cast<float>(DepthAtPixel(frame, kp)) * 0.001f;
    ASSERT_EQ(p.z, z) << i;
    EXPECT_NEAR(p.x, (kp.x - k.cx) * z / k.fx, 1e-5) << i;
    EXPECT_NEAR(p.y, (kp.y - k.cy) * z / k.fy, 1e-5) << i;
  }

  // RTAB-Map's default smoothing averages neighbours within 2 % of the centre depth.
  const FrameFeatures smoothed = ExtractFeatures(frame);
  ASSERT_EQ(smoothed.size(), exact.size());
  size_t changed = 0;
  for (size_t i = 0; i < smoothed.size(); ++i) {
    const float z = static_cast<float>(DepthAtPixel(frame, smoothed.keypoints[i])) * 0.001f;
    EXPECT_LE(std::fabs(smoothed.points[i].z - z), 0.02f * z) << i;
    changed += smoothed.points[i].z != z;
  }
  EXPECT_GT(changed, 0u);
}

TEST(Features, MaxDepthLimitsTheMaskAndThePoints) {
  EVOLOOP_REQUIRE_SHARED_DATA_OR_SKIP(TumPairDir());
  const camera::RgbdFrame frame = TumDeskFrame(1);
  FeatureOptions near;
  near.max_depth = 1.5f;  // Kp/MaxDepth
  const FrameFeatures f = ExtractFeatures(frame, near);
  ASSERT_GT(f.size(), 100u);
  EXPECT_LT(f.size(), 900u);
  for (size_t i = 0; i < f.size(); ++i) {
    EXPECT_LE(DepthAtPixel(frame, f.keypoints[i]), 1500) << i;
    EXPECT_LE(f.points[i].z, 1.5f) << i;
  }
}

TEST(Features, ExtractionIsDeterministic) {
  EVOLOOP_REQUIRE_SHARED_DATA_OR_SKIP(TumPairDir());
  const camera::RgbdFrame frame = TumDeskFrame(2);
  const FrameFeatures a = ExtractFeatures(frame);
  const FrameFeatures b = ExtractFeatures(frame);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a.word_count, b.word_count);
  EXPECT_EQ(a.descriptors, b.descriptors);
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.keypoints[i].x, b.keypoints[i].x);
    EXPECT_EQ(a.keypoints[i].y, b.keypoints[i].y);
  }
}

TEST(Features, AppearanceOnlyModeExtractsTheWordsOnly) {
  EVOLOOP_REQUIRE_SHARED_DATA_OR_SKIP(CorridorDir());
  const std::vector<camera::RgbdFrame> frames = FolderFrames(CorridorDir());
  ASSERT_EQ(frames.size(), 84u);
  FeatureOptions appearance;
  appearance.keep_registration_features = false;  // rtabmap-console: no pose, no 1000 budget
  const FrameFeatures words = ExtractFeatures(frames[0], appearance);
  EXPECT_LE(words.size(), 500u);
  EXPECT_GT(words.size(), 400u);  // measured 454 on 1.jpg (512x384)
  EXPECT_EQ(words.word_count, words.size());
  for (const Point3& p : words.points) EXPECT_FALSE(p.valid());  // no depth

  const FrameFeatures both = ExtractFeatures(frames[0]);
  EXPECT_EQ(both.word_count, 500u);
  EXPECT_GT(both.size(), 500u);
}

TEST(Features, NegativeMaxWordsExtractsNothing) {
  camera::RgbdFrame frame;
  frame.intrinsics = {64, 48, 50, 50, 32, 24};
  frame.rgb.assign(64 * 48 * 3, 128);
  FeatureOptions off;
  off.max_words = -1;  // Kp/MaxFeatures < 0 disables appearance loop closure
  EXPECT_EQ(ExtractFeatures(frame, off).size(), 0u);
  EXPECT_EQ(ExtractFeatures(frame).size(), 0u);  // a flat image has no corners
}

TEST(Features, MismatchedBuffersThrow) {
  camera::RgbdFrame frame;
  frame.intrinsics = {64, 48, 50, 50, 32, 24};
  frame.rgb.assign(64 * 48 * 3 - 1, 0);
  EXPECT_THROW(ExtractFeatures(frame), std::invalid_argument);
  frame.rgb.assign(64 * 48 * 3, 0);
  frame.depth.assign(10, 1000);
  EXPECT_THROW(ExtractFeatures(frame), std::invalid_argument);
  frame.intrinsics.width = 0;
  EXPECT_THROW(ExtractFeatures(frame), std::invalid_argument);
}

TEST(Features, DepthAtMatchesRtabmapSmoothing) {
  // 3x3 depths in mm; the centre is 1000, neighbours within 2 % (20 mm) count with weight 2
  // (edge) or 1 (corner), the centre with 4.
  const std::vector<uint16_t> depth = {1010, 1015, 5000,  //
                                       990,  1000, 0,     //
                                       1030, 1005, 1019};
  EXPECT_FLOAT_EQ(DepthAt(depth, 3, 3, 1.0f, 1.0f, false), 1.0f);
  const float expected = (1.010f + 2 * 1.015f + 2 * 0.990f + 4 * 1.000f + 2 * 1.005f + 1.019f) /
                         (1 + 2 + 2 + 4 + 2 + 1);
  EXPECT_NEAR(DepthAt(depth, 3, 3, 1.0f, 1.0f, true), expected, 1e-6);
  EXPECT_EQ(DepthAt(depth, 3, 3, 2.4f, 1.0f, true), 0.0f);  // rounds to the invalid pixel
  // int(x + 0.5) truncates, as in RTAB-Map: -1 lands on column 0, -2 outside.
  EXPECT_GT(DepthAt(depth, 3, 3, -1.0f, 1.0f, true), 0.0f);
  EXPECT_EQ(DepthAt(depth, 3, 3, -2.0f, 1.0f, true), 0.0f);
}

}  // namespace
}  // namespace evoloop::slam
