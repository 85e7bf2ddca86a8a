// Cost growth with the horizon: one QihMpc<Np, Np>::step for Np = Nc in {7, 10, 15, 20, 30}
// (3 Np decision variables), the leader alone on case 3's path (bench_harness.hpp
// leader_calls). In a file of its own: five QihMpc instantiations are slow to compile.
#include <benchmark/benchmark.h>

#include <memory>

#include "bench_harness.hpp"
#include "bench_timing.hpp"

namespace {

constexpr int kSteps = 600;  // 60 s of case 3

template <int Np>
void BM_MPC_Horizon(benchmark::State& state) {
  static const std::vector<usv::bench::MpcCall<Np>> calls = usv::bench::leader_calls<Np>(kSteps);
  const usv::sim::Scenario s = *usv::sim::paper_case(3);
  usv::ctl::FormationControlSettings c;
  c.vessel = s.vessels[0];
  c.q_diagonal = s.q_diagonal;
  c.period_s = s.period_s;
  auto mpc = std::make_unique<usv::mpc::QihMpc<Np, Np>>(s.vessels[0], usv::ctl::mpc_settings_of(c));
  usv::bench::Samples samples;
  std::size_t k = 0;
  long iterations = 0, steps = 0, mismatches = 0, fallbacks = 0;
  for (auto _ : state) {
    if (k == calls.size()) {
      k = 0;
      mpc->reset();
    }
    const auto& call = calls[k++];
    const std::int64_t t0 = usv::bench::now_ns();
    const usv::mpc::MpcStepReport r = mpc->step(call.chi, call.tau_prev, call.ref, call.d_hat);
    const std::int64_t dt = usv::bench::now_ns() - t0;
    state.SetIterationTime(1e-9 * static_cast<double>(dt));
    samples.add(dt);
    iterations += r.qp_iterations;
    fallbacks += r.fallback ? 1 : 0;
    mismatches += r.tau == call.tau ? 0 : 1;
    ++steps;
  }
  samples.report(state);
  state.counters["Np"] = Np;
  state.counters["qp_iterations"] = static_cast<double>(iterations) / static_cast<double>(steps);
  state.counters["fallbacks"] = static_cast<double>(fallbacks);
  state.counters["mismatches"] = static_cast<double>(mismatches);
}

BENCHMARK_TEMPLATE(BM_MPC_Horizon, 7)->UseManualTime()->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(BM_MPC_Horizon, 10)->UseManualTime()->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(BM_MPC_Horizon, 15)->UseManualTime()->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(BM_MPC_Horizon, 20)->UseManualTime()->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(BM_MPC_Horizon, 30)->UseManualTime()->Unit(benchmark::kMicrosecond);

}  // namespace
