#pragma once
/// `usv-fw --bench-loop`: the real loop cycle of all three vessels (FormationRig: in-memory bus,
/// simulated plants) run at a fixed period on CLOCK_MONOTONIC with hal::LoopTimer, reporting the
/// wake-up latency, compute-time distributions and overruns (docs/benchmarks.md).
#include <cstdio>

namespace usv::fw {

struct BenchLoopOptions {
  double period_s = 0.1;
  double seconds = 10.0;
  bool json = false;         ///< one JSON object on stdout instead of the table
  int fifo_priority = 0;     ///< SCHED_FIFO priority (0: the default scheduler)
  bool lock_memory = true;   ///< mlockall, as the firmware does
};

/// Runs the benchmark; returns the process exit code (0, or 2 when it could not start).
int run_bench_loop(const BenchLoopOptions& options, std::FILE* out);

}  // namespace usv::fw
