#include "bag/cdr.h"

#include <utility>

namespace evoloop::bag {
namespace {

constexpr size_t kHeaderBytes = 4;
constexpr int64_t kNsPerSecond = 1000000000;

// The byte order of a plain CDR payload: true for little endian, nothing when not CDR.
std::optional<bool> LittleEndian(const uint8_t* data, size_t size) {
  if (size < kHeaderBytes || data[0] != 0x00) return std::nullopt;
  if (data[1] == 0x00) return false;
  if (data[1] == 0x01) return true;
  return std::nullopt;
}

uint32_t ReadU32(const uint8_t* p, bool little_endian) {
  if (little_endian) {
    return static_cast<uint32_t>(p[0]) | static_cast<uint32_t>(p[1]) << 8 |
           static_cast<uint32_t>(p[2]) << 16 | static_cast<uint32_t>(p[3]) << 24;
  }
  return static_cast<uint32_t>(p[3]) | static_cast<uint32_t>(p[2]) << 8 |
         static_cast<uint32_t>(p[1]) << 16 | static_cast<uint32_t>(p[0]) << 24;
}

void WriteU32(uint8_t* p, uint32_t value, bool little_endian) {
  for (int i = 0; i < 4; ++i) {
    const int shift = little_endian ? 8 * i : 8 * (3 - i);
    p[i] = static_cast<uint8_t>(value >> shift);
  }
}

// A time in ns as ROS's (int32 sec, uint32 nanosec >= 0).
std::pair<int32_t, uint32_t> SplitNs(int64_t time_ns) {
  int64_t sec = time_ns / kNsPerSecond;
  int64_t nanosec = time_ns % kNsPerSecond;
  if (nanosec < 0) {
    nanosec += kNsPerSecond;
    sec -= 1;
  }
  return {static_cast<int32_t>(sec), static_cast<uint32_t>(nanosec)};
}

void AppendU32(std::vector<uint8_t>& out, uint32_t value) {
  for (int shift = 0; shift < 32; shift += 8) out.push_back(static_cast<uint8_t>(value >> shift));
}

}  // namespace

std::optional<int64_t> HeaderStampNs(const uint8_t* data, size_t size) {
  const std::optional<bool> little = LittleEndian(data, size);
  if (!little || size < kHeaderBytes + 8) return std::nullopt;
  const auto sec = static_cast<int32_t>(ReadU32(data + kHeaderBytes, *little));
  const uint32_t nanosec = ReadU32(data + kHeaderBytes + 4, *little);
  return static_cast<int64_t>(sec) * kNsPerSecond + nanosec;
}

bool SetHeaderStampNs(std::vector<uint8_t>& payload, int64_t stamp_ns) {
  const std::optional<bool> little = LittleEndian(payload.data(), payload.size());
  if (!little || payload.size() < kHeaderBytes + 8) return false;
  const auto [sec, nanosec] = SplitNs(stamp_ns);
  WriteU32(payload.data() + kHeaderBytes, static_cast<uint32_t>(sec), *little);
  WriteU32(payload.data() + kHeaderBytes + 4, nanosec, *little);
  return true;
}

std::vector<uint8_t> EncodeClock(int64_t time_ns) {
  const auto [sec, nanosec] = SplitNs(time_ns);
  std::vector<uint8_t> out{0x00, 0x01, 0x00, 0x00};
  AppendU32(out, static_cast<uint32_t>(sec));
  AppendU32(out, nanosec);
  return out;
}

std::optional<std::string> DecodeString(const std::vector<uint8_t>& payload) {
  const std::optional<bool> little = LittleEndian(payload.data(), payload.size());
  if (!little || payload.size() < kHeaderBytes + 4) return std::nullopt;
  const uint32_t length = ReadU32(payload.data() + kHeaderBytes, *little);
  const size_t begin = kHeaderBytes + 4;
  if (length == 0 || length > payload.size() - begin || payload[begin + length - 1] != '\0') {
    return std::nullopt;
  }
  return std::string(reinterpret_cast<const char*>(payload.data() + begin), length - 1);
}

}  // namespace evoloop::bag
