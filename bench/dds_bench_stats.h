#ifndef EVOLOOP_BENCH_DDS_BENCH_STATS_H_
#define EVOLOOP_BENCH_DDS_BENCH_STATS_H_

#include <cstdint>
#include <vector>

namespace evoloop::bench {

// Nanoseconds on CLOCK_MONOTONIC: one clock for every process on the host (network namespaces
// share it), so a stamp written by one process and read by another gives a one-way latency.
int64_t MonotonicNowNs();

// CPU time (user + system) this process has used so far, in seconds.
double ProcessCpuSeconds();

// The nearest-rank p-quantile (0..1) of values; 0 when empty.
double Percentile(std::vector<double> values, double p);

// CPU use between two points of a run, as a percentage of one core.
class CpuWindow {
 public:
  void Start();
  void Stop();
  double Percent() const;
  double WallSeconds() const;

 private:
  int64_t start_ns_ = 0, stop_ns_ = 0;
  double start_cpu_ = 0.0, stop_cpu_ = 0.0;
};

}  // namespace evoloop::bench

#endif  // EVOLOOP_BENCH_DDS_BENCH_STATS_H_
