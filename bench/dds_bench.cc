// evoloop_dds_bench: RGB-D frames between two processes over evoloop's own participant set-up,
// message types and QoS presets; `pub` sends, `sub` receives and measures. Each prints one
// "dds_bench pub:" or "dds_bench sub:" line of key=value pairs that bench/dds_bench.sh reads.
// docs/benchmarks.md, "DDS transport".
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include <cstdio>
#include <map>
#include <thread>

#include "bench/dds_bench_stats.h"
#include "bench/dds_bench_stream.h"
#include "participants/common/cli.h"
#include "participants/common/options.h"
#include "participants/common/shutdown.h"

namespace evoloop::bench {
namespace {

using std::chrono::milliseconds;

struct PubOptions {
  double rate_hz = 30.0;  // 0: as fast as the writer accepts frames
  double duration_s = 60.0;
  int frames = 0;  // > 0: stop after that many instead
  int readers = 1;
  double timeout_s = 30.0;  // for readers to match and for acknowledgments
  // After matching: the reader may not have matched the writer yet, and a volatile reader
  // drops what arrives before it has.
  double settle_s = 1.0;
};

struct SubOptions {
  int expect = 0;       // > 0: stop once that many frames are complete
  double idle_s = 3.0;  // stop this long after the last complete frame
  double timeout_s = 600.0;
};

milliseconds Ms(double seconds) { return milliseconds(static_cast<int64_t>(seconds * 1000)); }

int Publish(const dds::ParticipantOptions& dds_options, const StreamOptions& stream,
            const PubOptions& options, ShutdownSignal& shutdown) {
  dds::Participant participant(dds_options);
  FrameSender sender(participant, stream);
  if (!sender.WaitForReaders(options.readers, Ms(options.timeout_s))) {
    spdlog::error("no {} reader(s) matched within {} s", options.readers, options.timeout_s);
    return 1;
  }
  if (shutdown.WaitFor(Ms(options.settle_s))) return 1;
  const auto period = std::chrono::nanoseconds(
      options.rate_hz > 0.0 ? static_cast<int64_t>(1e9 / options.rate_hz) : 0);
  const int64_t end_ns = MonotonicNowNs() + static_cast<int64_t>(options.duration_s * 1e9);
  int sent = 0, failed = 0;
  CpuWindow cpu;
  cpu.Start();
  auto next = std::chrono::steady_clock::now();
  while (!shutdown.Requested()) {
    if (options.frames > 0 ? sent + failed >= options.frames : MonotonicNowNs() >= end_ns) break;
    if (sender.Send(MonotonicNowNs())) {
      ++sent;
    } else {
      ++failed;
    }
    if (period.count() > 0) {
      next += period;
      std::this_thread::sleep_until(next);
    }
  }
  cpu.Stop();
  const bool acked = sender.WaitForAcknowledgments(Ms(options.timeout_s));
  const double seconds = cpu.WallSeconds();
  std::printf(
      "dds_bench pub: sent=%d failed=%d seconds=%.3f rate_hz=%.2f mbit_s=%.1f cpu_pct=%.1f "
      "acked=%d\n",
      sent, failed, seconds, seconds > 0 ? sent / seconds : 0.0,
      seconds > 0 ? 8.0 * static_cast<double>(sender.BytesPerFrame()) * sent / seconds / 1e6 : 0.0,
      cpu.Percent(), acked ? 1 : 0);
  std::fflush(stdout);
  return failed == 0 && acked ? 0 : 1;
}

int Subscribe(const dds::ParticipantOptions& dds_options, const StreamOptions& stream,
              const SubOptions& options, ShutdownSignal& shutdown) {
  dds::Participant participant(dds_options);
  FrameReceiver receiver(participant, stream);
  const int64_t deadline = MonotonicNowNs() + static_cast<int64_t>(options.timeout_s * 1e9);
  const int64_t idle_ns = static_cast<int64_t>(options.idle_s * 1e9);
  while (!shutdown.WaitFor(milliseconds(20))) {
    if (options.expect > 0 && receiver.Frames() >= options.expect) break;
    if (receiver.IdleNs() > idle_ns || MonotonicNowNs() > deadline) break;
  }
  const ReceiveSummary s = receiver.Summary();
  std::printf(
      "dds_bench sub: frames=%d partial=%d seconds=%.3f rate_hz=%.2f latency_median_ms=%.3f "
      "latency_p99_ms=%.3f latency_max_ms=%.3f cpu_pct=%.1f\n",
      s.frames, s.partial, s.seconds, s.rate_hz, s.latency_median_ms, s.latency_p99_ms,
      s.latency_max_ms, s.cpu_percent);
  std::fflush(stdout);
  if (options.expect > 0) return s.frames >= options.expect ? 0 : 1;
  return s.frames > 0 ? 0 : 1;
}

void AddStreamFlags(CLI::App& app, StreamOptions& stream) {
  const std::map<std::string, Payload> payloads{{"rgbd", Payload::kRgbd},
                                                {"single", Payload::kSingle}};
  app.add_option("--payload", stream.payload,
                 "rgbd: 640x480 rgb8 + 16UC1 on the camera topics; single: one 720x720 rgb8 "
                 "image of 1555200 B")
      ->transform(CLI::CheckedTransformer(payloads));
  // camera: what the camera topics use; keepall: lossless, a full history blocks the writer.
  const std::map<std::string, dds::QosPreset> presets{{"camera", dds::QosPreset::kSensorStream},
                                                      {"keepall", dds::QosPreset::kReliableStream}};
  app.add_option("--qos", stream.qos,
                 "camera (reliable, keep last 5) or keepall (reliable, keep all 64)")
      ->transform(CLI::CheckedTransformer(presets));
}

}  // namespace
}  // namespace evoloop::bench

