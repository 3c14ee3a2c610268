#ifndef EVOLOOP_BASE_TYPES_H_
#define EVOLOOP_BASE_TYPES_H_

#include <cmath>

namespace evoloop::base {

// A planar pose of base_link: metres and radians, yaw counter-clockwise.
struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
};

// A velocity command or measurement of a differential-drive base (m/s, rad/s).
struct Velocity {
  double linear = 0.0;
  double angular = 0.0;
};

// Kobuki's limits: 0.7 m/s and 180 deg/s; accelerations as its driver's defaults.
struct VelocityLimits {
  double max_linear = 0.7;                // m/s
  double max_angular = M_PI;              // rad/s
  double max_linear_acceleration = 1.0;   // m/s^2
  double max_angular_acceleration = 4.0;  // rad/s^2
};

// Wraps an angle to (-pi, pi].
inline double WrapAngle(double a) {
  a = std::fmod(a + M_PI, 2.0 * M_PI);
  if (a <= 0.0) a += 2.0 * M_PI;
  return a - M_PI;
}

}  // namespace evoloop::base

#endif  // EVOLOOP_BASE_TYPES_H_
