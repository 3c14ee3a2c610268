#include "base/episode.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace evoloop::base {
namespace {

constexpr double kMaxTurns = 20.0;
constexpr double kMaxSettle = 60.0;
constexpr double kDoneTolerance = 0.2 * M_PI / 180.0;  // rad left when the turn counts as done
constexpr double kMinSpeed = 0.02;                     // rad/s, so the last degree still ends

std::string Format(const char* what, double value) {
  std::ostringstream s;
  s << what << " " << value;
  return s.str();
}

}  // namespace

std::string EpisodeRunner::Validate(const EpisodePlan& plan, const VelocityLimits& limits) {
  if (!std::isfinite(plan.turns) || plan.turns == 0.0 || std::abs(plan.turns) > kMaxTurns) {
    return Format("turns must be non-zero and at most 20 in magnitude, got", plan.turns);
  }
  if (!std::isfinite(plan.angular_speed) || plan.angular_speed <= 0.0 ||
      plan.angular_speed > limits.max_angular) {
    return Format("angular speed must be in (0, max_angular] rad/s, got", plan.angular_speed);
  }
  if (!std::isfinite(plan.settle_time) || plan.settle_time < 0.0 || plan.settle_time > kMaxSettle) {
    return Format("settle time must be in [0, 60] s, got", plan.settle_time);
  }
  return "";
}

bool EpisodeRunner::Start(const std::string& id, const EpisodePlan& plan,
                          const VelocityLimits& limits, double now, double odometry_yaw) {
  if (running()) {
    reason_ = "episode '" + id_ + "' is running";
    return false;
  }
  if (std::string why = Validate(plan, limits); !why.empty()) {
    reason_ = why;
    return false;
  }
  phase_ = plan.settle_time > 0.0 ? EpisodePhase::kSettling : EpisodePhase::kTurning;
  id_ = id;
  reason_.clear();
  plan_ = plan;
  max_acceleration_ = limits.max_angular_acceleration;
  start_time_ = now;
  last_yaw_ = odometry_yaw;
  travelled_ = 0.0;
  return true;
}

void EpisodeRunner::Abort(const std::string& reason) {
  if (!running()) return;
  phase_ = EpisodePhase::kAborted;
  reason_ = reason;
}

double EpisodeRunner::progress() const {
  const double target = 2.0 * M_PI * std::abs(plan_.turns);
  return std::clamp(std::abs(travelled_) / target, 0.0, 1.0);
}

double EpisodeRunner::Update(double now, double odometry_yaw) {
  if (!running()) return 0.0;
  travelled_ += WrapAngle(odometry_yaw - last_yaw_);
  last_yaw_ = odometry_yaw;
  if (phase_ == EpisodePhase::kSettling) {
    if (now - start_time_ < plan_.settle_time) return 0.0;
    phase_ = EpisodePhase::kTurning;
  }
  const double direction = plan_.turns > 0.0 ? 1.0 : -1.0;
  const double remaining = 2.0 * M_PI * std::abs(plan_.turns) - direction * travelled_;
  if (remaining <= kDoneTolerance) {
    phase_ = EpisodePhase::kDone;
    return 0.0;
  }
  // The fastest speed from which the base can still stop within what is left to turn.
  const double stoppable = std::sqrt(2.0 * max_acceleration_ * remaining);
  return direction * std::max(kMinSpeed, std::min(plan_.angular_speed, stoppable));
}

}  // namespace evoloop::base
