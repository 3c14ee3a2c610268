#ifndef EVOLOOP_GA_PLOTS_H_
#define EVOLOOP_GA_PLOTS_H_

// The PNG plots of a GA run, drawn with OpenCV (inside plots.cc only): white background, axes
// with tick labels, a title and a legend to the right of the plot area. Each file is written
// atomically, so a plot refreshed after every generation is never seen half written.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "ga/run_files.h"

namespace evoloop::ga {

// Every plot's size in pixels.
inline constexpr int kPlotWidth = 1000;
inline constexpr int kPlotHeight = 600;
// The axes' box inside the image; tick labels are outside it and the legend to its right.
inline constexpr int kPlotAreaLeft = 100;
inline constexpr int kPlotAreaTop = 50;
inline constexpr int kPlotAreaRight = 770;
inline constexpr int kPlotAreaBottom = 530;

// The series' colours (8-bit RGB), fixed so that a reader, or a test, can tell them apart.
struct PlotColor {
  uint8_t r = 0;
  uint8_t g = 0;
  uint8_t b = 0;
};
inline constexpr PlotColor kPlotBestColor{31, 119, 180};       // blue
inline constexpr PlotColor kPlotMeanColor{255, 127, 14};       // orange
inline constexpr PlotColor kPlotWorstColor{44, 160, 44};       // green, thin
inline constexpr PlotColor kPlotEvolvedColor{214, 39, 40};     // red
inline constexpr PlotColor kPlotReferenceColor{31, 119, 180};  // blue

// Best and mean fitness per generation (the paper's Figure 7), worst as a thin line, against
// GenerationRow::generation. Non-finite values leave a gap. `fitness_label` names the y axis
// ("Loop closures"; ASCII, OpenCV's fonts have no other glyphs). Throws std::runtime_error with
// one line when the PNG cannot be written.
void PlotFitnessPerGeneration(const std::vector<GenerationRow>& rows, const std::string& png_path,
                              const std::string& fitness_label);

// The transition curve against a reference (the paper's Figures 1 and 9): x is the neighbour
// level, LC at 0 and Nk at -k and +k (mirrored as RTAB-Map's documentation draws it), y the
// probability. VP, which has no level, is a dashed horizontal line of the curve's colour with a
// legend entry of its own. Throws std::runtime_error with one line when the PNG cannot be
// written.
void PlotCurves(const std::array<double, 18>& evolved, const std::array<double, 18>& reference,
                const std::string& png_path);

}  // namespace evoloop::ga

#endif  // EVOLOOP_GA_PLOTS_H_
