#ifndef EVOLOOP_PARTICIPANTS_COMMON_WRITER_H_
#define EVOLOOP_PARTICIPANTS_COMMON_WRITER_H_

#include <chrono>
#include <string>
#include <thread>

#include <fastdds/dds/publisher/DataWriter.hpp>

#include "participants/common/errors.h"
#include "participants/common/participant.h"
#include "participants/common/qos.h"

namespace evoloop::dds {

// A typed DataWriter. PubSubType is a fastddsgen TopicDataType, e.g.
// sensor_msgs::msg::ImagePubSubType. Not copyable; destroy before the participant.
template <class PubSubType>
class Writer {
 public:
  using Message = typename PubSubType::type;

  Writer(Participant& participant, const std::string& topic_name, QosPreset preset)
      : Writer(participant, topic_name, WriterQos(preset)) {}

  Writer(Participant& participant, const std::string& topic_name,
         const eprosima::fastdds::dds::DataWriterQos& qos)
      : participant_(participant) {
    auto* topic =
        participant.GetTopic(topic_name, eprosima::fastdds::dds::TypeSupport(new PubSubType()));
    writer_ = participant.publisher()->create_datawriter(topic, qos);
    if (writer_ == nullptr)
      throw Error("cannot create a writer on '" + topic_name + "'" +
                  participant.EndpointRefusalHint());
  }

  ~Writer() { participant_.publisher()->delete_datawriter(writer_); }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // False when the sample could not be queued (keep-all history full past the blocking time).
  bool Write(const Message& message) { return writer_->write(const_cast<Message*>(&message)); }

  int MatchedReaders() const {
    eprosima::fastdds::dds::PublicationMatchedStatus status;
    writer_->get_publication_matched_status(status);
    return status.current_count;
  }

  bool WaitForReaders(int count, std::chrono::milliseconds timeout) const {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (MatchedReaders() < count) {
      if (std::chrono::steady_clock::now() >= deadline) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return true;
  }

  // Waits until every matched reliable reader has acknowledged every sample.
  bool WaitForAcknowledgments(std::chrono::milliseconds timeout) {
    return writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(
               static_cast<double>(timeout.count()) / 1000.0)) == ReturnCode_t::RETCODE_OK;
  }

  eprosima::fastdds::dds::DataWriter* native() const { return writer_; }

 private:
  Participant& participant_;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
};

}  // namespace evoloop::dds

#endif  // EVOLOOP_PARTICIPANTS_COMMON_WRITER_H_
