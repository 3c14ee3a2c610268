#include "slam/map_builder.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <unordered_map>
#include <utility>

#include <pcl/common/common.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <Eigen/Eigenvalues>

namespace evoloop::slam {
namespace {

using PclCloud = pcl::PointCloud<pcl::PointXYZRGB>;

// ---- Occupancy ----------------------------------------------------------------------------

// Cell indices packed 21 bits each (+-2^20 cells: +-52 km at 5 cm).
constexpr int64_t kCellBias = int64_t{1} << 20;

bool CellKey(const Eigen::Vector3i& cell, uint64_t* key) {
  uint64_t packed = 0;
  for (int i = 0; i < 3; ++i) {
    const int64_t biased = int64_t{cell[i]} + kCellBias;
    if (biased < 0 || biased >= 2 * kCellBias) return false;
    packed = (packed << 21) | static_cast<uint64_t>(biased);
  }
  *key = packed;
  return true;
}

// Sums over the points of one cell, relative to the cell corner so the variance keeps its
// digits far from the origin.
struct CellSums {
  Eigen::Vector3i cell = Eigen::Vector3i::Zero();
  uint64_t count = 0;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d sum_outer = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rgb = Eigen::Vector3d::Zero();
};

class OccupancyAccumulator {
 public:
  explicit OccupancyAccumulator(double cell_m) : cell_m_(cell_m) {}

  void Add(const Eigen::Vector3d& p, uint8_t r, uint8_t g, uint8_t b) {
    const Eigen::Vector3i cell = (p / cell_m_).array().floor().cast<int>();
    uint64_t key = 0;
    if (!CellKey(cell, &key)) return;  // beyond +-52 km: not a real reading
    CellSums& sums = cells_[key];
    sums.cell = cell;
    const Eigen::Vector3d local = p - cell.cast<double>() * cell_m_;
    ++sums.count;
    sums.sum += local;
    sums.sum_outer += local * local.transpose();
    sums.rgb += Eigen::Vector3d(r, g, b);
  }

  // The occupied cells in (ix, iy, iz) order, and their statistics into `stats`.
  std::vector<OccupiedVoxel> Finish(int min_points_for_thickness, MapStats* stats) const {
    std::vector<const CellSums*> sorted;
    sorted.reserve(cells_.size());
    for (const auto& [key, sums] : cells_) sorted.push_back(&sums);
    std::sort(sorted.begin(), sorted.end(), [](const CellSums* a, const CellSums* b) {
      return std::lexicographical_compare(a->cell.data(), a->cell.data() + 3, b->cell.data(),
                                          b->cell.data() + 3);
    });

    uint64_t total = 0;
    for (const CellSums* sums : sorted) total += sums->count;
    std::vector<OccupiedVoxel> voxels;
    voxels.reserve(sorted.size());
    double entropy = 0.0, thickness_sum = 0.0, thickness_weight = 0.0;
    size_t thickness_cells = 0;
    for (const CellSums* sums : sorted) {
      const double n = static_cast<double>(sums->count);
      const Eigen::Vector3d rgb = sums->rgb / n;
      voxels.push_back(OccupiedVoxel{sums->cell.x(), sums->cell.y(), sums->cell.z(),
                                     static_cast<uint32_t>(std::min<uint64_t>(
                                         sums->count, std::numeric_limits<uint32_t>::max())),
                                     static_cast<uint8_t>(std::lround(rgb.x())),
                                     static_cast<uint8_t>(std::lround(rgb.y())),
                                     static_cast<uint8_t>(std::lround(rgb.z()))});
      const double p = n / static_cast<double>(total);
      entropy -= p * std::log2(p);
      if (sums->count >= static_cast<uint64_t>(min_points_for_thickness)) {
        const Eigen::Vector3d mean = sums->sum / n;
        const Eigen::Matrix3d covariance = sums->sum_outer / n - mean * mean.transpose();
        const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance,
                                                                    Eigen::EigenvaluesOnly);
        // Weighted by points, so the mean is over points, as the mean map entropy is.
        thickness_sum += n * std::sqrt(std::max(solver.eigenvalues()(0), 0.0));  // ascending
        thickness_weight += n;
        ++thickness_cells;
      }
    }
    stats->occupied_voxels = voxels.size();
    stats->occupancy_entropy_bits = entropy;
    stats->thickness_voxels = thickness_cells;
    stats->mean_thickness_m = thickness_weight > 0 ? thickness_sum / thickness_weight : 0.0;
    return voxels;
  }

