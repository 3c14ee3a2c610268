#ifndef EVOLOOP_BAG_INFO_H_
#define EVOLOOP_BAG_INFO_H_

#include <cstdint>
#include <string>

#include "bag/bag_reader.h"

namespace evoloop::bag {

// `ros2 bag info`'s layout: files, size, storage, duration, start and end (UTC), message count,
// then one line per topic with its type, count and serialization format.
std::string FormatInfo(const BagSummary& summary);

// "28.0 KiB", "1.4 GiB".
std::string HumanBytes(uint64_t bytes);
// "2020-04-02 22:23:55.112411371 UTC (1585866235.112411371)".
std::string HumanTime(int64_t ns_since_epoch);

}  // namespace evoloop::bag

#endif  // EVOLOOP_BAG_INFO_H_
