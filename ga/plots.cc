#include "ga/plots.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "ga/atomic_file.h"

namespace evoloop::ga {
namespace {

// ---- Axes -----------------------------------------------------------------------------------

// A data range rounded out to "nice" ticks (1, 2 or 5 times a power of ten).
struct Axis {
  double lo = 0;
  double hi = 1;
  std::vector<double> ticks;
};

double NiceStep(double raw) {
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double normalized = raw / magnitude;
  if (normalized < 1.5) return magnitude;
  if (normalized < 3.0) return 2 * magnitude;
  if (normalized < 7.0) return 5 * magnitude;
  return 10 * magnitude;
}

// About `target` ticks covering [lo, hi]; `integer` keeps steps whole (generations).
Axis NiceAxis(double lo, double hi, int target, bool integer) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) {  // no data
    lo = 0;
    hi = 1;
  }
  if (hi <= lo) {  // one value: give it some room
    const double pad = lo == 0 ? 1.0 : std::abs(lo) * 0.1;
    lo -= pad;
    hi += pad;
  }
  double step = NiceStep((hi - lo) / target);
  if (integer) step = std::max(1.0, std::round(step));
  Axis axis;
  const double first = std::floor(lo / step);
  const double last = std::ceil(hi / step);
  axis.lo = first * step;
  axis.hi = last * step;
  for (double i = first; i <= last; ++i) {
    const double tick = i * step;
    axis.ticks.push_back(std::abs(tick) < step * 1e-9 ? 0.0 : tick);  // no "-0" or "1e-17"
  }
  return axis;
}

// An axis from explicit bounds and ticks (the curve's fixed levels).
Axis FixedAxis(double lo, double hi, double step) {
  Axis axis{lo, hi, {}};
  for (double tick = lo; tick <= hi + step * 1e-9; tick += step) axis.ticks.push_back(tick);
  return axis;
}

std::string TickLabel(double v) {
  char text[32];
  std::snprintf(text, sizeof(text), "%g", v);
  return text;
}

// ---- Drawing --------------------------------------------------------------------------------

cv::Scalar Bgr(PlotColor c) { return cv::Scalar(c.b, c.g, c.r); }

const cv::Scalar kBlack(0, 0, 0);
const cv::Scalar kWhite(255, 255, 255);
const cv::Scalar kGrid(225, 225, 225);
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kTickFontScale = 0.45;
constexpr double kLabelFontScale = 0.55;
constexpr double kTitleFontScale = 0.75;

// An antialiased 1-pixel line is two half-tinted rows that read as a paler colour: thin lines
// are drawn aliased, in their true colour.
int LineType(int thickness) { return thickness > 1 ? cv::LINE_AA : cv::LINE_8; }

struct Series {
  std::vector<double> x;
  std::vector<double> y;
};

void Append(Series& series, double x, double y) {
  series.x.push_back(x);
  series.y.push_back(y);
}

struct LegendEntry {
  std::string label;
  PlotColor color;
  int thickness = 2;
  bool dashed = false;
};

// One plot: a white image with a plot area mapping data to pixels, axes and a legend column to
// the right of the area.
class Chart {
 public:
  Chart(const Axis& x, const Axis& y)
      : image_(kPlotHeight, kPlotWidth, CV_8UC3, kWhite),
        area_(kPlotAreaLeft, kPlotAreaTop, kPlotAreaRight - kPlotAreaLeft,
              kPlotAreaBottom - kPlotAreaTop),
        x_(x),
        y_(y) {}

  void DrawAxes(const std::string& title, const std::string& x_label, const std::string& y_label);
  void DrawLine(const Series& series, PlotColor color, int thickness);
  void DrawMarkers(const Series& series, PlotColor color, int radius);
  void DrawDashedLevel(double y, PlotColor color, int phase);
  void DrawLegend(const std::vector<LegendEntry>& entries);
  const cv::Mat& image() const { return image_; }

 private:
  cv::Point ToPixel(double x, double y) const;
  void PutText(const std::string& text, cv::Point anchor, double scale, double align_x,
               double align_y, int thickness = 1);
  void PutVerticalText(const std::string& text, cv::Point center, double scale);
  void DrawTicks();

  cv::Mat image_;
  cv::Rect area_;
  Axis x_;
  Axis y_;
};

cv::Point Chart::ToPixel(double x, double y) const {
  const double fx = (x - x_.lo) / (x_.hi - x_.lo);
  const double fy = (y - y_.lo) / (y_.hi - y_.lo);
  return cv::Point(static_cast<int>(std::lround(area_.x + fx * area_.width)),
                   static_cast<int>(std::lround(area_.y + (1 - fy) * area_.height)));
}

