#ifndef EVOLOOP_SIM_WORLD_H_
#define EVOLOOP_SIM_WORLD_H_

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "sim/options.h"

namespace evoloop::sim {

struct Scene;

// What a built world holds, for logs and tests.
struct WorldSummary {
  int posters = 0;  // posters and pictures, photos included
  int photos = 0;
  double poster_area = 0;  // m^2
  int doors = 0;
  int fixtures = 0;
  int furniture = 0;                       // pieces
  int boxes = 0;                           // boxes they are made of
  std::vector<std::string> texture_files;  // images used from the texture folder, in name order
};

// A textured room with box furniture, built once and then only read: copies share it, and
// any number of threads may render it at once.
class World {
 public:
  // texture_dir empty: procedural textures from seed. Otherwise every JPEG/PNG image in the
  // folder (name order) becomes a poster or picture. Throws std::invalid_argument for bad
  // options, std::runtime_error("texture folder X has no JPEG or PNG images") for a folder
  // without a readable image.
  static World Build(const WorldOptions& options, uint64_t seed,
                     const std::string& texture_dir = "");

  const WorldOptions& options() const { return options_; }
  uint64_t seed() const { return seed_; }
  const WorldSummary& summary() const { return summary_; }
  // Where the robot starts (options().start): base_link in the world.
  RobotPose start() const { return {options_.start.x, options_.start.y, options_.start.yaw}; }

  // Whether a round robot of `radius` at (x, y) touches no wall and no furniture.
  bool IsFree(double x, double y, double radius) const;

  const Scene& scene() const { return *scene_; }

 private:
  World() = default;

  WorldOptions options_;
  uint64_t seed_ = 0;
  WorldSummary summary_;
  std::shared_ptr<const Scene> scene_;
};

}  // namespace evoloop::sim

#endif  // EVOLOOP_SIM_WORLD_H_
