#include "slam/pnp_ransac.h"

#include <algorithm>
#include <cfloat>
#include <cmath>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

namespace evoloop::slam {
namespace {

constexpr int kModelPoints = 6;  // EPnP samples in the OpenCV 3 copy
constexpr double kConfidence = 0.99;

// OpenCV's RANSACUpdateNumIters.
int UpdateIterations(double confidence, double outlier_ratio, int model_points, int max_iters) {
  const double num = std::log(std::max(1.0 - confidence, DBL_MIN));
  const double denom_base = 1.0 - std::pow(1.0 - outlier_ratio, model_points);
  if (denom_base < DBL_MIN) return 0;
  const double denom = std::log(denom_base);
  return denom >= 0 || -num >= max_iters * (-denom) ? max_iters : cvRound(num / denom);
}

// Pixel distances between the observations and the projections of the object points.
std::vector<float> Errors(const std::vector<cv::Point3f>& object,
                          const std::vector<cv::Point2f>& image, const cv::Mat& k,
                          const cv::Mat& rvec, const cv::Mat& tvec) {
  std::vector<cv::Point2f> projected;
  cv::projectPoints(object, rvec, tvec, k, cv::noArray(), projected);
  std::vector<float> errors(object.size());
  for (size_t i = 0; i < object.size(); ++i) {
    errors[i] = static_cast<float>(cv::norm(image[i] - projected[i]));
  }
  return errors;
}

// RANSACPointSetRegistrator::run with PnPRansacCallback, as RTAB-Map's copy has them.
bool Ransac(const std::vector<cv::Point3f>& object, const std::vector<cv::Point2f>& image,
            const cv::Mat& k, const PnpRansacOptions& options, cv::Mat* best_rvec,
            cv::Mat* best_tvec, std::vector<int>* inliers) {
  const int count = static_cast<int>(object.size());
  if (count < kModelPoints) return false;
  if (count == kModelPoints) {  // the registrator's shortcut: one model, every point an inlier
    if (!cv::solvePnP(object, image, k, cv::noArray(), *best_rvec, *best_tvec, false,
                      cv::SOLVEPNP_EPNP)) {
      return false;
    }
    inliers->resize(count);
    for (int i = 0; i < count; ++i) (*inliers)[i] = i;
    return true;
  }
  const float threshold =
      static_cast<float>(options.reprojection_error * options.reprojection_error);
  cv::RNG rng(static_cast<uint64_t>(-1));
  int max_good = 0;
  int iterations = std::max(options.iterations, 1);
  std::vector<cv::Point3f> sample_object(kModelPoints);
  std::vector<cv::Point2f> sample_image(kModelPoints);
  int idx[kModelPoints];
  for (int iter = 0; iter < iterations; ++iter) {
    for (int i = 0; i < kModelPoints; ++i) {  // distinct indices, drawn in order
      for (;;) {
        idx[i] = rng.uniform(0, count);
        int j = 0;
        while (j < i && idx[j] != idx[i]) ++j;
        if (j == i) break;
      }
    }
    for (int i = 0; i < kModelPoints; ++i) {
      sample_object[i] = object[idx[i]];
      sample_image[i] = image[idx[i]];
    }
    cv::Mat rvec, tvec;
    if (!cv::solvePnP(sample_object, sample_image, k, cv::noArray(), rvec, tvec, false,
                      cv::SOLVEPNP_EPNP)) {
      continue;
    }
    const std::vector<float> errors = Errors(object, image, k, rvec, tvec);
    const int good = static_cast<int>(
        std::count_if(errors.begin(), errors.end(), [&](float e) { return e <= threshold; }));
    if (good > std::max(max_good, kModelPoints - 1)) {
      max_good = good;
      *best_rvec = rvec;
      *best_tvec = tvec;
      inliers->clear();
      for (int i = 0; i < count; ++i) {
        if (errors[i] <= threshold) inliers->push_back(i);
      }
      iterations =
          UpdateIterations(kConfidence, double(count - good) / count, kModelPoints, iterations);
    }
  }
  return max_good > 0;
}

// util3d::solvePnPRansac's refinement (PCL's refineModel): iterative PnP on the inliers, then
// the inliers within min(threshold, 3 sigma) of the refined model, until they stop changing.
void Refine(const std::vector<cv::Point3f>& object, const std::vector<cv::Point2f>& image,
            const cv::Mat& k, const PnpRansacOptions& options, cv::Mat* rvec, cv::Mat* tvec,
            std::vector<int>* inliers) {
  const float threshold = static_cast<float>(options.reprojection_error);
  const int min_inliers = std::max(4, options.min_inliers);
  float error_threshold = threshold;
  std::vector<int> previous = *inliers;
  std::vector<int> latest;
  for (int iteration = 0; iteration < options.refine_iterations; ++iteration) {
    std::vector<cv::Point3f> o;
    std::vector<cv::Point2f> p;
    for (int i : previous) o.push_back(object[i]), p.push_back(image[i]);
    cv::solvePnP(o, p, k, cv::noArray(), *rvec, *tvec, /*useExtrinsicGuess=*/true,
                 cv::SOLVEPNP_ITERATIVE);
    const std::vector<float> errors = Errors(object, image, k, *rvec, *tvec);
    latest.clear();
    std::vector<float> kept;
    for (size_t i = 0; i < errors.size(); ++i) {
      if (errors[i] <= error_threshold)
        latest.push_back(static_cast<int>(i)), kept.push_back(errors[i]);
    }
    *inliers = latest;
    if (static_cast<int>(latest.size()) < min_inliers || latest == previous) break;
    double mean = 0.0;
    for (float e : kept) mean += e;
    mean /= kept.size();
    double variance = 0.0;
    for (float e : kept) variance += (e - mean) * (e - mean);
    variance = kept.size() > 1 ? variance / (kept.size() - 1) : 0.0;  // uVariance: n - 1
    error_threshold = std::min(threshold, 3.0f * static_cast<float>(std::sqrt(variance)));
    previous.swap(latest);
  }
}

}  // namespace

PnpRansacResult SolvePnpRansac(const std::vector<Eigen::Vector3f>& object,
                               const std::vector<Eigen::Vector2f>& image,
                               const camera::Intrinsics& camera, const PnpRansacOptions& options) {
  PnpRansacResult result;
  std::vector<cv::Point3f> o;
  std::vector<cv::Point2f> p;
  for (size_t i = 0; i < object.size() && i < image.size(); ++i) {
    o.emplace_back(object[i].x(), object[i].y(), object[i].z());
    p.emplace_back(image[i].x(), image[i].y());
  }
  const cv::Mat k =
      (cv::Mat_<double>(3, 3) << camera.fx, 0.0, camera.cx, 0.0, camera.fy, camera.cy, 0, 0, 1);
  cv::Mat rvec, tvec;
  if (!Ransac(o, p, k, options, &rvec, &tvec, &result.inliers)) return result;
  if (static_cast<int>(result.inliers.size()) >= std::max(4, options.min_inliers) &&
      options.refine_iterations > 0) {
    Refine(o, p, k, options, &rvec, &tvec, &result.inliers);
  }
  cv::Mat r;
  cv::Rodrigues(rvec, r);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) result.object_to_camera.linear()(i, j) = r.at<double>(i, j);
    result.object_to_camera.translation()(i) = tvec.at<double>(i);
  }
  result.found = true;
  return result;
}

}  // namespace evoloop::slam
