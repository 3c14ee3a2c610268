#ifndef EVOLOOP_SIM_PAINT_H_
#define EVOLOOP_SIM_PAINT_H_

// Procedural textures drawn with OpenCV. Internal to sim/. Every image is CV_8UC3 in RGB
// order; every function is a pure function of its seed and arguments.

#include <opencv2/core.hpp>

#include <cstdint>
#include <string>

#include "sim/random.h"

namespace evoloop::sim::paint {

// Smooth random field in about [-1, 1] (CV_32F), with features about cell_px apart.
cv::Mat SmoothNoise(Random& rng, cv::Size size, double cell_px);
// Adds per-pixel noise of about +-amplitude levels to every channel alike.
void AddGrain(cv::Mat& image, Random& rng, double amplitude);
// A colour from hue (any), saturation and value ranges in [0, 1].
cv::Scalar RandomColor(Random& rng, double sat_lo, double sat_hi, double val_lo, double val_hi);
std::string RandomWord(Random& rng, int min_len, int max_len, bool capitals);

// A printed poster: title band, text columns, plots, tables, pictures. Full of corners.
cv::Mat Poster(uint64_t seed, cv::Size size);
// A framed photo: soft shapes, a few hard edges.
cv::Mat Photo(uint64_t seed, cv::Size size);

// Painted wall (rows = height from the top), faint mottling, a baseboard at the bottom.
cv::Mat PaintedWall(uint64_t seed, cv::Size size, cv::Scalar paint, double contrast,
                    double px_per_m);
cv::Mat Floor(uint64_t seed, cv::Size size, double contrast, double tile_m, double px_per_m);
cv::Mat Ceiling(uint64_t seed, cv::Size size, double px_per_m);

// Drawn into a wall image at `door` (pixels): leaf, frame, handle, kick plate, a sign.
void DrawDoor(cv::Mat& wall, cv::Rect door, uint64_t seed, double px_per_m);
void DrawSocket(cv::Mat& wall, cv::Point centre, double px_per_m);
void DrawSwitch(cv::Mat& wall, cv::Point centre, double px_per_m);
// A poster's drop shadow and thin edge, before the poster is pasted at `where`.
void DrawShadow(cv::Mat& wall, cv::Rect where, double px_per_m);

// Furniture: the face towards the room in one of these styles; plain panels for sides and
// tops; a monitor's screen.
enum CabinetStyle { kDrawers = 0, kDoors = 1, kBookshelf = 2, kLocker = 3 };
cv::Mat CabinetFront(uint64_t seed, cv::Size size, double px_per_m, int style, cv::Scalar color);
cv::Mat Panel(uint64_t seed, cv::Size size, cv::Scalar color, double contrast);
cv::Mat MonitorFront(uint64_t seed, cv::Size size, double px_per_m);

}  // namespace evoloop::sim::paint

#endif  // EVOLOOP_SIM_PAINT_H_
