// Geometric verification of loop-closure hypotheses on real frames (../shared/data): PnP on the
// two TUM fr1 desk frames, rejection of unrelated images, and the fundamental-matrix check of
// appearance-only mode on the corridor images.
#include "slam/verification.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "slam/correspondences.h"
#include "slam/features.h"
#include "tests/slam/vision_test_frames.h"
#include "tests/support/shared_data.h"

namespace evoloop::slam {
namespace {

using vision_test::CorridorDir;
using vision_test::FolderFrames;
using vision_test::TumDeskFrame;
using vision_test::TumLoopDir;
using vision_test::TumPairDir;

VerificationOptions Fundamental() {
  VerificationOptions options;
  options.estimation = Estimation::kFundamental;
  return options;
}

double RotationDegrees(const Eigen::Isometry3d& t) {
  return Eigen::AngleAxisd(t.linear()).angle() * 180.0 / M_PI;
}

TEST(Verification, TumDeskPairRegistersWithASmallMotion) {
  EVOLOOP_REQUIRE_SHARED_DATA_OR_SKIP(TumPairDir());
  const FrameFeatures old_frame = ExtractFeatures(TumDeskFrame(1));
  const FrameFeatures new_frame = ExtractFeatures(TumDeskFrame(2));
  const VerificationResult r = VerifyLoopClosure(old_frame, new_frame);
  ASSERT_TRUE(r.accepted) << r.reason;
  EXPECT_TRUE(r.reason.empty());
  // Measured: 194 inliers of 408 matches (second pass), 0.156 m, 4.27 deg.
  EXPECT_GE(r.inliers, 150);
  EXPECT_GE(r.matches, 300);
  const double moved = r.transform.translation().norm();
  EXPECT_GT(moved, 0.05);
  EXPECT_LT(moved, 0.2);
  EXPECT_LT(RotationDegrees(r.transform), 10.0);
  // The camera moved along +x of the first camera (slambook2 ch7 finds t = (-0.127, -0.008,
  // 0.061) for the opposite direction).
  EXPECT_GT(r.transform.translation().x(), 0.1);
  EXPECT_GT(r.linear_variance, 0.0);
  EXPECT_LT(r.linear_variance, 0.01);
  EXPECT_LT(r.angular_variance, 0.001);
}

TEST(Verification, TransformMapsNewCameraPointsIntoTheOldCamera) {
  EVOLOOP_REQUIRE_SHARED_DATA_OR_SKIP(TumPairDir());
  const FrameFeatures old_frame = ExtractFeatures(TumDeskFrame(1));
  const FrameFeatures new_frame = ExtractFeatures(TumDeskFrame(2));
  const VerificationResult r = VerifyLoopClosure(old_frame, new_frame);
  ASSERT_TRUE(r.accepted) << r.reason;
  // x_old = transform * x_new for matched features with depth on both sides.
  const Correspondences c = MatchGlobally(old_frame.descriptors, new_frame.descriptors, 0.8f);
  std::vector<double> errors, errors_inverse;
  for (const Correspondence& m : c.pairs) {
    const Point3& a = old_frame.points[m.old_index];
    const Point3& b = new_frame.points[m.new_index];
    if (!a.valid() || !b.valid()) continue;
    const Eigen::Vector3d pa(a.x, a.y, a.z), pb(b.x, b.y, b.z);
    errors.push_back((pa - r.transform * pb).norm());
    errors_inverse.push_back((pa - r.transform.inverse() * pb).norm());
  }
  ASSERT_GT(errors.size(), 100u);
  std::nth_element(errors.begin(), errors.begin() + errors.size() / 2, errors.end());
  std::nth_element(errors_inverse.begin(), errors_inverse.begin() + errors_inverse.size() / 2,
                   errors_inverse.end());
  EXPECT_LT(errors[errors.size() / 2], 0.03);
  EXPECT_GT(errors_inverse[errors_inverse.size() / 2], 0.1);
}

TEST(Verification, SecondPassWithTheGuessFindsMoreInliers) {
  EVOLOOP_REQUIRE_SHARED_DATA_OR_SKIP(TumPairDir());
  const FrameFeatures old_frame = ExtractFeatures(TumDeskFrame(1));
  const FrameFeatures new_frame = ExtractFeatures(TumDeskFrame(2));
  VerificationOptions once;
  once.repeat_once = false;  // Reg/RepeatOnce off: global matching only
  const VerificationResult first = VerifyLoopClosure(old_frame, new_frame, once);
  const VerificationResult both = VerifyLoopClosure(old_frame, new_frame);
  ASSERT_TRUE(first.accepted) << first.reason;
  ASSERT_TRUE(both.accepted) << both.reason;
  EXPECT_GT(both.inliers, first.inliers);  // measured 194 vs 149
  EXPECT_GT(both.matches, first.matches);  // measured 408 vs 285
  EXPECT_LT((both.transform.translation() - first.transform.translation()).norm(), 0.02);
}

TEST(Verification, SameInputGivesTheSameResult) {
  EVOLOOP_REQUIRE_SHARED_DATA_OR_SKIP(TumPairDir());
  const FrameFeatures old_frame = ExtractFeatures(TumDeskFrame(1));
  const FrameFeatures new_frame = ExtractFeatures(TumDeskFrame(2));
  for (const VerificationOptions& options : {VerificationOptions{}, Fundamental()}) {
    const VerificationResult a = VerifyLoopClosure(old_frame, new_frame, options);
    const VerificationResult b = VerifyLoopClosure(old_frame, new_frame, options);
    EXPECT_EQ(a.accepted, b.accepted);
    EXPECT_EQ(a.inliers, b.inliers);
    EXPECT_EQ(a.matches, b.matches);
    EXPECT_TRUE(a.transform.isApprox(b.transform, 0.0));
    EXPECT_EQ(a.fundamental, b.fundamental);
    EXPECT_EQ(a.linear_variance, b.linear_variance);
  }
}

TEST(Verification, UnrelatedImagesAreRejectedWithAReason) {
  EVOLOOP_REQUIRE_SHARED_DATA_OR_SKIP(TumPairDir());
  EVOLOOP_REQUIRE_SHARED_DATA_OR_SKIP(CorridorDir());
  const FrameFeatures desk = ExtractFeatures(TumDeskFrame(1));
  const FrameFeatures corridor = ExtractFeatures(FolderFrames(CorridorDir())[0]);
  // The desk has depth: PnP runs on the few matches and finds no consistent pose.
  const VerificationResult r = VerifyLoopClosure(desk, corridor);
  EXPECT_FALSE(r.accepted);
  EXPECT_LT(r.inliers, 20);
  EXPECT_EQ(r.reason, "Not enough inliers " + std::to_string(r.inliers) +
                          "/20 (matches=" + std::to_string(r.matches) + ")");
  EXPECT_TRUE(r.transform.isApprox(Eigen::Isometry3d::Identity()));
  // The corridor image has no depth: no 3D point to match.
  const VerificationResult back = VerifyLoopClosure(corridor, desk);
  EXPECT_FALSE(back.accepted);
  EXPECT_EQ(back.reason, "Not enough inliers 0/20 (matches=0)");
  // Nothing to match at all.
  const VerificationResult empty = VerifyLoopClosure(FrameFeatures{}, desk);
  EXPECT_EQ(empty.reason, "Not enough features in images (old=0, new=" +
                              std::to_string(desk.size()) + ", min=20)");
}

TEST(Verification, FundamentalMatrixAcceptsConsecutiveCorridorImages) {
  EVOLOOP_REQUIRE_SHARED_DATA_OR_SKIP(CorridorDir());
  const std::vector<camera::RgbdFrame> frames = FolderFrames(CorridorDir());
  ASSERT_EQ(frames.size(), 84u);
  // Measured inliers/matches: 1-2 39/81, 21-22 26/47, 41-42 35/75, 61-62 30/54.
  for (int i : {0, 20, 40, 60}) {
    const VerificationResult r = VerifyLoopClosure(ExtractFeatures(frames[i]),
                                                   ExtractFeatures(frames[i + 1]), Fundamental());
    EXPECT_TRUE(r.accepted) << (i + 1) << ": " << r.reason;
    EXPECT_GE(r.inliers, 20) << (i + 1);
    EXPECT_FALSE(r.fundamental.isZero()) << (i + 1);
    EXPECT_TRUE(r.transform.isApprox(Eigen::Isometry3d::Identity()));
  }
}

TEST(Verification, FundamentalMatrixRejectsUnrelatedImages) {
  EVOLOOP_REQUIRE_SHARED_DATA_OR_SKIP(TumPairDir());
  EVOLOOP_REQUIRE_SHARED_DATA_OR_SKIP(CorridorDir());
  const std::vector<camera::RgbdFrame> frames = FolderFrames(CorridorDir());
  const FrameFeatures desk = ExtractFeatures(TumDeskFrame(1));
  const FrameFeatures corridor = ExtractFeatures(frames[0]);
  for (const auto& [a, b] : {std::make_pair(&desk, &corridor), std::make_pair(&corridor, &desk)}) {
    const VerificationResult r = VerifyLoopClosure(*a, *b, Fundamental());
    EXPECT_FALSE(r.accepted);
    EXPECT_LT(r.inliers, 20);  // measured 10 of 33 matches
    EXPECT_TRUE(r.fundamental.isZero());
    EXPECT_EQ(r.reason.rfind("Not enough inliers ", 0), 0u) << r.reason;
  }
  // Images 6 and 51 are different stretches of the corridor (samples_GT.bmp: no loop).
  const VerificationResult far =
      VerifyLoopClosure(ExtractFeatures(frames[5]), ExtractFeatures(frames[50]), Fundamental());
  EXPECT_FALSE(far.accepted) << far.inliers;
}

TEST(Verification, FundamentalMatrixFindsTheTumDeskLoop) {
  EVOLOOP_REQUIRE_SHARED_DATA_OR_SKIP(TumLoopDir());
  const std::vector<camera::RgbdFrame> frames = FolderFrames(TumLoopDir());
  ASSERT_EQ(frames.size(), 10u);
  // Frames 1 and 10 show the same place (shared data README); measured 109 inliers.
  const VerificationResult r =
      VerifyLoopClosure(ExtractFeatures(frames[0]), ExtractFeatures(frames[9]), Fundamental());
  EXPECT_TRUE(r.accepted) << r.reason;
  EXPECT_GE(r.inliers, 60);
}

TEST(Verification, InconsistentFeaturesThrow) {
  FrameFeatures broken;
  broken.keypoints.resize(3);
  broken.descriptors.resize(2);
  broken.points.resize(3);
  EXPECT_THROW(VerifyLoopClosure(broken, FrameFeatures{}), std::invalid_argument);
  EXPECT_THROW(VerifyLoopClosure(FrameFeatures{}, broken), std::invalid_argument);
}

}  // namespace
}  // namespace evoloop::slam
