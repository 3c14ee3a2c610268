// Parameters evolved in simulation, run offline on real recorded sequences beside RTAB-Map's
// defaults: a result that only holds in the simulator is not a result (docs/ga.md "Real
// sequences"). Each sequence in the mode it supports:
//  - corridor (rtabmap_samples): RTAB-Map's own loop-closure demo, 84 hand-held images, monocular:
//    appearance only, judged by RTAB-Map's ground-truth image samples_GT.bmp;
//  - office (tum_fr3_office_17): 17 TUM frames at about 1 Hz, monocular, judged by the motion
//    capture poses;
//  - lab rotation (rendered_lab_rotation): the paper's 3-turn rotation in a sparse room, RGB-D with
//    the true poses as odometry (as RTAB-Map's reference results were made), judged by the poses.
// Prints accepted, correct and wrong loop closures per sequence and parameter set.
//
// The corridor also comes in two parts, by the image that closes the loop: corridor-a (images
// 41-62, the second lap's first half, closing on the first lap's images 1-24) and corridor-b
// (images 63-84). A choice made on real images is made on corridor-a and reported on
// corridor-b (docs/ga.md "Feature genes on real images"); the corridor runs once, and each part
// is counted from that run.
//
// usage: evoloop_real_sequences [--data DIR] [--sequences LIST] [FILE.ini|best.json ...]
//   --data DIR        the shared data folder (default: ../shared/data beside the checkout, or
//                     $EVOLOOP_SHARED_DATA)
//   --sequences LIST  comma-separated, from corridor, corridor-a, corridor-b, office, lab
//                     (default: corridor,corridor-a,corridor-b,office,lab)
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "camera/frame_source.h"
#include "params/parameters.h"
#include "slam/loop_closure_detector.h"
#include "slam/loop_closure_judge.h"

