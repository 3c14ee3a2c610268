// TumSource on real TUM RGB-D frames (../shared/data) and on temporary copies with bad input.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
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
#include "camera/tum_source.h"
#include "tests/support/shared_data.h"
#include "tests/support/test_files.h"

namespace evoloop::camera {
namespace {

namespace fs = std::filesystem;

using evoloop::testing::CapturedWarnings;
using evoloop::testing::TempDir;

void WriteText(const fs::path& path, const std::string& text) { std::ofstream(path) << text; }

const char kPairRgbList[] =
    "# color images\n# timestamp filename\n1305031453.359684 1.png\n1305031454.359684 2.png\n";
const char kPairDepthList[] =
    "# depth maps\n1305031453.374112 1_depth.png\n1305031454.370000 2_depth.png\n";

// A copy of tum_fr1_desk_pair with the rgb.txt and depth.txt it lacks. The folder name keeps
// "fr1", which selects freiburg1's intrinsics.
class Fr1PairCopy {
 public:
  Fr1PairCopy() : dir_("tum_fr1_desk_pair_copy") {
    const std::string source = evoloop::testing::SharedDataPath("tum_fr1_desk_pair");
    for (const char* file : {"1.png", "2.png", "1_depth.png", "2_depth.png"}) {
      fs::copy_file(fs::path(source) / file, dir_ / file);
    }
    WriteText(dir_ / "rgb.txt", kPairRgbList);
    WriteText(dir_ / "depth.txt", kPairDepthList);
  }
  const TempDir& dir() const { return dir_; }

