// The pieces without images: natural order, TUM stamps and lists, association, interpolation.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "camera/natural_order.h"
#include "camera/sequence_geometry.h"
#include "camera/trajectory.h"
#include "camera/tum_files.h"

namespace evoloop::camera {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::vector<std::string> Sorted(std::vector<std::string> names) {
  std::sort(names.begin(), names.end(), NaturalLess);
  return names;
}

TEST(NaturalOrder, DigitRunsCompareAsNumbers) {
  EXPECT_EQ(Sorted({"10.jpg", "2.jpg", "1.png"}),
            (std::vector<std::string>{"1.png", "2.jpg", "10.jpg"}));
  EXPECT_EQ(Sorted({"img10.png", "img9.png", "IMG11.png", "img1.png"}),
            (std::vector<std::string>{"img1.png", "img9.png", "img10.png", "IMG11.png"}));
  EXPECT_EQ(Sorted({"010.jpg", "002.jpg", "001.jpg"}),
            (std::vector<std::string>{"001.jpg", "002.jpg", "010.jpg"}));
  EXPECT_EQ(Sorted({"frame_2_b.png", "frame_2_a.png", "frame_12_a.png"}),
            (std::vector<std::string>{"frame_2_a.png", "frame_2_b.png", "frame_12_a.png"}));
}

TEST(NaturalOrder, IsStrictForEqualValues) {
  EXPECT_TRUE(NaturalLess("007.png", "7.png"));
  EXPECT_FALSE(NaturalLess("7.png", "007.png"));
  EXPECT_FALSE(NaturalLess("7.png", "7.png"));
  EXPECT_TRUE(NaturalLess("1.png", "1.png.bak"));
  // Numbers longer than any integer type still compare by value.
  EXPECT_TRUE(NaturalLess("99999999999999999999999.png", "100000000000000000000000.png"));
}

TEST(TumFiles, StampsParseExactlyToNanoseconds) {
  EXPECT_EQ(ParseStampNs("1305031102.175304"), 1305031102175304000LL);
  EXPECT_EQ(ParseStampNs("1341847980.7900"), 1341847980790000000LL);
  EXPECT_EQ(ParseStampNs("12"), 12000000000LL);
  EXPECT_EQ(ParseStampNs("1.0000000019"), 1000000001LL);  // past the nanosecond: dropped
  EXPECT_FALSE(ParseStampNs("").has_value());
  EXPECT_FALSE(ParseStampNs("-1.5").has_value());
  EXPECT_FALSE(ParseStampNs("12a.5").has_value());
  EXPECT_FALSE(ParseStampNs("1.2.3").has_value());
}

std::vector<StampedFile> Files(const std::vector<double>& seconds) {
  std::vector<StampedFile> files;
  for (double s : seconds) files.push_back(StampedFile{std::llround(s * 1e9), ""});
  return files;
}

TEST(TumFiles, AssociationTakesClosestPairsFirstAndEachDepthOnce) {
  // rgb 1.000 and 1.010 are both nearest to depth 1.004; the closer pair wins, and rgb 1.010
  // takes depth 1.020 instead. rgb 2.000 has nothing within 0.02 s; depth 1.5 stays unused.
  const auto rgb = Files({1.000, 1.010, 2.000, 3.000});
  const auto depth = Files({1.004, 1.020, 1.5, 3.0199});
  const auto matches = Associate(rgb, depth, 20'000'000);
  ASSERT_EQ(matches.size(), 3u);
  EXPECT_EQ(matches[0].rgb, 0u);
  EXPECT_EQ(matches[0].depth, 0u);
  EXPECT_EQ(matches[1].rgb, 1u);
  EXPECT_EQ(matches[1].depth, 1u);
  EXPECT_EQ(matches[2].rgb, 3u);
  EXPECT_EQ(matches[2].depth, 3u);
}

TEST(TumFiles, AssociationLimitIsStrictAsInAssociatePy) {
  const auto matches = Associate(Files({1.0}), Files({1.02}), 20'000'000);
  EXPECT_TRUE(matches.empty());
}

TEST(TumFiles, IntrinsicsFollowTheFolderName) {
  std::string which;
  EXPECT_DOUBLE_EQ(TumIntrinsicsForFolder("rgbd_dataset_freiburg1_desk", &which).fx, 517.3);
  EXPECT_EQ(which, "freiburg1");
  EXPECT_DOUBLE_EQ(TumIntrinsicsForFolder("FR2_xyz", &which).fx, 520.9);
  EXPECT_DOUBLE_EQ(TumIntrinsicsForFolder("tum_fr3_office_17", &which).fy, 539.2);
  const Intrinsics other = TumIntrinsicsForFolder("my_recording", &which);
  EXPECT_EQ(which, "ROS default");
  EXPECT_DOUBLE_EQ(other.fx, 525.0);
  EXPECT_DOUBLE_EQ(other.cy, 239.5);
  EXPECT_EQ(other.width, 0);
}

TEST(Trajectory, InterpolatesInsideItsSpanOnly) {
  const double h = std::sqrt(0.5);
  // A quarter turn about z between two samples one second apart, moving 2 m along x.
  Trajectory trajectory({StampedPose{1'000'000'000, Pose3{0, 0, 0, 0, 0, 0, 1}},
                         StampedPose{2'000'000'000, Pose3{2, 0, 0, 0, 0, h, h}}});
  EXPECT_FALSE(trajectory.At(999'999'999).has_value());
  EXPECT_FALSE(trajectory.At(2'000'000'001).has_value());
  const auto mid = trajectory.At(1'500'000'000);
  ASSERT_TRUE(mid.has_value());
  EXPECT_DOUBLE_EQ(mid->x, 1.0);
  // Slerp halfway: an eighth turn, sin/cos of pi/8 (a plain lerp would give the same here;
  // the quarter point below would not).
  EXPECT_NEAR(mid->qz, std::sin(kPi / 8), 1e-12);
  EXPECT_NEAR(mid->qw, std::cos(kPi / 8), 1e-12);
  const auto quarter = trajectory.At(1'250'000'000);
  ASSERT_TRUE(quarter.has_value());
  EXPECT_NEAR(quarter->qz, std::sin(kPi / 16), 1e-12);
  EXPECT_NEAR(quarter->qw, std::cos(kPi / 16), 1e-12);
  const auto end = trajectory.At(2'000'000'000);
  ASSERT_TRUE(end.has_value());
  EXPECT_DOUBLE_EQ(end->x, 2.0);
}

TEST(Trajectory, TakesTheShortArcAndNormalises) {
  // The same rotation written with opposite signs: the result must stay that rotation.
  const Pose3 a{0, 0, 0, 0, 0, 0, 1.0001};
  const Pose3 b{0, 0, 0, 0, 0, 0, -1};
  const Pose3 r = Interpolate(a, b, 0.5);
  EXPECT_NEAR(std::abs(r.qw), 1.0, 1e-12);
  EXPECT_NEAR(r.qz, 0.0, 1e-12);
}

TEST(SequenceGeometry, FirstImageFixesTheSize) {
  SequenceGeometry geometry(std::nullopt);
  std::string problem;
  const auto first = geometry.Fit(512, 384, &problem);
  ASSERT_TRUE(first.has_value());
  EXPECT_EQ(first->width, 512);
  EXPECT_DOUBLE_EQ(first->fx, 512.0);  // 2 atan(0.5) = 53.1 deg horizontal field of view
  EXPECT_DOUBLE_EQ(first->fy, 512.0);
  EXPECT_DOUBLE_EQ(first->cx, 255.5);
  EXPECT_DOUBLE_EQ(first->cy, 191.5);
  EXPECT_FALSE(geometry.Fit(640, 480, &problem).has_value());
  EXPECT_NE(problem.find("640x480"), std::string::npos) << problem;
  EXPECT_TRUE(geometry.Fit(512, 384, &problem).has_value());
}

TEST(SequenceGeometry, GivenIntrinsicsKeepTheirFocalLengths) {
  SequenceGeometry geometry(Intrinsics{0, 0, 500.0, 501.0, 300.0, 200.0});
  std::string problem;
  const auto fitted = geometry.Fit(640, 480, &problem);
  ASSERT_TRUE(fitted.has_value());
  EXPECT_EQ(fitted->height, 480);
  EXPECT_DOUBLE_EQ(fitted->fy, 501.0);
}

}  // namespace
}  // namespace evoloop::camera
