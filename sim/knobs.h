#ifndef EVOLOOP_SIM_KNOBS_H_
#define EVOLOOP_SIM_KNOBS_H_

#include <string>
#include <vector>

#include "sim/options.h"

namespace evoloop::sim {

// Every knob of WorldOptions by its dotted name as in a world file ("walls.poster_coverage").
std::vector<std::string> KnobNames();

// Sets one knob from text ("0.1", "true", "7"). Throws std::invalid_argument with a one-line
// message for an unknown name, a value of the wrong kind or one out of the knob's range.
void SetKnob(WorldOptions& options, const std::string& name, const std::string& value);

// The knob's current value as text.
std::string GetKnob(const WorldOptions& options, const std::string& name);

// Checks every knob's range and the relations between knobs (min <= max, the start inside
// the room, ...). Throws std::invalid_argument naming the first bad knob.
void CheckWorldOptions(const WorldOptions& options);

}  // namespace evoloop::sim

#endif  // EVOLOOP_SIM_KNOBS_H_