// align_x/align_y: 0 puts the anchor at the text's left/top, 0.5 at its centre, 1 at its
// right/bottom.
void Chart::PutText(const std::string& text, cv::Point anchor, double scale, double align_x,
                    double align_y, int thickness) {
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, kFont, scale, thickness, &baseline);
  const cv::Point origin(anchor.x - static_cast<int>(align_x * size.width),
                         anchor.y + static_cast<int>((1 - align_y) * size.height));
  cv::putText(image_, text, origin, kFont, scale, kBlack, thickness, cv::LINE_AA);
}

// OpenCV draws horizontal text only: draw it on its own image and turn that.
void Chart::PutVerticalText(const std::string& text, cv::Point center, double scale) {
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, kFont, scale, 1, &baseline);
  cv::Mat strip(size.height + baseline + 4, size.width + 4, CV_8UC3, kWhite);
  cv::putText(strip, text, cv::Point(2, size.height + 2), kFont, scale, kBlack, 1, cv::LINE_AA);
  cv::rotate(strip, strip, cv::ROTATE_90_COUNTERCLOCKWISE);
  cv::Rect target(center.x - strip.cols / 2, center.y - strip.rows / 2, strip.cols, strip.rows);
  target &= cv::Rect(0, 0, image_.cols, image_.rows);
  cv::Mat region = image_(target);
  cv::min(region, strip(cv::Rect(0, 0, target.width, target.height)), region);  // darkest wins
}

void Chart::DrawTicks() {
  for (double tick : x_.ticks) {
    const cv::Point p = ToPixel(tick, y_.lo);
    cv::line(image_, cv::Point(p.x, area_.y), cv::Point(p.x, area_.br().y), kGrid, 1);
    cv::line(image_, p, p + cv::Point(0, 5), kBlack, 1);
    PutText(TickLabel(tick), p + cv::Point(0, 9), kTickFontScale, 0.5, 0);
  }
  for (double tick : y_.ticks) {
    const cv::Point p = ToPixel(x_.lo, tick);
    cv::line(image_, cv::Point(area_.x, p.y), cv::Point(area_.br().x, p.y), kGrid, 1);
    cv::line(image_, p, p - cv::Point(5, 0), kBlack, 1);
    PutText(TickLabel(tick), p - cv::Point(9, 0), kTickFontScale, 1, 0.5);
  }
}

void Chart::DrawAxes(const std::string& title, const std::string& x_label,
                     const std::string& y_label) {
  DrawTicks();
  cv::rectangle(image_, area_, kBlack, 1);
  PutText(title, cv::Point(area_.x + area_.width / 2, 15), kTitleFontScale, 0.5, 0, 2);
  PutText(x_label, cv::Point(area_.x + area_.width / 2, area_.br().y + 38), kLabelFontScale, 0.5,
          0);
  PutVerticalText(y_label, cv::Point(20, area_.y + area_.height / 2), kLabelFontScale);
}

// Joins consecutive finite points; a non-finite value leaves a gap.
void Chart::DrawLine(const Series& series, PlotColor color, int thickness) {
  for (size_t i = 1; i < series.x.size(); ++i) {
    const bool finite = std::isfinite(series.y[i - 1]) && std::isfinite(series.y[i]);
    if (!finite) continue;
    cv::line(image_, ToPixel(series.x[i - 1], series.y[i - 1]), ToPixel(series.x[i], series.y[i]),
             Bgr(color), thickness, LineType(thickness));
  }
}

// Points as filled dots, so that a series of one generation still shows.
void Chart::DrawMarkers(const Series& series, PlotColor color, int radius) {
  for (size_t i = 0; i < series.x.size(); ++i) {
    if (!std::isfinite(series.y[i])) continue;
    cv::circle(image_, ToPixel(series.x[i], series.y[i]), radius, Bgr(color), cv::FILLED,
               cv::LINE_AA);
  }
}

// Dashes and gaps of equal length, so that two levels at the same height drawn with phases 0
// and 1 interleave and both stay visible (VP is the same 0.1 on both sides in the paper's runs).
void DrawDashes(cv::Mat& image, cv::Point from, int length, const cv::Scalar& color, int phase) {
  constexpr int kDash = 7;
  for (int x = phase * kDash; x < length; x += 2 * kDash) {
    const int end = std::min(x + kDash, length);
    cv::line(image, from + cv::Point(x, 0), from + cv::Point(end, 0), color, 2, cv::LINE_8);
  }
}

void Chart::DrawDashedLevel(double y, PlotColor color, int phase) {
  if (!std::isfinite(y)) return;
  DrawDashes(image_, ToPixel(x_.lo, y), area_.width, Bgr(color), phase);
}

void Chart::DrawLegend(const std::vector<LegendEntry>& entries) {
  const int left = area_.br().x + 20;
  int y = area_.y + 12;
  for (const LegendEntry& entry : entries) {
    const cv::Point from(left, y);
    if (entry.dashed) {
      DrawDashes(image_, from, 28, Bgr(entry.color), 0);
    } else {
      cv::line(image_, from, from + cv::Point(30, 0), Bgr(entry.color), entry.thickness,
               LineType(entry.thickness));
    }
    PutText(entry.label, from + cv::Point(38, 0), kLabelFontScale, 0, 0.5);
    y += 26;
  }
}

