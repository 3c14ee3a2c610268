#include "bench/dds_bench_stream.h"

#include <algorithm>
#include <numeric>

#include "bench/dds_bench_stats.h"
#include "participants/common/ros_time.h"
#include "participants/common/topic_names.h"

namespace evoloop::bench {
namespace {

using sensor_msgs::msg::Image;

struct ImageSpec {
  const char* topic;
  const char* encoding;
  uint32_t width, height, bytes_per_pixel;
};

// Depth first: the order CameraPublisher writes them in.
std::vector<ImageSpec> Specs(Payload payload) {
  if (payload == Payload::kSingle) return {{EVOLOOP_TOPIC_RGB_IMAGE, "rgb8", 720, 720, 3}};
  return {{EVOLOOP_TOPIC_DEPTH_IMAGE, "16UC1", 640, 480, 2},
          {EVOLOOP_TOPIC_RGB_IMAGE, "rgb8", 640, 480, 3}};
}

Image MakeImage(const ImageSpec& spec) {
  Image image;
  image.header().frame_id("camera_rgb_optical_frame");
  image.width(spec.width);
  image.height(spec.height);
  image.encoding(spec.encoding);
  image.is_bigendian(0);
  image.step(spec.width * spec.bytes_per_pixel);
  image.data().resize(static_cast<size_t>(image.step()) * spec.height);
  // Not all zeros, in case a layer below ever compresses or skips zero pages.
  std::iota(image.data().begin(), image.data().end(), uint8_t{0});
  return image;
}

}  // namespace

FrameSender::FrameSender(dds::Participant& participant, const StreamOptions& options) {
  for (const ImageSpec& spec : Specs(options.payload)) {
    Stream stream;
    stream.writer = std::make_unique<dds::Writer<sensor_msgs::msg::ImagePubSubType>>(
        participant, spec.topic, options.qos);
    stream.image = MakeImage(spec);
    streams_.push_back(std::move(stream));
  }
}

bool FrameSender::WaitForReaders(int count, std::chrono::milliseconds timeout) const {
  for (const Stream& stream : streams_) {
    if (!stream.writer->WaitForReaders(count, timeout)) return false;
  }
  return true;
}

bool FrameSender::Send(int64_t stamp_ns) {
  bool ok = true;
  for (Stream& stream : streams_) {
    stream.image.header().stamp(ToRosTime(stamp_ns));
    ok = stream.writer->Write(stream.image) && ok;
  }
  return ok;
}

bool FrameSender::WaitForAcknowledgments(std::chrono::milliseconds timeout) {
  // One deadline for all streams, so that a dead link costs the timeout once, not per stream.
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  bool ok = true;
  for (Stream& stream : streams_) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    ok = stream.writer->WaitForAcknowledgments(std::max(left, std::chrono::milliseconds(0))) && ok;
  }
  return ok;
}

size_t FrameSender::BytesPerFrame() const {
  size_t bytes = 0;
  for (const Stream& stream : streams_) bytes += stream.image.data().size();
  return bytes;
}

FrameReceiver::FrameReceiver(dds::Participant& participant, const StreamOptions& options) {
  const std::vector<ImageSpec> specs = Specs(options.payload);
  streams_per_frame_ = specs.size();
  for (const ImageSpec& spec : specs) {
    dds::ReaderCallbacks<Image> callbacks;
    callbacks.on_sample = [this](const Image& image, const dds::WriterId&) { OnImage(image); };
    readers_.push_back(std::make_unique<dds::Reader<sensor_msgs::msg::ImagePubSubType>>(
        participant, spec.topic, options.qos, std::move(callbacks)));
  }
}

FrameReceiver::~FrameReceiver() { readers_.clear(); }

void FrameReceiver::OnImage(const Image& image) {
  const int64_t now = MonotonicNowNs();
  const int64_t stamp = ToNanoseconds(image.header().stamp());
  std::lock_guard<std::mutex> lock(mutex_);
  if (++pending_[stamp] < streams_per_frame_) return;
  pending_.erase(stamp);
  latencies_ms_.push_back(static_cast<double>(now - stamp) / 1e6);
  last_ns_ = now;
  last_cpu_ = ProcessCpuSeconds();
  if (latencies_ms_.size() == 1) {
    first_ns_ = last_ns_;
    first_cpu_ = last_cpu_;
  }
}

int FrameReceiver::Frames() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return static_cast<int>(latencies_ms_.size());
}

int64_t FrameReceiver::IdleNs() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return last_ns_ == 0 ? 0 : MonotonicNowNs() - last_ns_;
}

ReceiveSummary FrameReceiver::Summary() const {
  std::lock_guard<std::mutex> lock(mutex_);
  ReceiveSummary s;
  s.frames = static_cast<int>(latencies_ms_.size());
  s.partial = static_cast<int>(pending_.size());
  s.seconds = static_cast<double>(last_ns_ - first_ns_) / 1e9;
  if (s.frames >= 2 && s.seconds > 0.0) {
    s.rate_hz = (s.frames - 1) / s.seconds;
    s.cpu_percent = 100.0 * (last_cpu_ - first_cpu_) / s.seconds;
  }
  s.latency_median_ms = Percentile(latencies_ms_, 0.5);
  s.latency_p99_ms = Percentile(latencies_ms_, 0.99);
  s.latency_max_ms = Percentile(latencies_ms_, 1.0);
  return s;
}

}  // namespace evoloop::bench
