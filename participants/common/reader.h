#ifndef EVOLOOP_PARTICIPANTS_COMMON_READER_H_
#define EVOLOOP_PARTICIPANTS_COMMON_READER_H_

#include <array>
#include <chrono>
#include <cstring>
#include <functional>
#include <optional>
#include <string>
#include <thread>

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "participants/common/errors.h"
#include "participants/common/participant.h"
#include "participants/common/qos.h"

namespace evoloop::dds {

// Identifies the writer a sample came from, comparable with the writer of a liveliness change.
struct WriterId {
  std::array<uint8_t, 16> value{};
  bool operator==(const WriterId& o) const { return value == o.value; }
  bool operator!=(const WriterId& o) const { return !(*this == o); }
  static WriterId From(const eprosima::fastdds::dds::InstanceHandle_t& handle) {
    WriterId id;
    std::memcpy(id.value.data(), handle.value, id.value.size());
    return id;
  }
};

// A matched writer became alive, or stopped being alive (lease expired, or it is gone).
struct LivelinessChange {
  int alive = 0;      // writers alive now
  int not_alive = 0;  // writers matched but not alive now
  WriterId writer;    // the writer whose state changed
  bool lost = false;  // that writer is no longer alive
};

// What a reader tells its owner; every callback runs on a Fast DDS thread.
template <class Message>
struct ReaderCallbacks {
  // Each valid sample, in arrival order, with its writer. When empty, samples wait for Take().
  std::function<void(const Message&, const WriterId&)> on_sample;
  std::function<void(const LivelinessChange&)> on_liveliness_changed;
};

// A typed DataReader, either pushing samples to a callback or polled with Take().
template <class PubSubType>
class Reader {
 public:
  using Message = typename PubSubType::type;

  Reader(Participant& participant, const std::string& topic_name, QosPreset preset,
         ReaderCallbacks<Message> callbacks = {})
      : Reader(participant, topic_name, ReaderQos(preset), std::move(callbacks)) {}

  Reader(Participant& participant, const std::string& topic_name,
         const eprosima::fastdds::dds::DataReaderQos& qos, ReaderCallbacks<Message> callbacks = {})
      : participant_(participant), listener_(std::move(callbacks)) {
    auto* topic =
        participant.GetTopic(topic_name, eprosima::fastdds::dds::TypeSupport(new PubSubType()));
    auto mask = eprosima::fastdds::dds::StatusMask::liveliness_changed();
    if (listener_.callbacks.on_sample) mask << eprosima::fastdds::dds::StatusMask::data_available();
    reader_ = participant.subscriber()->create_datareader(topic, qos, &listener_, mask);
    if (reader_ == nullptr)
      throw Error("cannot create a reader on '" + topic_name + "'" +
                  participant.EndpointRefusalHint());
  }

  ~Reader() {
    reader_->set_listener(nullptr);
    participant_.subscriber()->delete_datareader(reader_);
  }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  // The next valid sample, if one is waiting (polling mode).
  std::optional<Message> Take() { return TakeNext(reader_); }

  // Waits up to timeout for a sample to take; true when one is there.
  bool WaitForSample(std::chrono::milliseconds timeout) {
    return reader_->wait_for_unread_message(
        eprosima::fastrtps::Duration_t(static_cast<double>(timeout.count()) / 1000.0));
  }

  int MatchedWriters() const {
    eprosima::fastdds::dds::SubscriptionMatchedStatus status;
    reader_->get_subscription_matched_status(status);
    return status.current_count;
  }

  bool WaitForWriters(int count, std::chrono::milliseconds timeout) const {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (MatchedWriters() < count) {
      if (std::chrono::steady_clock::now() >= deadline) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return true;
  }

  eprosima::fastdds::dds::DataReader* native() const { return reader_; }

 private:
  static std::optional<Message> TakeNext(eprosima::fastdds::dds::DataReader* reader) {
    Message message;
    eprosima::fastdds::dds::SampleInfo info;
    while (reader->take_next_sample(&message, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) return message;
    }
    return std::nullopt;
  }

  struct Listener : eprosima::fastdds::dds::DataReaderListener {
    explicit Listener(ReaderCallbacks<Message> c) : callbacks(std::move(c)) {}
    void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
      Message message;
      eprosima::fastdds::dds::SampleInfo info;
      while (reader->take_next_sample(&message, &info) == ReturnCode_t::RETCODE_OK) {
        if (info.valid_data) callbacks.on_sample(message, WriterId::From(info.publication_handle));
      }
    }
    void on_liveliness_changed(eprosima::fastdds::dds::DataReader*,
                               const eprosima::fastdds::dds::LivelinessChangedStatus& s) override {
      if (!callbacks.on_liveliness_changed) return;
      LivelinessChange change;
      change.alive = s.alive_count;
      change.not_alive = s.not_alive_count;
      change.writer = WriterId::From(s.last_publication_handle);
      change.lost = s.alive_count_change < 0;
      callbacks.on_liveliness_changed(change);
    }
    ReaderCallbacks<Message> callbacks;
  };

  Participant& participant_;
  Listener listener_;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
};

}  // namespace evoloop::dds

#endif  // EVOLOOP_PARTICIPANTS_COMMON_READER_H_
