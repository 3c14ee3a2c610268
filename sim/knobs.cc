#include "sim/knobs.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <variant>

namespace evoloop::sim {
namespace {

using DoubleRef = double& (*)(WorldOptions&);
using IntRef = int& (*)(WorldOptions&);
using BoolRef = bool& (*)(WorldOptions&);
using SeedRef = uint64_t& (*)(WorldOptions&);

// One knob: where it lives in WorldOptions and its valid range (inclusive).
struct Knob {
  const char* name;
  std::variant<DoubleRef, IntRef, BoolRef, SeedRef> ref;
  double min;
  double max;
};

// The one list of knobs: the world file, SetKnob and CheckWorldOptions all read it.
#define EVOLOOP_KNOB(path, lo, hi)                           \
  Knob {                                                     \
#path, +[](WorldOptions & o) -> auto& { return o.path; } \
    , lo, hi                                                 \
  }

const std::vector<Knob>& Knobs() {
  static const std::vector<Knob> knobs = {
      EVOLOOP_KNOB(room.length, 2.0, 30.0),
      EVOLOOP_KNOB(room.width, 2.0, 30.0),
      EVOLOOP_KNOB(room.height, 2.0, 6.0),
      EVOLOOP_KNOB(start.x, 0.0, 30.0),
      EVOLOOP_KNOB(start.y, 0.0, 30.0),
      EVOLOOP_KNOB(start.yaw, -10.0, 10.0),
      EVOLOOP_KNOB(start.clearance, 0.0, 10.0),
      EVOLOOP_KNOB(walls.poster_coverage, 0.0, 0.6),
      EVOLOOP_KNOB(walls.poster_designs, 0, 1000),
      EVOLOOP_KNOB(walls.photo_fraction, 0.0, 1.0),
      EVOLOOP_KNOB(walls.poster_bottom, 0.0, 3.0),
      EVOLOOP_KNOB(walls.plain_contrast, 0.0, 0.3),
      EVOLOOP_KNOB(walls.doors, 0, 8),
      EVOLOOP_KNOB(walls.fixtures, 0, 100),
      EVOLOOP_KNOB(furniture.count, 0, 40),
      EVOLOOP_KNOB(furniture.designs, 1, 40),
      EVOLOOP_KNOB(furniture.bookshelves, 0, 20),
      EVOLOOP_KNOB(furniture.desk_fraction, 0.0, 1.0),
      EVOLOOP_KNOB(furniture.min_width, 0.2, 3.0),
      EVOLOOP_KNOB(furniture.max_width, 0.2, 3.0),
      EVOLOOP_KNOB(furniture.min_depth, 0.2, 1.5),
      EVOLOOP_KNOB(furniture.max_depth, 0.2, 1.5),
      EVOLOOP_KNOB(furniture.min_height, 0.1, 2.4),
      EVOLOOP_KNOB(furniture.max_height, 0.1, 2.4),
      EVOLOOP_KNOB(floor.contrast, 0.0, 0.5),
      EVOLOOP_KNOB(floor.tile_size, 0.0, 3.0),
      EVOLOOP_KNOB(lighting.ambient, 0.0, 2.0),
      EVOLOOP_KNOB(lighting.lamps, 0.0, 2.0),
      EVOLOOP_KNOB(lighting.lamp_variation, 0.0, 1.0),
      EVOLOOP_KNOB(exposure.target, 0.05, 0.95),
      EVOLOOP_KNOB(exposure.response, 0.0, 1.0),
      EVOLOOP_KNOB(exposure.drift, 0.0, 0.5),
      EVOLOOP_KNOB(exposure.range, 0.0, 0.9),
      EVOLOOP_KNOB(exposure.drift_period, 1.0, 1e6),
      EVOLOOP_KNOB(camera.motion_blur, 0, 1),
      EVOLOOP_KNOB(camera.exposure_time, 0.0, 0.2),
      EVOLOOP_KNOB(camera.vignetting, 0.0, 0.8),
      EVOLOOP_KNOB(camera.min_depth, 0.0, 20.0),
      EVOLOOP_KNOB(camera.max_depth, 0.1, 20.0),
      EVOLOOP_KNOB(noise.read, 0.0, 50.0),
      EVOLOOP_KNOB(noise.shot, 0.0, 5.0),
      EVOLOOP_KNOB(noise.depth_scale, 0.0, 20.0),
      EVOLOOP_KNOB(noise.depth_quantization, 0, 1),
      EVOLOOP_KNOB(noise.depth_edge_threshold, 0.001, 2.0),
      EVOLOOP_KNOB(noise.depth_edge_dropout, 0.0, 1.0),
      EVOLOOP_KNOB(noise.depth_dropout, 0.0, 1.0),
      EVOLOOP_KNOB(texels_per_metre, 32.0, 1024.0),
      EVOLOOP_KNOB(noise_seed, 0, 0),  // any 64-bit value
  };
  return knobs;
}
#undef EVOLOOP_KNOB

const Knob& Find(const std::string& name) {
  for (const Knob& k : Knobs()) {
    if (name == k.name) return k;
  }
  throw std::invalid_argument("unknown key '" + name + "'");
}

// The shortest text that reads back as exactly v.
std::string Text(double v) {
  for (int precision = 6;; ++precision) {
    std::ostringstream s;
    s.precision(precision);
    s << v;
    if (precision >= 17 || std::strtod(s.str().c_str(), nullptr) == v) return s.str();
  }
}

std::string RangeText(const Knob& k) { return "[" + Text(k.min) + ", " + Text(k.max) + "]"; }

[[noreturn]] void Bad(const Knob& k, const std::string& expected, const std::string& value) {
  throw std::invalid_argument(std::string(k.name) + ": expected " + expected + ", got '" + value +
                              "'");
}

void CheckRange(const Knob& k, double v) {
  if (!(v >= k.min && v <= k.max)) {
    throw std::invalid_argument(std::string(k.name) + " = " + Text(v) + " is out of range " +
                                RangeText(k));
  }
}

// The visitor for SetKnob: parses text strictly (the whole text, nothing left over).
struct Setter {
  const Knob& k;
  WorldOptions& o;
  const std::string& text;

