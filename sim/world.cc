#include "sim/world.h"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <stdexcept>

#include "sim/knobs.h"
#include "sim/lighting.h"
#include "sim/paint.h"
#include "sim/random.h"
#include "sim/scene.h"
#include "sim/world_layout.h"

namespace evoloop::sim {
namespace {

// Seed streams, so that a change to one part leaves the others as they were.
enum Stream : uint64_t { kLayout = 1, kLight, kPaint, kFloor, kCeiling, kWalls, kFurniture };

struct Folder {
  std::vector<cv::Mat> images;  // RGB
  std::vector<std::string> names;
};

Folder LoadTextureFolder(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code error;
  if (!fs::is_directory(dir, error)) {
    throw std::runtime_error("texture folder " + dir + " is not a folder");
  }
  std::vector<fs::path> files;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, error)) {
    std::string ext = e.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return std::tolower(c); });
    if (e.is_regular_file(error) && (ext == ".jpg" || ext == ".jpeg" || ext == ".png")) {
      files.push_back(e.path());
    }
  }
  std::sort(files.begin(), files.end());
  Folder folder;
  for (const fs::path& file : files) {
    cv::Mat bgr = cv::imread(file.string(), cv::IMREAD_COLOR);
    if (bgr.empty() || bgr.cols < 2 || bgr.rows < 2) continue;  // unreadable: skipped
    cv::Mat rgb;
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
    folder.images.push_back(rgb);
    folder.names.push_back(file.filename().string());
  }
  if (folder.images.empty()) {
    throw std::runtime_error("texture folder " + dir + " has no JPEG or PNG images");
  }
  return folder;
}

// One box of a piece of furniture and what its faces look like.
enum class Part { kCabinet, kDeskTop, kLeg, kPedestal, kMonitor, kStand };

struct Piece {
  Box box;
  Part part;
  int design;
  int front;  // BoxSide facing into the room
};

int SideFacing(const VerticalFace& wall) {
  if (wall.nx > 0.5) return kPlusX;
  if (wall.nx < -0.5) return kMinusX;
  return wall.ny > 0 ? kPlusY : kMinusY;
}

// The boxes of one piece of furniture, in the wall's frame (s along, q out, z up).
std::vector<Piece> Pieces(const RoomOptions& room, const FurniturePlacement& p,
                          const FurnitureDesign& d, int design) {
  const int front = SideFacing(WallFace(room, p.wall));
  std::vector<Piece> pieces;
  const auto add = [&](Part part, double s0, double s1, double q0, double q1, double z0,
                       double z1) {
    const cv::Rect2d fp = WallFootprint(room, p.wall, p.s0 + s0, p.s0 + s1, q0, q1);
    Box b;
    b.x0 = fp.x, b.x1 = fp.x + fp.width, b.y0 = fp.y, b.y1 = fp.y + fp.height;
    b.z0 = z0, b.z1 = z1;
    pieces.push_back({b, part, design, front});
  };
  const double w = d.width, dp = d.depth;
  if (!d.desk) {
    add(Part::kCabinet, 0, w, 0, dp, 0, d.height);
    return pieces;
  }
  const double top = d.height - 0.03;
  add(Part::kDeskTop, 0, w, 0, dp, top, d.height);
  for (double s : {0.03, w - 0.07}) {
    for (double q : {0.03, dp - 0.07}) add(Part::kLeg, s, s + 0.04, q, q + 0.04, 0, top);
  }
  if (d.pedestal) add(Part::kPedestal, w - 0.5, w - 0.1, 0.05, dp - 0.08, 0, 0.6);
  const double mw = std::min(0.56, w - 0.2), mq = dp * 0.3;
  add(Part::kStand, w / 2 - 0.03, w / 2 + 0.03, mq - 0.02, mq + 0.06, d.height, d.height + 0.1);
  add(Part::kMonitor, w / 2 - mw / 2, w / 2 + mw / 2, mq, mq + 0.04, d.height + 0.08,
      d.height + 0.42);
  return pieces;
}

class Builder {
 public:
  Builder(const WorldOptions& o, uint64_t seed, Scene& scene)
      : o_(o), seed_(seed), ppm_(o.texels_per_metre), scene_(scene) {}

  int Add(const cv::Mat& rgb) {
    scene_.textures.push_back(MakeTexture(rgb));
    return static_cast<int>(scene_.textures.size()) - 1;
  }
  // A vertical face's image (rows down from the top, columns along s) -> texture, lit.
  int AddVertical(cv::Mat image, const VerticalFace& face, const Lighting& light) {
    light.LightVertical(image, face, scene_.texel);
    cv::Mat transposed;
    cv::transpose(image, transposed);
    return Add(transposed);
  }
  cv::Size Size(double w, double h) const {
    return cv::Size(std::max(2, static_cast<int>(std::lround(w * ppm_))),
                    std::max(2, static_cast<int>(std::lround(h * ppm_))));
  }

