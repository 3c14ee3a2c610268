#include "camera/tum_source.h"

#include <filesystem>
#include <stdexcept>
#include <utility>

#include <spdlog/spdlog.h>

#include "camera/image_io.h"
#include "camera/source_checks.h"
#include "camera/trajectory.h"
#include "camera/tum_files.h"

namespace evoloop::camera {
namespace {

namespace fs = std::filesystem;

// The folder's name as given (symlinks not followed), also for "DIR/" and ".".
std::string FolderName(const std::string& dir) {
  std::error_code ec;
  fs::path path = fs::absolute(dir, ec);
  if (ec) path = dir;
  path = path.lexically_normal();
  if (path.filename().empty()) path = path.parent_path();
  return path.filename().string();
}

// Everything the folder's text files say, before the range is selected.
struct Listing {
  std::vector<std::pair<StampedFile, std::string>> frames;  // rgb, depth path ("" = none)
  bool has_depth = false;
};

Listing ReadListing(const std::string& name, const std::string& dir) {
  const fs::path folder(dir);
  const fs::path rgb_list = folder / "rgb.txt";
  const fs::path depth_list = folder / "depth.txt";
  std::error_code ec;
  if (!fs::exists(rgb_list, ec)) throw std::runtime_error(name + ": no rgb.txt in the folder");
  Listing listing;
  const std::vector<StampedFile> rgb = ReadFileList(rgb_list.string());
  if (rgb.empty()) throw std::runtime_error(name + ": rgb.txt lists no images");
  if (!fs::exists(depth_list, ec)) {
    for (const StampedFile& file : rgb) listing.frames.emplace_back(file, "");
    return listing;
  }
  listing.has_depth = true;
  const std::vector<StampedFile> depth = ReadFileList(depth_list.string());
  if (depth.empty()) throw std::runtime_error(name + ": depth.txt lists no images");
  for (const Association& a : Associate(rgb, depth, TumSource::kMaxDifferenceNs)) {
    listing.frames.emplace_back(rgb[a.rgb], depth[a.depth].path);
  }
  if (listing.frames.empty()) {
    throw std::runtime_error(name + ": no rgb image has a depth image within 0.02 s");
  }
  if (listing.frames.size() < rgb.size()) {
    spdlog::info("{}: {} of {} rgb images have no depth image within 0.02 s and are left out", name,
                 rgb.size() - listing.frames.size(), rgb.size());
  }
  return listing;
}

std::optional<Intrinsics> ChooseIntrinsics(const std::string& dir, const SourceOptions& options,
                                           std::string* which) {
  if (options.intrinsics) {
    *which = "given";
    return options.intrinsics;
  }
  return TumIntrinsicsForFolder(FolderName(dir), which);
}

}  // namespace

TumSource::TumSource(const std::string& dir, const SourceOptions& options)
    : dir_(dir), geometry_(std::nullopt), cursor_(0) {
  const std::string name = "tum:" + dir;
  RequireFolder(name, dir);
  Listing listing = ReadListing(name, dir);
  const FrameRange range = SelectRange(name, listing.frames.size(), options.start, options.end);

  std::optional<Trajectory> ground_truth;
  const fs::path ground_truth_file = fs::path(dir) / "groundtruth.txt";
  std::error_code ec;
  if (fs::exists(ground_truth_file, ec)) {
    ground_truth.emplace(ReadGroundTruth(ground_truth_file.string()));
  }

  has_depth_ = listing.has_depth;
  for (size_t i = range.begin; i < range.end; ++i) {
    auto& [rgb, depth] = listing.frames[i];
    Entry entry{rgb.stamp_ns, std::move(rgb.path), std::move(depth), std::nullopt};
    if (ground_truth) entry.ground_truth = ground_truth->At(entry.stamp_ns);
    has_ground_truth_ = has_ground_truth_ || entry.ground_truth.has_value();
    entries_.push_back(std::move(entry));
  }
  std::string which;
  geometry_ = SequenceGeometry(ChooseIntrinsics(dir, options, &which));
  cursor_ = FrameCursor(entries_.size());
  spdlog::info("{}: {} frames, {}, {}, {} intrinsics", name, entries_.size(),
               has_depth_ ? "rgb-d" : "monocular",
               has_ground_truth_ ? "ground truth" : "no ground truth", which);
}

std::optional<RgbdFrame> TumSource::Next() {
  return cursor_.NextGood(
      [&](size_t i, std::string* problem) { return Load(entries_[i], problem); });
}

std::optional<RgbdFrame> TumSource::Load(const Entry& entry, std::string* problem) {
  const fs::path folder(dir_);
  auto rgb = ReadRgb8((folder / entry.rgb).string(), problem);
  if (!rgb) return std::nullopt;
  std::optional<DepthImage> depth;
  if (!entry.depth.empty()) {
    const std::string depth_path = (folder / entry.depth).string();
    depth = ReadDepthMillimetres(depth_path, kDepthUnitsPerMetre, problem);
    if (!depth) return std::nullopt;
    if (depth->width != rgb->width || depth->height != rgb->height) {
      *problem = depth_path + ": depth is " + std::to_string(depth->width) + "x" +
                 std::to_string(depth->height) + ", its rgb image " + std::to_string(rgb->width) +
                 "x" + std::to_string(rgb->height);
      return std::nullopt;
    }
  }
  std::string size_problem;
  const auto intrinsics = geometry_.Fit(rgb->width, rgb->height, &size_problem);
  if (!intrinsics) {
    *problem = (folder / entry.rgb).string() + ": " + size_problem;
    return std::nullopt;
  }
  RgbdFrame frame;
  frame.stamp_ns = entry.stamp_ns;
  frame.intrinsics = *intrinsics;
  frame.rgb = std::move(rgb->pixels);
  if (depth) frame.depth = std::move(depth->millimetres);
  frame.ground_truth = entry.ground_truth;
  frame.name = entry.rgb;
  return frame;
}

}  // namespace evoloop::camera
