#include "camera/image_io.h"

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace evoloop::camera {
namespace {

// Reads the file ourselves so that a missing file and an undecodable one get distinct reasons
// (cv::imread reports both as an empty image).
std::optional<std::vector<uint8_t>> ReadBytes(const std::string& path, std::string* problem) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    *problem = path + ": cannot open (" + std::strerror(errno) + ")";
    return std::nullopt;
  }
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  in.seekg(0, std::ios::beg);
  std::vector<uint8_t> bytes(size > 0 ? static_cast<size_t>(size) : 0);
  in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (size < 0 || !in) {
    *problem = path + ": read error";
    return std::nullopt;
  }
  if (bytes.empty()) {
    *problem = path + ": empty file";
    return std::nullopt;
  }
  return bytes;
}

// A file cut short (an interrupted copy, a full disk) is the usual corrupt image. The codecs
// would print their own complaints to stderr and, for JPEG, deliver a half-grey picture, so
// truncation is caught here first, from the file's structure.
bool IsTruncatedPng(const std::vector<uint8_t>& bytes) {
  // Chunks (4-byte big-endian length, type, data, CRC) after the signature, up to IEND.
  size_t at = 8;
  while (at + 8 <= bytes.size()) {
    const uint32_t length = (uint32_t{bytes[at]} << 24) | (uint32_t{bytes[at + 1]} << 16) |
                            (uint32_t{bytes[at + 2]} << 8) | uint32_t{bytes[at + 3]};
    const bool iend = std::memcmp(&bytes[at + 4], "IEND", 4) == 0;
    const uint64_t next = uint64_t{at} + 12 + length;
    if (next > bytes.size()) return true;
    if (iend) return false;
    at = static_cast<size_t>(next);
  }
  return true;
}

bool IsTruncatedJpeg(const std::vector<uint8_t>& bytes) {
  // The image ends with EOI (FF D9) after its last start-of-scan (FF DA); neither pair can
  // occur inside entropy-coded data, and an embedded thumbnail's come before the main scan.
  size_t last_sos = 0;
  for (size_t i = 2; i + 1 < bytes.size(); ++i) {
    if (bytes[i] == 0xFF && bytes[i + 1] == 0xDA) last_sos = i;
  }
  if (last_sos == 0) return true;
  for (size_t i = last_sos + 2; i + 1 < bytes.size(); ++i) {
    if (bytes[i] == 0xFF && bytes[i + 1] == 0xD9) return false;
  }
  return true;
}

std::optional<std::string> StructureProblem(const std::vector<uint8_t>& bytes) {
  static constexpr uint8_t kPng[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  if (bytes.size() >= 8 && std::memcmp(bytes.data(), kPng, 8) == 0) {
    if (IsTruncatedPng(bytes)) return "truncated PNG (no complete IEND chunk)";
  } else if (bytes.size() >= 3 && bytes[0] == 0xFF && bytes[1] == 0xD8 && bytes[2] == 0xFF) {
    if (IsTruncatedJpeg(bytes)) return "truncated JPEG (no end-of-image marker after the scan)";
  }
  return std::nullopt;  // other formats: up to the codec
}

std::optional<cv::Mat> Decode(const std::string& path, int flags, std::string* problem) {
  const auto bytes = ReadBytes(path, problem);
  if (!bytes) return std::nullopt;
  if (const auto structure = StructureProblem(*bytes)) {
    *problem = path + ": " + *structure;
    return std::nullopt;
  }
  cv::Mat image;
  try {
    image = cv::imdecode(*bytes, flags);
  } catch (const cv::Exception& e) {
    *problem = path + ": cannot be decoded (" + e.err + ")";
    return std::nullopt;
  }
  if (image.empty()) {
    *problem = path + ": not a readable image (corrupt or unknown format)";
    return std::nullopt;
  }
  return image;
}

std::string Describe(const cv::Mat& image) {
  return std::to_string(image.channels()) + " channel(s) of " +
         std::to_string(8 * image.elemSize1()) + " bits";
}

}  // namespace

std::optional<Rgb8Image> ReadRgb8(const std::string& path, std::string* problem) {
  // ANYDEPTH | ANYCOLOR keeps 16-bit and grey images as they are, and still applies EXIF
  // orientation (IMREAD_UNCHANGED would not).
  auto image = Decode(path, cv::IMREAD_ANYDEPTH | cv::IMREAD_ANYCOLOR, problem);
  if (!image) return std::nullopt;
  cv::Mat eight;
  if (image->depth() == CV_8U) {
    eight = *image;
  } else if (image->depth() == CV_16U) {
    image->convertTo(eight, CV_8U, 255.0 / 65535.0);
  } else {
    *problem = path + ": unsupported pixel format (" + Describe(*image) + ")";
    return std::nullopt;
  }
  cv::Mat rgb;
  switch (eight.channels()) {
    case 1:
      cv::cvtColor(eight, rgb, cv::COLOR_GRAY2RGB);
      break;
    case 3:
      cv::cvtColor(eight, rgb, cv::COLOR_BGR2RGB);
      break;
    case 4:
      cv::cvtColor(eight, rgb, cv::COLOR_BGRA2RGB);
      break;
    default:
      *problem = path + ": unsupported pixel format (" + Describe(*image) + ")";
      return std::nullopt;
  }
  Rgb8Image out;
  out.width = rgb.cols;
  out.height = rgb.rows;
  out.pixels.assign(rgb.data, rgb.data + rgb.total() * rgb.elemSize());  // cvtColor: continuous
  return out;
}

std::optional<DepthImage> ReadDepthMillimetres(const std::string& path, double units_per_metre,
                                               std::string* problem) {
  auto image = Decode(path, cv::IMREAD_UNCHANGED, problem);
  if (!image) return std::nullopt;
  if (image->type() != CV_16UC1) {
    *problem = path + ": depth must be 16-bit single-channel, this is " + Describe(*image);
    return std::nullopt;
  }
  const double scale = 1000.0 / units_per_metre;
  DepthImage out;
  out.width = image->cols;
  out.height = image->rows;
  out.millimetres.resize(image->total());
  size_t k = 0;
  for (int r = 0; r < image->rows; ++r) {
    const uint16_t* row = image->ptr<uint16_t>(r);
    for (int c = 0; c < image->cols; ++c) {
      out.millimetres[k++] = cv::saturate_cast<uint16_t>(std::lround(row[c] * scale));
    }
  }
  return out;
}

}  // namespace evoloop::camera
