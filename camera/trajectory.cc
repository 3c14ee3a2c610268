#include "camera/trajectory.h"

#include <algorithm>
#include <cmath>
#include <iterator>

namespace evoloop::camera {
namespace {

struct Quat {
  double x, y, z, w;
};

Quat Normalized(const Quat& q) {
  const double n = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
  if (n == 0.0) return Quat{0.0, 0.0, 0.0, 1.0};
  return Quat{q.x / n, q.y / n, q.z / n, q.w / n};
}

}  // namespace

Pose3 Interpolate(const Pose3& a, const Pose3& b, double t) {
  Pose3 out;
  out.x = a.x + t * (b.x - a.x);
  out.y = a.y + t * (b.y - a.y);
  out.z = a.z + t * (b.z - a.z);

  // Recorded quaternions are rounded, hence not quite unit: normalise before and after.
  const Quat p = Normalized({a.qx, a.qy, a.qz, a.qw});
  Quat q = Normalized({b.qx, b.qy, b.qz, b.qw});
  double dot = p.x * q.x + p.y * q.y + p.z * q.z + p.w * q.w;
  if (dot < 0.0) {  // q and -q are the same rotation; take the short way
    q = Quat{-q.x, -q.y, -q.z, -q.w};
    dot = -dot;
  }
  double wp = 1.0 - t, wq = t;
  if (dot < 0.9995) {  // else nearly parallel: the linear weights are exact enough and stable
    const double theta = std::acos(std::min(dot, 1.0));
    const double s = std::sin(theta);
    wp = std::sin((1.0 - t) * theta) / s;
    wq = std::sin(t * theta) / s;
  }
  const Quat r = Normalized(
      {wp * p.x + wq * q.x, wp * p.y + wq * q.y, wp * p.z + wq * q.z, wp * p.w + wq * q.w});
  out.qx = r.x;
  out.qy = r.y;
  out.qz = r.z;
  out.qw = r.w;
  return out;
}

std::optional<Pose3> Trajectory::At(int64_t stamp_ns) const {
  if (poses_.empty() || stamp_ns < poses_.front().stamp_ns || stamp_ns > poses_.back().stamp_ns) {
    return std::nullopt;
  }
  // The first sample at or after the stamp, and the one before it.
  const auto after =
      std::lower_bound(poses_.begin(), poses_.end(), stamp_ns,
                       [](const StampedPose& p, int64_t stamp) { return p.stamp_ns < stamp; });
  if (after->stamp_ns == stamp_ns || after == poses_.begin()) {
    return Interpolate(after->pose, after->pose, 0.0);  // normalised like the rest
  }
  const auto before = std::prev(after);
  const double t = static_cast<double>(stamp_ns - before->stamp_ns) /
                   static_cast<double>(after->stamp_ns - before->stamp_ns);
  return Interpolate(before->pose, after->pose, t);
}

}  // namespace evoloop::camera