namespace {

namespace fs = std::filesystem;
using evoloop::camera::Pose3;

struct Counts {
  int frames = 0, accepted = 0, correct = 0, wrong = 0, revisits = 0;
};

Eigen::Isometry3d ToIsometry(const Pose3& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(p.x, p.y, p.z);
  t.linear() = Eigen::Quaterniond(p.qw, p.qx, p.qy, p.qz).normalized().toRotationMatrix();
  return t;
}

// A sequence judged by its poses (office, lab): the LoopClosureJudge's rule, 20 deg and 1 m.
Counts RunJudgedByPoses(const std::string& spec, const evoloop::params::Parameters& parameters,
                        bool poses_as_odometry) {
  auto source = evoloop::camera::OpenSource(spec);
  evoloop::slam::LoopClosureDetector detector(parameters);
  const evoloop::slam::LoopClosureJudge judge(20.0, 1.0, parameters.mem.stm_size);
  std::map<int, Pose3> poses;
  Counts c;
  while (auto frame = source->Next()) {
    ++c.frames;
    std::optional<Eigen::Isometry3d> odometry;
    if (poses_as_odometry && frame->ground_truth) odometry = ToIsometry(*frame->ground_truth);
    const evoloop::slam::FrameResult r = detector.Process(*frame, odometry);
    if (r.ref_id <= 0 || !frame->ground_truth) continue;
    poses[r.ref_id] = *frame->ground_truth;
    const evoloop::slam::JudgedFrame j = judge.Judge(r.ref_id, r.loop_closure_id, poses);
    c.revisits += j.revisit ? 1 : 0;
    if (!j.closed) continue;
    ++c.accepted;
    (j.correct ? c.correct : c.wrong)++;
  }
  return c;
}

// The corridor: samples_GT.bmp, row i and column j white where image i+1 may close on j+1.
// One entry per image, judged; its parts are counted from the same run (CountImages).
struct CorridorImage {
  bool revisit = false;  // some earlier image shows the same place
  bool closed = false;
  bool right = false;
};

std::vector<CorridorImage> RunCorridor(const std::string& dir,
                                       const evoloop::params::Parameters& parameters) {
  const cv::Mat gt = cv::imread(dir + "/samples_GT.bmp", cv::IMREAD_GRAYSCALE);
  if (gt.empty()) throw std::runtime_error("cannot read " + dir + "/samples_GT.bmp");
  auto source = evoloop::camera::OpenSource("images:" + dir);
  evoloop::slam::LoopClosureDetector detector(parameters);
  std::vector<CorridorImage> images;
  for (int i = 0; auto frame = source->Next(); ++i) {
    const evoloop::slam::FrameResult r = detector.Process(*frame);
    CorridorImage image;
    for (int j = 0; i < gt.rows && j < i && j < gt.cols; ++j)
      image.revisit = image.revisit || gt.at<uint8_t>(i, j) > 128;
    image.closed = r.loop_closure_id != 0;
    image.right = image.closed && i < gt.rows && r.loop_closure_id - 1 < gt.cols &&
                  gt.at<uint8_t>(i, r.loop_closure_id - 1) > 128;
    images.push_back(image);
  }
  return images;
}

// The images first..last (1-based) as the ones that close a loop.
Counts CountImages(const std::vector<CorridorImage>& images, int first, int last) {
  Counts c;
  for (int n = first; n <= last && n <= static_cast<int>(images.size()); ++n) {
    const CorridorImage& image = images[n - 1];
    ++c.frames;
    c.revisits += image.revisit ? 1 : 0;
    if (!image.closed) continue;
    ++c.accepted;
    (image.right ? c.correct : c.wrong)++;
  }
  return c;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read '" + path + "'");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// An ini through the vocabulary's reader, or best.json's curve and parameters.
evoloop::params::Parameters Load(const std::string& path) {
  const std::string text = ReadFile(path);
  const size_t first = text.find_first_not_of(" \t\r\n");
  if (first == std::string::npos || text[first] != '{') {
    return evoloop::params::ParametersFromIni(text);
  }
  const nlohmann::json best = nlohmann::json::parse(text);
  evoloop::params::Parameters base;
  const nlohmann::json& curve = best.at("prediction_lc");
  for (size_t i = 0; i < base.bayes.prediction_lc.size(); ++i) {
    base.bayes.prediction_lc[i] = curve.at(i).get<double>();
  }
  evoloop::params::KeyValues values;
  if (best.contains("parameters")) {
    for (const auto& [name, value] : best["parameters"].items()) {
      values.push_back({name, value.is_string() ? value.get<std::string>() : value.dump()});
    }
  }
  return evoloop::params::WithValues(base, values);
}

std::string DataDir(const std::string& given) {
  if (!given.empty()) return given;
  if (const char* env = std::getenv("EVOLOOP_SHARED_DATA"); env != nullptr && *env != '\0')
    return env;
  return std::string(EVOLOOP_SOURCE_DIR) + "/../shared/data";
}

void Print(const std::string& sequence, const std::string& label, const Counts& c) {
  std::printf("%-13s %-34s %6d %8d %7d %5d %8d\n", sequence.c_str(), label.c_str(), c.frames,
              c.accepted, c.correct, c.wrong, c.revisits);
}

std::vector<std::string> SplitList(const std::string& list) {
  std::vector<std::string> items;
  std::stringstream in(list);
  for (std::string item; std::getline(in, item, ',');) {
    if (!item.empty()) items.push_back(item);
  }
  return items;
}

using ParameterSets = std::vector<std::pair<std::string, evoloop::params::Parameters>>;

// Prints one row per parameter set. The corridor runs once per set, whichever parts are asked
// for (`corridor` caches it).
void RunSequence(const std::string& name, const std::string& dir, const ParameterSets& sets,
                 std::vector<std::vector<CorridorImage>>& corridor) {
  if (name.rfind("corridor", 0) == 0) {
    if (corridor.empty()) {
      for (const auto& set : sets)
        corridor.push_back(RunCorridor(dir + "/rtabmap_samples", set.second));
    }
    const int first = name == "corridor-a" ? 41 : name == "corridor-b" ? 63 : 1;
    const int last = name == "corridor-a"   ? 62
                     : name == "corridor-b" ? 84
                                            : std::numeric_limits<int>::max();
    for (size_t k = 0; k < sets.size(); ++k) {
      Print(name, sets[k].first, CountImages(corridor[k], first, last));
    }
    return;
  }
  for (const auto& [label, p] : sets) {
    if (name == "office") {
      Print(name, label, RunJudgedByPoses("tum:" + dir + "/tum_fr3_office_17", p, false));
    } else {
      Print("lab rotation", label,
            RunJudgedByPoses("tum:" + dir + "/rendered_lab_rotation", p, true));
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> known = {"corridor", "corridor-a", "corridor-b", "office", "lab"};
  std::string data;
  std::vector<std::string> sequences = known;
  std::vector<std::string> files;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--data" && i + 1 < argc) {
      data = argv[++i];
    } else if (arg == "--sequences" && i + 1 < argc) {
      sequences = SplitList(argv[++i]);
      for (const std::string& name : sequences) {
        if (std::find(known.begin(), known.end(), name) == known.end()) {
          std::fprintf(stderr,
                       "evoloop_real_sequences: error: unknown sequence '%s' (valid: corridor, "
                       "corridor-a, corridor-b, office, lab)\n",
                       name.c_str());
          return 2;
        }
      }
    } else if (arg == "-h" || arg == "--help") {
      std::printf(
          "usage: evoloop_real_sequences [--data DIR] [--sequences LIST] [FILE.ini|best.json "
          "...]\n");
      return 0;
    } else if (!arg.empty() && arg[0] == '-') {
      std::fprintf(stderr, "evoloop_real_sequences: error: unknown option '%s'\n", arg.c_str());
      return 2;
    } else {
      files.push_back(arg);
    }
  }
  try {
    const std::string dir = DataDir(data);
    ParameterSets sets = {{"RTAB-Map defaults", evoloop::params::Parameters{}}};
    for (const std::string& f : files) sets.emplace_back(fs::path(f).filename().string(), Load(f));
    std::printf("%-13s %-34s %6s %8s %7s %5s %8s\n", "sequence", "parameters", "frames", "accepted",
                "correct", "wrong", "revisits");
    std::vector<std::vector<CorridorImage>> corridor;
    for (const std::string& name : sequences) RunSequence(name, dir, sets, corridor);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "evoloop_real_sequences: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
