// ROS 2 names in a bag, DDS names on the wire, both ways.
#include <gtest/gtest.h>

#include "bag/names.h"

namespace evoloop::bag {
namespace {

TEST(BagNames, TopicsMapBothWays) {
  EXPECT_EQ(RosTopicToDds("/camera/rgb/image_raw"), "rt/camera/rgb/image_raw");
  EXPECT_EQ(DdsTopicToRos("rt/camera/rgb/image_raw"), "/camera/rgb/image_raw");
  EXPECT_EQ(RosTopicToDds("/clock"), "rt/clock");
  EXPECT_EQ(DdsTopicToRos("rt/clock"), "/clock");
  // Names outside the mapping pass unchanged, so they still round-trip.
  EXPECT_EQ(DdsTopicToRos("ros_discovery_info"), "ros_discovery_info");
  EXPECT_EQ(RosTopicToDds("ros_discovery_info"), "ros_discovery_info");
  EXPECT_EQ(DdsTopicToRos("rt/"), "rt/");
  EXPECT_EQ(RosTopicToDds("/"), "/");
  for (const char* dds : {"rt/a", "rt/a/b/c", "rq/x", "plain"}) {
    EXPECT_EQ(RosTopicToDds(DdsTopicToRos(dds)), dds);
  }
}

TEST(BagNames, TypesMapBothWays) {
  EXPECT_EQ(RosTypeToDds("sensor_msgs/msg/Image"), "sensor_msgs::msg::dds_::Image_");
  EXPECT_EQ(DdsTypeToRos("sensor_msgs::msg::dds_::Image_"), "sensor_msgs/msg/Image");
  EXPECT_EQ(RosTypeToDds("rosgraph_msgs/msg/Clock"), "rosgraph_msgs::msg::dds_::Clock_");
  EXPECT_EQ(DdsTypeToRos("evoloop_msgs::msg::dds_::SlamInfo_"), "evoloop_msgs/msg/SlamInfo");
  EXPECT_EQ(RosTypeToDds("example_interfaces/srv/AddTwoInts_Request"),
            "example_interfaces::srv::dds_::AddTwoInts_Request_");
  // A plain DDS type (not generated with -typeros2) is kept as it is.
  EXPECT_EQ(DdsTypeToRos("rgbd::Image"), "rgbd::Image");
  EXPECT_EQ(RosTypeToDds("rgbd::Image"), "rgbd::Image");
  EXPECT_EQ(DdsTypeToRos("a::dds_::_"), "a::dds_::_");
  for (const char* dds : {"std_msgs::msg::dds_::String_", "a::b::c::dds_::T_", "rgbd::Image"}) {
    EXPECT_EQ(RosTypeToDds(DdsTypeToRos(dds)), dds);
  }
  for (const char* ros : {"std_msgs/msg/String", "a/b/c/T", "nav_msgs/msg/Odometry"}) {
    EXPECT_EQ(DdsTypeToRos(RosTypeToDds(ros)), ros);
  }
}

TEST(BagNames, CommandLineTopicsTakeEitherName) {
  EXPECT_EQ(TopicArgumentToDds("/slam/info"), "rt/slam/info");
  EXPECT_EQ(TopicArgumentToDds("rt/slam/info"), "rt/slam/info");
}

}  // namespace
}  // namespace evoloop::bag
