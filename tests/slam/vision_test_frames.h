// Real frames of ../shared/data for the vision tests (features, vocabulary, verification).
// Each test calls EVOLOOP_REQUIRE_SHARED_DATA_OR_SKIP on the folder first.
#ifndef EVOLOOP_TESTS_SLAM_VISION_TEST_FRAMES_H_
#define EVOLOOP_TESTS_SLAM_VISION_TEST_FRAMES_H_

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "camera/frame_source.h"
#include "camera/image_io.h"
#include "camera/rgbd_frame.h"
#include "tests/support/shared_data.h"

namespace evoloop::slam::vision_test {

inline std::string TumPairDir() { return evoloop::testing::SharedDataPath("tum_fr1_desk_pair"); }
inline std::string CorridorDir() { return evoloop::testing::SharedDataPath("rtabmap_samples"); }
inline std::string TumLoopDir() { return evoloop::testing::SharedDataPath("tum_fr1_desk_loop10"); }

// TUM freiburg1 calibration (shared data README).
inline camera::Intrinsics TumFr1() { return {640, 480, 517.3, 516.5, 318.6, 255.3}; }

// tum_fr1_desk_pair/<index>.png with its depth (16-bit PNG, 5000 units per metre) in mm.
inline camera::RgbdFrame TumDeskFrame(int index) {
  const std::string stem = TumPairDir() + "/" + std::to_string(index);
  std::string problem;
  auto rgb = camera::ReadRgb8(stem + ".png", &problem);
  EXPECT_TRUE(rgb.has_value()) << problem;
  auto depth = camera::ReadDepthMillimetres(stem + "_depth.png", 5000.0, &problem);
  EXPECT_TRUE(depth.has_value()) << problem;
  camera::RgbdFrame frame;
  frame.intrinsics = TumFr1();
  if (rgb) frame.rgb = rgb->pixels;
  if (depth) frame.depth = depth->millimetres;
  frame.name = stem + ".png";
  return frame;
}

// Every image of a folder in natural order (rtabmap_samples: 1.jpg .. 84.jpg), monocular.
inline std::vector<camera::RgbdFrame> FolderFrames(const std::string& dir) {
  std::vector<camera::RgbdFrame> frames;
  auto source = camera::OpenSource("images:" + dir);
  while (auto frame = source->Next()) frames.push_back(std::move(*frame));
  return frames;
}

}  // namespace evoloop::slam::vision_test

#endif  // EVOLOOP_TESTS_SLAM_VISION_TEST_FRAMES_H_
