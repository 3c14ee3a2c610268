// Shared drawing helpers, posters and photos.
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include "sim/paint.h"

namespace evoloop::sim::paint {
namespace {

int Clamp8(double v) { return static_cast<int>(std::clamp(v, 0.0, 255.0)); }

// Text scaled to a given glyph height in pixels.
void Text(cv::Mat& img, const std::string& text, cv::Point origin, int font, double height_px,
          cv::Scalar color, int thickness = 1) {
  int base = 0;
  const cv::Size unit = cv::getTextSize("H", font, 1.0, thickness, &base);
  const double scale = height_px / std::max(1, unit.height);
  cv::putText(img, text, origin, font, scale, color, thickness, cv::LINE_AA);
}

double TextWidth(const std::string& text, int font, double height_px, int thickness = 1) {
  int base = 0;
  const cv::Size unit = cv::getTextSize("H", font, 1.0, thickness, &base);
  const cv::Size size = cv::getTextSize(text, font, 1.0, thickness, &base);
  return size.width * height_px / std::max(1, unit.height);
}

// Ragged lines of small words filling `box`.
void Paragraph(cv::Mat& img, Random& rng, cv::Rect box, cv::Scalar ink) {
  const double line = std::max(5.0, std::min(box.height / 4.0, img.rows * 0.022));
  for (double y = box.y + line; y <= box.y + box.height; y += line * 1.6) {
    double x = box.x;
    const double end = box.x + box.width * rng.Uniform(0.7, 1.0);
    while (x < end) {
      const std::string word = RandomWord(rng, 2, 8, false);
      const double w = TextWidth(word, cv::FONT_HERSHEY_PLAIN, line);
      if (x + w > box.x + box.width) break;
      Text(img, word, cv::Point(static_cast<int>(x), static_cast<int>(y)), cv::FONT_HERSHEY_PLAIN,
           line, ink);
      x += w + line * 0.6;
    }
  }
}

void Plot(cv::Mat& img, Random& rng, cv::Rect box, cv::Scalar ink) {
  const int m = std::max(3, box.width / 10);
  const cv::Point o(box.x + m, box.y + box.height - m);
  const cv::Point xend(box.x + box.width - 2, o.y), yend(o.x, box.y + 2);
  cv::line(img, o, xend, ink, 1, cv::LINE_AA);
  cv::line(img, o, yend, ink, 1, cv::LINE_AA);
  for (int t = 1; t <= 5; ++t) {
    const int x = o.x + (xend.x - o.x) * t / 5, y = o.y - (o.y - yend.y) * t / 5;
    cv::line(img, {x, o.y}, {x, o.y + 2}, ink);
    cv::line(img, {o.x - 2, y}, {o.x, y}, ink);
  }
  const int curves = rng.Int(1, 3);
  for (int c = 0; c < curves; ++c) {
    const cv::Scalar color = RandomColor(rng, 0.6, 1.0, 0.4, 0.9);
    std::vector<cv::Point> pts;
    double v = rng.Uniform(0.2, 0.8);
    const int n = rng.Int(6, 14);
    for (int i = 0; i < n; ++i) {
      v = std::clamp(v + rng.Uniform(-0.2, 0.2), 0.05, 0.95);
      pts.emplace_back(o.x + (xend.x - o.x) * i / (n - 1),
                       o.y - static_cast<int>(v * (o.y - yend.y)));
    }
    cv::polylines(img, pts, false, color, rng.Int(1, 2), cv::LINE_AA);
    if (rng.Chance(0.5)) {
      for (const cv::Point& p : pts) cv::circle(img, p, 2, color, cv::FILLED, cv::LINE_AA);
    }
  }
}

void Bars(cv::Mat& img, Random& rng, cv::Rect box, cv::Scalar ink) {
  const int n = rng.Int(3, 8);
  const cv::Scalar a = RandomColor(rng, 0.5, 1.0, 0.4, 0.9), b = RandomColor(rng, 0.5, 1, 0.4, 0.9);
  const int base = box.y + box.height - 2;
  cv::line(img, {box.x, base}, {box.x + box.width, base}, ink, 1);
  for (int i = 0; i < n; ++i) {
    const int x0 = box.x + box.width * i / n + 2, x1 = box.x + box.width * (i + 1) / n - 2;
    const int h = static_cast<int>(rng.Uniform(0.2, 0.95) * (box.height - 4));
    cv::rectangle(img, cv::Rect(x0, base - h, std::max(2, x1 - x0), h), i % 2 ? a : b, cv::FILLED);
  }
}

void Table(cv::Mat& img, Random& rng, cv::Rect box, cv::Scalar ink) {
  const int rows = rng.Int(3, 7), cols = rng.Int(2, 5);
  const double line = std::max(4.0, box.height / (rows * 1.8));
  for (int r = 0; r <= rows; ++r) {
    const int y = box.y + box.height * r / rows;
    cv::line(img, {box.x, y}, {box.x + box.width, y}, ink, r == 1 ? 2 : 1);
  }
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const std::string cell = std::to_string(rng.Int(0, 999));
      Text(img, cell, {box.x + box.width * c / cols + 2, box.y + box.height * (r + 1) / rows - 2},
           cv::FONT_HERSHEY_PLAIN, line, ink);
    }
  }
}

