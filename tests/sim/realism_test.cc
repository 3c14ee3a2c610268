// Do the frames look like a real camera's where it matters for loop closure: revisits match,
// other views do not, presets order by texture, turning blurs.
#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "sim/renderer.h"
#include "sim/world.h"

namespace evoloop::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTurnSpeed = 18 * kPi / 180;  // rad/s, the paper's episode
constexpr int kFramesPerTurn = 600;            // 20 s at 30 Hz

cv::Mat Gray(const camera::RgbdFrame& f) {
  const cv::Mat rgb(f.intrinsics.height, f.intrinsics.width, CV_8UC3,
                    const_cast<uint8_t*>(f.rgb.data()));
  cv::Mat gray;
  cv::cvtColor(rgb, gray, cv::COLOR_RGB2GRAY);
  return gray;
}

// Normalised cross-correlation of two grayscale images.
double Ncc(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat fa, fb;
  a.convertTo(fa, CV_64F);
  b.convertTo(fb, CV_64F);
  fa -= cv::mean(fa)[0];
  fb -= cv::mean(fb)[0];
  return fa.dot(fb) / std::sqrt(fa.dot(fa) * fb.dot(fb));
}

// ORB matches that pass the ratio test and land within 3 pixels of where they started:
// what survives geometric checking for two views from the same pose.
int SamePlaceMatches(const cv::Mat& a, const cv::Mat& b) {
  const cv::Ptr<cv::ORB> orb = cv::ORB::create(1000);
  std::vector<cv::KeyPoint> ka, kb;
  cv::Mat da, db;
  orb->detectAndCompute(a, cv::noArray(), ka, da);
  orb->detectAndCompute(b, cv::noArray(), kb, db);
  if (da.empty() || db.empty()) return 0;
  std::vector<std::vector<cv::DMatch>> knn;
  cv::BFMatcher(cv::NORM_HAMMING).knnMatch(da, db, knn, 2);
  int n = 0;
  for (const auto& m : knn) {
    if (m.size() < 2 || m[0].distance > 0.8 * m[1].distance) continue;
    const cv::Point2f d = ka[m[0].queryIdx].pt - kb[m[0].trainIdx].pt;
    n += std::hypot(d.x, d.y) < 3 ? 1 : 0;
  }
  return n;
}

double LaplacianVariance(const cv::Mat& gray) {
  cv::Mat lap;
  cv::Laplacian(gray, lap, CV_64F);
  cv::Scalar mean, stddev;
  cv::meanStdDev(lap, mean, stddev);
  return stddev[0] * stddev[0];
}

// The most textured of eight headings: where a loop closure can happen at all in the lab.
double MostTexturedYaw(const Renderer& r, const RobotPose& start) {
  const cv::Ptr<cv::ORB> orb = cv::ORB::create(1000);
  double best_yaw = start.yaw;
  size_t best = 0;
  for (int i = 0; i < 8; ++i) {
    const double yaw = start.yaw + kPi / 4 * i;
    std::vector<cv::KeyPoint> kp;
    orb->detect(Gray(r.Render({start.x, start.y, yaw}, kTurnSpeed, 0)), kp);
    if (kp.size() > best) best = kp.size(), best_yaw = yaw;
  }
  return best_yaw;
}

TEST(SimRealismTest, FullTurnReturnsToTheFirstViewAndAQuarterTurnDoesNot) {
  const WorldOptions o = WorldPreset("lab");
  for (uint64_t seed : {1, 2, 3}) {
    const Renderer r(World::Build(o, seed));
    const double yaw = MostTexturedYaw(r, {o.start.x, o.start.y, o.start.yaw});
    const cv::Mat first = Gray(r.Render({o.start.x, o.start.y, yaw}, kTurnSpeed, 0));
    // Other noise, another exposure: frame indices a turn and a quarter turn later.
    const cv::Mat again =
        Gray(r.Render({o.start.x, o.start.y, yaw + 2 * kPi}, kTurnSpeed, kFramesPerTurn));
    const cv::Mat quarter =
        Gray(r.Render({o.start.x, o.start.y, yaw + kPi / 2}, kTurnSpeed, kFramesPerTurn / 4));
    const double ncc_again = Ncc(first, again), ncc_quarter = Ncc(first, quarter);
    EXPECT_GT(ncc_again, 0.9) << "seed " << seed;
    // Repeated furniture can keep a quarter turn away fairly similar; features tell.
    EXPECT_LT(ncc_quarter, 0.8) << "seed " << seed;
    const int matches_again = SamePlaceMatches(first, again);
    const int matches_quarter = SamePlaceMatches(first, quarter);
    EXPECT_GT(matches_again, 50) << "seed " << seed;
    EXPECT_LT(matches_quarter, matches_again / 5) << "seed " << seed;
  }
}

