// The map builder: back-projection, the real Kinect frames of kinect_rgbd_5 overlapping at
// their true poses and not at perturbed ones, the paper's Figure 11 as numbers on a rendered
// room turned in three times (odometry drift against loop-closure-corrected poses), files read
// back by PCL, and errors.
#include "slam/map_builder.h"

#include <cmath>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_types.h>

#include "camera/image_io.h"
#include "slam/pose_graph.h"
#include "tests/support/shared_data.h"
#include "tests/support/test_files.h"

namespace evoloop::slam {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

std::string Describe(const MapStats& s) {
  return "nodes " + std::to_string(s.nodes) + ", points " + std::to_string(s.input_points) +
         " -> " + std::to_string(s.cloud_points) + ", occupied " +
         std::to_string(s.occupied_voxels) + ", entropy " +
         std::to_string(s.occupancy_entropy_bits) + " bit, thickness " +
         std::to_string(s.mean_thickness_m * 1000) + " mm over " +
         std::to_string(s.thickness_voxels) + " cells";
}

// ---- Real frames: kinect_rgbd_5 -----------------------------------------------------------

struct PosedFrame {
  Eigen::Isometry3d pose;
  camera::RgbdFrame frame;
};

std::vector<PosedFrame> LoadKinectFrames(const std::string& folder) {
  std::ifstream pose_file(folder + "/pose.txt");
  std::vector<PosedFrame> frames;
  for (int i = 1; i <= 5; ++i) {
    double tx, ty, tz, qx, qy, qz, qw;
    if (!(pose_file >> tx >> ty >> tz >> qx >> qy >> qz >> qw)) {
      ADD_FAILURE() << "pose.txt: line " << i << " unreadable";
      return {};
    }
    std::string problem;
    const auto rgb = camera::ReadRgb8(folder + "/color/" + std::to_string(i) + ".png", &problem);
    const auto depth = camera::ReadDepthMillimetres(folder + "/depth/" + std::to_string(i) + ".pgm",
                                                    1000.0, &problem);
    if (!rgb || !depth) {
      ADD_FAILURE() << problem;
      return {};
    }
    PosedFrame posed;
    posed.pose = Eigen::Isometry3d::Identity();
    posed.pose.linear() = Eigen::Quaterniond(qw, qx, qy, qz).normalized().toRotationMatrix();
    posed.pose.translation() = Eigen::Vector3d(tx, ty, tz);
    posed.frame.intrinsics = {depth->width, depth->height, 518.0, 519.0, 325.5, 253.5};
    posed.frame.rgb = rgb->pixels;
    posed.frame.depth = depth->millimetres;
    posed.frame.name = std::to_string(i);
    frames.push_back(std::move(posed));
  }
  return frames;
}

MapStats StatsOf(const std::vector<PosedFrame>& frames) {
  MapBuilder builder;
  for (size_t i = 0; i < frames.size(); ++i) {
    builder.Add(static_cast<int>(i), frames[i].pose, frames[i].frame);
  }
  return builder.Stats();
}

// 0.2 m and 10 deg, in a different direction and about a different axis for each frame.
Eigen::Isometry3d Perturbed(const Eigen::Isometry3d& pose, int i) {
  const Eigen::Vector3d direction =
      Eigen::Vector3d(std::cos(2.0 * i), std::sin(2.0 * i), i % 2 ? 0.5 : -0.5).normalized();
  const Eigen::Vector3d axis =
      Eigen::Vector3d(std::sin(3.0 * i), 1.0, std::cos(3.0 * i)).normalized();
  Eigen::Isometry3d perturbed = pose;
  perturbed.translation() += 0.2 * direction;
  perturbed.linear() = pose.linear() * Eigen::AngleAxisd(10 * kDeg, axis).toRotationMatrix();
  return perturbed;
}

class KinectMap : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string folder = testing::SharedDataPath("kinect_rgbd_5");
    EVOLOOP_REQUIRE_SHARED_DATA_OR_SKIP(folder + "/pose.txt");
    frames_ = LoadKinectFrames(folder);
    ASSERT_EQ(frames_.size(), 5u);
  }
  std::vector<PosedFrame> frames_;
};