 private:
  double cell_m_;
  std::unordered_map<uint64_t, CellSums> cells_;
};

// ---- Cloud voxel filter -------------------------------------------------------------------

// pcl::VoxelGrid refuses (and passes the input through) when the cells of the bounding box
// overflow a 32-bit index, about 25 m of extent at 2 cm. Such clouds are cut in two along a
// cell boundary, with PCL's own cell formula, until each part fits; the result is the same.
void VoxelFilter(const PclCloud::Ptr& cloud, float leaf, PclCloud* out) {
  if (cloud->empty()) return;
  Eigen::Vector4f min_p, max_p;
  pcl::getMinMax3D(*cloud, min_p, max_p);
  const float inverse_leaf = 1.0f / leaf;
  const Eigen::Array3d cells = (max_p.head<3>().array() * inverse_leaf).floor().cast<double>() -
                               (min_p.head<3>().array() * inverse_leaf).floor().cast<double>() +
                               1.0;
  if (cells.prod() < static_cast<double>(std::numeric_limits<int32_t>::max()) ||
      cells.maxCoeff() < 2) {
    PclCloud filtered;
    pcl::VoxelGrid<pcl::PointXYZRGB> grid;
    grid.setInputCloud(cloud);
    grid.setLeafSize(leaf, leaf, leaf);
    grid.filter(filtered);
    *out += filtered;
    return;
  }
  int axis = 0;
  cells.maxCoeff(&axis);
  const int split =
      static_cast<int>(std::floor(min_p[axis] * inverse_leaf)) + static_cast<int>(cells[axis] / 2);
  PclCloud::Ptr lower(new PclCloud), upper(new PclCloud);
  for (const pcl::PointXYZRGB& point : cloud->points) {
    const float coordinate = point.getVector3fMap()[axis];
    (static_cast<int>(std::floor(coordinate * inverse_leaf)) < split ? lower : upper)
        ->push_back(point);
  }
  VoxelFilter(lower, leaf, out);
  VoxelFilter(upper, leaf, out);
}

// ---- Files --------------------------------------------------------------------------------

// Written here rather than with pcl::io so that an empty map is still a valid file and a
// failure is one exception naming the path, not a PCL console message. Binary data is in host
// order, little-endian on every target of this project.
class OutputFile {
 public:
  OutputFile(const std::string& path, const char* what) : path_(path), what_(what) {
    stream_.open(path, std::ios::binary | std::ios::trunc);
    if (!stream_) Fail(std::strerror(errno));
  }
  template <typename T>
  void Put(const T& value) {
    stream_.write(reinterpret_cast<const char*>(&value), sizeof(T));
  }
  std::ofstream& stream() { return stream_; }
  void Close() {
    stream_.close();
    if (!stream_) Fail("write failed");
  }

 private:
  [[noreturn]] void Fail(const std::string& reason) const {
    throw std::runtime_error("cannot write " + what_ + " to '" + path_ + "': " + reason);
  }
  std::string path_;
  std::string what_;
  std::ofstream stream_;
};

void PutPoint(OutputFile& file, float x, float y, float z, uint8_t r, uint8_t g, uint8_t b) {
  file.Put(x);
  file.Put(y);
  file.Put(z);
  file.Put(r);
  file.Put(g);
  file.Put(b);
}

}  // namespace

// ---- MapBuilder ---------------------------------------------------------------------------

