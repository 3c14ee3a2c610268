#ifndef EVOLOOP_SIM_OPTIONS_H_
#define EVOLOOP_SIM_OPTIONS_H_

#include <cstdint>
#include <string>
#include <vector>

namespace evoloop::sim {

// base_link in the world (m, rad); world z up, yaw about z from the x axis.
struct RobotPose {
  double x = 0.0, y = 0.0, yaw = 0.0;
};

// The Kinect on a Turtlebot 2, relative to base_link: level, looking along the robot's x axis.
struct CameraMount {
  double height = 0.42;
  double forward = 0.10;
};

// The room: walls at x = 0 and x = length, y = 0 and y = width; floor z = 0, ceiling z = height.
struct RoomOptions {
  double length = 5.0;
  double width = 4.0;
  double height = 2.6;
};

// Where the robot starts and turns; furniture keeps clear of it.
struct StartOptions {
  double x = 2.3;
  double y = 1.9;
  double yaw = 0.0;
  double clearance = 0.8;  // m from (x, y) to the nearest furniture
};

// What hangs on the walls.
struct WallOptions {
  double poster_coverage = 0.03;  // fraction of the wall area under posters and pictures
  int poster_designs = 0;         // distinct poster images; 0 = every poster its own
  double photo_fraction = 0.3;    // share of photos (soft, few corners) among the posters
  double poster_bottom = 0.9;     // lowest bottom edge of a poster (m); the camera is low
  double plain_contrast = 0.02;   // relative contrast of the painted wall between posters
  int doors = 1;
  int fixtures = 4;  // sockets and light switches (small, identical: perceptual aliasing)
};

// Box furniture against the walls: cabinets (one box), desks (top, legs, monitor) and
// bookshelves.
struct FurnitureOptions {
  int count = 5;
  int designs = 2;             // distinct looks; the others repeat them exactly
  int bookshelves = 0;         // open shelves of books, each filled differently (extra pieces)
  double desk_fraction = 0.4;  // share of designs that are desks
  double min_width = 0.6;      // along the wall (m)
  double max_width = 1.2;
  double min_depth = 0.4;
  double max_depth = 0.6;
  double min_height = 0.7;  // cabinets; desks are 0.74 m high
  double max_height = 1.1;
};

struct FloorOptions {
  double contrast = 0.05;  // relative contrast of the mottled vinyl
  double tile_size = 0.0;  // m between tile seams; 0 = seamless
};

// Static light, baked into the textures: ambient plus a grid of ceiling lamps.
struct LightingOptions {
  double ambient = 0.6;
  double lamps = 0.45;          // strength of the lamps directly below one
  double lamp_variation = 0.1;  // relative random spread of the lamps' strengths
};

// Auto exposure: gain = clamp((target / view mean)^response * (1 + drift(frame)), 1 +- range).
struct ExposureOptions {
  double target = 0.5;        // mean image level aimed at (fraction of 255)
  double response = 0.5;      // 0 = fixed gain, 1 = the gain fully follows the view's brightness
  double drift = 0.07;        // amplitude of the slow random gain drift
  double range = 0.15;        // the gain stays within 1 +- range
  double drift_period = 240;  // frames of the slowest drift component
};

struct CameraOptions {
  bool motion_blur = true;
  double exposure_time = 1.0 / 30.0;  // s; blur length = |angular speed| * this * fx pixels
  double vignetting = 0.2;            // brightness lost in the image corners
  double min_depth = 0.5;             // m; nearer or farther -> 0 (no reading)
  double max_depth = 4.5;
};

// Sensor noise: image noise in 8-bit levels, depth noise like a Kinect v1.
struct NoiseOptions {
  double read = 2.0;                   // sigma of the signal-independent noise (levels)
  double shot = 0.06;                  // variance added per level of signal (levels)
  double depth_scale = 1.0;            // times Kinect's sigma(z) = 1.425e-3 z^2 (m)
  bool depth_quantization = true;      // to 1/8-pixel disparity steps
  double depth_edge_threshold = 0.04;  // m between neighbours that makes an edge
  double depth_edge_dropout = 0.5;     // probability of no reading on an edge
  double depth_dropout = 0.002;        // probability of no reading anywhere
};

// Every knob of the simulated world. The defaults are the "lab" preset.
struct WorldOptions {
  RoomOptions room;
  StartOptions start;
  WallOptions walls;
  FurnitureOptions furniture;
  FloorOptions floor;
  LightingOptions lighting;
  ExposureOptions exposure;
  CameraOptions camera;
  NoiseOptions noise;
  double texels_per_metre = 256;  // texture resolution
  uint64_t noise_seed = 0;        // seed of the per-frame noise; 0 = derived from the world seed
};

// "easy" | "lab" | "hard". Throws std::invalid_argument naming the valid presets.
WorldOptions WorldPreset(const std::string& name);
std::vector<std::string> WorldPresetNames();

}  // namespace evoloop::sim

#endif  // EVOLOOP_SIM_OPTIONS_H_