TEST_F(KinectMap, FramesOverlapAtTheirTruePoses) {
  size_t sum_of_frames = 0;
  for (const PosedFrame& frame : frames_) sum_of_frames += StatsOf({frame}).occupied_voxels;
  const MapStats map = StatsOf(frames_);
  RecordProperty("true_poses", Describe(map));
  RecordProperty("sum_of_single_frame_voxels", std::to_string(sum_of_frames));
  EXPECT_EQ(map.nodes, 5u);
  EXPECT_GT(map.input_points, 40000u);  // 5 x 160 x 120 pixels, about half within 4 m
  EXPECT_LT(map.cloud_points, map.input_points);
  // The views, up to 1.6 m and 30 deg apart, share about a third of their cells (measured: 0.68
  // of the sum); with the poses inverted (the wrong convention) they share almost none (0.98).
  EXPECT_LT(map.occupied_voxels, sum_of_frames * 3 / 4) << Describe(map);
}

TEST_F(KinectMap, PerturbedPosesGiveALargerBlurrierMap) {
  const MapStats truth = StatsOf(frames_);
  std::vector<PosedFrame> perturbed = frames_;
  for (size_t i = 0; i < perturbed.size(); ++i) {
    perturbed[i].pose = Perturbed(perturbed[i].pose, static_cast<int>(i));
  }
  const MapStats blurred = StatsOf(perturbed);
  RecordProperty("true_poses", Describe(truth));
  RecordProperty("perturbed_poses", Describe(blurred));
  EXPECT_GT(blurred.occupied_voxels, truth.occupied_voxels * 13 / 10)
      << Describe(truth) << " | " << Describe(blurred);
  EXPECT_GT(blurred.occupancy_entropy_bits, truth.occupancy_entropy_bits + 0.3);
  // mean_thickness_m is not compared: offsets this large leave few cells shared by two views,
  // and those it measures are single-view (docs/maps.md).
}

// ---- Rendered frames: a box room turned in three times ------------------------------------

// A box room about 5.5 x 4.2 x 2.5 m (x forward, z up) with striped walls. The walls lie off
// the 2 cm and 5 cm cell boundaries: a plane exactly on one is split between two cells by
// rounding, which doubles its cells for reasons that have nothing to do with the poses.
camera::RgbdFrame RenderRoom(const Eigen::Isometry3d& camera_in_world) {
  camera::RgbdFrame frame;
  frame.intrinsics = {160, 120, 130.0, 130.0, 79.5, 59.5};
  const camera::Intrinsics& k = frame.intrinsics;
  frame.depth.resize(static_cast<size_t>(k.width) * k.height);
  frame.rgb.resize(frame.depth.size() * 3);
  const Eigen::Vector3d low(-2.487, -1.962, -0.011), high(3.012, 2.213, 2.488);
  const Eigen::Vector3d origin = camera_in_world.translation();
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      // Optical ray with unit z, so the hit distance along it is the depth.
      const Eigen::Vector3d ray =
          camera_in_world.linear() * Eigen::Vector3d((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
      double depth = 1e9;
      int wall = 0;
      for (int axis = 0; axis < 3; ++axis) {
        if (std::abs(ray[axis]) < 1e-12) continue;
        const double bound = ray[axis] > 0 ? high[axis] : low[axis];
        const double t = (bound - origin[axis]) / ray[axis];
        if (t > 0 && t < depth) {
          depth = t;
          wall = 2 * axis + (ray[axis] > 0);
        }
      }
      const Eigen::Vector3d hit = origin + depth * ray;
      const size_t index = static_cast<size_t>(v) * k.width + u;
      frame.depth[index] = static_cast<uint16_t>(std::lround(depth * 1000.0));
      const bool stripe = static_cast<int>(std::floor((hit.x() + hit.y() + hit.z()) * 4)) % 2;
      frame.rgb[index * 3 + 0] = static_cast<uint8_t>(40 * wall + (stripe ? 30 : 0));
      frame.rgb[index * 3 + 1] = static_cast<uint8_t>(stripe ? 200 : 60);
      frame.rgb[index * 3 + 2] = static_cast<uint8_t>(250 - 40 * wall);
    }
  }
  return frame;
}

Eigen::Isometry3d BaseAtYaw(double yaw) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return pose;
}

// A Kinect 0.1 m ahead of the rotation axis, 0.5 m up, looking forward (optical z = base x).
Eigen::Isometry3d CameraInBase() {
  Eigen::Isometry3d camera = Eigen::Isometry3d::Identity();
  camera.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  camera.translation() = Eigen::Vector3d(0.1, 0.0, 0.5);
  return camera;
}

constexpr int kFramesPerTurn = 36;  // every 10 deg

