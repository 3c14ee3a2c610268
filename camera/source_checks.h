// Open-time checks shared by the frame sources. Each throws std::runtime_error with one line
// that starts with the source's name ("tum:DIR", "images:DIR").
#ifndef EVOLOOP_CAMERA_SOURCE_CHECKS_H_
#define EVOLOOP_CAMERA_SOURCE_CHECKS_H_

#include <cstddef>
#include <string>

namespace evoloop::camera {

// Throws unless `dir` is an existing folder.
void RequireFolder(const std::string& name, const std::string& dir);

// A half-open range [begin, end) of a list of `size` frames.
struct FrameRange {
  size_t begin = 0;
  size_t end = 0;
};

// Resolves start/end (end 0 = to the end); throws for an end beyond `size` or start >= end.
FrameRange SelectRange(const std::string& name, size_t size, size_t start, size_t end);

}  // namespace evoloop::camera

#endif  // EVOLOOP_CAMERA_SOURCE_CHECKS_H_
