// ImageFolderSource on real frames (../shared/data) and temporary folders, and OpenSource's
// handling of bad specs.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "camera/frame_source.h"
#include "camera/image_folder_source.h"
#include "tests/support/shared_data.h"
#include "tests/support/test_files.h"

namespace evoloop::camera {
namespace {

namespace fs = std::filesystem;

using evoloop::testing::CapturedWarnings;
using evoloop::testing::TempDir;

std::string Stem(const std::string& name) { return fs::path(name).stem().string(); }

std::vector<std::string> Stems(FrameSource& source) {
  std::vector<std::string> stems;
  while (auto frame = source.Next()) stems.push_back(Stem(frame->name));
  return stems;
}

void WriteImage(const fs::path& path, const cv::Mat& image) {
  ASSERT_TRUE(cv::imwrite(path.string(), image)) << path;
}

// A small picture whose pixels tell its channels apart: B = 10, G = 20, R = 30.
cv::Mat Bgr(int width = 64, int height = 48) {
  return cv::Mat(height, width, CV_8UC3, cv::Scalar(10, 20, 30));
}

std::string OpenError(const std::string& spec, const SourceOptions& options = {}) {
  try {
    OpenSource(spec, options);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "(no error)";
}

const std::vector<std::string> kOneToTen = {"1", "2", "3", "4", "5", "6", "7", "8", "9", "10"};

TEST(ImageFolderSource, Loop10InNaturalOrderAt1Hz) {
  const std::string dir = evoloop::testing::SharedDataPath("tum_fr1_desk_loop10");
  EVOLOOP_REQUIRE_SHARED_DATA_OR_SKIP(dir);
  const auto source = OpenSource("images:" + dir);
  EXPECT_EQ(source->size(), 10u);
  EXPECT_FALSE(source->has_depth());
  EXPECT_FALSE(source->has_ground_truth());
  std::vector<std::string> stems;
  int64_t expected_stamp = 1'000'000'000;
  while (auto frame = source->Next()) {
    stems.push_back(Stem(frame->name));
    EXPECT_EQ(frame->stamp_ns, expected_stamp);
    expected_stamp += 1'000'000'000;
    EXPECT_FALSE(frame->has_depth());
    EXPECT_FALSE(frame->ground_truth.has_value());
    const Intrinsics& k = frame->intrinsics;
    EXPECT_EQ(k.width, 640);
    EXPECT_EQ(k.height, 480);
    EXPECT_DOUBLE_EQ(k.fx, 640.0);  // fx = width: 53 deg horizontal field of view
    EXPECT_DOUBLE_EQ(k.fy, 640.0);
    EXPECT_DOUBLE_EQ(k.cx, 319.5);
    EXPECT_DOUBLE_EQ(k.cy, 239.5);
    ASSERT_EQ(frame->rgb.size(), 640u * 480u * 3u);
    if (stems.size() == 10) {  // colour order, checked on the last one
      const cv::Mat bgr = cv::imread(dir + "/10.png", cv::IMREAD_COLOR);
      cv::Mat rgb;
      cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
      EXPECT_TRUE(std::equal(frame->rgb.begin(), frame->rgb.end(), rgb.data));
    }
  }
  EXPECT_EQ(stems, kOneToTen);
  EXPECT_EQ(source->dropped(), 0u);
}

TEST(ImageFolderSource, MixedNamesSortNaturallyAndOtherFilesAreIgnored) {
  TempDir dir("images_mixed");
  WriteImage(dir / "2.jpg", Bgr());
  WriteImage(dir / "10.jpg", Bgr());
  WriteImage(dir / "1.png", Bgr());
  WriteImage(dir / "3.PNG", Bgr());
  WriteImage(dir / "4.JPEG", Bgr());
  std::ofstream(dir / "notes.txt") << "not an image\n";
  fs::create_directory(dir / "5.png");  // a folder, whatever its name
  ImageFolderSource source(dir.str());
  EXPECT_EQ(source.size(), 5u);
  EXPECT_EQ(Stems(source), (std::vector<std::string>{"1", "2", "3", "4", "10"}));

  TempDir padded("images_padded");
  for (const char* name : {"010.jpg", "002.jpg", "001.jpg"}) WriteImage(padded / name, Bgr());
  ImageFolderSource padded_source(padded.str());
  EXPECT_EQ(Stems(padded_source), (std::vector<std::string>{"001", "002", "010"}));
}

TEST(ImageFolderSource, GreySixteenBitAndAlphaBecomeRgb8) {
  TempDir dir("images_formats");
  WriteImage(dir / "1.png", cv::Mat(48, 64, CV_8UC1, cv::Scalar(77)));
  WriteImage(dir / "2.png", cv::Mat(48, 64, CV_16UC3, cv::Scalar(10 * 257, 20 * 257, 30 * 257)));
  WriteImage(dir / "3.png", cv::Mat(48, 64, CV_8UC4, cv::Scalar(10, 20, 30, 128)));
  WriteImage(dir / "4.jpg", Bgr());
  ImageFolderSource source(dir.str());
  const std::vector<std::vector<uint8_t>> expected = {
      {77, 77, 77}, {30, 20, 10}, {30, 20, 10}, {30, 20, 10}};
  for (size_t i = 0; i < expected.size(); ++i) {
    SCOPED_TRACE(i);
    const auto frame = source.Next();
    ASSERT_TRUE(frame.has_value());
    ASSERT_EQ(frame->rgb.size(), 64u * 48u * 3u);
    const int tolerance = i == 3 ? 2 : 0;  // JPEG is lossy
    for (size_t p = 0; p < frame->rgb.size(); p += 3 * 97) {
      for (int c = 0; c < 3; ++c) {
        ASSERT_NEAR(frame->rgb[p + c], expected[i][c], tolerance) << "byte " << p + c;
      }
    }
  }
  EXPECT_EQ(source.dropped(), 0u);
}

// The first half of a real image file: what an interrupted copy leaves behind.
void WriteTruncatedCopy(const fs::path& from, const fs::path& to) {
  std::ifstream in(from.string(), std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::ofstream(to.string(), std::ios::binary) << bytes.substr(0, bytes.size() / 2);
}

TEST(ImageFolderSource, CorruptImagesAreSkippedCountedAndNamed) {
  TempDir dir("images_corrupt");
  cv::Mat noise(48, 64, CV_8UC3);
  cv::randu(noise, 0, 255);  // so that half a file is really half an image
  for (const char* name : {"1.png", "2.png", "5.jpg", "7.jpg"}) WriteImage(dir / name, noise);
  std::ofstream(dir / "3.png") << "this is not a PNG file";
  WriteTruncatedCopy(dir / "1.png", dir / "4.png");
  WriteImage(dir / "6.png", Bgr(32, 24));  // a different size from the sequence's
  WriteTruncatedCopy(dir / "7.jpg", dir / "8.jpg");
  fs::create_symlink(dir / "gone.png", dir / "9.png");  // dangling: not listed at all

  CapturedWarnings warnings;
  ::testing::internal::CaptureStderr();
  const auto source = OpenSource("images:" + dir.str());
  EXPECT_EQ(source->size(), 8u);
  EXPECT_EQ(Stems(*source), (std::vector<std::string>{"1", "2", "5", "7"}));
  // Nothing but the warnings below: no codec chatter on stderr.
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
  EXPECT_EQ(source->dropped(), 4u);
  const auto lines = warnings.lines();
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_NE(lines[0].find("3.png: not a readable image"), std::string::npos) << lines[0];
  EXPECT_NE(lines[1].find("4.png: truncated PNG"), std::string::npos) << lines[1];
  EXPECT_NE(lines[2].find("6.png: image is 32x24"), std::string::npos) << lines[2];
  EXPECT_NE(lines[3].find("8.jpg: truncated JPEG"), std::string::npos) << lines[3];
  for (const std::string& line : lines) {
    EXPECT_NE(line.find(dir.str()), std::string::npos) << line;  // the whole path
    EXPECT_NE(line.find("frame skipped"), std::string::npos) << line;
  }
}

TEST(ImageFolderSource, OneCorruptFileAmongGoodOnes) {
  TempDir dir("images_one_corrupt");
  for (const char* name : {"1.jpg", "2.jpg", "4.jpg"}) WriteImage(dir / name, Bgr());
  std::ofstream(dir / "3.jpg") << "garbage";
  ImageFolderSource source(dir.str());
  EXPECT_EQ(Stems(source), (std::vector<std::string>{"1", "2", "4"}));
  EXPECT_EQ(source.dropped(), 1u);
}

TEST(ImageFolderSource, RangeRateIntrinsicsAndRewind) {
  const std::string dir = evoloop::testing::SharedDataPath("tum_fr1_desk_loop10");
  EVOLOOP_REQUIRE_SHARED_DATA_OR_SKIP(dir);
  SourceOptions options;
  options.start = 2;
  options.end = 5;
  options.frame_rate_hz = 4.0;
  options.intrinsics = Intrinsics{640, 480, 517.3, 516.5, 318.6, 255.3};
  ImageFolderSource source(dir, options);
  ASSERT_EQ(source.size(), 3u);
  for (int pass = 0; pass < 2; ++pass) {
    SCOPED_TRACE(pass);
    std::vector<std::string> stems;
    std::vector<int64_t> stamps;
    while (auto frame = source.Next()) {
      stems.push_back(Stem(frame->name));
      stamps.push_back(frame->stamp_ns);
      EXPECT_DOUBLE_EQ(frame->intrinsics.fx, 517.3);
    }
    EXPECT_EQ(stems, (std::vector<std::string>{"3", "4", "5"}));
    // Stamps follow the image's place in the folder, not in the range: image 3 is at 3/4 s.
    EXPECT_EQ(stamps, (std::vector<int64_t>{750'000'000, 1'000'000'000, 1'250'000'000}));
    source.Rewind();
  }

  options.start = 9;
  options.end = 0;
  EXPECT_EQ(Stems(*OpenSource("images:" + dir, options)), std::vector<std::string>{"10"});
}

TEST(OpenSource, BadSpecsFoldersAndRangesThrowOneLineNamingThem) {
  TempDir empty("images_empty");
  std::ofstream(empty / "readme.txt") << "no images here\n";
  EXPECT_EQ(OpenError("images:" + empty.str()),
            "images:" + empty.str() + ": no .jpg, .jpeg or .png images");
  const std::string missing = empty.str() + "/missing";
  EXPECT_EQ(OpenError("images:" + missing), "images:" + missing + ": no such folder");
  EXPECT_EQ(OpenError("images:" + (empty / "readme.txt").string()),
            "images:" + (empty / "readme.txt").string() + ": not a folder");
  EXPECT_EQ(OpenError("images:"), "frame source 'images:' names no folder (images:DIR)");
  EXPECT_EQ(OpenError("foo:" + empty.str()),
            "frame source 'foo:" + empty.str() + "': unknown backend 'foo' (known: tum, images)");
  EXPECT_EQ(OpenError(empty.str()),
            "frame source '" + empty.str() + "' is not BACKEND:DIR (tum:DIR or images:DIR)");

  WriteImage(empty / "1.png", Bgr());
  WriteImage(empty / "2.png", Bgr());
  SourceOptions options;
  options.end = 3;
  EXPECT_EQ(OpenError("images:" + empty.str(), options),
            "images:" + empty.str() +
                ": bad frame range start 0 end 3: the dataset has 2 frames, and start must be "
                "below end");
  options.start = 2;
  options.end = 0;
  EXPECT_NE(OpenError("images:" + empty.str(), options).find("start 2 end (the end)"),
            std::string::npos);
  options = SourceOptions{};
  options.frame_rate_hz = 0.0;
  EXPECT_NE(OpenError("images:" + empty.str(), options).find("frame rate"), std::string::npos);
}

}  // namespace
}  // namespace evoloop::camera