void Diagram(cv::Mat& img, Random& rng, cv::Rect box, cv::Scalar ink) {
  const int n = rng.Int(3, 6);
  std::vector<cv::Point> centres;
  const cv::Scalar fill = RandomColor(rng, 0.2, 0.6, 0.7, 1.0);
  for (int i = 0; i < n; ++i) {
    const int w = box.width / 4, h = std::max(6, box.height / 5);
    const int x = box.x + rng.Int(0, std::max(0, box.width - w));
    const int y = box.y + rng.Int(0, std::max(0, box.height - h));
    centres.emplace_back(x + w / 2, y + h / 2);
    if (rng.Chance(0.5)) {
      cv::rectangle(img, cv::Rect(x, y, w, h), fill, cv::FILLED);
      cv::rectangle(img, cv::Rect(x, y, w, h), ink, 1);
    } else {
      cv::ellipse(img, centres.back(), {w / 2, h / 2}, 0, 0, 360, fill, cv::FILLED, cv::LINE_AA);
      cv::ellipse(img, centres.back(), {w / 2, h / 2}, 0, 0, 360, ink, 1, cv::LINE_AA);
    }
  }
  for (int i = 1; i < n; ++i) {
    cv::arrowedLine(img, centres[i - 1], centres[i], ink, 1, cv::LINE_AA, 0, 0.15);
  }
}

void Picture(cv::Mat& img, Random& rng, cv::Rect box) {
  cv::Mat roi = img(box);
  roi.setTo(RandomColor(rng, 0.2, 0.8, 0.3, 0.9));
  const int n = rng.Int(4, 12);
  for (int i = 0; i < n; ++i) {
    const cv::Point c(rng.Int(0, box.width), rng.Int(0, box.height));
    const cv::Size axes(rng.Int(2, std::max(3, box.width / 3)),
                        rng.Int(2, std::max(3, box.height / 3)));
    cv::ellipse(roi, c, axes, rng.Uniform(0, 180), 0, 360, RandomColor(rng, 0.2, 1, 0.1, 1),
                cv::FILLED, cv::LINE_AA);
  }
}

}  // namespace

cv::Mat SmoothNoise(Random& rng, cv::Size size, double cell_px) {
  const int gw = std::max(2, static_cast<int>(size.width / std::max(1.0, cell_px)) + 2);
  const int gh = std::max(2, static_cast<int>(size.height / std::max(1.0, cell_px)) + 2);
  cv::Mat grid(gh, gw, CV_32F);
  for (int r = 0; r < gh; ++r) {
    for (int c = 0; c < gw; ++c) grid.at<float>(r, c) = static_cast<float>(rng.Uniform(-1, 1));
  }
  cv::Mat out;
  cv::resize(grid, out, size, 0, 0, cv::INTER_CUBIC);
  return out;
}

