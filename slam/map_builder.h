// The 3-D map of the graph: each node's RGB-D frame back-projected at the node's (optimised)
// pose, as a voxel-filtered colour cloud and an occupancy voxel grid, with numbers that tell a
// crisp map from a doubled one (docs/maps.md). PCL stays inside map_builder.cc.
#ifndef EVOLOOP_SLAM_MAP_BUILDER_H_
#define EVOLOOP_SLAM_MAP_BUILDER_H_

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "camera/rgbd_frame.h"

namespace evoloop::slam {

struct MapOptions {
  int decimation = 4;                 // every n-th pixel in u and v (RTAB-Map Grid/DepthDecimation)
  double min_depth_m = 0.0;           // nearer readings are dropped
  double max_depth_m = 4.0;           // farther ones too: Kinect depth noise grows with z^2
  double cloud_voxel_m = 0.02;        // leaf of the voxel filter of the saved cloud
  double occupancy_voxel_m = 0.05;    // occupancy cell (RTAB-Map Grid/CellSize)
  int min_points_for_thickness = 10;  // voxels with fewer points do not enter mean_thickness_m
  // The camera optical frame (x right, y down, z forward) in the node frame, for graphs whose
  // nodes are base poses. Identity when the nodes are camera poses.
  Eigen::Isometry3d camera_in_node = Eigen::Isometry3d::Identity();
};

// A point of the map cloud, in the map frame.
struct MapPoint {
  float x = 0, y = 0, z = 0;
  uint8_t r = 0, g = 0, b = 0;
};

// An occupied cell: cell (ix, iy, iz) spans [i * size, (i + 1) * size) on each axis.
struct OccupiedVoxel {
  int32_t ix = 0, iy = 0, iz = 0;
  uint32_t points = 0;          // points that fell in it
  uint8_t r = 0, g = 0, b = 0;  // their mean colour
};

// Numbers that make "each object once" against "doubled with drift" comparable (formulas in
// docs/maps.md). Compare maps built from the same frames or the same scene.
struct MapStats {
  size_t nodes = 0;
  size_t input_points = 0;     // back-projected points, before the voxel filter
  size_t cloud_points = 0;     // after the voxel filter
  size_t occupied_voxels = 0;  // cells with at least one point
  // Shannon entropy of the occupancy histogram, -sum p_v log2 p_v with p_v = n_v / N: grows by
  // about 1 bit when every surface appears twice, in cells apart.
  double occupancy_entropy_bits = 0.0;
  // Over the points in cells with >= min_points_for_thickness points, the mean of their cell's
  // sqrt(smallest eigenvalue of the covariance of its points): the RMS distance from the cell's
  // best plane. Grows when a surface appears twice less than a cell apart; blind to larger
  // offsets (those raise the two numbers above).
  double mean_thickness_m = 0.0;
  size_t thickness_voxels = 0;  // cells that entered mean_thickness_m
};

// One build of the map: the filtered cloud, the occupancy grid and their numbers. Deterministic:
// the same nodes and poses give the same bytes.
struct MapSnapshot {
  std::vector<MapPoint> cloud;           // sorted by voxel of the filter
  std::vector<OccupiedVoxel> occupancy;  // sorted by (ix, iy, iz)
  double occupancy_voxel_m = 0.0;
  MapStats stats;
};

// Keeps each node's back-projected points in its camera frame, so moving the nodes (after a
// graph optimisation) and rebuilding costs no image work. Not thread-safe.
class MapBuilder {
 public:
  // Throws std::invalid_argument on options out of range.
  explicit MapBuilder(MapOptions options = {});

  // A node's frame at its pose in the map. A frame without depth adds a node with no points.
  // Throws std::invalid_argument on a duplicate id or a frame whose image sizes do not match
  // its intrinsics.
  void Add(int node_id, const Eigen::Isometry3d& node_pose_in_map, const camera::RgbdFrame& frame);
  // Moves the known nodes to `poses` (e.g. PoseGraph::optimized_poses()); other ids are ignored.
  void UpdatePoses(const std::map<int, Eigen::Isometry3d>& poses);
  void Remove(int node_id);
  bool Has(int node_id) const { return nodes_.count(node_id) != 0; }
  size_t node_count() const { return nodes_.size(); }
  const MapOptions& options() const { return options_; }

  // Each of these builds the map afresh; to save several files, Build() once and use the free
  // functions below.
  MapSnapshot Build() const;
  MapStats Stats() const { return Build().stats; }
  // Throw std::runtime_error with one line naming the path when it cannot be written.
  void SavePcd(const std::string& path) const;
  void SavePly(const std::string& path) const;
  void SaveOccupancy(const std::string& path) const;

 private:
  struct LocalPoint {  // in the camera optical frame
    float x, y, z;
    uint8_t r, g, b;
  };
  struct Node {
    Eigen::Isometry3d pose;
    std::vector<LocalPoint> points;
  };
  std::vector<LocalPoint> BackProject(const camera::RgbdFrame& frame) const;

  MapOptions options_;
  std::map<int, Node> nodes_;  // by id, so builds are in a fixed order
};

// The cloud as binary PCD (x y z rgb; rgb packed as PCL's float) and binary little-endian PLY
// (x y z red green blue); the occupancy grid as binary PLY of cell centres with red green blue
// and a uint "count" per vertex and the cell size in a header comment. All open in pcl_viewer,
// CloudCompare and MeshLab. Throw std::runtime_error naming the path on failure.
void SaveCloudPcd(const std::vector<MapPoint>& cloud, const std::string& path);
void SaveCloudPly(const std::vector<MapPoint>& cloud, const std::string& path);
void SaveOccupancyPly(const MapSnapshot& map, const std::string& path);

}  // namespace evoloop::slam

#endif  // EVOLOOP_SLAM_MAP_BUILDER_H_