 private:
  TempDir dir_;
};

#define REQUIRE_PAIR() \
  EVOLOOP_REQUIRE_SHARED_DATA_OR_SKIP(evoloop::testing::SharedDataPath("tum_fr1_desk_pair"))
#define REQUIRE_OFFICE() \
  EVOLOOP_REQUIRE_SHARED_DATA_OR_SKIP(evoloop::testing::SharedDataPath("tum_fr3_office_17"))

TEST(TumSource, Fr1PairDeliversMillimetresRgbOrderAndFr1Intrinsics) {
  REQUIRE_PAIR();
  Fr1PairCopy copy;
  const auto source = OpenSource("tum:" + copy.dir().str());
  EXPECT_EQ(source->size(), 2u);
  EXPECT_TRUE(source->has_depth());
  EXPECT_FALSE(source->has_ground_truth());

  for (const std::string stem : {"1", "2"}) {
    SCOPED_TRACE(stem);
    const auto frame = source->Next();
    ASSERT_TRUE(frame.has_value());
    EXPECT_EQ(frame->name, stem + ".png");
    EXPECT_EQ(frame->stamp_ns, stem == "1" ? 1305031453359684000LL : 1305031454359684000LL);
    EXPECT_FALSE(frame->ground_truth.has_value());
    const Intrinsics& k = frame->intrinsics;
    EXPECT_EQ(k.width, 640);
    EXPECT_EQ(k.height, 480);
    EXPECT_DOUBLE_EQ(k.fx, 517.3);
    EXPECT_DOUBLE_EQ(k.fy, 516.5);
    EXPECT_DOUBLE_EQ(k.cx, 318.6);
    EXPECT_DOUBLE_EQ(k.cy, 255.3);

    // Depth: the raw 16-bit PNG at 5000 units per metre has 5 units per millimetre; OpenCV's
    // raw / 5 rounds to the nearest millimetre, as the source must.
    const cv::Mat raw =
        cv::imread((copy.dir() / (stem + "_depth.png")).string(), cv::IMREAD_UNCHANGED);
    ASSERT_EQ(raw.type(), CV_16UC1);
    ASSERT_EQ(frame->depth.size(), raw.total());
    const cv::Mat expected = raw / 5;
    EXPECT_TRUE(std::equal(frame->depth.begin(), frame->depth.end(), expected.ptr<uint16_t>()));
    int readings = 0, holes = 0, off_grid = 0;
    for (int r = 0; r < raw.rows; r += 7) {
      for (int c = 0; c < raw.cols; c += 5) {
        const int units = raw.at<uint16_t>(r, c);
        ASSERT_EQ(frame->depth[r * raw.cols + c], (units + 2) / 5) << "at " << r << "," << c;
        readings += units != 0;
        holes += units == 0;
        off_grid += units % 5 != 0;
      }
    }
    EXPECT_GT(readings, 1000);  // real readings, not just holes
    EXPECT_GT(holes, 0);        // and holes stay 0
    EXPECT_GT(off_grid, 0);     // TUM depth is finer than 1 mm: rounding matters here

    // Colour: RGB order, byte for byte what OpenCV reads (BGR) converted.
    const cv::Mat bgr = cv::imread((copy.dir() / (stem + ".png")).string(), cv::IMREAD_COLOR);
    cv::Mat rgb;
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
    ASSERT_EQ(frame->rgb.size(), rgb.total() * 3);
    EXPECT_TRUE(std::equal(frame->rgb.begin(), frame->rgb.end(), rgb.data));
    EXPECT_FALSE(std::equal(frame->rgb.begin(), frame->rgb.end(), bgr.data));
  }
  EXPECT_FALSE(source->Next().has_value());
  EXPECT_EQ(source->dropped(), 0u);
}

TEST(TumSource, Fr3OfficeIsMonocularWithInterpolatedGroundTruth) {
  REQUIRE_OFFICE();
  TumSource source(evoloop::testing::SharedDataPath("tum_fr3_office_17"));
  EXPECT_EQ(source.size(), 17u);
  EXPECT_FALSE(source.has_depth());
  EXPECT_TRUE(source.has_ground_truth());

  std::vector<RgbdFrame> frames;
  while (auto frame = source.Next()) frames.push_back(std::move(*frame));
  ASSERT_EQ(frames.size(), 17u);
  EXPECT_EQ(source.dropped(), 0u);
  for (const RgbdFrame& frame : frames) {
    EXPECT_FALSE(frame.has_depth());
    EXPECT_EQ(frame.rgb.size(), 640u * 480u * 3u);
    EXPECT_DOUBLE_EQ(frame.intrinsics.fx, 535.4);
    EXPECT_DOUBLE_EQ(frame.intrinsics.cy, 247.6);
  }
  EXPECT_EQ(frames[0].name, "rgb/1341847980.722988.png");
  EXPECT_EQ(frames[0].stamp_ns, 1341847980722988000LL);
  // The ground truth starts at 1341847980.7900, after the first image: no pose, no guess.
  EXPECT_FALSE(frames[0].ground_truth.has_value());
  for (size_t i = 1; i < frames.size(); ++i) {
    EXPECT_TRUE(frames[i].ground_truth.has_value()) << i;
  }

  // Frame 1 (1341847981.726650) lies between groundtruth.txt lines 97 and 98:
  //   1341847981.7206 -0.5965 2.7160 1.7361 0.0134 0.8590 -0.5113 -0.0235
  //   1341847981.7300 -0.5947 2.7165 1.7357 0.0137 0.8591 -0.5110 -0.0232
  const double t = (0.726650 - 0.7206) / (0.7300 - 0.7206);
  const auto lerp = [t](double a, double b) { return a + t * (b - a); };
  const Pose3& gt = *frames[1].ground_truth;
  EXPECT_NEAR(gt.x, lerp(-0.5965, -0.5947), 1e-9);
  EXPECT_NEAR(gt.y, lerp(2.7160, 2.7165), 1e-9);
  EXPECT_NEAR(gt.z, lerp(1.7361, 1.7357), 1e-9);
  // Over 9 ms the rotation barely moves: slerp equals the normalised lerp to well below 1e-9.
  double q[4] = {lerp(0.0134, 0.0137), lerp(0.8590, 0.8591), lerp(-0.5113, -0.5110),
                 lerp(-0.0235, -0.0232)};
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  EXPECT_NEAR(gt.qx, q[0] / n, 1e-6);
  EXPECT_NEAR(gt.qy, q[1] / n, 1e-6);
  EXPECT_NEAR(gt.qz, q[2] / n, 1e-6);
  EXPECT_NEAR(gt.qw, q[3] / n, 1e-6);
  EXPECT_NEAR(gt.qx * gt.qx + gt.qy * gt.qy + gt.qz * gt.qz + gt.qw * gt.qw, 1.0, 1e-12);
}

TEST(TumSource, RangeSelectsFramesAndRewindRepeatsThem) {
  REQUIRE_OFFICE();
  SourceOptions options;
  options.start = 5;
  options.end = 8;
  const auto source =
      OpenSource("tum:" + evoloop::testing::SharedDataPath("tum_fr3_office_17"), options);
  ASSERT_EQ(source->size(), 3u);
  const std::vector<std::string> expected = {
      "rgb/1341847985.746954.png", "rgb/1341847986.762616.png", "rgb/1341847987.758741.png"};
  for (int pass = 0; pass < 2; ++pass) {
    SCOPED_TRACE(pass);
    std::vector<std::string> names;
    std::vector<uint8_t> first_rgb;
    while (auto frame = source->Next()) {
      if (names.empty()) first_rgb = frame->rgb;
      names.push_back(frame->name);
    }
    EXPECT_EQ(names, expected);
    EXPECT_FALSE(first_rgb.empty());
    source->Rewind();
  }
}

TEST(TumSource, GivenIntrinsicsWinAndOtherFoldersGetTheRosDefault) {
  REQUIRE_PAIR();
  Fr1PairCopy copy;
  SourceOptions options;
  options.intrinsics = Intrinsics{0, 0, 600.0, 601.0, 320.0, 240.0};
  TumSource given(copy.dir().str(), options);
  const auto frame = given.Next();
  ASSERT_TRUE(frame.has_value());
  EXPECT_DOUBLE_EQ(frame->intrinsics.fy, 601.0);
  EXPECT_EQ(frame->intrinsics.width, 640);

  TempDir plain("tum_desk_copy");
  for (const char* file : {"1.png", "2.png", "1_depth.png", "2_depth.png", "rgb.txt"}) {
    fs::copy_file(copy.dir() / file, plain / file);
  }
  TumSource monocular(plain.str());  // no depth.txt: monocular
  EXPECT_FALSE(monocular.has_depth());
  const auto plain_frame = monocular.Next();
  ASSERT_TRUE(plain_frame.has_value());
  EXPECT_FALSE(plain_frame->has_depth());
  EXPECT_DOUBLE_EQ(plain_frame->intrinsics.fx, 525.0);
  EXPECT_DOUBLE_EQ(plain_frame->intrinsics.cx, 319.5);
}

TEST(TumSource, WrongSizeDepthIsSkippedCountedAndNamed) {
  REQUIRE_PAIR();
  Fr1PairCopy copy;
  cv::imwrite((copy.dir() / "1_depth.png").string(), cv::Mat(240, 320, CV_16UC1, cv::Scalar(5000)));
  CapturedWarnings warnings;
  const auto source = OpenSource("tum:" + copy.dir().str());
  const auto frame = source->Next();
  ASSERT_TRUE(frame.has_value());
  EXPECT_EQ(frame->name, "2.png");
  EXPECT_FALSE(source->Next().has_value());
  EXPECT_EQ(source->dropped(), 1u);
  const auto lines = warnings.lines();
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_NE(lines[0].find("1_depth.png"), std::string::npos) << lines[0];
  EXPECT_NE(lines[0].find("320x240"), std::string::npos) << lines[0];

  // After a rewind the bad frame is skipped again, without a second warning or count.
  source->Rewind();
  ASSERT_TRUE(source->Next().has_value());
  EXPECT_EQ(source->dropped(), 1u);
  EXPECT_EQ(warnings.lines().size(), 1u);
}

TEST(TumSource, EightBitDepthAndMissingFilesAreSkipped) {
  REQUIRE_PAIR();
  Fr1PairCopy copy;
  cv::imwrite((copy.dir() / "2_depth.png").string(), cv::Mat(480, 640, CV_8UC1, cv::Scalar(9)));
  WriteText(copy.dir() / "rgb.txt", std::string(kPairRgbList) + "1305031455.359684 3.png\n");
  WriteText(copy.dir() / "depth.txt",
            std::string(kPairDepthList) + "1305031455.360000 3_depth.png\n");
  CapturedWarnings warnings;
  TumSource source(copy.dir().str());
  EXPECT_EQ(source.size(), 3u);
  std::vector<std::string> names;
  while (auto frame = source.Next()) names.push_back(frame->name);
  EXPECT_EQ(names, std::vector<std::string>{"1.png"});
  EXPECT_EQ(source.dropped(), 2u);
  const auto lines = warnings.lines();
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_NE(lines[0].find("2_depth.png: depth must be 16-bit"), std::string::npos) << lines[0];
  EXPECT_NE(lines[1].find("3.png: cannot open"), std::string::npos) << lines[1];
}

std::string OpenError(const std::string& spec, const SourceOptions& options = {}) {
  try {
    OpenSource(spec, options);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(TumSource, BadFoldersAndRangesThrowOneLine) {
  TempDir empty("tum_empty");
  EXPECT_EQ(OpenError("tum:" + empty.str()), "tum:" + empty.str() + ": no rgb.txt in the folder");
  WriteText(empty / "rgb.txt", "# nothing yet\n");
  EXPECT_EQ(OpenError("tum:" + empty.str()), "tum:" + empty.str() + ": rgb.txt lists no images");
  const std::string missing = empty.str() + "/not_here";
  EXPECT_EQ(OpenError("tum:" + missing), "tum:" + missing + ": no such folder");

  WriteText(empty / "rgb.txt", "1.0 a.png\n2.0 b.png\n");
  WriteText(empty / "depth.txt", "5.0 a_depth.png\n");
  EXPECT_EQ(OpenError("tum:" + empty.str()),
            "tum:" + empty.str() + ": no rgb image has a depth image within 0.02 s");

  fs::remove(empty / "depth.txt");
  SourceOptions options;
  options.end = 3;
  const std::string message = OpenError("tum:" + empty.str(), options);
  EXPECT_NE(message.find("bad frame range"), std::string::npos) << message;
  EXPECT_NE(message.find("2 frames"), std::string::npos) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos);
  options.start = 2;
  options.end = 2;
  EXPECT_NE(OpenError("tum:" + empty.str(), options).find("bad frame range"), std::string::npos);
  options.start = 1;
  options.end = 0;  // to the end: one frame
  EXPECT_EQ(OpenSource("tum:" + empty.str(), options)->size(), 1u);
}

}  // namespace
}  // namespace evoloop::camera
