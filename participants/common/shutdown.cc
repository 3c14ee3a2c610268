#include "participants/common/shutdown.h"

#include <csignal>
#include <ctime>

#include <pthread.h>

namespace evoloop {
namespace {

sigset_t ShutdownSignals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  return set;
}

}  // namespace

ShutdownSignal::ShutdownSignal() {
  const sigset_t set = ShutdownSignals();
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
}

ShutdownSignal::~ShutdownSignal() = default;  // the mask stays: the process is ending

bool ShutdownSignal::WaitFor(std::chrono::milliseconds timeout) {
  if (requested_) return true;
  const sigset_t set = ShutdownSignals();
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(timeout.count() / 1000);
  ts.tv_nsec = static_cast<long>((timeout.count() % 1000) * 1000000);
  const int received = sigtimedwait(&set, nullptr, &ts);
  if (received > 0) {
    signal_ = received;
    requested_ = true;
  }
  return requested_;
}

bool ShutdownSignal::Requested() { return WaitFor(std::chrono::milliseconds(0)); }

}  // namespace evoloop
