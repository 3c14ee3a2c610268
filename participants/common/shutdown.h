#ifndef EVOLOOP_PARTICIPANTS_COMMON_SHUTDOWN_H_
#define EVOLOOP_PARTICIPANTS_COMMON_SHUTDOWN_H_

#include <atomic>
#include <chrono>

namespace evoloop {

// Turns SIGINT and SIGTERM into a clean shutdown request. Construct it first in main(), before
// any thread exists: it blocks both signals for the whole process (threads inherit the mask)
// and receives them synchronously with sigtimedwait, so no handler runs at an arbitrary point.
class ShutdownSignal {
 public:
  ShutdownSignal();
  ~ShutdownSignal();
  ShutdownSignal(const ShutdownSignal&) = delete;
  ShutdownSignal& operator=(const ShutdownSignal&) = delete;

  // Waits up to timeout for a signal; true once shutdown was requested (now or earlier).
  bool WaitFor(std::chrono::milliseconds timeout);
  // True once a signal arrived. Does not wait; checks for a pending signal.
  bool Requested();
  // Requests shutdown from inside the program (e.g. when its work is done).
  void Request() { requested_ = true; }
  // The signal that was received, 0 if none.
  int signal() const { return signal_; }

 private:
  std::atomic<bool> requested_{false};
  std::atomic<int> signal_{0};
};

}  // namespace evoloop

#endif  // EVOLOOP_PARTICIPANTS_COMMON_SHUTDOWN_H_
