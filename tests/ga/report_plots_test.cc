#include "ga/plots.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "tests/support/test_files.h"

namespace evoloop::ga {
namespace {

using evoloop::testing::TempDir;

constexpr std::array<double, 18> kDefaultCurve = {
    0.1,     0.36,    0.30,    0.16,    0.062,   0.0151,  0.00255, 0.000324, 2.5e-05,
    1.3e-06, 4.8e-08, 1.2e-09, 1.9e-11, 2.2e-13, 1.7e-15, 8.5e-18, 2.9e-20,  6.9e-23};

// Pixels of one colour (within antialiasing's blur of it) inside a rectangle.
struct ColorPixels {
  int count = 0;
  double mean_x = NAN;
  double mean_y = NAN;
  int left = 0;  // pixels left of the rectangle's centre column
  int right = 0;
  int top_y = -1;  // row of the highest pixel
  int top_x = -1;
};

bool Near(const cv::Vec3b& bgr, PlotColor c) {
  constexpr int kTolerance = 10;
  return std::abs(bgr[0] - c.b) <= kTolerance && std::abs(bgr[1] - c.g) <= kTolerance &&
         std::abs(bgr[2] - c.r) <= kTolerance;
}

ColorPixels Find(const cv::Mat& image, PlotColor color, cv::Rect area) {
  ColorPixels p;
  double sum_x = 0;
  double sum_y = 0;
  const int centre = area.x + area.width / 2;
  for (int y = area.y; y < area.br().y; ++y) {
    for (int x = area.x; x < area.br().x; ++x) {
      if (!Near(image.at<cv::Vec3b>(y, x), color)) continue;
      if (p.count == 0) {
        p.top_y = y;
        p.top_x = x;
      }
      ++p.count;
      sum_x += x;
      sum_y += y;
      if (x < centre) ++p.left;
      if (x > centre) ++p.right;
    }
  }
  if (p.count > 0) {
    p.mean_x = sum_x / p.count;
    p.mean_y = sum_y / p.count;
  }
  return p;
}

const cv::Rect kArea(kPlotAreaLeft, kPlotAreaTop, kPlotAreaRight - kPlotAreaLeft,
                     kPlotAreaBottom - kPlotAreaTop);
const cv::Rect kLegend(kPlotAreaRight, 0, kPlotWidth - kPlotAreaRight, kPlotHeight);

cv::Mat ReadPng(const std::string& path) {
  EXPECT_TRUE(std::filesystem::exists(path));
  cv::Mat image = cv::imread(path, cv::IMREAD_COLOR);
  EXPECT_FALSE(image.empty()) << path;
  return image;
}

// Fitness rising over `generations`, best above mean above worst, mean zigzagging.
std::vector<GenerationRow> Rows(int generations) {
  std::vector<GenerationRow> rows;
  for (int g = 0; g < generations; ++g) {
    GenerationRow row;
    row.generation = g;
    row.best = 20 + g + 4 * (g % 2);
    row.mean = 12 + g + 4 * (g % 2);
    row.worst = 4 + g;
    row.best_so_far = row.best;
    row.evaluations = 10;
    rows.push_back(row);
  }
  return rows;
}

TEST(PlotFitnessPerGeneration, DrawsBestAboveMeanAboveWorst) {
  TempDir dir("ga_plots");
  const std::string path = (dir / "fitness.png").string();
  PlotFitnessPerGeneration(Rows(15), path, "Loop closures");
  const cv::Mat image = ReadPng(path);
  EXPECT_EQ(image.cols, kPlotWidth);
  EXPECT_EQ(image.rows, kPlotHeight);

  const ColorPixels best = Find(image, kPlotBestColor, kArea);
  const ColorPixels mean = Find(image, kPlotMeanColor, kArea);
  const ColorPixels worst = Find(image, kPlotWorstColor, kArea);
  EXPECT_GT(best.count, 500);
  EXPECT_GT(mean.count, 500);
  EXPECT_GT(worst.count, 200);
  EXPECT_LT(best.mean_y, mean.mean_y);  // higher fitness is higher up
  EXPECT_LT(mean.mean_y, worst.mean_y);
  EXPECT_GT(best.count, worst.count);  // thick against thin
  // The legend has one sample of each.
  EXPECT_GT(Find(image, kPlotBestColor, kLegend).count, 20);
  EXPECT_GT(Find(image, kPlotWorstColor, kLegend).count, 10);
}

TEST(PlotFitnessPerGeneration, LongerZigzagDrawsMorePixels) {
  TempDir dir("ga_plots");
  const std::string short_path = (dir / "short.png").string();
  const std::string long_path = (dir / "long.png").string();
  PlotFitnessPerGeneration(Rows(3), short_path, "Fitness");
  PlotFitnessPerGeneration(Rows(40), long_path, "Fitness");
  EXPECT_GT(Find(ReadPng(long_path), kPlotBestColor, kArea).count,
            2 * Find(ReadPng(short_path), kPlotBestColor, kArea).count);
}

TEST(PlotFitnessPerGeneration, OneGenerationShowsItsPoints) {
  TempDir dir("ga_plots");
  const std::string path = (dir / "one.png").string();
  PlotFitnessPerGeneration(Rows(1), path, "Fitness");
  const cv::Mat image = ReadPng(path);
  EXPECT_GT(Find(image, kPlotBestColor, kArea).count, 10);
  EXPECT_GT(Find(image, kPlotMeanColor, kArea).count, 10);
}

TEST(PlotFitnessPerGeneration, NoRowsGiveEmptyAxes) {
  TempDir dir("ga_plots");
  const std::string path = (dir / "none.png").string();
  PlotFitnessPerGeneration({}, path, "Fitness");
  const cv::Mat image = ReadPng(path);
  EXPECT_EQ(Find(image, kPlotBestColor, kArea).count, 0);
  // Axes and labels are drawn: dark pixels exist.
  cv::Mat gray;
  cv::extractChannel(image, gray, 0);
  EXPECT_GT(cv::countNonZero(gray < 64), 1000);
}

TEST(PlotFitnessPerGeneration, UnwritablePathThrowsWithThePath) {
  TempDir dir("ga_plots");
  const std::string path = (dir / "missing" / "fitness.png").string();
  try {
    PlotFitnessPerGeneration(Rows(3), path, "Fitness");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

TEST(PlotCurves, DrawsBothCurvesMirroredAroundLc) {
  TempDir dir("ga_plots");
  const std::string path = (dir / "curves.png").string();
  std::array<double, 18> evolved = kDefaultCurve;
  evolved[0] = 0.05;  // VP
  evolved[1] = 0.8;   // LC, well above the default's 0.36
  evolved[2] = 0.5;
  evolved[3] = 0.25;
  PlotCurves(evolved, kDefaultCurve, path);
  const cv::Mat image = ReadPng(path);
  EXPECT_EQ(image.cols, kPlotWidth);
  EXPECT_EQ(image.rows, kPlotHeight);

  const ColorPixels e = Find(image, kPlotEvolvedColor, kArea);
  const ColorPixels r = Find(image, kPlotReferenceColor, kArea);
  ASSERT_GT(e.count, 500);
  ASSERT_GT(r.count, 500);
  const double centre = kArea.x + kArea.width / 2.0;
  EXPECT_NEAR(e.mean_x, centre, 5);  // symmetric about LC
  EXPECT_NEAR(r.mean_x, centre, 5);
  EXPECT_NEAR(e.left, e.right, 0.05 * e.count);
  // Both peak at LC, the evolved one higher.
  EXPECT_NEAR(e.top_x, centre, 6);
  EXPECT_NEAR(r.top_x, centre, 6);
  EXPECT_LT(e.top_y, r.top_y);
  // Four legend entries: two curves and two VP levels.
  EXPECT_GT(Find(image, kPlotEvolvedColor, kLegend).count, 30);
  EXPECT_GT(Find(image, kPlotReferenceColor, kLegend).count, 30);
}

// VP is a dashed level across the plot: its colour shows on the rows of its value far from LC.
TEST(PlotCurves, DrawsVpAsALevelOfItsOwn) {
  TempDir dir("ga_plots");
  const std::string with_vp = (dir / "vp.png").string();
  const std::string without_vp = (dir / "novp.png").string();
  std::array<double, 18> evolved = kDefaultCurve;
  evolved[0] = 0.3;
  PlotCurves(evolved, kDefaultCurve, with_vp);
  evolved[0] = 0.0;
  PlotCurves(evolved, kDefaultCurve, without_vp);
  // Far left of the area, above the x axis: only VP's dashes can be there.
  const cv::Rect edge(kArea.x + 2, kArea.y, 60, kArea.height - 20);
  EXPECT_GT(Find(ReadPng(with_vp), kPlotEvolvedColor, edge).count, 10);
  EXPECT_EQ(Find(ReadPng(without_vp), kPlotEvolvedColor, edge).count, 0);
}

// The paper's runs keep VP at 0.1 on both sides: the two dashed levels must both show.
TEST(PlotCurves, EqualVpLevelsBothShow) {
  TempDir dir("ga_plots");
  const std::string path = (dir / "same_vp.png").string();
  PlotCurves(kDefaultCurve, kDefaultCurve, path);
  const cv::Mat image = ReadPng(path);
  const cv::Rect edge(kArea.x + 2, kArea.y, 60, kArea.height - 20);
  EXPECT_GT(Find(image, kPlotEvolvedColor, edge).count, 20);
  EXPECT_GT(Find(image, kPlotReferenceColor, edge).count, 20);
}

TEST(PlotCurves, UnwritablePathThrows) {
  TempDir dir("ga_plots");
  EXPECT_THROW(PlotCurves(kDefaultCurve, kDefaultCurve, (dir / "no" / "c.png").string()),
               std::runtime_error);
}

}  // namespace
}  // namespace evoloop::ga
