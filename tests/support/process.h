#ifndef EVOLOOP_TESTS_SUPPORT_PROCESS_H_
#define EVOLOOP_TESTS_SUPPORT_PROCESS_H_

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace evoloop::testing {

// How long a test waits for discovery to match its endpoints with another process's. Generous:
// on a loaded, shared machine discovery can take seconds. It bounds a wait; it asserts no timing.
inline constexpr std::chrono::milliseconds kDiscoveryTimeout{30000};

// The folder of evoloop's executables: $EVOLOOP_BIN (set by ctest), else build/bin.
inline std::string BinDir() {
  const char* bin = std::getenv("EVOLOOP_BIN");
  return bin != nullptr ? bin : std::string(EVOLOOP_SOURCE_DIR) + "/build/bin";
}

// A child process of a multi-process test. At destruction a process still running is asked to
// stop (SIGTERM: a clean DDS shutdown, so no stale shared-memory ports are left for the next
// test), and killed when it does not within 5 s.
class Process {
 public:
  // Starts BinDir()/program with args, stdout and stderr shared with the test.
  Process(const std::string& program, const std::vector<std::string>& args) {
    std::vector<std::string> argv_storage{BinDir() + "/" + program};
    argv_storage.insert(argv_storage.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : argv_storage) argv.push_back(a.data());
    argv.push_back(nullptr);
    if (posix_spawn(&pid_, argv[0], nullptr, nullptr, argv.data(), environ) != 0) {
      throw std::runtime_error("cannot start " + argv_storage[0]);
    }
  }
  ~Process() {
    if (pid_ > 0 && !exited_) {
      ::kill(pid_, SIGTERM);
      if (Wait(std::chrono::seconds(5)) < 0) {
        ::kill(pid_, SIGKILL);
        Wait(std::chrono::seconds(5));
      }
    }
  }
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;

  void Signal(int sig) { ::kill(pid_, sig); }

  // The exit code (128 + signal when killed), or -1 when it is still running after timeout.
  int Wait(std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (!exited_) {
      int status = 0;
      const pid_t r = waitpid(pid_, &status, WNOHANG);
      if (r == pid_) {
        exited_ = true;
        code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        break;
      }
      if (std::chrono::steady_clock::now() > deadline) return -1;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return code_;
  }

 private:
  pid_t pid_ = -1;
  bool exited_ = false;
  int code_ = -1;
};

}  // namespace evoloop::testing

#endif  // EVOLOOP_TESTS_SUPPORT_PROCESS_H_
