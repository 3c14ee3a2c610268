#include "participants/slam/map_output.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace evoloop {
namespace {

nlohmann::json ToJson(const slam::MapStats& s) {
  return {{"nodes", s.nodes},
          {"cloud_points", s.cloud_points},
          {"occupied_voxels", s.occupied_voxels},
          {"occupancy_entropy_bits", s.occupancy_entropy_bits},
          {"mean_thickness_m", s.mean_thickness_m}};
}

// Yaw of the optical axis about the world z axis (the camera looks along its z).
double Heading(const Eigen::Isometry3d& camera) {
  const Eigen::Vector3d axis = camera.rotation() * Eigen::Vector3d::UnitZ();
  return std::atan2(axis.y(), axis.x());
}

}  // namespace

MapOutput::MapOutput(std::string dir) : dir_(std::move(dir)) {}

void MapOutput::Add(int node_id, const Eigen::Isometry3d& odometry_pose,
                    const camera::RgbdFrame& frame) {
  if (last_pose_)
    turned_ += std::abs(std::remainder(Heading(odometry_pose) - Heading(*last_pose_), 2 * M_PI));
  last_pose_ = odometry_pose;
  builder_.Add(node_id, odometry_pose, frame);
  odometry_[node_id] = odometry_pose;
  if (turned_ < 2 * M_PI) first_turn_.Add(node_id, odometry_pose, frame);
}

std::string MapOutput::Write(const slam::PoseGraph& graph) {
  std::filesystem::create_directories(dir_);
  builder_.UpdatePoses(odometry_);
  const slam::MapStats raw = builder_.Stats();
  builder_.UpdatePoses(graph.optimized_poses());
  const slam::MapSnapshot map = builder_.Build();
  slam::SaveCloudPcd(map.cloud, dir_ + "/map.pcd");
  slam::SaveCloudPly(map.cloud, dir_ + "/map.ply");
  slam::SaveOccupancyPly(map, dir_ + "/occupancy.ply");
  const slam::MapStats first = first_turn_.Stats();
  const nlohmann::json stats = {{"optimized", ToJson(map.stats)},
                                {"odometry", ToJson(raw)},
                                {"first_turn", ToJson(first)},
                                {"loop_closures", graph.loop_closure_count()}};
  std::ofstream out(dir_ + "/map_stats.json");
  out << stats.dump(2) << "\n";
  if (!out) throw std::runtime_error("cannot write '" + dir_ + "/map_stats.json'");
  return fmt::format(
      "map in {}: {} occupied voxels optimised, {} from odometry, {} for the first turn alone",
      dir_, map.stats.occupied_voxels, raw.occupied_voxels, first.occupied_voxels);
}

}  // namespace evoloop
