#ifndef EVOLOOP_PARTICIPANTS_BASE_CONFIG_H_
#define EVOLOOP_PARTICIPANTS_BASE_CONFIG_H_

#include <string>

#include "base/base_controller.h"
#include "base/sim_backend.h"

namespace evoloop {

// Everything evoloop-base reads from its YAML config (every key optional):
//   limits: {max_linear, max_angular, max_linear_acceleration, max_angular_acceleration}
//   command_timeout: 0.5
//   sim: {seed, start: {x, y, yaw},
//         odometry_noise: {linear_scale_error, angular_scale_error, yaw_drift, angular_noise}}
struct BaseConfig {
  base::BaseControllerOptions controller;
  base::SimBackendOptions sim;
};

// Throws std::runtime_error with one line naming the file and the key for unknown keys, values
// of the wrong type, and values out of range (negative limits, NaN).
BaseConfig LoadBaseConfig(const std::string& path);

// Checks a config built in code or from flags the same way.
void ValidateBaseConfig(const BaseConfig& config);

}  // namespace evoloop

#endif  // EVOLOOP_PARTICIPANTS_BASE_CONFIG_H_
