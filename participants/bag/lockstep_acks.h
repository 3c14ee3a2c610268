#ifndef EVOLOOP_PARTICIPANTS_BAG_LOCKSTEP_ACKS_H_
#define EVOLOOP_PARTICIPANTS_BAG_LOCKSTEP_ACKS_H_

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <set>
#include <string>

#include "participants/bag/raw_endpoints.h"
#include "participants/common/participant.h"
#include "participants/common/shutdown.h"

namespace evoloop::bag {

// The DDS type of the lockstep answers (evoloop_msgs/SlamInfo, header first).
constexpr const char* kLockstepAnswerType = "evoloop_msgs::msg::dds_::SlamInfo_";

// The answers of a lockstep consumer: one SlamInfo per frame, stamped like the frame (as
// evoloop-sensor's LockstepGate expects them). Read raw: only the header stamp matters, and a
// bag may hold the same type raw on another topic.
class LockstepAcks {
 public:
  LockstepAcks(dds::Participant& participant, const std::string& topic);

  // Waits until a consumer publishes on the topic; false on timeout or shutdown.
  bool WaitForConsumer(std::chrono::milliseconds timeout, ShutdownSignal& shutdown);
  // Forgets an earlier answer for stamp_ns: call it before sending the frame it answers.
  void Expect(int64_t stamp_ns);
  // Waits until the frame stamped stamp_ns is answered. Every second without an answer it calls
  // resend (a frame or an answer sent while discovery completed is lost on volatile topics; a
  // consumer answers a repeat without processing it twice). timeout 0: as long as it takes.
  // False on timeout or shutdown.
  bool WaitForAck(int64_t stamp_ns, std::chrono::milliseconds timeout, ShutdownSignal& shutdown,
                  const std::function<void()>& resend);

 private:
  void OnAnswer(const RawSample& sample);

  std::mutex mutex_;
  std::condition_variable answered_;
  std::set<int64_t> answers_;  // stamps answered and not yet waited for
  RawReader reader_;
};

}  // namespace evoloop::bag

#endif  // EVOLOOP_PARTICIPANTS_BAG_LOCKSTEP_ACKS_H_