struct Keypoints {
  double orb = 0;   // ORB's FAST corners (absolute threshold)
  double gftt = 0;  // GFTT corners (RTAB-Map's defaults) found again in a second frame
};

// GFTT corners of a that b has within 1.5 pixels. GFTT's threshold is relative to the
// strongest corner, so in a plain view it returns noise; only texture gives corners that
// come back with other noise.
int RepeatedCorners(const cv::Mat& a, const cv::Mat& b) {
  const cv::Ptr<cv::GFTTDetector> gftt = cv::GFTTDetector::create(500, 0.001, 7);
  std::vector<cv::KeyPoint> ka, kb;
  gftt->detect(a, ka);
  gftt->detect(b, kb);
  int n = 0;
  for (const cv::KeyPoint& p : ka) {
    for (const cv::KeyPoint& q : kb) {
      if (std::hypot(p.pt.x - q.pt.x, p.pt.y - q.pt.y) < 1.5) {
        ++n;
        break;
      }
    }
  }
  return n;
}

// Keypoints per frame averaged over one turn at the robot's start.
Keypoints KeypointsOverATurn(const std::string& preset, uint64_t seed) {
  const WorldOptions o = WorldPreset(preset);
  const Renderer r(World::Build(o, seed));
  const cv::Ptr<cv::ORB> orb = cv::ORB::create(5000);
  Keypoints k;
  const int views = 12;
  for (int i = 0; i < views; ++i) {
    const RobotPose pose{o.start.x, o.start.y, 2 * kPi * i / views};
    const uint64_t frame = static_cast<uint64_t>(i * kFramesPerTurn / views);
    const cv::Mat gray = Gray(r.Render(pose, kTurnSpeed, frame));
    std::vector<cv::KeyPoint> kp;
    orb->detect(gray, kp);
    k.orb += static_cast<double>(kp.size()) / views;
    const cv::Mat next_turn = Gray(r.Render(pose, kTurnSpeed, frame + kFramesPerTurn));
    k.gftt += static_cast<double>(RepeatedCorners(gray, next_turn)) / views;
  }
  return k;
}

TEST(SimRealismTest, EasyHasTheMostKeypointsHardTheFewest) {
  for (uint64_t seed : {1, 2, 3}) {
    const Keypoints easy = KeypointsOverATurn("easy", seed);
    const Keypoints lab = KeypointsOverATurn("lab", seed);
    const Keypoints hard = KeypointsOverATurn("hard", seed);
    EXPECT_GT(easy.orb, 1.5 * lab.orb) << "seed " << seed;
    EXPECT_GT(lab.orb, 1.2 * hard.orb) << "seed " << seed;
    EXPECT_GT(easy.gftt, lab.gftt) << "seed " << seed;
    EXPECT_GT(lab.gftt, hard.gftt) << "seed " << seed;
  }
}

TEST(SimRealismTest, TurningBlursTheImage) {
  const WorldOptions o = WorldPreset("lab");
  const Renderer r(World::Build(o, 1));
  for (int i = 0; i < 4; ++i) {
    const RobotPose pose{o.start.x, o.start.y, kPi / 2 * i + 0.3};
    const double still = LaplacianVariance(Gray(r.Render(pose, 0.0, 10)));
    const double turning = LaplacianVariance(Gray(r.Render(pose, kTurnSpeed, 10)));
    EXPECT_LT(turning, 0.8 * still) << "view " << i;
  }
}

// Mean grey level of the same view over many frames: the auto exposure at work.
std::pair<double, double> BrightnessRange(const std::string& preset) {
  const WorldOptions o = WorldPreset(preset);
  const Renderer r(World::Build(o, 1));
  double lo = 1e9, hi = 0;
  for (int f = 0; f < 600; f += 25) {
    const double mean = cv::mean(Gray(r.Render({o.start.x, o.start.y, 1.0}, 0.0, f)))[0];
    lo = std::min(lo, mean);
    hi = std::max(hi, mean);
  }
  return {lo, hi};
}

TEST(SimRealismTest, ExposureDriftsInLabAndStaysInEasy) {
  const auto [easy_lo, easy_hi] = BrightnessRange("easy");
  EXPECT_LT(easy_hi / easy_lo, 1.01);
  const auto [lab_lo, lab_hi] = BrightnessRange("lab");
  EXPECT_GT(lab_hi / lab_lo, 1.03);
  EXPECT_LT(lab_hi / lab_lo, 1.15 / 0.85 + 0.02);  // the gain stays within 1 +- 15 %
}

}  // namespace
}  // namespace evoloop::sim
