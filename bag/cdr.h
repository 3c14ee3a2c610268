#ifndef EVOLOOP_BAG_CDR_H_
#define EVOLOOP_BAG_CDR_H_

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace evoloop::bag {

// The little CDR a bag tool needs without the message types: a serialized payload starts with
// a 4-byte encapsulation header (00 00 big endian, 00 01 little endian, then two option bytes),
// and the body is aligned from the byte after it.

// The header stamp of a message whose first field is std_msgs/Header (sensor_msgs/Image,
// evoloop_msgs/SlamInfo, ...): int32 sec, uint32 nanosec. Nothing when the payload is too short
// or its encapsulation is not CDR.
std::optional<int64_t> HeaderStampNs(const uint8_t* data, size_t size);
inline std::optional<int64_t> HeaderStampNs(const std::vector<uint8_t>& payload) {
  return HeaderStampNs(payload.data(), payload.size());
}

// Rewrites that header stamp in place (same layout as above); false when the payload is not CDR
// or too short, and then it is left as it was.
bool SetHeaderStampNs(std::vector<uint8_t>& payload, int64_t stamp_ns);

// A rosgraph_msgs/Clock payload (little endian) for a time in ns.
std::vector<uint8_t> EncodeClock(int64_t time_ns);

// The text of a std_msgs/String payload: uint32 length including the NUL, then the bytes.
std::optional<std::string> DecodeString(const std::vector<uint8_t>& payload);

}  // namespace evoloop::bag

#endif  // EVOLOOP_BAG_CDR_H_
