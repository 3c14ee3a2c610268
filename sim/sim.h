#ifndef EVOLOOP_SIM_SIM_H_
#define EVOLOOP_SIM_SIM_H_

// The simulator's public API in one include: options and presets, world files, the world and
// its renderer. See docs/simulator.md.

#include "sim/knobs.h"       // IWYU pragma: export
#include "sim/options.h"     // IWYU pragma: export
#include "sim/renderer.h"    // IWYU pragma: export
#include "sim/world.h"       // IWYU pragma: export
#include "sim/world_file.h"  // IWYU pragma: export

#endif  // EVOLOOP_SIM_SIM_H_