  // The look of a face of a piece: same design and face, same image.
  cv::Mat FaceImage(const Piece& p, const FurnitureDesign& d, bool front, cv::Size size) const {
    const uint64_t seed =
        MixSeed(MixSeed(seed_, kFurniture), MixSeed(d.seed, static_cast<int>(p.part)));
    switch (p.part) {
      case Part::kCabinet:
        return front ? paint::CabinetFront(seed, size, ppm_, d.style, d.color)
                     : paint::Panel(seed + 1, size, d.color * 0.95, 0.02);
      case Part::kPedestal:
        return front ? paint::CabinetFront(seed, size, ppm_, paint::kDrawers, d.color)
                     : paint::Panel(seed + 1, size, d.color * 0.95, 0.02);
      case Part::kDeskTop:
        return paint::Panel(seed, size, d.color * 0.9, 0.03);
      case Part::kLeg:
      case Part::kStand:
        return paint::Panel(seed, size, cv::Scalar(70, 70, 72), 0.02);
      default:
        return front ? paint::MonitorFront(seed, size, ppm_)
                     : paint::Panel(seed, size, cv::Scalar(38, 38, 40), 0.02);
    }
  }

  void AddFurniture(const std::vector<Piece>& pieces, const std::vector<FurnitureDesign>& designs,
                    const Lighting& light) {
    const int hidden = Add(cv::Mat(8, 8, CV_8UC3, cv::Scalar(40, 40, 40)));
    for (const Piece& p : pieces) {
      Box b = p.box;
      const FurnitureDesign& d = designs[p.design];
      for (int side = 0; side < 4; ++side) {
        if (side == (p.front ^ 1)) {  // the back, against the wall
          b.side[side] = hidden;
          continue;
        }
        const VerticalFace f = BoxSideFace(b, side);
        b.side[side] =
            AddVertical(FaceImage(p, d, side == p.front, Size(f.width, b.z1 - b.z0)), f, light);
      }
      cv::Mat top = paint::Panel(MixSeed(d.seed, 7), Size(b.x1 - b.x0, b.y1 - b.y0), d.color, 0.03);
      light.LightHorizontal(top, b.x0, b.y0, b.z1, true, scene_.texel);
      b.top = Add(top);
      cv::Mat bottom(8, 8, CV_8UC3, d.color * 0.5);
      b.bottom = Add(bottom);
      scene_.boxes.push_back(b);
    }
  }

  cv::Mat PosterImage(const PosterDesign& d, const Folder& folder, cv::Size size) const {
    if (d.image >= 0) {
      cv::Mat out;
      cv::resize(folder.images[d.image], out, size, 0, 0, cv::INTER_AREA);
      return out;
    }
    return d.photo ? paint::Photo(d.seed, size) : paint::Poster(d.seed, size);
  }

  void AddWalls(const Layout& layout, const Folder& folder, const Lighting& light) {
    Random rng(MixSeed(seed_, kPaint));
    static const cv::Scalar kPaints[] = {
        {228, 226, 218}, {235, 232, 225}, {218, 223, 226}, {230, 222, 205}, {214, 220, 208}};
    const cv::Scalar paint = kPaints[rng.Int(0, 4)] * rng.Uniform(0.94, 1.0);
    const double h = o_.room.height;
    std::map<int, cv::Mat> posters;  // by design, so that repeats are identical
    for (int k = 0; k < 4; ++k) {
      VerticalFace face = WallFace(o_.room, k);
      cv::Mat img = paint::PaintedWall(MixSeed(MixSeed(seed_, kWalls), k), Size(face.width, h),
                                       paint, o_.walls.plain_contrast, ppm_);
      const cv::Rect bounds(0, 0, img.cols, img.rows);
      const auto pixels = [&](const WallRect& r) {
        return cv::Rect(static_cast<int>(std::lround(r.s0 * ppm_)),
                        static_cast<int>(std::lround((h - r.z1) * ppm_)),
                        static_cast<int>(std::lround((r.s1 - r.s0) * ppm_)),
                        static_cast<int>(std::lround((r.z1 - r.z0) * ppm_)));
      };
      for (size_t i = 0; i < layout.doors.size(); ++i) {
        if (layout.doors[i].wall != k) continue;
        paint::DrawDoor(img, pixels(layout.doors[i]) & bounds, MixSeed(seed_, 100 + i), ppm_);
      }
      for (const FixturePlacement& f : layout.fixtures) {
        if (f.wall != k) continue;
        const cv::Point c(static_cast<int>(f.s * ppm_), static_cast<int>((h - f.z) * ppm_));
        f.socket ? paint::DrawSocket(img, c, ppm_) : paint::DrawSwitch(img, c, ppm_);
      }
      for (const PosterPlacement& p : layout.posters) {
        if (p.rect.wall != k) continue;
        const cv::Rect r = pixels(p.rect) & bounds;
        if (r.width < 2 || r.height < 2) continue;
        cv::Mat& poster = posters[p.design];
        if (poster.empty() || poster.size() != r.size()) {
          poster = PosterImage(layout.poster_designs[p.design], folder, r.size());
        }
        paint::DrawShadow(img, r, ppm_);
        poster.copyTo(img(r));
      }
      face.texture = AddVertical(img, face, light);
      scene_.walls[k] = face;
    }
  }