void WritePng(const cv::Mat& image, const std::string& path) {
  std::vector<uchar> bytes;
  bool encoded = false;
  try {
    encoded = cv::imencode(".png", image, bytes);
  } catch (const cv::Exception&) {
    encoded = false;
  }
  if (!encoded) throw std::runtime_error("cannot write " + path + ": PNG encoding failed");
  WriteFileAtomically(path, std::string(bytes.begin(), bytes.end()));
}

// ---- The fitness plot's data ----------------------------------------------------------------

struct FitnessSeries {
  Series best;
  Series mean;
  Series worst;
};

FitnessSeries SeriesOf(const std::vector<GenerationRow>& rows) {
  FitnessSeries s;
  for (const GenerationRow& row : rows) {
    const double g = row.generation;
    Append(s.best, g, row.best);
    Append(s.mean, g, row.mean);
    Append(s.worst, g, row.worst);
  }
  return s;
}

// Smallest and largest finite value of the series.
std::pair<double, double> FiniteRange(const std::vector<const std::vector<double>*>& values) {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for (const std::vector<double>* series : values) {
    for (double v : *series) {
      if (!std::isfinite(v)) continue;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  return {lo, hi};
}

// ---- The curve plot's data ------------------------------------------------------------------

constexpr int kLevels = 16;  // N1..N16

// LC at 0 and Nk at -k and +k.
Series MirroredCurve(const std::array<double, 18>& curve) {
  Series s;
  for (int level = -kLevels; level <= kLevels; ++level) {
    Append(s, level, curve[1 + std::abs(level)]);
  }
  return s;
}

std::string VpLabel(const std::string& side, double vp) {
  char text[64];
  std::snprintf(text, sizeof(text), "%s VP = %.3g", side.c_str(), vp);
  return text;
}

}  // namespace

void PlotFitnessPerGeneration(const std::vector<GenerationRow>& rows, const std::string& png_path,
                              const std::string& fitness_label) {
  const FitnessSeries s = SeriesOf(rows);
  const auto [x_lo, x_hi] = FiniteRange({&s.best.x});
  const auto [y_lo, y_hi] = FiniteRange({&s.best.y, &s.mean.y, &s.worst.y});
  Chart chart(NiceAxis(x_lo, x_hi, 10, true), NiceAxis(y_lo, y_hi, 6, false));
  chart.DrawAxes("Fitness per generation", "Generation",
                 fitness_label.empty() ? "Fitness" : fitness_label);
  // Worst first and best last, so that best stays visible where the series meet.
  chart.DrawLine(s.worst, kPlotWorstColor, 1);
  chart.DrawLine(s.mean, kPlotMeanColor, 2);
  chart.DrawMarkers(s.mean, kPlotMeanColor, 3);
  chart.DrawLine(s.best, kPlotBestColor, 2);
  chart.DrawMarkers(s.best, kPlotBestColor, 3);
  chart.DrawLegend({{"Best", kPlotBestColor, 2, false},
                    {"Mean", kPlotMeanColor, 2, false},
                    {"Worst", kPlotWorstColor, 1, false}});
  WritePng(chart.image(), png_path);
}

void PlotCurves(const std::array<double, 18>& evolved, const std::array<double, 18>& reference,
                const std::string& png_path) {
  const Series e = MirroredCurve(evolved);
  const Series r = MirroredCurve(reference);
  const std::vector<double> vps = {evolved[0], reference[0]};
  const auto [lo, hi] = FiniteRange({&e.y, &r.y, &vps});
  Chart chart(FixedAxis(-kLevels, kLevels, 2), NiceAxis(std::min(0.0, lo), hi, 6, false));
  chart.DrawAxes("Bayes/PredictionLC: evolved vs default",
                 "Neighbour level (0 = LC, -k and +k = Nk)", "Probability");
  chart.DrawDashedLevel(reference[0], kPlotReferenceColor, 1);
  chart.DrawDashedLevel(evolved[0], kPlotEvolvedColor, 0);
  chart.DrawLine(r, kPlotReferenceColor, 2);
  chart.DrawMarkers(r, kPlotReferenceColor, 3);
  chart.DrawLine(e, kPlotEvolvedColor, 2);
  chart.DrawMarkers(e, kPlotEvolvedColor, 3);
  chart.DrawLegend({{"Evolved", kPlotEvolvedColor, 2, false},
                    {"Default", kPlotReferenceColor, 2, false},
                    {VpLabel("Evolved", evolved[0]), kPlotEvolvedColor, 2, true},
                    {VpLabel("Default", reference[0]), kPlotReferenceColor, 2, true}});
  WritePng(chart.image(), png_path);
}

}  // namespace evoloop::ga
