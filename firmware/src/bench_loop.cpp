#include "bench_loop.hpp"

#include <malloc.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <string>
#include <vector>

#include "formation_rig.hpp"
#include "hal/loop_timer.hpp"
#include "hal/monotonic_clock.hpp"
#include "hal/realtime.hpp"

namespace usv::fw {

namespace {

struct Distribution {
  double min_us = 0.0, median_us = 0.0, p99_us = 0.0, p999_us = 0.0, max_us = 0.0, mean_us = 0.0;
};

/// Order statistics of samples (ns) in microseconds; sorts the vector (after the run).
Distribution distribution(std::vector<std::int64_t>& ns) {
  Distribution d;
  if (ns.empty()) return d;
  std::sort(ns.begin(), ns.end());
  const auto at = [&](double q) {
    const std::size_t k = static_cast<std::size_t>(std::ceil(q * static_cast<double>(ns.size()))) - 1;
    return 1e-3 * static_cast<double>(ns[std::min(k, ns.size() - 1)]);
  };
  const double sum =
      std::accumulate(ns.begin(), ns.end(), 0.0, [](double acc, std::int64_t v) { return acc + static_cast<double>(v); });
  d.min_us = 1e-3 * static_cast<double>(ns.front());
  d.median_us = at(0.5);
  d.p99_us = at(0.99);
  d.p999_us = at(0.999);
  d.max_us = 1e-3 * static_cast<double>(ns.back());
  d.mean_us = 1e-3 * sum / static_cast<double>(ns.size());
  return d;
}

void print_row(std::FILE* out, const char* name, const Distribution& d) {
  std::fprintf(out, "  %-26s %9.1f %9.1f %9.1f %9.1f %9.1f %9.1f\n", name, d.min_us, d.median_us, d.p99_us, d.p999_us,
               d.max_us, d.mean_us);
}

void print_json(std::FILE* out, const char* name, const Distribution& d, bool last) {
  std::fprintf(out,
               "  \"%s\": {\"min_us\": %.3f, \"median_us\": %.3f, \"p99_us\": %.3f, \"p999_us\": %.3f, "
               "\"max_us\": %.3f, \"mean_us\": %.3f}%s\n",
               name, d.min_us, d.median_us, d.p99_us, d.p999_us, d.max_us, d.mean_us, last ? "" : ",");
}

}  // namespace

int run_bench_loop(const BenchLoopOptions& options, std::FILE* out) {
  const auto cycles = static_cast<std::size_t>(std::llround(options.seconds / options.period_s));
  if (!(options.period_s > 0.0) || cycles < 1) {
    std::fprintf(stderr, "usv-fw: --bench-loop needs a positive period and at least one cycle\n");
    return 2;
  }
  hal::MonotonicClock clock;
  std::string error;
  std::unique_ptr<FormationRig> rig = FormationRig::create(clock, error);
  if (!rig) {
    std::fprintf(stderr, "usv-fw: %s\n", error.c_str());
    return 2;
  }
  // Every sample buffer is sized here, before the loop: the loop itself never allocates.
  std::vector<std::int64_t> wake(cycles);
  std::vector<std::int64_t> cycle(cycles);
  std::vector<std::int64_t> plant(cycles);
  std::array<std::vector<std::int64_t>, FormationRig::kVessels> vessel;
  for (auto& v : vessel) v.resize(cycles);
  std::vector<std::int64_t> vessels_total(cycles);

  hal::RealtimeOptions rt;
  rt.lock_memory = options.lock_memory;
  rt.fifo_priority = options.fifo_priority;
  const hal::RealtimeReport report = hal::setup_realtime(rt);
  if (!options.json) hal::print_realtime_report(report, stderr);
  bool memory_locked = false;
  for (int i = 0; i < report.count; ++i) {
    const hal::RealtimeStepResult& step = report.steps[static_cast<std::size_t>(i)];
    if (std::string(step.step) == "mlockall") memory_locked = step.ok;
  }

  const struct mallinfo2 heap_before = mallinfo2();
  hal::LoopTimer timer(clock, static_cast<std::int64_t>(std::llround(options.period_s * 1e9)));
  hal::LoopWake w;
  std::uint64_t solved = 0;
  std::size_t n = 0;
  for (; n < cycles; ++n) {
    if (!timer.wait_next(w)) break;
    wake[n] = w.latency_ns;
    const std::int64_t t0 = clock.now_ns();
    rig->publish_sensors();  // the plant's side: the sensors' frames of this instant
    const std::int64_t t1 = clock.now_ns();
    for (int i = 0; i < FormationRig::kVessels; ++i) {
      const std::int64_t a = clock.now_ns();
      const CycleReport& r = rig->step_vessel(i, static_cast<std::uint32_t>(timer.stats().overruns));
      solved += r.solved ? 1u : 0u;
      vessel[static_cast<std::size_t>(i)][n] = clock.now_ns() - a;
    }
    const std::int64_t t2 = clock.now_ns();
    rig->collect_commands();
    rig->advance_plant(rig->period_s());
    const std::int64_t t3 = clock.now_ns();
    vessels_total[n] = t2 - t1;
    plant[n] = (t1 - t0) + (t3 - t2);
    cycle[n] = t3 - t0;
  }
  const struct mallinfo2 heap_after = mallinfo2();
  const long long heap_growth =
      static_cast<long long>(heap_after.uordblks) - static_cast<long long>(heap_before.uordblks);
  for (auto* v : {&wake, &cycle, &plant, &vessels_total}) v->resize(n);
  for (auto& v : vessel) v.resize(n);

  const Distribution d_wake = distribution(wake);
  const Distribution d_total = distribution(vessels_total);
  const Distribution d_leader = distribution(vessel[0]);
  const Distribution d_f1 = distribution(vessel[1]);
  const Distribution d_f2 = distribution(vessel[2]);
  const Distribution d_plant = distribution(plant);
  const Distribution d_cycle = distribution(cycle);
  const hal::LoopTimerStats& st = timer.stats();
  const double period_us = options.period_s * 1e6;
  if (options.json) {
    std::fprintf(out, "{\n  \"period_s\": %.6g, \"seconds\": %.6g, \"cycles\": %zu, \"overruns\": %llu, "
                      "\"missed_deadlines\": %llu, \"vessel_steps_solved\": %llu, \"heap_in_use_growth_bytes\": %lld,\n",
                 options.period_s, options.seconds, n, static_cast<unsigned long long>(st.overruns),
                 static_cast<unsigned long long>(st.missed_deadlines), static_cast<unsigned long long>(solved),
                 heap_growth);
    std::fprintf(out, "  \"fifo_priority\": %d, \"memory_locked\": %s,\n", options.fifo_priority,
                 memory_locked ? "true" : "false");
    print_json(out, "wakeup_latency", d_wake, false);
    print_json(out, "compute_three_vessels", d_total, false);
    print_json(out, "compute_leader", d_leader, false);
    print_json(out, "compute_follower1", d_f1, false);
    print_json(out, "compute_follower2", d_f2, false);
    print_json(out, "plant_and_bus", d_plant, false);
    print_json(out, "cycle_total", d_cycle, true);
    std::fprintf(out, "}\n");
  } else {
    std::fprintf(out, "usv-fw --bench-loop: %zu cycles at %.3f s (%.1f s), three vessels on one thread\n", n,
                 options.period_s, static_cast<double>(n) * options.period_s);
    std::fprintf(out, "  %-26s %9s %9s %9s %9s %9s %9s   (microseconds)\n", "", "min", "median", "p99", "p99.9", "max",
                 "mean");
    print_row(out, "wake-up latency", d_wake);
    print_row(out, "compute, three vessels", d_total);
    print_row(out, "compute, leader", d_leader);
    print_row(out, "compute, follower 1", d_f1);
    print_row(out, "compute, follower 2", d_f2);
    print_row(out, "plant + bus (simulated)", d_plant);
    print_row(out, "whole cycle", d_cycle);
    std::fprintf(out, "  overruns %llu, missed deadlines %llu, vessel steps that ran the MPC %llu of %zu\n",
                 static_cast<unsigned long long>(st.overruns), static_cast<unsigned long long>(st.missed_deadlines),
                 static_cast<unsigned long long>(solved), n * FormationRig::kVessels);
    std::fprintf(out, "  worst three-vessel compute + worst wake-up = %.1f us = %.2f %% of the period\n",
                 d_total.max_us + d_wake.max_us, 100.0 * (d_total.max_us + d_wake.max_us) / period_us);
    std::fprintf(out, "  heap in use grew by %lld bytes during the loop (mallinfo2)\n", heap_growth);
  }
  return 0;
}

}  // namespace usv::fw
