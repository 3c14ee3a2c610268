#ifndef EVOLOOP_SIM_WORLD_FILE_H_
#define EVOLOOP_SIM_WORLD_FILE_H_

#include <string>

#include "sim/options.h"

namespace evoloop::sim {

// Reads a world file (YAML): an optional `preset: easy|lab|hard` (default lab), then any knob
// overrides in groups, e.g.
//   preset: lab
//   walls: {poster_coverage: 0.1, doors: 2}
//   camera: {motion_blur: false}
// An unreadable file, a YAML error, an unknown key or a bad value -> std::runtime_error with a
// one-line message naming the file and the key.
WorldOptions LoadWorldFile(const std::string& path);

// The same from YAML text; `source` names it in messages.
WorldOptions ParseWorldYaml(const std::string& text, const std::string& source);

}  // namespace evoloop::sim

#endif  // EVOLOOP_SIM_WORLD_FILE_H_