MapBuilder::MapBuilder(MapOptions options) : options_(std::move(options)) {
  const MapOptions& o = options_;
  if (o.decimation < 1 || !(o.cloud_voxel_m > 0) || !(o.occupancy_voxel_m > 0) ||
      !(o.min_depth_m >= 0) || !(o.max_depth_m > o.min_depth_m) || o.min_points_for_thickness < 3 ||
      !o.camera_in_node.matrix().allFinite()) {
    throw std::invalid_argument(
        "map options: need decimation >= 1, voxel sizes > 0, 0 <= min_depth_m < max_depth_m, "
        "min_points_for_thickness >= 3");
  }
}

std::vector<MapBuilder::LocalPoint> MapBuilder::BackProject(const camera::RgbdFrame& frame) const {
  const camera::Intrinsics& k = frame.intrinsics;
  const std::string name = frame.name.empty() ? "frame" : "frame '" + frame.name + "'";
  if (!frame.has_depth()) return {};
  const size_t pixels = static_cast<size_t>(std::max(k.width, 0)) * std::max(k.height, 0);
  if (k.width <= 0 || k.height <= 0 || !(k.fx > 0) || !(k.fy > 0)) {
    throw std::invalid_argument(name + ": intrinsics need a positive size and focal length");
  }
  if (frame.depth.size() != pixels || (!frame.rgb.empty() && frame.rgb.size() != pixels * 3)) {
    throw std::invalid_argument(name + ": image sizes do not match " + std::to_string(k.width) +
                                "x" + std::to_string(k.height));
  }
  std::vector<LocalPoint> points;
  const int step = options_.decimation;
  points.reserve(pixels / (static_cast<size_t>(step) * step) + 1);
  for (int v = 0; v < k.height; v += step) {
    for (int u = 0; u < k.width; u += step) {
      const size_t index = static_cast<size_t>(v) * k.width + u;
      const uint16_t millimetres = frame.depth[index];
      if (millimetres == 0) continue;  // no reading
      const double z = millimetres * 1e-3;
      if (z < options_.min_depth_m || z > options_.max_depth_m) continue;
      LocalPoint point;
      point.x = static_cast<float>((u - k.cx) * z / k.fx);
      point.y = static_cast<float>((v - k.cy) * z / k.fy);
      point.z = static_cast<float>(z);
      const uint8_t* rgb = frame.rgb.empty() ? nullptr : &frame.rgb[index * 3];
      point.r = rgb ? rgb[0] : 255;  // no colour image: white
      point.g = rgb ? rgb[1] : 255;
      point.b = rgb ? rgb[2] : 255;
      points.push_back(point);
    }
  }
  return points;
}

void MapBuilder::Add(int node_id, const Eigen::Isometry3d& node_pose_in_map,
                     const camera::RgbdFrame& frame) {
  if (Has(node_id)) {
    throw std::invalid_argument("map: node " + std::to_string(node_id) + " is already there");
  }
  nodes_.emplace(node_id, Node{node_pose_in_map, BackProject(frame)});
}

void MapBuilder::UpdatePoses(const std::map<int, Eigen::Isometry3d>& poses) {
  for (auto& [id, node] : nodes_) {
    const auto pose = poses.find(id);
    if (pose != poses.end()) node.pose = pose->second;
  }
}

void MapBuilder::Remove(int node_id) { nodes_.erase(node_id); }

