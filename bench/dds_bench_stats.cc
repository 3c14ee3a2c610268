#include "bench/dds_bench_stats.h"

#include <sys/resource.h>
#include <time.h>

#include <algorithm>
#include <cmath>

namespace evoloop::bench {

int64_t MonotonicNowNs() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<int64_t>(t.tv_sec) * 1000000000 + t.tv_nsec;
}

double ProcessCpuSeconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  auto seconds = [](const timeval& t) {
    return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_usec) / 1e6;
  };
  return seconds(usage.ru_utime) + seconds(usage.ru_stime);
}

double Percentile(std::vector<double> values, double p) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double rank = std::ceil(p * static_cast<double>(values.size()));
  const size_t index = rank < 1.0 ? 0 : static_cast<size_t>(rank) - 1;
  return values[std::min(index, values.size() - 1)];
}

void CpuWindow::Start() {
  start_ns_ = MonotonicNowNs();
  start_cpu_ = ProcessCpuSeconds();
  stop_ns_ = start_ns_;
  stop_cpu_ = start_cpu_;
}

void CpuWindow::Stop() {
  stop_ns_ = MonotonicNowNs();
  stop_cpu_ = ProcessCpuSeconds();
}

double CpuWindow::WallSeconds() const { return static_cast<double>(stop_ns_ - start_ns_) / 1e9; }

double CpuWindow::Percent() const {
  const double wall = WallSeconds();
  return wall > 0.0 ? 100.0 * (stop_cpu_ - start_cpu_) / wall : 0.0;
}

}  // namespace evoloop::bench