void AddGrain(cv::Mat& image, Random& rng, double amplitude) {
  if (amplitude <= 0) return;
  const double k = amplitude / 255.0;
  for (int r = 0; r < image.rows; ++r) {
    uint8_t* p = image.ptr<uint8_t>(r);
    uint64_t bits = 0;
    for (int c = 0; c < image.cols; ++c) {
      if (c % 4 == 0) bits = rng.Bits();
      // Triangular in [-amplitude, amplitude]: the sum of two random bytes.
      const double n =
          (static_cast<int>(bits & 0xff) + static_cast<int>((bits >> 8) & 0xff) - 255) * k;
      bits >>= 16;
      for (int ch = 0; ch < 3; ++ch)
        p[3 * c + ch] = static_cast<uint8_t>(Clamp8(p[3 * c + ch] + n));
    }
  }
}

cv::Scalar RandomColor(Random& rng, double sat_lo, double sat_hi, double val_lo, double val_hi) {
  const double h = rng.Uniform(0, 6), s = rng.Uniform(sat_lo, sat_hi),
               v = rng.Uniform(val_lo, val_hi);
  const int i = static_cast<int>(h) % 6;
  const double f = h - std::floor(h), p = v * (1 - s), q = v * (1 - s * f),
               t = v * (1 - s * (1 - f));
  double r = v, g = t, b = p;
  switch (i) {
    case 1:
      r = q, g = v, b = p;
      break;
    case 2:
      r = p, g = v, b = t;
      break;
    case 3:
      r = p, g = q, b = v;
      break;
    case 4:
      r = t, g = p, b = v;
      break;
    case 5:
      r = v, g = p, b = q;
      break;
    default:
      break;
  }
  return cv::Scalar(r * 255, g * 255, b * 255);
}

std::string RandomWord(Random& rng, int min_len, int max_len, bool capitals) {
  const int n = rng.Int(min_len, max_len);
  std::string word;
  for (int i = 0; i < n; ++i) word += static_cast<char>((capitals ? 'A' : 'a') + rng.Int(0, 25));
  return word;
}

cv::Mat Poster(uint64_t seed, cv::Size size) {
  Random rng(seed);
  const bool dark = rng.Chance(0.2);
  const cv::Scalar bg =
      dark ? RandomColor(rng, 0.3, 0.8, 0.15, 0.35) : RandomColor(rng, 0, 0.15, 0.85, 0.97);
  const cv::Scalar ink = dark ? cv::Scalar(235, 235, 235) : RandomColor(rng, 0, 0.4, 0.05, 0.3);
  const cv::Scalar accent = RandomColor(rng, 0.5, 1.0, 0.45, 0.9);
  cv::Mat img(size, CV_8UC3, bg);
  const int w = size.width, h = size.height, m = std::max(2, w / 20);

  // Title band and title.
  const int band = static_cast<int>(h * rng.Uniform(0.1, 0.17));
  cv::rectangle(img, cv::Rect(0, 0, w, band), accent, cv::FILLED);
  const std::string title = RandomWord(rng, 3, 7, true) + " " + RandomWord(rng, 2, 6, true);
  const double th =
      std::min(band * 0.55,
               (w - 2.0 * m) * 0.9 / std::max(1.0, TextWidth(title, cv::FONT_HERSHEY_DUPLEX, 1.0)));
  Text(img, title, {m, static_cast<int>(band * 0.5 + th / 2)}, cv::FONT_HERSHEY_DUPLEX, th,
       cv::Scalar(250, 250, 250), std::max(1, static_cast<int>(th / 12)));
  Paragraph(img, rng, cv::Rect(m, band + 2, w - 2 * m, std::max(6, h / 30)), ink);

  // Body: one to three columns of blocks.
  const int columns = w > h * 1.2 ? 3 : (w > 120 ? 2 : 1);
  const int top = band + std::max(8, h / 20), bottom = h - std::max(8, h / 12);
  const int col_w = (w - 2 * m - (columns - 1) * m) / columns;
  for (int c = 0; c < columns; ++c) {
    const int x = m + c * (col_w + m);
    int y = top;
    while (y < bottom - 10) {
      const int bh = std::min(bottom - y, static_cast<int>(h * rng.Uniform(0.1, 0.3)));
      const cv::Rect box(x, y, col_w, std::max(6, bh - m / 2));
      switch (rng.Int(0, 6)) {
        case 0:
        case 1:
          Paragraph(img, rng, box, ink);
          break;
        case 2:
          Plot(img, rng, box, ink);
          break;
        case 3:
          Bars(img, rng, box, ink);
          break;
        case 4:
          Table(img, rng, box, ink);
          break;
        case 5:
          Diagram(img, rng, box, ink);
          break;
        default:
          Picture(img, rng, box);
          break;
      }
      y += bh + m / 2;
    }
  }
  // Footer: logos and small print.
  const int fy = h - std::max(8, h / 12);
  cv::line(img, {m, fy}, {w - m, fy}, accent, 1);
  for (int i = 0; i < rng.Int(1, 3); ++i) {
    const int r = std::max(3, h / 40);
    cv::circle(img, {w - m - r - i * 3 * r, fy + (h - fy) / 2}, r,
               RandomColor(rng, 0.5, 1, 0.3, 0.8), cv::FILLED, cv::LINE_AA);
  }
  Paragraph(img, rng, cv::Rect(m, fy + 1, w / 2, h - fy - 2), ink);
  cv::rectangle(img, cv::Rect(0, 0, w, h), ink * 0.5 + bg * 0.5, 1);
  AddGrain(img, rng, 2.0);
  return img;
}

