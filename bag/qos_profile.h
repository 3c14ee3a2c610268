#ifndef EVOLOOP_BAG_QOS_PROFILE_H_
#define EVOLOOP_BAG_QOS_PROFILE_H_

#include <cstdint>
#include <string>
#include <vector>

namespace evoloop::bag {

// A duration as rmw writes it; {2147483647, 4294967295} is infinite.
struct RosDuration {
  int64_t sec = 0;
  int64_t nsec = 0;
};

// One publisher's QoS in rosbag2's offered_qos_profiles, with rmw's enum values.
struct OfferedQos {
  static constexpr int kHistoryUnknown = 3;
  static constexpr int kReliable = 1;
  static constexpr int kBestEffort = 2;
  static constexpr int kTransientLocal = 1;
  static constexpr int kVolatile = 2;
  static constexpr int kLivelinessAutomatic = 1;
  static constexpr int kLivelinessManualByTopic = 3;

  int history = kHistoryUnknown;  // publishers do not announce their history
  int depth = 0;
  int reliability = kReliable;
  int durability = kVolatile;
  RosDuration deadline;
  RosDuration lifespan;
  int liveliness = kLivelinessAutomatic;
  RosDuration liveliness_lease_duration;
  bool avoid_ros_namespace_conventions = false;
};

// rosbag2's text for a topic's publishers ("- history: 3\n  depth: 0\n  ...").
std::string FormatOfferedQos(const std::vector<OfferedQos>& offers);
// The publishers in that text; an empty or unreadable text gives none.
std::vector<OfferedQos> ParseOfferedQos(const std::string& text);

// What a reader may request so that it matches every one of the offers (and a writer may offer
// so that the recorded publishers' readers match it): reliable unless one of them is best
// effort, transient local only when all of them are. No offers: reliable, volatile.
struct CompatibleQos {
  bool reliable = true;
  bool transient_local = false;
};
CompatibleQos CompatibleWith(const std::vector<OfferedQos>& offers);

}  // namespace evoloop::bag

#endif  // EVOLOOP_BAG_QOS_PROFILE_H_
