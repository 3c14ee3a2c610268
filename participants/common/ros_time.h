#ifndef EVOLOOP_PARTICIPANTS_COMMON_ROS_TIME_H_
#define EVOLOOP_PARTICIPANTS_COMMON_ROS_TIME_H_

#include <chrono>
#include <cstdint>

#include "builtin_interfaces.h"

namespace evoloop {

inline builtin_interfaces::msg::Time ToRosTime(int64_t nanoseconds) {
  builtin_interfaces::msg::Time t;
  t.sec(static_cast<int32_t>(nanoseconds / 1000000000));
  t.nanosec(static_cast<uint32_t>(nanoseconds % 1000000000));
  return t;
}

inline int64_t ToNanoseconds(const builtin_interfaces::msg::Time& t) {
  return static_cast<int64_t>(t.sec()) * 1000000000 + t.nanosec();
}

// Wall-clock time now, in ns since the epoch.
inline int64_t WallNowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace evoloop

#endif  // EVOLOOP_PARTICIPANTS_COMMON_ROS_TIME_H_