class RotatingRoom : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    frames_ = new std::vector<camera::RgbdFrame>;
    for (int i = 0; i < 3 * kFramesPerTurn; ++i) {
      frames_->push_back(RenderRoom(BaseAtYaw(i * 10 * kDeg) * CameraInBase()));
    }
  }
  static void TearDownTestSuite() { delete frames_; }

  static MapOptions Options() {
    MapOptions options;
    options.decimation = 2;
    options.camera_in_node = CameraInBase();
    return options;
  }
  static MapStats StatsOf(const std::map<int, Eigen::Isometry3d>& base_poses) {
    MapBuilder builder(Options());
    for (const auto& [id, pose] : base_poses) builder.Add(id, pose, frames_->at(id));
    return builder.Stats();
  }

  static std::vector<camera::RgbdFrame>* frames_;
};
std::vector<camera::RgbdFrame>* RotatingRoom::frames_ = nullptr;

// Figure 11 of the paper as numbers: three turns with drifting odometry show every wall several
// times; with loop closures after the first turn the map is the single-turn map again.
TEST_F(RotatingRoom, LoopClosuresUndoTheDoubledWallsOfOdometryDrift) {
  const int frames = 3 * kFramesPerTurn;
  std::map<int, Eigen::Isometry3d> truth, single_turn, odometry;
  for (int i = 0; i < frames; ++i) {
    truth[i] = BaseAtYaw(i * 10 * kDeg);
    if (i < kFramesPerTurn) single_turn[i] = truth[i];
    odometry[i] = BaseAtYaw(i * 10 * kDeg * 1.03);  // wheel odometry over-reads turns by 3%
  }

  PoseGraph graph;
  int accepted = 0;
  for (int i = 0; i < frames; ++i) {
    graph.AddNode(i, odometry.at(i));
    if (i == 0) continue;
    graph.AddNeighborLink(i - 1, i, odometry.at(i - 1).inverse() * odometry.at(i));
    if (i >= kFramesPerTurn) {  // the same view one turn earlier: registration says identity
      const LoopClosureResult result =
          graph.TryAddLoopClosure(i, i - kFramesPerTurn, Eigen::Isometry3d::Identity(),
                                  InformationFromVariances(1e-4, 1e-4));
      accepted += result.accepted;
      EXPECT_TRUE(result.accepted) << "node " << i << ": " << result.reason;
    }
  }
  EXPECT_EQ(accepted, 2 * kFramesPerTurn);

  const MapStats reference = StatsOf(single_turn);
  const MapStats drifted = StatsOf(odometry);
  const MapStats corrected = StatsOf(graph.optimized_poses());
  const MapStats perfect = StatsOf(truth);
  RecordProperty("single_turn", Describe(reference));
  RecordProperty("three_turns_odometry", Describe(drifted));
  RecordProperty("three_turns_optimised", Describe(corrected));
  RecordProperty("three_turns_true", Describe(perfect));

  EXPECT_GT(drifted.occupied_voxels, reference.occupied_voxels * 3 / 2)
      << Describe(reference) << " | " << Describe(drifted);
  EXPECT_GT(drifted.occupancy_entropy_bits, reference.occupancy_entropy_bits + 0.5);
  EXPECT_LT(corrected.occupied_voxels, reference.occupied_voxels * 103 / 100)
      << Describe(reference) << " | " << Describe(corrected);
  EXPECT_LT(corrected.occupancy_entropy_bits, reference.occupancy_entropy_bits + 0.05);
  EXPECT_LT(perfect.occupied_voxels, reference.occupied_voxels * 101 / 100);
}

// An error below the cell size, here each turn 0.5 deg (up to 2.6 cm on the walls) off the
// previous, hardly adds cells but thickens every wall.
TEST_F(RotatingRoom, SmallOffsetsThickenTheWalls) {
  std::map<int, Eigen::Isometry3d> truth, offset;
  for (int i = 0; i < 3 * kFramesPerTurn; ++i) {
    truth[i] = BaseAtYaw(i * 10 * kDeg);
    offset[i] = BaseAtYaw(i * 10 * kDeg + (i / kFramesPerTurn) * 0.5 * kDeg);
  }
  const MapStats crisp = StatsOf(truth);
  const MapStats thick = StatsOf(offset);
  RecordProperty("three_turns_true", Describe(crisp));
  RecordProperty("three_turns_0.5deg_apart", Describe(thick));
  EXPECT_GT(thick.mean_thickness_m, 3 * crisp.mean_thickness_m)
      << Describe(crisp) << " | " << Describe(thick);
  EXPECT_GT(thick.mean_thickness_m, 0.002);
}

