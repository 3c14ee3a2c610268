#ifndef EVOLOOP_PARTICIPANTS_BAG_RAW_ENDPOINTS_H_
#define EVOLOOP_PARTICIPANTS_BAG_RAW_ENDPOINTS_H_

#include <chrono>
#include <cstdint>
#include <functional>
#include <string>

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>

#include "bag/qos_profile.h"
#include "participants/bag/raw_type.h"
#include "participants/common/participant.h"

namespace evoloop::bag {

// The QoS of the bag tool's endpoints: the frame-record preset (100 ms heartbeats) made to
// match the recorded or discovered publishers; reliable ones keep all of their last 64 samples,
// so neither the player nor the recorder drops a sample a slow peer has not taken yet.
eprosima::fastdds::dds::DataWriterQos RawWriterQos(const CompatibleQos& compatible);
eprosima::fastdds::dds::DataReaderQos RawReaderQos(const CompatibleQos& compatible);

// A DataWriter of raw samples on a DDS topic of the given DDS type name.
class RawWriter {
 public:
  // Throws dds::Error when the writer cannot be created.
  RawWriter(dds::Participant& participant, const std::string& topic, const std::string& type,
            const eprosima::fastdds::dds::DataWriterQos& qos);
  ~RawWriter();
  RawWriter(const RawWriter&) = delete;
  RawWriter& operator=(const RawWriter&) = delete;

  // False when the sample could not be queued: a reliable reader has not taken the last 64
  // samples for a second (the history keeps all of them until it does).
  bool Write(RawSample& sample) { return writer_->write(&sample); }
  int MatchedReaders() const;
  // Waits until every matched reliable reader has acknowledged every sample.
  bool WaitForAcknowledgments(std::chrono::milliseconds timeout);
  const std::string& topic() const { return topic_; }

 private:
  dds::Participant& participant_;
  std::string topic_;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
};

// Each sample, in delivery order, with the time it was delivered (system clock, ns since the
// epoch); runs on a Fast DDS thread.
using RawSampleCallback = std::function<void(RawSample&& sample, int64_t reception_ns)>;

// A DataReader of raw samples, pushing each one to a callback as it arrives.
class RawReader {
 public:
  // Throws dds::Error when the reader cannot be created.
  RawReader(dds::Participant& participant, const std::string& topic, const std::string& type,
            const eprosima::fastdds::dds::DataReaderQos& qos, RawSampleCallback on_sample);
  ~RawReader();
  RawReader(const RawReader&) = delete;
  RawReader& operator=(const RawReader&) = delete;

  int MatchedWriters() const;
  const std::string& topic() const { return topic_; }

 private:
  struct Listener : eprosima::fastdds::dds::DataReaderListener {
    explicit Listener(RawSampleCallback callback) : on_sample(std::move(callback)) {}
    void on_data_available(eprosima::fastdds::dds::DataReader* reader) override;
    RawSampleCallback on_sample;
  };

  dds::Participant& participant_;
  std::string topic_;
  Listener listener_;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
};

}  // namespace evoloop::bag

#endif  // EVOLOOP_PARTICIPANTS_BAG_RAW_ENDPOINTS_H_
