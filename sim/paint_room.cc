// Walls, floor, ceiling, doors, fixtures and furniture faces.
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include "sim/paint.h"

namespace evoloop::sim::paint {
namespace {

// image = color * (1 + contrast * field), per channel.
cv::Mat Modulated(cv::Size size, cv::Scalar color, const cv::Mat& field, double contrast) {
  cv::Mat img(size, CV_8UC3);
  for (int r = 0; r < size.height; ++r) {
    const float* f = field.ptr<float>(r);
    uint8_t* p = img.ptr<uint8_t>(r);
    for (int c = 0; c < size.width; ++c) {
      const double k = 1.0 + contrast * f[c];
      for (int ch = 0; ch < 3; ++ch) {
        p[3 * c + ch] = static_cast<uint8_t>(std::clamp(color[ch] * k, 0.0, 255.0));
      }
    }
  }
  return img;
}

int Px(double metres, double px_per_m) {
  return std::max(1, static_cast<int>(std::lround(metres * px_per_m)));
}

void Handle(cv::Mat& img, cv::Point centre, int length, int thick, bool vertical) {
  const cv::Size s = vertical ? cv::Size(thick, length) : cv::Size(length, thick);
  const cv::Rect r(centre.x - s.width / 2, centre.y - s.height / 2, s.width, s.height);
  cv::rectangle(img, r + cv::Point(1, 1), cv::Scalar(40, 40, 40), cv::FILLED);  // its shadow
  cv::rectangle(img, r, cv::Scalar(200, 200, 195), cv::FILLED);
  cv::rectangle(img, r, cv::Scalar(120, 120, 118), 1);
}

void Books(cv::Mat& img, Random& rng, cv::Rect shelf, double ppm) {
  int x = shelf.x + rng.Int(0, Px(0.03, ppm));
  while (x < shelf.x + shelf.width - Px(0.02, ppm)) {
    const int bw = std::min(shelf.x + shelf.width - x, rng.Int(Px(0.02, ppm), Px(0.08, ppm)));
    const int bh = static_cast<int>(shelf.height * rng.Uniform(0.6, 0.95));
    const cv::Rect book(x, shelf.y + shelf.height - bh, bw, bh);
    const cv::Scalar color = RandomColor(rng, 0.2, 0.9, 0.2, 0.9);
    cv::rectangle(img, book, color, cv::FILLED);
    cv::rectangle(img, book, color * 0.5, 1);
    if (bw > 6 && rng.Chance(0.5)) {  // a spine label
      const int lh = std::max(3, bh / 6);
      cv::rectangle(img, cv::Rect(x + 2, book.y + bh / 4, bw - 4, lh), cv::Scalar(235, 235, 230),
                    cv::FILLED);
    }
    x += bw + (rng.Chance(0.1) ? rng.Int(Px(0.02, ppm), Px(0.1, ppm)) : 0);
  }
}

}  // namespace

cv::Mat PaintedWall(uint64_t seed, cv::Size size, cv::Scalar paint, double contrast, double ppm) {
  Random rng(seed);
  cv::Mat field = SmoothNoise(rng, size, 0.6 * ppm) * 0.6 + SmoothNoise(rng, size, 0.1 * ppm) * 0.4;
  cv::Mat img = Modulated(size, paint, field, contrast);
  AddGrain(img, rng, contrast * 255 * 0.4);
  // Scuffs and marks, faint.
  for (int i = 0; i < rng.Int(2, 8); ++i) {
    const cv::Point a(rng.Int(0, size.width), size.height - rng.Int(Px(0.1, ppm), Px(0.8, ppm)));
    const cv::Point b = a + cv::Point(rng.Int(-Px(0.1, ppm), Px(0.1, ppm)), rng.Int(-3, 3));
    cv::line(img, a, b, paint * (1 - 3 * contrast), 1, cv::LINE_AA);
  }
  // Baseboard: 8 cm, darker, with a highlight on its top edge.
  const int bb = Px(0.08, ppm);
  const cv::Scalar board = paint * 0.6;
  cv::rectangle(img, cv::Rect(0, size.height - bb, size.width, bb), board, cv::FILLED);
  cv::line(img, {0, size.height - bb}, {size.width, size.height - bb}, paint * 1.05, 1);
  cv::line(img, {0, size.height - bb - 1}, {size.width, size.height - bb - 1}, paint * 0.85, 1);
  return img;
}

cv::Mat Floor(uint64_t seed, cv::Size size, double contrast, double tile_m, double ppm) {
  Random rng(seed);
  static const cv::Scalar kVinyl[] = {
      {150, 150, 145}, {170, 160, 140}, {125, 130, 140}, {160, 140, 115}};
  const cv::Scalar base = kVinyl[rng.Int(0, 3)];
  cv::Mat field =
      SmoothNoise(rng, size, 0.35 * ppm) * 0.7 + SmoothNoise(rng, size, 0.05 * ppm) * 0.3;
  cv::Mat img = Modulated(size, base, field, contrast);
  // Flecks in the vinyl.
  const int flecks = static_cast<int>(size.area() / 400.0);
  for (int i = 0; i < flecks; ++i) {
    const cv::Point p(rng.Int(0, size.width - 1), rng.Int(0, size.height - 1));
    const double k = 1 + contrast * 1.5 * (rng.Chance(0.5) ? 1 : -1);
    cv::circle(img, p, rng.Int(0, 1), base * k, cv::FILLED);
  }
  AddGrain(img, rng, contrast * 255 * 0.3);
  const double tile_px = tile_m * ppm;
  if (tile_px > 0) {
    const cv::Scalar seam = base * (1 - 2.5 * contrast);
    for (double x = tile_px; x < size.width; x += tile_px) {
      cv::line(img, {static_cast<int>(x), 0}, {static_cast<int>(x), size.height}, seam, 1);
    }
    for (double y = tile_px; y < size.height; y += tile_px) {
      cv::line(img, {0, static_cast<int>(y)}, {size.width, static_cast<int>(y)}, seam, 1);
    }
  }
  return img;
}

cv::Mat Ceiling(uint64_t seed, cv::Size size, double ppm) {
  Random rng(seed);
  cv::Mat img =
      Modulated(size, cv::Scalar(225, 225, 222), SmoothNoise(rng, size, 0.05 * ppm), 0.03);
  const int tile = Px(0.6, ppm);
  for (int x = tile; x < size.width; x += tile) {
    cv::line(img, {x, 0}, {x, size.height}, cv::Scalar(175, 175, 172), Px(0.02, ppm));
  }
  for (int y = tile; y < size.height; y += tile) {
    cv::line(img, {0, y}, {size.width, y}, cv::Scalar(175, 175, 172), Px(0.02, ppm));
  }
  return img;
}

void DrawDoor(cv::Mat& wall, cv::Rect door, uint64_t seed, double ppm) {
  Random rng(seed);
  const int fw = Px(0.05, ppm);
  const cv::Scalar frame = RandomColor(rng, 0, 0.15, 0.45, 0.8);
  cv::rectangle(wall, cv::Rect(door.x - fw, door.y - fw, door.width + 2 * fw, door.height + fw),
                frame, cv::FILLED);
  const bool wood = rng.Chance(0.5);
  const cv::Scalar leaf = wood ? cv::Scalar(165, 115, 70) * rng.Uniform(0.8, 1.1)
                               : RandomColor(rng, 0.1, 0.5, 0.5, 0.85);
  cv::Mat grain(door.size(), CV_32F);
  cv::resize(SmoothNoise(rng, cv::Size(door.width / 6 + 2, door.height / 60 + 2), 1.0), grain,
             door.size(), 0, 0, cv::INTER_CUBIC);
  cv::Mat leaf_img = Modulated(door.size(), leaf, grain, wood ? 0.08 : 0.02);
  leaf_img.copyTo(wall(door));
  cv::rectangle(wall, door, leaf * 0.6, 1);
  // Kick plate, handle, sign.
  const int kick = Px(0.2, ppm);
  cv::rectangle(wall, cv::Rect(door.x + 2, door.y + door.height - kick, door.width - 4, kick - 2),
                cv::Scalar(175, 175, 172), cv::FILLED);
  cv::rectangle(wall, cv::Rect(door.x + 2, door.y + door.height - kick, door.width - 4, kick - 2),
                cv::Scalar(110, 110, 108), 1);
  const bool hinge_left = rng.Chance(0.5);
  const int hx = hinge_left ? door.x + door.width - Px(0.08, ppm) : door.x + Px(0.08, ppm);
  const int hy = door.y + door.height - Px(1.0, ppm);
  cv::circle(wall, {hx, hy}, Px(0.025, ppm), cv::Scalar(190, 190, 185), cv::FILLED, cv::LINE_AA);
  Handle(wall, {hx + (hinge_left ? -1 : 1) * Px(0.05, ppm), hy}, Px(0.12, ppm), Px(0.02, ppm),
         false);
  const cv::Rect sign(door.x + door.width / 2 - Px(0.1, ppm), door.y + door.height - Px(1.55, ppm),
                      Px(0.2, ppm), Px(0.1, ppm));
  cv::rectangle(wall, sign, cv::Scalar(240, 240, 235), cv::FILLED);
  cv::putText(wall, std::to_string(rng.Int(100, 499)), sign.tl() + cv::Point(3, sign.height - 5),
              cv::FONT_HERSHEY_SIMPLEX, sign.height / 30.0, cv::Scalar(30, 30, 30), 1, cv::LINE_AA);
  cv::line(wall, {door.x, door.y + door.height - 1},
           {door.x + door.width, door.y + door.height - 1}, cv::Scalar(25, 25, 25),
           2);  // the gap under the door
}

void DrawSocket(cv::Mat& wall, cv::Point c, double ppm) {
  const int s = Px(0.08, ppm);
  const cv::Rect plate(c.x - s / 2, c.y - s / 2, s, s);
  cv::rectangle(wall, plate + cv::Point(1, 1), cv::Scalar(120, 120, 118), cv::FILLED);
  cv::rectangle(wall, plate, cv::Scalar(235, 235, 228), cv::FILLED);
  cv::circle(wall, c, s / 3, cv::Scalar(205, 205, 200), 1, cv::LINE_AA);
  cv::circle(wall, c - cv::Point(s / 7, 0), std::max(1, s / 14), cv::Scalar(40, 40, 40),
             cv::FILLED);
  cv::circle(wall, c + cv::Point(s / 7, 0), std::max(1, s / 14), cv::Scalar(40, 40, 40),
             cv::FILLED);
}

void DrawSwitch(cv::Mat& wall, cv::Point c, double ppm) {
  const int s = Px(0.08, ppm);
  const cv::Rect plate(c.x - s / 2, c.y - s / 2, s, s);
  cv::rectangle(wall, plate + cv::Point(1, 1), cv::Scalar(120, 120, 118), cv::FILLED);
  cv::rectangle(wall, plate, cv::Scalar(235, 235, 228), cv::FILLED);
  cv::rectangle(wall, cv::Rect(c.x - s / 4, c.y - s / 3, s / 2, 2 * s / 3),
                cv::Scalar(200, 200, 195), 1);
}

void DrawShadow(cv::Mat& wall, cv::Rect where, double ppm) {
  const int d = Px(0.01, ppm);
  const cv::Rect shadow = (where + cv::Point(d, d)) & cv::Rect(0, 0, wall.cols, wall.rows);
  cv::Mat roi = wall(shadow);
  roi.convertTo(roi, -1, 0.8);
}

cv::Mat CabinetFront(uint64_t seed, cv::Size size, double ppm, int style, cv::Scalar color) {
  Random rng(seed);
  cv::Mat img = Panel(rng.Bits(), size, color, 0.02);
  const int w = size.width, h = size.height;
  const cv::Scalar gap = color * 0.4;
  const int plinth = Px(0.06, ppm);
  switch (style) {
    case kDrawers: {  // with handles and label holders
      const int n = std::clamp(static_cast<int>(h / (0.25 * ppm)), 2, 6);
      const int dh = (h - plinth) / n;
      for (int i = 0; i < n; ++i) {
        const int y = i * dh;
        cv::line(img, {0, y}, {w, y}, gap, 1);
        Handle(img, {w / 2, y + dh / 4}, Px(0.12, ppm), Px(0.015, ppm), false);
        if (rng.Chance(0.6)) {
          const cv::Rect label(w / 2 - Px(0.04, ppm), y + dh / 2, Px(0.08, ppm), Px(0.03, ppm));
          cv::rectangle(img, label, cv::Scalar(235, 235, 230), cv::FILLED);
          cv::rectangle(img, label, cv::Scalar(90, 90, 90), 1);
        }
      }
      break;
    }
    case kDoors: {  // two of them
      cv::line(img, {w / 2, 0}, {w / 2, h - plinth}, gap, 1);
      Handle(img, {w / 2 - Px(0.04, ppm), h / 3}, Px(0.12, ppm), Px(0.015, ppm), true);
      Handle(img, {w / 2 + Px(0.04, ppm), h / 3}, Px(0.12, ppm), Px(0.015, ppm), true);
      cv::circle(img, {w / 2 + Px(0.04, ppm), h / 3 - Px(0.1, ppm)}, Px(0.008, ppm),
                 cv::Scalar(60, 60, 60), cv::FILLED, cv::LINE_AA);
      break;
    }
    case kBookshelf: {  // open shelves with books and binders
      const int side = Px(0.02, ppm);
      cv::rectangle(img, cv::Rect(side, side, w - 2 * side, h - plinth - side), color * 0.45,
                    cv::FILLED);
      const int n = std::clamp(static_cast<int>(h / (0.33 * ppm)), 1, 6);
      const int sh = (h - plinth - side) / n;
      for (int i = 0; i < n; ++i) {
        Books(img, rng, cv::Rect(side, side + i * sh, w - 2 * side, sh - side), ppm);
        cv::rectangle(img, cv::Rect(0, side + (i + 1) * sh - side, w, side), color, cv::FILLED);
      }
      break;
    }
    default: {  // a metal locker: vents and a number plate
      for (int y = Px(0.05, ppm); y < Px(0.2, ppm); y += Px(0.02, ppm)) {
        cv::line(img, {w / 4, y}, {3 * w / 4, y}, color * 0.35, 1);
      }
      const cv::Rect plate(w / 2 - Px(0.04, ppm), Px(0.25, ppm), Px(0.08, ppm), Px(0.04, ppm));
      cv::rectangle(img, plate, cv::Scalar(220, 220, 215), cv::FILLED);
      cv::putText(img, std::to_string(rng.Int(1, 99)), plate.tl() + cv::Point(2, plate.height - 2),
                  cv::FONT_HERSHEY_PLAIN, plate.height / 14.0, cv::Scalar(20, 20, 20), 1,
                  cv::LINE_AA);
      Handle(img, {w - Px(0.08, ppm), h / 2}, Px(0.1, ppm), Px(0.02, ppm), true);
      break;
    }
  }
  cv::rectangle(img, cv::Rect(0, h - plinth, w, plinth), color * 0.35, cv::FILLED);
  cv::rectangle(img, cv::Rect(0, 0, w, h), gap, 1);
  return img;
}

cv::Mat Panel(uint64_t seed, cv::Size size, cv::Scalar color, double contrast) {
  Random rng(seed);
  cv::Mat img = Modulated(size, color, SmoothNoise(rng, size, 20), contrast);
  AddGrain(img, rng, 1.5);
  return img;
}

cv::Mat MonitorFront(uint64_t seed, cv::Size size, double ppm) {
  Random rng(seed);
  cv::Mat img(size, CV_8UC3, cv::Scalar(32, 32, 34));
  const int b = Px(0.015, ppm), chin = Px(0.03, ppm);
  const cv::Rect screen(b, b, size.width - 2 * b, size.height - b - chin);
  for (int r = screen.y; r < screen.y + screen.height; ++r) {
    for (int c = screen.x; c < screen.x + screen.width; ++c) {
      // An off screen shows a faint diagonal reflection of the room.
      const double t = (c - screen.x + 0.7 * (r - screen.y)) / (1.7 * screen.width);
      const double v = 16 + 18 * std::exp(-std::pow((t - 0.45) * 5, 2));
      img.at<cv::Vec3b>(r, c) = cv::Vec3b(static_cast<uint8_t>(v), static_cast<uint8_t>(v + 1),
                                          static_cast<uint8_t>(v + 4));
    }
  }
  cv::putText(img, RandomWord(rng, 3, 5, true),
              {size.width / 2 - Px(0.02, ppm), size.height - chin / 3}, cv::FONT_HERSHEY_PLAIN,
              chin / 40.0, cv::Scalar(120, 120, 120), 1, cv::LINE_AA);
  cv::circle(img, {size.width - Px(0.03, ppm), size.height - chin / 2}, 1,
             cv::Scalar(120, 170, 255), cv::FILLED);
  return img;
}

}  // namespace evoloop::sim::paint