TEST_F(RotatingRoom, RebuildingAfterUpdatePosesEqualsBuildingThere) {
  std::map<int, Eigen::Isometry3d> first, second;
  for (int i = 0; i < 6; ++i) {
    first[i] = BaseAtYaw(i * 10 * kDeg * 1.05);
    second[i] = BaseAtYaw(i * 10 * kDeg);
  }
  MapBuilder moved(Options()), direct(Options());
  for (int i = 0; i < 6; ++i) {
    moved.Add(i, first.at(i), frames_->at(i));
    direct.Add(i, second.at(i), frames_->at(i));
  }
  second[99] = Eigen::Isometry3d::Identity();  // not in the map: ignored
  moved.UpdatePoses(second);
  const MapSnapshot a = moved.Build();
  const MapSnapshot b = direct.Build();
  ASSERT_EQ(a.cloud.size(), b.cloud.size());
  ASSERT_EQ(a.occupancy.size(), b.occupancy.size());
  for (size_t i = 0; i < a.cloud.size(); ++i) {
    ASSERT_EQ(a.cloud[i].x, b.cloud[i].x);
    ASSERT_EQ(a.cloud[i].y, b.cloud[i].y);
    ASSERT_EQ(a.cloud[i].z, b.cloud[i].z);
    ASSERT_EQ(a.cloud[i].g, b.cloud[i].g);
  }
  EXPECT_EQ(a.stats.occupancy_entropy_bits, b.stats.occupancy_entropy_bits);
  moved.Remove(5);
  EXPECT_FALSE(moved.Has(5));
  EXPECT_LT(moved.Stats().input_points, a.stats.input_points);
}

TEST_F(RotatingRoom, FilesReadBackWithPcl) {
  MapBuilder builder(Options());
  for (int i = 0; i < 4; ++i) builder.Add(i, BaseAtYaw(i * 10 * kDeg), frames_->at(i));
  const MapSnapshot map = builder.Build();
  ASSERT_GT(map.cloud.size(), 1000u);
  const testing::TempDir dir("slam_map_files");
  const std::string pcd = (dir / "map.pcd").string();
  const std::string ply = (dir / "map.ply").string();
  const std::string occupancy = (dir / "occupancy.ply").string();
  builder.SavePcd(pcd);
  builder.SavePly(ply);
  builder.SaveOccupancy(occupancy);

  pcl::PointCloud<pcl::PointXYZRGB> from_pcd, from_ply;
  ASSERT_EQ(pcl::io::loadPCDFile(pcd, from_pcd), 0);
  ASSERT_EQ(pcl::io::loadPLYFile(ply, from_ply), 0);
  ASSERT_EQ(from_pcd.size(), map.cloud.size());
  ASSERT_EQ(from_ply.size(), map.cloud.size());
  for (size_t i : {size_t{0}, map.cloud.size() / 2, map.cloud.size() - 1}) {
    for (const auto* read : {&from_pcd, &from_ply}) {
      const pcl::PointXYZRGB& p = read->points[i];
      EXPECT_EQ(p.x, map.cloud[i].x);
      EXPECT_EQ(p.z, map.cloud[i].z);
      EXPECT_EQ(p.r, map.cloud[i].r);
      EXPECT_EQ(p.g, map.cloud[i].g);
      EXPECT_EQ(p.b, map.cloud[i].b);
    }
  }

  pcl::PCLPointCloud2 cells;
  ASSERT_EQ(pcl::io::loadPLYFile(occupancy, cells), 0);
  EXPECT_EQ(static_cast<size_t>(cells.width) * cells.height, map.stats.occupied_voxels);
  bool has_count = false;
  for (const pcl::PCLPointField& field : cells.fields) has_count |= field.name == "count";
  EXPECT_TRUE(has_count);
  pcl::PointCloud<pcl::PointXYZ> centres;
  ASSERT_EQ(pcl::io::loadPLYFile(occupancy, centres), 0);
  const OccupiedVoxel& first = map.occupancy.front();
  EXPECT_NEAR(centres.points[0].x, (first.ix + 0.5) * 0.05, 1e-6);
  EXPECT_NEAR(centres.points[0].z, (first.iz + 0.5) * 0.05, 1e-6);

  // An empty map is still a valid, empty file.
  MapBuilder empty;
  const std::string empty_pcd = (dir / "empty.pcd").string();
  empty.SavePcd(empty_pcd);
  pcl::PCLPointCloud2 nothing;
  EXPECT_EQ(pcl::io::loadPCDFile(empty_pcd, nothing), 0);
  EXPECT_EQ(nothing.width * nothing.height, 0u);
}