int main(int argc, char** argv) {
  evoloop::ShutdownSignal shutdown;  // first, before any thread exists
  CLI::App app{"Streams RGB-D frames between two processes and measures loss, latency and CPU",
               "evoloop_dds_bench"};
  app.require_subcommand(1);
  evoloop::dds::DdsFlags dds_flags;
  std::string log_level = "warn";
  evoloop::dds::AddDdsFlags(app, dds_flags);
  evoloop::AddLoggingFlags(app, log_level);
  evoloop::bench::StreamOptions stream;
  evoloop::bench::AddStreamFlags(app, stream);

  evoloop::bench::PubOptions pub;
  auto* pub_cmd = app.add_subcommand("pub", "send frames once the readers have matched");
  pub_cmd->add_option("--rate", pub.rate_hz, "frames/s; 0 = as fast as possible")
      ->check(CLI::Range(0.0, 100000.0));
  pub_cmd->add_option("--duration", pub.duration_s, "s of sending")->check(CLI::Range(0.001, 1e6));
  pub_cmd->add_option("--frames", pub.frames, "frames to send instead of --duration")
      ->check(CLI::Range(1, 100000000));
  pub_cmd->add_option("--readers", pub.readers, "readers to wait for")->check(CLI::Range(1, 64));
  pub_cmd->add_option("--timeout", pub.timeout_s, "s to wait for readers and acknowledgments")
      ->check(CLI::Range(0.001, 1e6));

  evoloop::bench::SubOptions sub;
  auto* sub_cmd = app.add_subcommand("sub", "receive frames and report what arrived");
  sub_cmd->add_option("--expect", sub.expect, "stop once this many frames are complete")
      ->check(CLI::Range(1, 100000000));
  sub_cmd->add_option("--idle", sub.idle_s, "stop this many s after the last frame")
      ->check(CLI::Range(0.001, 1e6));
  sub_cmd->add_option("--timeout", sub.timeout_s, "stop after this many s in any case")
      ->check(CLI::Range(0.001, 1e6));

  return evoloop::RunMain(app, argc, argv, [&] {
    evoloop::SetUpLogging("dds_bench", log_level);
    const auto options = evoloop::dds::ResolveParticipantOptions(dds_flags, "evoloop_dds_bench");
    if (*pub_cmd) return evoloop::bench::Publish(options, stream, pub, shutdown);
    return evoloop::bench::Subscribe(options, stream, sub, shutdown);
  });
}
