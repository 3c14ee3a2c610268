#ifndef EVOLOOP_BAG_TOPIC_H_
#define EVOLOOP_BAG_TOPIC_H_

#include <string>

namespace evoloop::bag {

// One row of rosbag2's topics table, with ROS 2 names ("/clock", "rosgraph_msgs/msg/Clock").
struct TopicMetadata {
  std::string name;
  std::string type;
  std::string serialization_format = "cdr";
  std::string offered_qos_profiles;  // rosbag2's YAML list of the publishers' QoS
  std::string type_description_hash;
};

inline bool operator==(const TopicMetadata& a, const TopicMetadata& b) {
  return a.name == b.name && a.type == b.type && a.serialization_format == b.serialization_format &&
         a.offered_qos_profiles == b.offered_qos_profiles &&
         a.type_description_hash == b.type_description_hash;
}

}  // namespace evoloop::bag

#endif  // EVOLOOP_BAG_TOPIC_H_
