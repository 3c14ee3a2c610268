// RTAB-Map's PnP RANSAC (util3d::solvePnPRansac over its copy of OpenCV 3's solvePnPRansac,
// corelib/src/opencv/solvepnp.cpp), reproduced because OpenCV 4's version differs: with an
// extrinsic guess it refines from the guess instead of the RANSAC model and can land far off.
//   1. RANSAC over 6-point EPnP models, generator seeded with -1 on every call (deterministic),
//      iterations cut by the confidence 0.99; a point is an inlier when its reprojection error
//      in pixels is <= reprojection_error^2 (the copy compares a distance with a squared
//      threshold: 4 px for RTAB-Map's 2).
//   2. The best model is refined by iterative PnP on its inliers, then the inliers are those
//      within reprojection_error pixels, repeated up to refine_iterations times.
#ifndef EVOLOOP_SLAM_PNP_RANSAC_H_
#define EVOLOOP_SLAM_PNP_RANSAC_H_

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "camera/rgbd_frame.h"

namespace evoloop::slam {

struct PnpRansacOptions {
  int iterations = 300;             // Vis/Iterations
  double reprojection_error = 2.0;  // Vis/PnPReprojError (px)
  int refine_iterations = 1;        // Vis/PnPRefineIterations
  int min_inliers = 20;             // refinement runs only from this many RANSAC inliers
};

struct PnpRansacResult {
  bool found = false;  // RANSAC found a model (check the inlier count yourself)
  // Maps object coordinates to camera coordinates: x_camera = object_to_camera * x_object.
  Eigen::Isometry3d object_to_camera = Eigen::Isometry3d::Identity();
  std::vector<int> inliers;  // indices into the correspondences, ascending
};

// `object` (3D, any frame) and `image` (pixels in the camera `camera`) correspond pairwise.
PnpRansacResult SolvePnpRansac(const std::vector<Eigen::Vector3f>& object,
                               const std::vector<Eigen::Vector2f>& image,
                               const camera::Intrinsics& camera, const PnpRansacOptions& options);

}  // namespace evoloop::slam

#endif  // EVOLOOP_SLAM_PNP_RANSAC_H_
