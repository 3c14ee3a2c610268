// Feature correspondences between an old and a new frame for geometric verification, as
// RTAB-Map's RegistrationVis re-matches them (design spec 5.3.1): all extracted features, not
// only the words, matched by descriptor with the ratio test Vis/CorNNDR. Deviation: both
// searches are exact (brute-force Hamming, exact pixel window) where RTAB-Map's defaults use
// randomised FLANN kd-trees (Vis/CorNNType 1, and a kd-tree radius search for the window),
// so the matches are deterministic and never miss a candidate.
#ifndef EVOLOOP_SLAM_CORRESPONDENCES_H_
#define EVOLOOP_SLAM_CORRESPONDENCES_H_

#include <vector>

#include <Eigen/Geometry>

#include "slam/binary_descriptor.h"
#include "slam/features.h"

namespace evoloop::slam {

struct Correspondence {
  int old_index = 0;  // into the old frame's features
  int new_index = 0;  // into the new frame's features
};

// A correspondence set with the feature counts RTAB-Map checks against Vis/MinInliers.
struct Correspondences {
  std::vector<Correspondence> pairs;  // ascending old_index
  int old_features = 0;               // features of the old frame taking part
  int new_features = 0;               // features of the new frame taking part
};

// Without a guess: every new descriptor is matched against all old descriptors (exact
// Hamming, nearest <= nndr * second, at least two old ones); an old feature claimed by more
// than one new feature is dropped with all its claimants (RTAB-Map keeps ids that are unique
// on both sides).
Correspondences MatchGlobally(const std::vector<Descriptor>& old_descriptors,
                              const std::vector<Descriptor>& new_descriptors, float nndr);

// With a guess (the second pass of Reg/RepeatOnce): each old feature with a 3D point is
// projected into the new image with `new_in_old` (pose of the new camera in the old camera's
// frame); the new features within `window_px` of the projection are its candidates: two or
// more go through the ratio test (nearest < nndr * second), a single one is taken as it is.
// Each new feature is used once, by the first old feature that claims it.
Correspondences MatchWithGuess(const FrameFeatures& old_frame, const FrameFeatures& new_frame,
                               const Eigen::Isometry3d& new_in_old, double window_px, float nndr);

}  // namespace evoloop::slam

#endif  // EVOLOOP_SLAM_CORRESPONDENCES_H_
