#ifndef EVOLOOP_PARTICIPANTS_COMMON_ODOMETRY_H_
#define EVOLOOP_PARTICIPANTS_COMMON_ODOMETRY_H_

#include <cmath>
#include <string>

#include "base/types.h"
#include "nav_msgs.h"
#include "participants/common/ros_time.h"

namespace evoloop {

inline geometry_msgs::msg::Quaternion YawToQuaternion(double yaw) {
  geometry_msgs::msg::Quaternion q;
  q.z(std::sin(yaw / 2));
  q.w(std::cos(yaw / 2));
  return q;
}

inline double QuaternionToYaw(const geometry_msgs::msg::Quaternion& q) {
  return std::atan2(2.0 * (q.w() * q.z() + q.x() * q.y()),
                    1.0 - 2.0 * (q.y() * q.y() + q.z() * q.z()));
}

// A planar pose and velocity as nav_msgs/Odometry (REP 105 frames).
inline nav_msgs::msg::Odometry ToOdometry(const base::Pose2& pose, const base::Velocity& velocity,
                                          int64_t stamp_ns, const std::string& frame_id) {
  nav_msgs::msg::Odometry odom;
  odom.header().stamp(ToRosTime(stamp_ns));
  odom.header().frame_id(frame_id);
  odom.child_frame_id("base_link");
  odom.pose().pose().position().x(pose.x);
  odom.pose().pose().position().y(pose.y);
  odom.pose().pose().orientation(YawToQuaternion(pose.yaw));
  odom.twist().twist().linear().x(velocity.linear);
  odom.twist().twist().angular().z(velocity.angular);
  // Planar robot: x, y, yaw uncertain; z, roll, pitch known (tiny variance, as Kobuki's driver).
  const double variances[6] = {1e-3, 1e-3, 1e-9, 1e-9, 1e-9, 1e-3};
  for (int i = 0; i < 6; ++i) {
    odom.pose().covariance()[i * 7] = variances[i];
    odom.twist().covariance()[i * 7] = variances[i];
  }
  return odom;
}

inline base::Pose2 FromOdometry(const nav_msgs::msg::Odometry& odom) {
  const auto& p = odom.pose().pose();
  return base::Pose2{p.position().x(), p.position().y(), QuaternionToYaw(p.orientation())};
}

}  // namespace evoloop

#endif  // EVOLOOP_PARTICIPANTS_COMMON_ODOMETRY_H_
