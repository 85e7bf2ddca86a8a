#pragma once
/// Per-iteration timing for benchmarks that need a distribution (median, p99, max over the steps
/// of one run), not only Google Benchmark's mean: samples are stored in a buffer sized before the
/// timed loop and reported as counters in microseconds.
#include <benchmark/benchmark.h>
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace usv::bench {

/// CPU time of the calling thread: excludes the time it was descheduled (other processes on a
/// shared host), so its distribution is the compute alone.
inline std::int64_t thread_cpu_ns() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

inline std::int64_t now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

class Samples {
 public:
  Samples() { ns_.reserve(1 << 16); }
  void add(std::int64_t ns) {
    if (ns_.size() < ns_.capacity()) ns_.push_back(ns);
  }
  std::size_t size() const { return ns_.size(); }
  /// Quantile q of the samples, microseconds (sorts a copy).
  double quantile_us(double q) const {
    if (ns_.empty()) return 0.0;
    std::vector<std::int64_t> s = ns_;
    std::sort(s.begin(), s.end());
    const auto k = static_cast<std::size_t>(std::ceil(q * static_cast<double>(s.size())));
    return 1e-3 * static_cast<double>(s[std::min(k == 0 ? 0 : k - 1, s.size() - 1)]);
  }
  /// Counters <prefix>p50_us, p99_us, max_us (and min_us) on the state.
  void report(benchmark::State& state, const std::string& prefix = "") const {
    state.counters[prefix + "min_us"] = quantile_us(0.0);
    state.counters[prefix + "p50_us"] = quantile_us(0.5);
    state.counters[prefix + "p99_us"] = quantile_us(0.99);
    state.counters[prefix + "max_us"] = quantile_us(1.0);
  }

 private:
  std::vector<std::int64_t> ns_;
};

}  // namespace usv::bench
