// The onboard estimator (control/estimation/, docs/estimation.md): one VesselEkf step as the
// vessel runs it at 100 Hz, replayed from a recorded run of case 1 with the standard sensor set
// (the estimator's test bench, tests/estimation/estimation_sim.hpp: GNSS position and SOG / COG
// at 10 Hz, heading 10 Hz, attitude, rate of turn and roll rate at 20 Hz, latencies 10 to 100 ms).
//   BM_Estimator_Step            push() of the measurements that arrived during the step, then step()
//   BM_Estimator_Step/outage:1   the same run with a GNSS outage from 20 s to 30 s (dead reckoning)
// Counters p50_us, p99_us, max_us over the steps (bench_timing.hpp) and cpu_p50_us .. of the
// thread's CPU time; scalars_per_step, the measurements pushed per step on average. Google
// Benchmark's own time is the mean (manual timing: the filter's restart at the end of the
// recorded run is not timed).
#include <benchmark/benchmark.h>

#include <vector>

#include "bench_timing.hpp"
#include "estimation/vessel_ekf.hpp"
#include "estimation_sim.hpp"

namespace {

using usv::bench::now_ns;
using usv::bench::Samples;
using namespace usv::est;

struct RecordedStep {
  int first = 0;  ///< index of its first measurement in Recording::measurements
  int count = 0;
  usv::Input tau = usv::Input::Zero();
  usv::Disturbance d_hat = usv::Disturbance::Zero();
};

struct Recording {
  std::vector<Measurement> measurements;
  std::vector<RecordedStep> steps;
};

/// 60 s of case 1 (6000 steps): what the filter was handed, step by step.
Recording record(bool outage) {
  test::RunConfig config;
  config.seed = 1;
  config.duration_s = 60.0;
  if (outage) {
    config.gnss_outage_start_s = 20.0;
    config.gnss_outage_end_s = 30.0;
  }
  test::CaseOneRun sim(config);
  Recording r;
  r.measurements.reserve(20000);
  r.steps.reserve(6001);
  RecordedStep current;
  sim.tamper = [&](Measurement& m) {
    r.measurements.push_back(m);
    ++current.count;
    return true;
  };
  VesselEkf filter(usv::VesselParams{}, EkfSettings{});
  filter.reset(0.0);
  while (sim.advance(filter)) {
    current.tau = sim.last_tau();
    current.d_hat = sim.last_d_hat();
    r.steps.push_back(current);
    current = RecordedStep{};
    current.first = static_cast<int>(r.measurements.size());
  }
  return r;
}

void BM_Estimator_Step(benchmark::State& state) {
  const bool outage = state.range(0) != 0;
  const Recording r = record(outage);
  VesselEkf filter(usv::VesselParams{}, EkfSettings{});
  filter.reset(0.0);
  Samples samples, cpu;
  std::size_t k = 0;
  long scalars = 0, steps = 0, not_ok = 0;
  for (auto _ : state) {
    if (k == r.steps.size()) {
      k = 0;
      filter.reset(0.0);  // the run again from its start: initialization from the first fixes
    }
    const RecordedStep& s = r.steps[k++];
    const std::int64_t c0 = usv::bench::thread_cpu_ns();
    const std::int64_t t0 = now_ns();
    for (int i = 0; i < s.count; ++i) filter.push(r.measurements[static_cast<std::size_t>(s.first + i)]);
    const StepStatus status = filter.step(test::CaseOneRun::kFilterStepS, s.tau, s.d_hat);
    const std::int64_t dt = now_ns() - t0;
    cpu.add(usv::bench::thread_cpu_ns() - c0);
    state.SetIterationTime(1e-9 * static_cast<double>(dt));
    samples.add(dt);
    benchmark::DoNotOptimize(filter.state());
    scalars += s.count;
    not_ok += status == StepStatus::kOk ? 0 : 1;
    ++steps;
  }
  samples.report(state);
  cpu.report(state, "cpu_");
  state.counters["scalars_per_step"] = static_cast<double>(scalars) / static_cast<double>(steps);
  state.counters["steps_not_ok"] = static_cast<double>(not_ok);
}

}  // namespace

BENCHMARK(BM_Estimator_Step)->ArgName("outage")->Arg(0)->Arg(1)->UseManualTime()->Unit(benchmark::kMicrosecond);
