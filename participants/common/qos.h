#ifndef EVOLOOP_PARTICIPANTS_COMMON_QOS_H_
#define EVOLOOP_PARTICIPANTS_COMMON_QOS_H_

#include <cstdint>

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

namespace evoloop::dds {

// QoS presets named after their use; docs/topics.md says which topic uses which.
enum class QosPreset {
  // Camera frames, odometry, clock, SLAM info: reliable (so lockstep replay never loses a
  // frame, and best-effort readers such as rviz2 still match), volatile, keep last 5.
  kSensorStream,
  // Small records per tick or frame (odometry, true pose, SLAM info): as kSensorStream
  // but keep last 100, so that a reader lagging by seconds of fast lockstep replay (a loaded
  // machine, a monitor over Wi-Fi) still receives every record.
  kFrameRecord,
  // Sensor-stream readers that prefer the newest sample to a complete history (live viewers).
  kSensorStreamBestEffort,
  // cmd_vel, e-stop, episode commands: reliable, volatile, keep last 10, and writer liveliness
  // asserted automatically with a 0.5 s lease so that a vanished commander is noticed.
  kCommand,
  // Evaluation requests and results: reliable, transient local, keep last 256, so a peer that
  // was cut off or started late still receives them.
  kDurableResult,
  // Latest state (episode status, robot status, GA progress): reliable, transient local,
  // keep last 1: a late joiner sees the current state at once.
  kLatestState,
  // Link check and benchmarks: reliable, transient local, keep all (64); nothing may be lost or
  // overwritten. Transient local because a writer can match a reader before that reader has
  // matched the writer, and a volatile reader drops what arrives in between.
  kReliableStream,
};

eprosima::fastdds::dds::DataWriterQos WriterQos(QosPreset preset);
eprosima::fastdds::dds::DataReaderQos ReaderQos(QosPreset preset);

// The lease within which a command writer must show it is alive (kCommand).
constexpr int64_t kCommandLivelinessLeaseMs = 500;

}  // namespace evoloop::dds

#endif  // EVOLOOP_PARTICIPANTS_COMMON_QOS_H_
