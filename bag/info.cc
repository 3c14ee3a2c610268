#include "bag/info.h"

#include <cinttypes>
#include <cstdio>
#include <ctime>
#include <sstream>

namespace evoloop::bag {
namespace {

constexpr int64_t kNsPerSecond = 1000000000;
constexpr int kLabelWidth = 19;

std::string Label(const std::string& label) {
  return label + std::string(kLabelWidth - label.size(), ' ');
}

std::string Seconds(int64_t ns) {
  char text[48];
  const char* sign = ns < 0 ? "-" : "";
  const uint64_t magnitude = ns < 0 ? static_cast<uint64_t>(-(ns + 1)) + 1 : ns;
  std::snprintf(text, sizeof(text), "%s%" PRIu64 ".%09" PRIu64, sign, magnitude / kNsPerSecond,
                magnitude % kNsPerSecond);
  return text;
}

}  // namespace

std::string HumanBytes(uint64_t bytes) {
  const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB"};
  double value = static_cast<double>(bytes);
  int unit = 0;
  while (value >= 1024.0 && unit < 4) {
    value /= 1024.0;
    ++unit;
  }
  char text[32];
  if (unit == 0) {
    std::snprintf(text, sizeof(text), "%" PRIu64 " B", bytes);
  } else {
    std::snprintf(text, sizeof(text), "%.1f %s", value, units[unit]);
  }
  return text;
}

std::string HumanTime(int64_t ns) {
  int64_t sec = ns / kNsPerSecond;
  int64_t frac = ns % kNsPerSecond;
  if (frac < 0) {
    frac += kNsPerSecond;
    sec -= 1;
  }
  const auto t = static_cast<std::time_t>(sec);
  std::tm utc{};
  gmtime_r(&t, &utc);
  char date[32];
  std::strftime(date, sizeof(date), "%Y-%m-%d %H:%M:%S", &utc);
  char text[96];
  std::snprintf(text, sizeof(text), "%s.%09" PRId64 " UTC (%s)", date, frac, Seconds(ns).c_str());
  return text;
}

std::string FormatInfo(const BagSummary& s) {
  std::ostringstream out;
  out << Label("Files:");
  for (size_t i = 0; i < s.files.size(); ++i) {
    out << (i == 0 ? "" : "\n" + std::string(kLabelWidth, ' ')) << s.files[i];
  }
  out << "\n" << Label("Bag size:") << HumanBytes(s.size_bytes) << "\n";
  out << Label("Storage id:") << s.storage_identifier << "\n";
  out << Label("Metadata:")
      << (s.has_metadata_file ? "metadata.yaml" : "none (counted from the .db3 files)") << "\n";
  const bool empty = s.message_count == 0;
  out << Label("Duration:") << (empty ? "0.000000000" : Seconds(s.end_ns - s.start_ns)) << "s\n";
  out << Label("Start:") << (empty ? "-" : HumanTime(s.start_ns)) << "\n";
  out << Label("End:") << (empty ? "-" : HumanTime(s.end_ns)) << "\n";
  out << Label("Messages:") << s.message_count << "\n";
  out << Label("Topic information:");
  if (s.topics.empty()) out << "none";
  for (size_t i = 0; i < s.topics.size(); ++i) {
    const TopicSummary& t = s.topics[i];
    out << (i == 0 ? "" : std::string(kLabelWidth, ' ')) << "Topic: " << t.topic.name
        << " | Type: " << t.topic.type << " | Count: " << t.message_count
        << " | Serialization Format: " << t.topic.serialization_format << "\n";
  }
  if (s.topics.empty()) out << "\n";
  return out.str();
}

}  // namespace evoloop::bag
