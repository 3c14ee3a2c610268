#include "slam/correspondences.h"

#include <algorithm>
#include <utility>

#include "slam/descriptor_index.h"

namespace evoloop::slam {

Correspondences MatchGlobally(const std::vector<Descriptor>& old_descriptors,
                              const std::vector<Descriptor>& new_descriptors, float nndr) {
  Correspondences out;
  out.old_features = static_cast<int>(old_descriptors.size());
  // RTAB-Map builds a throw-away dictionary of the old descriptors (ids = indices) and
  // quantises the new ones into it without comparing them with each other.
  DescriptorIndex index(DescriptorIndexOptions{SearchStrategy::kBruteForce});
  for (size_t i = 0; i < old_descriptors.size(); ++i) {
    index.Add(static_cast<int>(i), old_descriptors[i]);
  }
  std::vector<int> claimed_by(new_descriptors.size(), -1);
  std::vector<int> claims(old_descriptors.size(), 0);
  if (old_descriptors.size() >= 2) {
    for (size_t j = 0; j < new_descriptors.size(); ++j) {
      const NearestTwo found = index.Search(new_descriptors[j]);
      if (found.count < 2) continue;
      const float d1 = static_cast<float>(found.neighbors[0].distance);
      const float d2 = static_cast<float>(found.neighbors[1].distance);
      if (d1 > nndr * d2) continue;  // would become a new word: no correspondence
      claimed_by[j] = found.neighbors[0].id;
      ++claims[found.neighbors[0].id];
    }
  }
  int duplicated_new = 0;
  for (size_t j = 0; j < new_descriptors.size(); ++j) {
    const int i = claimed_by[j];
    if (i < 0) continue;
    if (claims[i] == 1) {
      out.pairs.push_back({i, static_cast<int>(j)});
    } else {
      ++duplicated_new;
    }
  }
  out.new_features = static_cast<int>(new_descriptors.size()) - duplicated_new;
  std::sort(
      out.pairs.begin(), out.pairs.end(),
      [](const Correspondence& a, const Correspondence& b) { return a.old_index < b.old_index; });
  return out;
}

Correspondences MatchWithGuess(const FrameFeatures& old_frame, const FrameFeatures& new_frame,
                               const Eigen::Isometry3d& new_in_old, double window_px, float nndr) {
  Correspondences out;
  out.new_features = static_cast<int>(new_frame.size());
  const camera::Intrinsics& k = new_frame.intrinsics;
  const Eigen::Isometry3d old_to_new = new_in_old.inverse();
  const double radius_sq = window_px * window_px;
  std::vector<bool> used(new_frame.size(), false);
  std::vector<std::pair<double, int>> window;  // (squared pixel distance, new index)

  for (size_t i = 0; i < old_frame.size(); ++i) {
    const Point3& p = old_frame.points[i];
    if (!p.valid()) continue;
    ++out.old_features;
    const Eigen::Vector3d q = old_to_new * Eigen::Vector3d(p.x, p.y, p.z);
    if (q.z() <= 0.0) continue;
    const double u = k.fx * q.x() / q.z() + k.cx;
    const double v = k.fy * q.y() / q.z() + k.cy;
    // uIsInBounds: low <= value < high.
    if (u < 0.0 || u >= k.width - 1 || v < 0.0 || v >= k.height - 1) continue;

    window.clear();
    for (size_t j = 0; j < new_frame.size(); ++j) {
      const double du = new_frame.keypoints[j].x - u;
      const double dv = new_frame.keypoints[j].y - v;
      const double d2 = du * du + dv * dv;
      if (d2 < radius_sq) window.emplace_back(d2, static_cast<int>(j));
    }
    std::sort(window.begin(), window.end());  // a radius search returns them nearest first

    int match = -1;
    if (window.size() == 1) {
      match = window[0].second;
    } else if (window.size() >= 2) {
      // BFMatcher::knnMatch(k = 2) over the window: ties keep the earlier candidate.
      int best[2] = {-1, -1};
      int dist[2] = {1 << 30, 1 << 30};
      for (const auto& [unused, j] : window) {
        const int d = HammingDistance(old_frame.descriptors[i], new_frame.descriptors[j]);
        if (d < dist[0]) {
          best[1] = best[0], dist[1] = dist[0];
          best[0] = j, dist[0] = d;
        } else if (d < dist[1]) {
          best[1] = j, dist[1] = d;
        }
      }
      if (static_cast<float>(dist[0]) < nndr * static_cast<float>(dist[1])) match = best[0];
    }
    if (match >= 0 && !used[match]) {
      used[match] = true;
      out.pairs.push_back({static_cast<int>(i), match});
    }
  }
  return out;
}

}  // namespace evoloop::slam
