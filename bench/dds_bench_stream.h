#ifndef EVOLOOP_BENCH_DDS_BENCH_STREAM_H_
#define EVOLOOP_BENCH_DDS_BENCH_STREAM_H_

#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "participants/common/participant.h"
#include "participants/common/qos.h"
#include "participants/common/reader.h"
#include "participants/common/writer.h"
#include "sensor_msgsPubSubTypes.h"

namespace evoloop::bench {

// What one benchmark frame is.
enum class Payload {
  kRgbd,    // 640x480 rgb8 + 640x480 16UC1 on the camera topics, as evoloop-sensor sends them
  kSingle,  // one 720x720 rgb8 image: 1555200 bytes, the sample size given to ddsperf
};

// The streams of one frame and the QoS they use; publisher and subscriber must agree.
struct StreamOptions {
  Payload payload = Payload::kRgbd;
  dds::QosPreset qos = dds::QosPreset::kSensorStream;
};

// Publishes frames: every image of a frame carries the same stamp (the send time on
// MonotonicNowNs), depth before rgb as CameraPublisher does. The images are built once; only
// the stamp changes, so the time measured is DDS's, not the filling of 1.5 MB.
class FrameSender {
 public:
  FrameSender(dds::Participant& participant, const StreamOptions& options);

  bool WaitForReaders(int count, std::chrono::milliseconds timeout) const;
  // False when a write failed (a keep-all history still full after the blocking time).
  bool Send(int64_t stamp_ns);
  bool WaitForAcknowledgments(std::chrono::milliseconds timeout);
  size_t BytesPerFrame() const;

 private:
  struct Stream {
    std::unique_ptr<dds::Writer<sensor_msgs::msg::ImagePubSubType>> writer;
    sensor_msgs::msg::Image image;
  };
  std::vector<Stream> streams_;
};

// What a receiver saw: frames whose every image arrived, and their one-way latency (stamp to
// the arrival of the frame's last image, in the reader callback after deserialization, as the
// SLAM node receives it).
struct ReceiveSummary {
  int frames = 0;        // complete frames
  int partial = 0;       // frames with some images missing at the end
  double seconds = 0.0;  // first to last complete frame
  double rate_hz = 0.0;  // complete frames per second over that window
  double latency_median_ms = 0.0;
  double latency_p99_ms = 0.0;
  double latency_max_ms = 0.0;
  double cpu_percent = 0.0;  // of one core, over the same window
};

class FrameReceiver {
 public:
  FrameReceiver(dds::Participant& participant, const StreamOptions& options);
  ~FrameReceiver();

  int Frames() const;
  // Nanoseconds (MonotonicNowNs) since the last complete frame; 0 before the first one.
  int64_t IdleNs() const;
  ReceiveSummary Summary() const;

 private:
  void OnImage(const sensor_msgs::msg::Image& image);

  size_t streams_per_frame_ = 0;
  mutable std::mutex mutex_;
  std::map<int64_t, size_t> pending_;  // stamp -> images arrived so far
  std::vector<double> latencies_ms_;
  int64_t first_ns_ = 0, last_ns_ = 0;
  double first_cpu_ = 0.0, last_cpu_ = 0.0;
  // Last: destroyed first, so no callback runs on a half-destroyed receiver.
  std::vector<std::unique_ptr<dds::Reader<sensor_msgs::msg::ImagePubSubType>>> readers_;
};

}  // namespace evoloop::bench

#endif  // EVOLOOP_BENCH_DDS_BENCH_STREAM_H_
