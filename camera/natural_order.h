// File-name order as people expect it: "2.jpg" before "10.jpg".
#ifndef EVOLOOP_CAMERA_NATURAL_ORDER_H_
#define EVOLOOP_CAMERA_NATURAL_ORDER_H_

#include <string>

namespace evoloop::camera {

// Compares digit runs as numbers (any length; "007" equals "7" and then sorts first) and other
// characters case-insensitively; ties fall back to plain byte order, so the order is strict.
bool NaturalLess(const std::string& a, const std::string& b);

}  // namespace evoloop::camera

#endif  // EVOLOOP_CAMERA_NATURAL_ORDER_H_
