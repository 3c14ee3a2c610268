#ifndef EVOLOOP_BAG_NAMES_H_
#define EVOLOOP_BAG_NAMES_H_

#include <string>

namespace evoloop::bag {

// ROS 2 names in a bag, DDS names on the wire (rmw_fastrtps's mapping). Names outside that
// mapping (a DDS topic without "rt/", a type that is not pkg::msg::dds_::T_) pass unchanged in
// both directions, so every mapping round-trips.

// "/camera/rgb/image_raw" <-> "rt/camera/rgb/image_raw".
std::string RosTopicToDds(const std::string& ros_topic);
std::string DdsTopicToRos(const std::string& dds_topic);

// "sensor_msgs/msg/Image" <-> "sensor_msgs::msg::dds_::Image_".
std::string RosTypeToDds(const std::string& ros_type);
std::string DdsTypeToRos(const std::string& dds_type);

// A topic named on the command line, either way ("/clock" or "rt/clock"), as a DDS name.
std::string TopicArgumentToDds(const std::string& topic);

}  // namespace evoloop::bag

#endif  // EVOLOOP_BAG_NAMES_H_