  void AddFloorAndCeiling(const Lighting& light) {
    const cv::Size size = Size(o_.room.length, o_.room.width);  // columns along x, rows along y
    cv::Mat floor =
        paint::Floor(MixSeed(seed_, kFloor), size, o_.floor.contrast, o_.floor.tile_size, ppm_);
    light.LightHorizontal(floor, 0, 0, 0, true, scene_.texel);
    scene_.floor_texture = Add(floor);
    // The ceiling is seldom seen from 0.42 m; half the resolution will do.
    const double half = ppm_ / 2;
    const cv::Size csize(std::max(2, static_cast<int>(o_.room.length * half)),
                         std::max(2, static_cast<int>(o_.room.width * half)));
    cv::Mat ceiling = paint::Ceiling(MixSeed(seed_, kCeiling), csize, half);
    light.LightHorizontal(ceiling, 0, 0, o_.room.height, false, 2 * scene_.texel);
    for (const Lighting::Lamp& l : light.lamps()) {
      const cv::Rect panel(static_cast<int>((l.x - 0.3) * half),
                           static_cast<int>((l.y - 0.6) * half), static_cast<int>(0.6 * half),
                           static_cast<int>(1.2 * half));
      cv::rectangle(ceiling, panel & cv::Rect(0, 0, csize.width, csize.height),
                    cv::Scalar(255, 255, 250), cv::FILLED);
    }
    // Sampled at the floor's texel size: scale it up so one texture texel is one floor texel.
    cv::Mat full;
    cv::resize(ceiling, full, size, 0, 0, cv::INTER_LINEAR);
    scene_.ceiling_texture = Add(full);
  }

 private:
  const WorldOptions& o_;
  uint64_t seed_;
  double ppm_;
  Scene& scene_;
};

}  // namespace

World World::Build(const WorldOptions& options, uint64_t seed, const std::string& texture_dir) {
  CheckWorldOptions(options);
  Folder folder;
  std::vector<double> aspects;
  if (!texture_dir.empty()) {
    folder = LoadTextureFolder(texture_dir);
    for (const cv::Mat& m : folder.images) aspects.push_back(static_cast<double>(m.rows) / m.cols);
  }
  const Layout layout = PlanLayout(options, MixSeed(seed, kLayout), aspects);

  auto scene = std::make_shared<Scene>();
  scene->room = options.room;
  scene->texel = 1.0 / options.texels_per_metre;
  std::vector<Piece> pieces;
  for (const FurniturePlacement& p : layout.furniture) {
    for (const Piece& piece :
         Pieces(options.room, p, layout.furniture_designs[p.design], p.design)) {
      pieces.push_back(piece);
    }
  }
  std::vector<Box> boxes;
  for (const Piece& p : pieces) boxes.push_back(p.box);
  const Lighting light(options.room, options.lighting, MixSeed(seed, kLight), boxes);

  Builder builder(options, seed, *scene);
  builder.AddWalls(layout, folder, light);
  builder.AddFloorAndCeiling(light);
  builder.AddFurniture(pieces, layout.furniture_designs, light);

  World world;
  world.options_ = options;
  world.seed_ = seed;
  WorldSummary& s = world.summary_;
  for (const PosterPlacement& p : layout.posters) {
    const PosterDesign& d = layout.poster_designs[p.design];
    ++s.posters;
    s.photos += d.photo ? 1 : 0;
    s.poster_area += (p.rect.s1 - p.rect.s0) * (p.rect.z1 - p.rect.z0);
  }
  s.doors = static_cast<int>(layout.doors.size());
  s.fixtures = static_cast<int>(layout.fixtures.size());
  s.furniture = static_cast<int>(layout.furniture.size());
  s.boxes = static_cast<int>(scene->boxes.size());
  s.texture_files = folder.names;
  world.scene_ = std::move(scene);
  return world;
}

bool World::IsFree(double x, double y, double radius) const {
  const RoomOptions& room = options_.room;
  if (x < radius || y < radius || x > room.length - radius || y > room.width - radius) return false;
  constexpr double kRobotHeight = 0.55;  // a Turtlebot 2 with its Kinect; desk tops are higher
  for (const Box& b : scene_->boxes) {
    if (b.z0 >= kRobotHeight) continue;
    const double dx = std::max({b.x0 - x, 0.0, x - b.x1});
    const double dy = std::max({b.y0 - y, 0.0, y - b.y1});
    if (dx * dx + dy * dy < radius * radius) return false;
  }
  return true;
}

}  // namespace evoloop::sim