MapSnapshot MapBuilder::Build() const {
  MapSnapshot map;
  map.occupancy_voxel_m = options_.occupancy_voxel_m;
  map.stats.nodes = nodes_.size();

  PclCloud::Ptr cloud(new PclCloud);
  OccupancyAccumulator occupancy(options_.occupancy_voxel_m);
  for (const auto& [id, node] : nodes_) {
    const Eigen::Isometry3d camera_in_map = node.pose * options_.camera_in_node;
    for (const LocalPoint& local : node.points) {
      const Eigen::Vector3d p = camera_in_map * Eigen::Vector3d(local.x, local.y, local.z);
      if (!p.allFinite()) continue;
      pcl::PointXYZRGB point(local.r, local.g, local.b);
      point.x = static_cast<float>(p.x());
      point.y = static_cast<float>(p.y());
      point.z = static_cast<float>(p.z());
      cloud->push_back(point);
      occupancy.Add(p, local.r, local.g, local.b);
    }
  }
  map.stats.input_points = cloud->size();

  PclCloud filtered;
  VoxelFilter(cloud, static_cast<float>(options_.cloud_voxel_m), &filtered);
  map.cloud.reserve(filtered.size());
  for (const pcl::PointXYZRGB& point : filtered.points) {
    map.cloud.push_back(MapPoint{point.x, point.y, point.z, point.r, point.g, point.b});
  }
  map.stats.cloud_points = map.cloud.size();
  map.occupancy = occupancy.Finish(options_.min_points_for_thickness, &map.stats);
  return map;
}

void MapBuilder::SavePcd(const std::string& path) const { SaveCloudPcd(Build().cloud, path); }
void MapBuilder::SavePly(const std::string& path) const { SaveCloudPly(Build().cloud, path); }
void MapBuilder::SaveOccupancy(const std::string& path) const { SaveOccupancyPly(Build(), path); }

// ---- Files --------------------------------------------------------------------------------

void SaveCloudPcd(const std::vector<MapPoint>& cloud, const std::string& path) {
  OutputFile file(path, "map cloud (PCD)");
  file.stream() << "# .PCD v0.7 - Point Cloud Data file format\n"
                << "VERSION 0.7\nFIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\n"
                << "WIDTH " << cloud.size() << "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\n"
                << "POINTS " << cloud.size() << "\nDATA binary\n";
  for (const MapPoint& p : cloud) {
    // PCL's packing: 0x00RRGGBB in the bits of a float.
    const uint32_t packed = (uint32_t{p.r} << 16) | (uint32_t{p.g} << 8) | uint32_t{p.b};
    float rgb = 0.0f;
    std::memcpy(&rgb, &packed, sizeof rgb);
    file.Put(p.x);
    file.Put(p.y);
    file.Put(p.z);
    file.Put(rgb);
  }
  file.Close();
}

void SaveCloudPly(const std::vector<MapPoint>& cloud, const std::string& path) {
  OutputFile file(path, "map cloud (PLY)");
  file.stream() << "ply\nformat binary_little_endian 1.0\ncomment evoloop map cloud\n"
                << "element vertex " << cloud.size() << "\n"
                << "property float x\nproperty float y\nproperty float z\n"
                << "property uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n";
  for (const MapPoint& p : cloud) PutPoint(file, p.x, p.y, p.z, p.r, p.g, p.b);
  file.Close();
}

void SaveOccupancyPly(const MapSnapshot& map, const std::string& path) {
  OutputFile file(path, "occupancy grid (PLY)");
  const double size = map.occupancy_voxel_m;
  std::ostringstream size_text;
  size_text.precision(9);
  size_text << size;
  file.stream() << "ply\nformat binary_little_endian 1.0\n"
                << "comment evoloop occupancy grid: one vertex per occupied cell centre\n"
                << "comment voxel_size " << size_text.str() << "\n"
                << "element vertex " << map.occupancy.size() << "\n"
                << "property float x\nproperty float y\nproperty float z\n"
                << "property uchar red\nproperty uchar green\nproperty uchar blue\n"
                << "property uint count\nend_header\n";
  for (const OccupiedVoxel& v : map.occupancy) {
    PutPoint(file, static_cast<float>((v.ix + 0.5) * size), static_cast<float>((v.iy + 0.5) * size),
             static_cast<float>((v.iz + 0.5) * size), v.r, v.g, v.b);
    file.Put(v.points);
  }
  file.Close();
}

}  // namespace evoloop::slam
