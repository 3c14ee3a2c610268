#include "sim/world_layout.h"

#include <algorithm>
#include <cmath>

#include "sim/paint.h"
#include "sim/random.h"
#include "sim/scene.h"

namespace evoloop::sim {
namespace {

constexpr double kDoorWidth = 0.9, kDoorHeight = 2.05;
constexpr double kDeskHeight = 0.74, kMonitorTop = 1.16;

double WallLength(const RoomOptions& room, int wall) {
  return wall % 2 == 0 ? room.length : room.width;
}

double Distance(const cv::Rect2d& r, double x, double y) {
  const double dx = std::max({r.x - x, 0.0, x - (r.x + r.width)});
  const double dy = std::max({r.y - y, 0.0, y - (r.y + r.height)});
  return std::hypot(dx, dy);
}

bool Overlap(const cv::Rect2d& a, const cv::Rect2d& b, double gap) {
  return a.x < b.x + b.width + gap && b.x < a.x + a.width + gap && a.y < b.y + b.height + gap &&
         b.y < a.y + a.height + gap;
}

bool Overlap(const WallRect& a, const WallRect& b, double gap) {
  return a.wall == b.wall && a.s0 < b.s1 + gap && b.s0 < a.s1 + gap && a.z0 < b.z1 + gap &&
         b.z0 < a.z1 + gap;
}

// Light, muted furniture colours: grey, beige, white, wood, blue-grey.
cv::Scalar FurnitureColor(Random& rng) {
  static const cv::Scalar kColors[] = {{175, 175, 172}, {200, 190, 165}, {220, 220, 215},
                                       {170, 120, 78},  {120, 135, 150}, {95, 95, 98}};
  return kColors[rng.Int(0, 5)] * rng.Uniform(0.9, 1.05);
}

std::vector<FurnitureDesign> FurnitureDesigns(const FurnitureOptions& f, Random& rng) {
  std::vector<FurnitureDesign> designs;
  const int desks = static_cast<int>(std::lround(f.designs * f.desk_fraction));
  for (int i = 0; i < f.designs; ++i) {
    FurnitureDesign d;
    d.desk = i < desks;
    d.width = rng.Uniform(f.min_width, f.max_width) + (d.desk ? 0.4 : 0.0);
    d.depth = rng.Uniform(f.min_depth, f.max_depth) + (d.desk ? 0.2 : 0.0);
    d.height = d.desk ? kDeskHeight : rng.Uniform(f.min_height, f.max_height);
    static const int kClosedStyles[] = {paint::kDrawers, paint::kDoors, paint::kLocker};
    d.style = kClosedStyles[rng.Int(0, 2)];
    d.pedestal = rng.Chance(0.5);
    d.color = FurnitureColor(rng);
    d.seed = rng.Bits();
    designs.push_back(d);
  }
  // Bookshelves: tall, shallow, and each one's books its own.
  for (int i = 0; i < f.bookshelves; ++i) {
    FurnitureDesign d;
    d.width = rng.Uniform(0.7, 1.0);
    d.depth = 0.35;
    d.height = rng.Uniform(1.6, 2.0);
    d.style = paint::kBookshelf;
    d.color = FurnitureColor(rng);
    d.seed = rng.Bits();
    designs.push_back(d);
  }
  return designs;
}

PosterDesign NewPosterDesign(const WallOptions& w, Random& rng, int image, double aspect) {
  PosterDesign d;
  d.seed = rng.Bits();
  d.image = image;
  if (image >= 0) {
    d.width = rng.Uniform(0.4, 0.9);
    d.height = d.width * aspect;
  } else {
    d.photo = rng.Chance(w.photo_fraction);
    if (d.photo) {
      d.width = rng.Uniform(0.3, 0.7);
      d.height = d.width * (rng.Chance(0.7) ? rng.Uniform(0.65, 0.8) : rng.Uniform(1.2, 1.4));
    } else {
      d.width = rng.Uniform(0.45, 0.85);
      d.height = d.width * (rng.Chance(0.75) ? rng.Uniform(1.25, 1.45) : rng.Uniform(0.65, 0.8));
    }
  }
  const double tallest = 1.1;
  if (d.height > tallest) {
    d.width *= tallest / d.height;
    d.height = tallest;
  }
  return d;
}

}  // namespace

cv::Rect2d WallFootprint(const RoomOptions& room, int wall, double s0, double s1, double q0,
                         double q1) {
  const VerticalFace f = WallFace(room, wall);
  const double ax = f.ox + s0 * f.rx + q0 * f.nx, ay = f.oy + s0 * f.ry + q0 * f.ny;
  const double bx = f.ox + s1 * f.rx + q1 * f.nx, by = f.oy + s1 * f.ry + q1 * f.ny;
  return cv::Rect2d(std::min(ax, bx), std::min(ay, by), std::abs(bx - ax), std::abs(by - ay));
}

Layout PlanLayout(const WorldOptions& o, uint64_t seed, const std::vector<double>& image_aspects) {
  Random rng(seed);
  const RoomOptions& room = o.room;
  Layout layout;

  // Doors, and the floor in front of them that furniture leaves free.
  std::vector<cv::Rect2d> keep_free;
  for (int i = 0, tries = 0; i < o.walls.doors && tries < 100; ++tries) {
    const int wall = rng.Int(0, 3);
    const double len = WallLength(room, wall);
    if (len < kDoorWidth + 0.8) continue;
    const double s0 = rng.Uniform(0.3, len - 0.3 - kDoorWidth);
    const WallRect door{wall, s0, s0 + kDoorWidth, 0.0, std::min(kDoorHeight, room.height - 0.1)};
    bool clash = false;
    for (const WallRect& d : layout.doors) clash |= Overlap(d, door, 0.4);
    if (clash) continue;
    layout.doors.push_back(door);
    keep_free.push_back(WallFootprint(room, wall, s0 - 0.1, door.s1 + 0.1, 0.0, 0.9));
    ++i;
  }

  // Furniture against the walls, often side by side (rows of identical cabinets).
  layout.furniture_designs = FurnitureDesigns(o.furniture, rng);
  std::vector<cv::Rect2d> taken;
  std::vector<double> tops;
  for (int i = 0; i < o.furniture.count + o.furniture.bookshelves; ++i) {
    const int design = i < o.furniture.count ? i % o.furniture.designs
                                             : o.furniture.designs + i - o.furniture.count;
    const FurnitureDesign& d = layout.furniture_designs[design];
    for (int tries = 0; tries < 200; ++tries) {
      FurniturePlacement p{design, rng.Int(0, 3), 0.0};
      const double len = WallLength(room, p.wall);
      if (len < d.width + 0.05) continue;
      if (!layout.furniture.empty() && rng.Chance(0.4)) {  // next to an earlier piece
        const FurniturePlacement& other =
            layout.furniture[rng.Int(0, static_cast<int>(layout.furniture.size()) - 1)];
        p.wall = other.wall;
        const double other_w = layout.furniture_designs[other.design].width;
        p.s0 = rng.Chance(0.5) ? other.s0 + other_w + 0.02 : other.s0 - d.width - 0.02;
      } else if (rng.Chance(0.3)) {  // in a corner
        p.s0 = rng.Chance(0.5) ? 0.01 : len - d.width - 0.01;
      } else {
        p.s0 = rng.Uniform(0.01, len - d.width - 0.01);
      }
      if (p.s0 < 0.01 || p.s0 + d.width > len - 0.01) continue;
      const cv::Rect2d fp = WallFootprint(room, p.wall, p.s0, p.s0 + d.width, 0.0, d.depth);
      bool clash = Distance(fp, o.start.x, o.start.y) < o.start.clearance;
      for (const cv::Rect2d& r : taken) clash |= Overlap(r, fp, 0.01);
      for (const cv::Rect2d& r : keep_free) clash |= Overlap(r, fp, 0.0);
      if (clash) continue;
      layout.furniture.push_back(p);
      taken.push_back(fp);
      tops.push_back(d.desk ? kMonitorTop : d.height);
      break;
    }
  }

  // Posters and pictures above the furniture, until they cover their share of the walls.
  const bool images = !image_aspects.empty();
  if (images) {
    for (size_t i = 0; i < image_aspects.size(); ++i) {
      layout.poster_designs.push_back(
          NewPosterDesign(o.walls, rng, static_cast<int>(i), image_aspects[i]));
    }
  } else {
    for (int i = 0; i < o.walls.poster_designs; ++i) {
      layout.poster_designs.push_back(NewPosterDesign(o.walls, rng, -1, 1.0));
    }
  }
  const double perimeter = 2 * (room.length + room.width);
  const double wanted = o.walls.poster_coverage * perimeter * room.height;
  double covered = 0;
  const int attempts = 200 + static_cast<int>(wanted * 200);
  for (int tries = 0; tries < attempts && covered < wanted; ++tries) {
    const bool pooled = !layout.poster_designs.empty() && (images || o.walls.poster_designs > 0);
    int design = 0;
    if (pooled) {
      design = static_cast<int>(layout.posters.size() % layout.poster_designs.size());
    } else {
      layout.poster_designs.push_back(NewPosterDesign(o.walls, rng, -1, 1.0));
      design = static_cast<int>(layout.poster_designs.size()) - 1;
    }
    const PosterDesign& d = layout.poster_designs[design];
    // Stop near the wanted area rather than past it (the first poster always goes up).
    if (covered > 0 && covered + 0.5 * d.width * d.height > wanted) {
      if (pooled) break;  // the next design in turn does not fit
      layout.poster_designs.pop_back();
      continue;
    }
    // A wall in proportion to its length.
    const double at = rng.Uniform(0, perimeter);
    const int wall = at < room.length                    ? 0
                     : at < room.length + room.width     ? 1
                     : at < 2 * room.length + room.width ? 2
                                                         : 3;
    const double len = WallLength(room, wall);
    if (len < d.width + 0.2) continue;
    WallRect r{wall, 0, 0, 0, 0};
    r.s0 = rng.Uniform(0.1, len - d.width - 0.1);
    r.s1 = r.s0 + d.width;
    double lowest = o.walls.poster_bottom;
    const cv::Rect2d strip = WallFootprint(room, wall, r.s0, r.s1, 0.0, 0.05);
    for (size_t k = 0; k < taken.size(); ++k) {
      if (Overlap(taken[k], strip, 0.02)) lowest = std::max(lowest, tops[k] + 0.1);
    }
    // Mostly low enough for the camera to see, sometimes anywhere up to the ceiling.
    const double highest = room.height - 0.1 - d.height;
    r.z0 = rng.Chance(0.7) || highest < lowest + 0.35 ? lowest + rng.Uniform(0, 0.35)
                                                      : rng.Uniform(lowest, highest);
    r.z1 = r.z0 + d.height;
    if (r.z1 > room.height - 0.1) continue;
    bool clash = false;
    for (const WallRect& door : layout.doors) clash |= Overlap(door, r, 0.15);
    for (const PosterPlacement& p : layout.posters) clash |= Overlap(p.rect, r, 0.08);
    if (clash) {
      if (!pooled) layout.poster_designs.pop_back();
      continue;
    }
    layout.posters.push_back({r, design});
    covered += d.width * d.height;
  }

  // Sockets low on the walls, light switches beside the doors; never hidden by furniture.
  for (int i = 0, tries = 0; i < o.walls.fixtures && tries < 200; ++tries) {
    FixturePlacement f;
    f.socket = layout.doors.empty() || rng.Chance(0.7);
    if (f.socket) {
      f.wall = rng.Int(0, 3);
      f.s = rng.Uniform(0.2, WallLength(room, f.wall) - 0.2);
      f.z = 0.3;
    } else {
      const WallRect& door = layout.doors[rng.Int(0, static_cast<int>(layout.doors.size()) - 1)];
      f.wall = door.wall;
      f.s = rng.Chance(0.5) ? door.s0 - 0.2 : door.s1 + 0.2;
      f.z = 1.05;
      if (f.s < 0.1 || f.s > WallLength(room, f.wall) - 0.1) continue;
    }
    const WallRect plate{f.wall, f.s - 0.05, f.s + 0.05, f.z - 0.05, f.z + 0.05};
    bool clash = false;
    for (const WallRect& door : layout.doors) clash |= Overlap(door, plate, 0.07);
    for (const PosterPlacement& p : layout.posters) clash |= Overlap(p.rect, plate, 0.02);
    const cv::Rect2d fp = WallFootprint(room, f.wall, plate.s0, plate.s1, 0.0, 0.05);
    for (size_t k = 0; k < taken.size(); ++k)
      clash |= Overlap(taken[k], fp, 0.02) && tops[k] > f.z - 0.1;
    if (clash) continue;
    layout.fixtures.push_back(f);
    ++i;
  }
  return layout;
}

}  // namespace evoloop::sim