  void operator()(DoubleRef ref) const {
    errno = 0;
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0' || errno != 0 || !std::isfinite(v)) {
      Bad(k, "a number in " + RangeText(k), text);
    }
    if (!(v >= k.min && v <= k.max)) Bad(k, "a number in " + RangeText(k), text);
    ref(o) = v;
  }
  void operator()(IntRef ref) const {
    errno = 0;
    char* end = nullptr;
    const long v = std::strtol(text.c_str(), &end, 10);
    if (text.empty() || *end != '\0' || errno != 0 || v < k.min || v > k.max) {
      Bad(k, "an integer in " + RangeText(k), text);
    }
    ref(o) = static_cast<int>(v);
  }
  void operator()(BoolRef ref) const {
    if (text == "true" || text == "yes" || text == "on" || text == "1") {
      ref(o) = true;
    } else if (text == "false" || text == "no" || text == "off" || text == "0") {
      ref(o) = false;
    } else {
      Bad(k, "true or false", text);
    }
  }
  void operator()(SeedRef ref) const {
    errno = 0;
    char* end = nullptr;
    const unsigned long long v = std::strtoull(text.c_str(), &end, 10);
    if (text.empty() || text[0] == '-' || *end != '\0' || errno != 0) {
      Bad(k, "an unsigned 64-bit integer", text);
    }
    ref(o) = v;
  }
};

void Require(bool ok, const std::string& message) {
  if (!ok) throw std::invalid_argument(message);
}

}  // namespace

std::vector<std::string> KnobNames() {
  std::vector<std::string> names;
  for (const Knob& k : Knobs()) names.emplace_back(k.name);
  return names;
}

void SetKnob(WorldOptions& options, const std::string& name, const std::string& value) {
  const Knob& k = Find(name);
  std::visit(Setter{k, options, value}, k.ref);
}

std::string GetKnob(const WorldOptions& options, const std::string& name) {
  const Knob& k = Find(name);
  WorldOptions copy = options;
  return std::visit(
      [&copy](auto ref) -> std::string {
        using T = std::decay_t<decltype(ref(copy))>;
        if constexpr (std::is_same_v<T, bool>) return ref(copy) ? "true" : "false";
        if constexpr (std::is_same_v<T, double>) return Text(ref(copy));
        return std::to_string(ref(copy));
      },
      k.ref);
}

void CheckWorldOptions(const WorldOptions& options) {
  WorldOptions o = options;  // the accessors take a mutable reference; nothing is changed
  for (const Knob& k : Knobs()) {
    std::visit(
        [&](auto ref) {
          using T = std::decay_t<decltype(ref(o))>;
          if constexpr (std::is_same_v<T, double> || std::is_same_v<T, int>) {
            CheckRange(k, static_cast<double>(ref(o)));
          }
        },
        k.ref);
  }
  const auto pair = [](const char* a, double va, const char* b, double vb) {
    Require(va <= vb,
            std::string(a) + " (" + Text(va) + ") is larger than " + b + " (" + Text(vb) + ")");
  };
  pair("furniture.min_width", o.furniture.min_width, "furniture.max_width", o.furniture.max_width);
  pair("furniture.min_depth", o.furniture.min_depth, "furniture.max_depth", o.furniture.max_depth);
  pair("furniture.min_height", o.furniture.min_height, "furniture.max_height",
       o.furniture.max_height);
  pair("camera.min_depth", o.camera.min_depth, "camera.max_depth", o.camera.max_depth);
  // The robot (radius 0.18 m) must fit where it starts.
  const double margin = 0.3;
  Require(o.start.x >= margin && o.start.x <= o.room.length - margin,
          "start.x = " + Text(o.start.x) + " is not inside the room (0.3 m from its walls)");
  Require(o.start.y >= margin && o.start.y <= o.room.width - margin,
          "start.y = " + Text(o.start.y) + " is not inside the room (0.3 m from its walls)");
  Require(o.floor.tile_size == 0.0 || o.floor.tile_size >= 0.1,
          "floor.tile_size = " + Text(o.floor.tile_size) + " must be 0 (seamless) or >= 0.1");
}

}  // namespace evoloop::sim