// ---- Small cases and errors ---------------------------------------------------------------

camera::RgbdFrame TinyFrame() {
  camera::RgbdFrame frame;
  frame.intrinsics = {4, 4, 2.0, 2.0, 1.5, 1.5};
  frame.depth.assign(16, 0);
  frame.rgb.assign(48, 0);
  frame.depth[3] = 2000;  // pixel (u 3, v 0) at 2 m
  frame.rgb[9] = 10;
  frame.rgb[10] = 20;
  frame.rgb[11] = 30;
  return frame;
}

TEST(MapBuilder, BackProjectsWithTheOpticalConvention) {
  MapOptions options;
  options.decimation = 1;
  MapBuilder builder(options);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(1.0, 0.0, 0.0);
  builder.Add(7, pose, TinyFrame());
  const MapSnapshot map = builder.Build();
  ASSERT_EQ(map.cloud.size(), 1u);
  // x = (u - cx) z / fx = 1.5, y = (v - cy) z / fy = -1.5, z = 2; then 1 m along map x.
  EXPECT_FLOAT_EQ(map.cloud[0].x, 2.5f);
  EXPECT_FLOAT_EQ(map.cloud[0].y, -1.5f);
  EXPECT_FLOAT_EQ(map.cloud[0].z, 2.0f);
  EXPECT_EQ(map.cloud[0].r, 10);
  EXPECT_EQ(map.cloud[0].b, 30);
  ASSERT_EQ(map.occupancy.size(), 1u);
  EXPECT_EQ(map.occupancy[0].ix, 50);
  EXPECT_EQ(map.occupancy[0].iy, -30);
  EXPECT_EQ(map.occupancy[0].iz, 40);
  EXPECT_EQ(map.stats.occupancy_entropy_bits, 0.0);  // one cell

  options.max_depth_m = 1.9;  // the only reading is beyond it
  MapBuilder near_only(options);
  near_only.Add(1, pose, TinyFrame());
  EXPECT_EQ(near_only.Stats().input_points, 0u);
}

TEST(MapBuilder, RefusesBadFramesAndOptions) {
  MapBuilder builder;
  camera::RgbdFrame frame = TinyFrame();
  builder.Add(1, Eigen::Isometry3d::Identity(), frame);
  EXPECT_THROW(builder.Add(1, Eigen::Isometry3d::Identity(), frame), std::invalid_argument);
  frame.rgb.resize(5);
  EXPECT_THROW(builder.Add(2, Eigen::Isometry3d::Identity(), frame), std::invalid_argument);
  camera::RgbdFrame no_depth = TinyFrame();
  no_depth.depth.clear();
  builder.Add(3, Eigen::Isometry3d::Identity(), no_depth);  // a node with no points
  EXPECT_EQ(builder.node_count(), 2u);

  MapOptions bad;
  bad.decimation = 0;
  EXPECT_THROW(MapBuilder{bad}, std::invalid_argument);
  bad = MapOptions{};
  bad.max_depth_m = 0.0;
  EXPECT_THROW(MapBuilder{bad}, std::invalid_argument);
}

TEST(MapBuilder, UnwritablePathIsOneClearError) {
  MapBuilder builder;
  builder.Add(1, Eigen::Isometry3d::Identity(), TinyFrame());
  const testing::TempDir dir("slam_map_unwritable");
  const std::string path = (dir / "no_such_folder" / "map.pcd").string();
  for (int kind = 0; kind < 3; ++kind) {
    try {
      if (kind == 0) builder.SavePcd(path);
      if (kind == 1) builder.SavePly(path);
      if (kind == 2) builder.SaveOccupancy(path);
      ADD_FAILURE() << "no error for " << path;
    } catch (const std::runtime_error& error) {
      const std::string message = error.what();
      EXPECT_NE(message.find(path), std::string::npos) << message;
      EXPECT_NE(message.find("No such file or directory"), std::string::npos) << message;
      EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    }
  }
}

}  // namespace
}  // namespace evoloop::slam
