// evoloop-netdelay: the latency of a busy Wi-Fi link where the kernel has no netem. Packets that
// an nftables rule sends to NFQUEUE number --queue are held for --delay-ms (plus a uniform
// jitter of +- --jitter-ms, seeded) and then let through, in the order they came (no
// reordering, as netem without its reorder option). Runs until SIGINT or SIGTERM. Test tool:
//   nft add rule inet wifi out oifname vr queue num 7 bypass
//   evoloop-netdelay --queue 7 --delay-ms 100 --jitter-ms 20
#include <arpa/inet.h>
#include <libnetfilter_queue/libnetfilter_queue.h>
#include <linux/netfilter.h>
#include <poll.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <deque>
#include <random>

#include <CLI/CLI.hpp>

namespace {

using Clock = std::chrono::steady_clock;

struct Options {
  int queue = 0;
  double delay_ms = 100;
  double jitter_ms = 0;
  uint64_t seed = 1;
};

struct Held {
  uint32_t id;
  Clock::time_point due;
};

// The packets held, oldest first, and when each may go.
struct DelayLine {
  explicit DelayLine(const Options& o) : options(o), rng(o.seed) {}
  Options options;
  std::mt19937_64 rng;
  std::deque<Held> held;
  Clock::time_point last_due{};
  uint64_t packets = 0;

  void Hold(uint32_t id) {
    std::uniform_real_distribution<double> jitter(-options.jitter_ms, options.jitter_ms);
    const double ms = std::max(0.0, options.delay_ms + (options.jitter_ms > 0 ? jitter(rng) : 0));
    Clock::time_point due =
        Clock::now() + std::chrono::microseconds(static_cast<int64_t>(ms * 1000));
    due = std::max(due, last_due);  // never overtake the packet before
    last_due = due;
    held.push_back({id, due});
    ++packets;
  }
};

volatile std::sig_atomic_t stop = 0;
void OnSignal(int) { stop = 1; }

int OnPacket(nfq_q_handle*, nfgenmsg*, nfq_data* data, void* line) {
  const nfqnl_msg_packet_hdr* header = nfq_get_msg_packet_hdr(data);
  if (header != nullptr) static_cast<DelayLine*>(line)->Hold(ntohl(header->packet_id));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options options;
  CLI::App app{"hold queued packets for a while: latency without netem", "evoloop-netdelay"};
  app.add_option("--queue", options.queue, "NFQUEUE number (nft ... queue num N)")
      ->check(CLI::Range(0, 65535));
  app.add_option("--delay-ms", options.delay_ms, "mean delay")->check(CLI::Range(0.0, 10000.0));
  app.add_option("--jitter-ms", options.jitter_ms, "uniform jitter +-")
      ->check(CLI::Range(0.0, 10000.0));
  app.add_option("--seed", options.seed, "jitter seed");
  CLI11_PARSE(app, argc, argv);
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);

  DelayLine line(options);
  nfq_handle* handle = nfq_open();
  if (handle == nullptr || nfq_bind_pf(handle, AF_INET) < 0) {
    std::fprintf(stderr, "evoloop-netdelay: error: cannot open NFQUEUE (root, nfnetlink_queue?)\n");
    return 1;
  }
  nfq_q_handle* queue =
      nfq_create_queue(handle, static_cast<uint16_t>(options.queue), &OnPacket, &line);
  if (queue == nullptr || nfq_set_mode(queue, NFQNL_COPY_META, 0) < 0) {
    std::fprintf(stderr, "evoloop-netdelay: error: cannot bind queue %d (in use?)\n",
                 options.queue);
    nfq_close(handle);
    return 1;
  }
  nfq_set_queue_maxlen(queue, 65536);
  const int fd = nfq_fd(handle);
  std::fprintf(stderr, "evoloop-netdelay: queue %d: %.0f ms +- %.0f ms\n", options.queue,
               options.delay_ms, options.jitter_ms);
  alignas(nlmsghdr) char buffer[65536];
  while (!stop) {
    int timeout_ms = 100;
    if (!line.held.empty()) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          line.held.front().due - Clock::now());
      timeout_ms = static_cast<int>(std::clamp<int64_t>(left.count(), 0, 100));
    }
    pollfd p{fd, POLLIN, 0};
    if (poll(&p, 1, timeout_ms) > 0 && (p.revents & POLLIN)) {
      const ssize_t n = recv(fd, buffer, sizeof buffer, MSG_DONTWAIT);
      if (n > 0) nfq_handle_packet(handle, buffer, static_cast<int>(n));
    }
    const auto now = Clock::now();
    while (!line.held.empty() && line.held.front().due <= now) {
      nfq_set_verdict(queue, line.held.front().id, NF_ACCEPT, 0, nullptr);
      line.held.pop_front();
    }
  }
  for (const Held& h : line.held) nfq_set_verdict(queue, h.id, NF_ACCEPT, 0, nullptr);
  std::fprintf(stderr, "evoloop-netdelay: %llu packets delayed\n",
               static_cast<unsigned long long>(line.packets));
  nfq_destroy_queue(queue);
  nfq_close(handle);
  return 0;
}
