#ifndef EVOLOOP_PARTICIPANTS_BAG_DISCOVERY_H_
#define EVOLOOP_PARTICIPANTS_BAG_DISCOVERY_H_

#include <functional>
#include <memory>
#include <string>

#include <fastdds/dds/domain/DomainParticipantListener.hpp>

#include "bag/qos_profile.h"
#include "participants/common/options.h"
#include "participants/common/participant.h"

namespace evoloop::bag {

// A writer of another participant, as discovery announced it (DDS names).
struct Publication {
  std::string topic;
  std::string type;
  OfferedQos qos;
};

// Reports every discovered publication; runs on a Fast DDS discovery thread, so the callback
// should only hand the publication on (creating a reader in it could deadlock discovery).
class PublicationListener : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  explicit PublicationListener(std::function<void(const Publication&)> on_publication)
      : on_publication_(std::move(on_publication)) {}

  void on_publisher_discovery(eprosima::fastdds::dds::DomainParticipant* participant,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override;

 private:
  std::function<void(const Publication&)> on_publication_;
};

// A participant that hears every publication from the first one on: it is created disabled,
// given the listener, and only then enabled (set after creation, a listener misses what
// discovery found in between). The listener must outlive the participant.
std::unique_ptr<dds::Participant> CreateListeningParticipant(
    const dds::ParticipantOptions& options,
    eprosima::fastdds::dds::DomainParticipantListener* listener);

}  // namespace evoloop::bag

#endif  // EVOLOOP_PARTICIPANTS_BAG_DISCOVERY_H_
