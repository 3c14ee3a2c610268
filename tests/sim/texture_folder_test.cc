// A folder of images as posters and pictures, and the errors for folders without any.
#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include <unistd.h>

#include "sim/renderer.h"
#include "sim/world.h"

namespace evoloop::sim {
namespace {

namespace fs = std::filesystem;

// A fresh, empty folder under the test's temporary directory.
std::string Folder(const std::string& name) {
  const fs::path dir =
      fs::path(::testing::TempDir()) / ("evoloop_sim_" + std::to_string(getpid()) + "_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

// A checkerboard of two colours (BGR, as cv::imwrite takes them).
cv::Mat Checker(cv::Scalar a, cv::Scalar b, int w, int h) {
  cv::Mat img(h, w, CV_8UC3, a);
  for (int y = 0; y < h; y += 8) {
    for (int x = (y / 8) % 2 * 8; x < w; x += 16) {
      cv::rectangle(img, cv::Rect(x, y, 8, 8), b, cv::FILLED);
    }
  }
  return img;
}

std::string BuildError(const std::string& dir) {
  try {
    World::Build(WorldPreset("lab"), 1, dir);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(SimTextureFolderTest, FolderWithoutImagesIsAnError) {
  const std::string dir = Folder("no_images");
  std::ofstream(dir + "/notes.txt") << "not an image";
  std::ofstream(dir + "/broken.png") << "not a PNG either";
  EXPECT_EQ(BuildError(dir), "texture folder " + dir + " has no JPEG or PNG images");
  const std::string missing = dir + "/missing";
  EXPECT_EQ(BuildError(missing), "texture folder " + missing + " is not a folder");
  fs::remove_all(dir);
}

// Pixels of saturated magenta, a colour the procedural textures hardly use.
int MagentaPixels(const Renderer& r, const WorldOptions& o) {
  int n = 0;
  for (int i = 0; i < 8; ++i) {
    const camera::RgbdFrame f = r.Render({o.start.x, o.start.y, i * 3.14159265 / 4}, 0.0, i);
    for (size_t p = 0; p < f.rgb.size(); p += 3) {
      n += f.rgb[p] > 180 && f.rgb[p + 1] < 70 && f.rgb[p + 2] > 180 ? 1 : 0;
    }
  }
  return n;
}

TEST(SimTextureFolderTest, ImagesBecomePostersInNameOrder) {
  const std::string dir = Folder("images");
  ASSERT_TRUE(cv::imwrite(dir + "/b_magenta.png", Checker({255, 0, 255}, {0, 0, 0}, 96, 128)));
  ASSERT_TRUE(
      cv::imwrite(dir + "/a_magenta.png", Checker({255, 0, 255}, {255, 255, 255}, 128, 96)));
  ASSERT_TRUE(cv::imwrite(dir + "/c_photo.JPG", Checker({0, 200, 0}, {200, 0, 0}, 80, 80)));
  std::ofstream(dir + "/readme.txt") << "ignored";
  const WorldOptions o = WorldPreset("easy");
  const World with_images = World::Build(o, 1, dir);
  EXPECT_EQ(with_images.summary().texture_files,
            (std::vector<std::string>{"a_magenta.png", "b_magenta.png", "c_photo.JPG"}));
  EXPECT_GE(with_images.summary().posters, 3);  // each image at least once
  const World procedural = World::Build(o, 1);
  EXPECT_TRUE(procedural.summary().texture_files.empty());
  const int seen = MagentaPixels(Renderer(with_images), o);
  const int without = MagentaPixels(Renderer(procedural), o);
  EXPECT_GT(seen, 10 * without + 1000);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace evoloop::sim
