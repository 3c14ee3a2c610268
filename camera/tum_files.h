// The text files of a TUM RGB-D folder (https://cvg.cit.tum.de/data/datasets/rgbd-dataset/
// file_formats) and the association of rgb with depth images. No image reading here.
#ifndef EVOLOOP_CAMERA_TUM_FILES_H_
#define EVOLOOP_CAMERA_TUM_FILES_H_

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "camera/rgbd_frame.h"
#include "camera/trajectory.h"

namespace evoloop::camera {

// "1305031102.175304" -> nanoseconds, without going through a double (exact to the digit).
std::optional<int64_t> ParseStampNs(const std::string& text);

struct StampedFile {
  int64_t stamp_ns = 0;
  std::string path;  // as written, relative to the dataset folder
};

// rgb.txt / depth.txt: "timestamp filename" lines, '#' comments. Sorted by stamp. Malformed
// lines are skipped with one warning for the file. Throws std::runtime_error if unreadable.
std::vector<StampedFile> ReadFileList(const std::string& path);

// groundtruth.txt: "timestamp tx ty tz qx qy qz qw" lines. Sorted by stamp, as ReadFileList.
std::vector<StampedPose> ReadGroundTruth(const std::string& path);

struct Association {
  size_t rgb = 0;    // index into the rgb list
  size_t depth = 0;  // index into the depth list
};

// As TUM's associate.py: candidate pairs closer than `max_difference_ns`, taken greedily from
// the closest, each rgb and each depth used at most once; the result is in rgb order.
std::vector<Association> Associate(const std::vector<StampedFile>& rgb,
                                   const std::vector<StampedFile>& depth,
                                   int64_t max_difference_ns);

// TUM's calibrated intrinsics when `folder_name` contains freiburg1/fr1, freiburg2/fr2 or
// freiburg3/fr3 (case-insensitive), else the ROS default for TUM (525, 525, 319.5, 239.5).
// Width and height are 0 (taken from the first image). `which` names the choice for logs.
Intrinsics TumIntrinsicsForFolder(const std::string& folder_name, std::string* which);

}  // namespace evoloop::camera

#endif  // EVOLOOP_CAMERA_TUM_FILES_H_
