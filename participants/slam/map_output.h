#ifndef EVOLOOP_PARTICIPANTS_SLAM_MAP_OUTPUT_H_
#define EVOLOOP_PARTICIPANTS_SLAM_MAP_OUTPUT_H_

#include <map>
#include <optional>
#include <set>
#include <string>

#include <Eigen/Geometry>

#include "camera/rgbd_frame.h"
#include "slam/map_builder.h"
#include "slam/pose_graph.h"

namespace evoloop {

// Collects the frames of the SLAM's nodes and, at the end, writes the map of the optimised
// graph (map.pcd, map.ply, occupancy.ply) and map_stats.json, which compares it with the map
// from raw odometry and with the map of the first turn alone: with good loop closures three
// turns in place map each object once, so their occupied voxels and entropy stay near the
// first turn's (the paper's Figure 11, as numbers).
class MapOutput {
 public:
  explicit MapOutput(std::string dir);

  // A node that entered the graph, with its frame and odometry camera pose.
  void Add(int node_id, const Eigen::Isometry3d& odometry_pose, const camera::RgbdFrame& frame);
  bool Has(int node_id) const { return builder_.Has(node_id); }

  // Writes everything; returns a one-line summary. Throws std::runtime_error when a file cannot
  // be written.
  std::string Write(const slam::PoseGraph& graph);

 private:
  std::string dir_;
  slam::MapBuilder builder_;
  slam::MapBuilder first_turn_;
  std::optional<Eigen::Isometry3d> first_pose_;
  double turned_ = 0.0;  // rad of yaw since the first node, from odometry
  std::optional<Eigen::Isometry3d> last_pose_;
  std::map<int, Eigen::Isometry3d> odometry_;
};

}  // namespace evoloop

#endif  // EVOLOOP_PARTICIPANTS_SLAM_MAP_OUTPUT_H_
