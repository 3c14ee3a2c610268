#include "participants/bag/lockstep_acks.h"

#include "bag/cdr.h"

namespace evoloop::bag {
namespace {

constexpr auto kResendPeriod = std::chrono::seconds(1);
constexpr auto kWaitSlice = std::chrono::milliseconds(20);
constexpr size_t kMaxKeptAnswers = 10000;  // answers to frames nobody waits for

}  // namespace

LockstepAcks::LockstepAcks(dds::Participant& participant, const std::string& topic)
    : reader_(participant, topic, kLockstepAnswerType, RawReaderQos(CompatibleQos{}),
              [this](RawSample&& sample, int64_t) { OnAnswer(sample); }) {}

void LockstepAcks::OnAnswer(const RawSample& sample) {
  const std::optional<int64_t> stamp = HeaderStampNs(sample.bytes);
  if (!stamp) return;
  std::lock_guard<std::mutex> lock(mutex_);
  answers_.insert(*stamp);
  if (answers_.size() > kMaxKeptAnswers) answers_.erase(answers_.begin());
  answered_.notify_all();
}

bool LockstepAcks::WaitForConsumer(std::chrono::milliseconds timeout, ShutdownSignal& shutdown) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (reader_.MatchedWriters() == 0) {
    if (shutdown.WaitFor(kWaitSlice) || std::chrono::steady_clock::now() >= deadline) {
      return false;
    }
  }
  return true;
}

void LockstepAcks::Expect(int64_t stamp_ns) {
  std::lock_guard<std::mutex> lock(mutex_);
  answers_.erase(stamp_ns);
}

bool LockstepAcks::WaitForAck(int64_t stamp_ns, std::chrono::milliseconds timeout,
                              ShutdownSignal& shutdown, const std::function<void()>& resend) {
  const bool forever = timeout.count() <= 0;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  auto next_resend = std::chrono::steady_clock::now() + kResendPeriod;
  std::unique_lock<std::mutex> lock(mutex_);
  while (answers_.count(stamp_ns) == 0) {
    const auto now = std::chrono::steady_clock::now();
    if (shutdown.Requested() || (!forever && now >= deadline)) return false;
    if (resend && now >= next_resend) {
      lock.unlock();
      resend();
      lock.lock();
      next_resend = now + kResendPeriod;
    }
    answered_.wait_for(lock, kWaitSlice);
  }
  answers_.erase(stamp_ns);
  return true;
}

}  // namespace evoloop::bag