cv::Mat Photo(uint64_t seed, cv::Size size) {
  Random rng(seed);
  const int w = size.width, h = size.height;
  cv::Mat img(size, CV_8UC3);
  const cv::Scalar sky_top = RandomColor(rng, 0.3, 0.7, 0.5, 0.9);
  const cv::Scalar sky_low = RandomColor(rng, 0.0, 0.4, 0.7, 1.0);
  const cv::Scalar ground = RandomColor(rng, 0.3, 0.8, 0.2, 0.6);
  const int horizon = static_cast<int>(h * rng.Uniform(0.35, 0.7));
  for (int r = 0; r < h; ++r) {
    const double t =
        r < horizon ? static_cast<double>(r) / horizon : (r - horizon) / double(h - horizon);
    const cv::Scalar c = r < horizon ? sky_top * (1 - t) + sky_low * t : ground * (1 - 0.5 * t);
    img.row(r).setTo(c);
  }
  const int blobs = rng.Int(4, 14);
  for (int i = 0; i < blobs; ++i) {
    const cv::Point c(rng.Int(0, w), rng.Int(horizon - h / 6, h));
    const cv::Size axes(rng.Int(3, std::max(4, w / 4)), rng.Int(3, std::max(4, h / 5)));
    cv::ellipse(img, c, axes, rng.Uniform(0, 180), 0, 360, RandomColor(rng, 0.2, 0.9, 0.1, 0.8),
                cv::FILLED, cv::LINE_AA);
  }
  if (rng.Chance(0.5)) {  // buildings with windows
    for (int i = 0; i < rng.Int(1, 4); ++i) {
      const int bw = rng.Int(w / 8, w / 3), bh = rng.Int(h / 6, h / 2);
      const int x = rng.Int(0, w - bw);
      const cv::Rect b(x, horizon - bh, bw, bh);
      cv::rectangle(img, b, RandomColor(rng, 0, 0.3, 0.3, 0.8), cv::FILLED);
      const cv::Scalar glass = RandomColor(rng, 0, 0.3, 0.1, 0.4);
      const int step = std::max(4, bw / 5);
      for (int yy = b.y + 3; yy < b.y + bh - step / 2; yy += step) {
        for (int xx = b.x + 2; xx < b.x + bw - step / 2; xx += step) {
          cv::rectangle(img, cv::Rect(xx, yy, step / 2, step / 2), glass, cv::FILLED);
        }
      }
    }
  }
  cv::GaussianBlur(img, img, cv::Size(0, 0), 1.0);
  AddGrain(img, rng, 3.0);
  // Frame: a passe-partout and a thin moulding.
  const int fw = std::max(2, std::min(w, h) / 18);
  const cv::Scalar frame =
      rng.Chance(0.5) ? cv::Scalar(30, 28, 26) : RandomColor(rng, 0.3, 0.6, 0.3, 0.6);
  cv::rectangle(img, cv::Rect(0, 0, w, h), frame, fw * 2);
  cv::rectangle(img, cv::Rect(fw, fw, w - 2 * fw, h - 2 * fw), frame * 0.6, 1);
  return img;
}

}  // namespace evoloop::sim::paint
