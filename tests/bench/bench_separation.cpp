// usv-bench-separation: the MPC step with the separation rows of 0, 2 and 8 neighbours
// (docs/separation.md), on its own: it links usv_control only, so it builds in minutes where
// usv-bench needs the simulator and the firmware. (usv-bench's BM_MPC_Separation replays
// case 3's follower 1 with the same neighbours; this one runs a closed loop of its own.)
//
//   BM_Separation_Step/neighbours:N/close:C   one QihMpc<20, 20>::step of a follower on case 1's
//       line (case 1's weights, recorded from an RK4 plant at 10 ms), its N neighbours moving with
//       it (beacons one period old); close:0 3.2-5.3 m around it (rows in range, almost never
//       active: today's QP's solution keeps them), close:1 2.7-4.45 m (inside the grown buffer:
//       every step solves the QP with rows, with the slack). N = 0: step() with an empty set.
// Counters: p50_us, p99_us, max_us and cpu_p50_us .. (thread CPU time) (bench_timing.hpp), qp_iterations, rows, active_rows,
// slack_steps, not_optimal. With USV_CALLGRIND set, only the step() calls are collected
// (CALLGRIND_TOGGLE_COLLECT); instructions per step = callgrind's total / the steps printed at exit:
//     USV_CALLGRIND=1 valgrind --tool=callgrind --collect-atstart=no
//         build/release/bin/usv-bench-separation --benchmark_filter='Replay1000/neighbours:8/close:0/'
//   (one command line)
#include <benchmark/benchmark.h>
#include <valgrind/callgrind.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <vector>

#include "bench_timing.hpp"
#include "controller/controller_settings.hpp"
#include "formation/desired_state.hpp"
#include "formation/leader_path.hpp"
#include "model/vessel_model.hpp"
#include "mpc/qih_mpc.hpp"

namespace {

constexpr int kNp = 20;
constexpr double kH = 0.1;
using Mpc = usv::mpc::QihMpc<kNp, kNp>;
using usv::bench::now_ns;
using usv::bench::Samples;

/// Steps collected under callgrind over every run of every benchmark (Google Benchmark runs a
/// function more than once): printed at exit, instructions per step = callgrind's total / it.
struct CollectedSteps {
  long count = 0;
  ~CollectedSteps() {
    if (count > 0) std::fprintf(stderr, "usv-bench-separation: %ld steps collected\n", count);
  }
};
CollectedSteps collected;

/// Recorded calls of a follower's MPC on case 1's line from a start 2 m off it (so the QP has
/// active bounds now and then), without separation rows: the replay below is open loop.
struct Call {
  usv::State chi;
  usv::Input tau_prev;
  Mpc::Reference ref;
};

usv::mpc::MpcSettings settings() {
  usv::mpc::MpcSettings s;
  s.q_diagonal << 1000, 1000, 1000, 1000, 100, 100, 100, 100;
  // The product's reuse of the terminal ingredients and of the prediction model (docs/mpc.md).
  s.terminal_reuse = usv::ctl::kOursTerminalReuse;
  s.prediction_reuse = usv::ctl::kOursPredictionReuse;
  return s;
}

Mpc::Reference reference_at(const usv::LeaderPath& path, double t0) {
  const usv::VesselParams params;
  usv::DesiredStateGenerator gen(params);
  Mpc::Reference ref;
  const usv::DesiredState& d0 = gen.reset(usv::evaluate_path(path, t0), usv::Disturbance::Zero(), 0.4);
  ref.chi[0] = d0.chi;
  ref.tau[0] = d0.tau;
  for (int s = 1; s <= kNp; ++s) {
    const usv::DesiredState& d = gen.advance(usv::evaluate_path(path, t0 + kH * s), usv::Disturbance::Zero(), kH);
    ref.chi[static_cast<std::size_t>(s)] = d.chi;
    ref.tau[static_cast<std::size_t>(s)] = d.tau;
  }
  return ref;
}

const std::vector<Call>& calls() {
  static const std::vector<Call> recorded = [] {
    std::vector<Call> out;
    const usv::VesselParams params;
    const usv::LeaderPath path = usv::LeaderPath::line(Eigen::Vector2d(0.0, 4.0), Eigen::Vector2d(0.8, 0.32));
    auto mpc = std::make_unique<Mpc>(params, settings());
    usv::State chi = reference_at(path, 0.0).chi[0];
    chi[usv::kY] += 2.0;
    usv::Input tau = reference_at(path, 0.0).tau[0];
    for (int k = 0; k < 1000; ++k) {
      const double t = k * kH;
      Call c{chi, tau, reference_at(path, t)};
      tau = mpc->step(c.chi, c.tau_prev, c.ref, usv::Disturbance::Zero()).tau;
      out.push_back(c);
      for (int q = 0; q < 10; ++q) chi = usv::rk4_step(params, chi, tau, usv::DisturbanceSource{}, t + 0.01 * q, 0.01);
    }
    return out;
  }();
  return recorded;
}

/// The neighbours of usv-bench's BM_MPC_Separation (bench_harness.hpp separation_neighbours).
usv::mpc::NeighbourSet neighbours_around(const usv::State& chi, int count, bool close) {
  usv::mpc::NeighbourSet set;
  set.count = count;
  const Eigen::Vector2d v = usv::earth_velocity_mps(chi);
  for (int j = 0; j < count; ++j) {
    usv::mpc::NeighbourPrediction& n = set.items[static_cast<std::size_t>(j)];
    const double bearing = chi[usv::kPsi] + 0.8 + 2.0 * 3.141592653589793 * j / usv::mpc::kMaxNeighbours;
    const double r = close ? 2.7 + 0.25 * j : 3.2 + 0.3 * j;
    n.id = static_cast<std::uint8_t>(j + 1);
    n.role = usv::mpc::VesselRole::kFollower;
    n.position_m = chi.head<2>() + r * Eigen::Vector2d(std::cos(bearing), std::sin(bearing)) - kH * v;
    n.velocity_mps = v;
    n.age_s = kH;
    n.stride_s = kH;
    n.count = usv::mpc::kNeighbourMaxPoints;
    for (int i = 0; i < n.count; ++i) n.points[static_cast<std::size_t>(i)] = n.position_m + (i + 1) * kH * v;
  }
  return set;
}

void BM_Separation_Step(benchmark::State& state) {
  const int neighbours = static_cast<int>(state.range(0));
  const bool close = state.range(1) != 0;
  const std::vector<Call>& c = calls();
  std::vector<usv::mpc::NeighbourSet> sets;
  sets.reserve(c.size());
  for (const Call& call : c) sets.push_back(neighbours_around(call.chi, neighbours, close));
  auto mpc = std::make_unique<Mpc>(usv::VesselParams{}, settings());
  const bool callgrind = std::getenv("USV_CALLGRIND") != nullptr;
  Samples samples, cpu;
  std::size_t k = 0;
  long iterations = 0, steps = 0, rows = 0, active = 0, slack = 0, not_optimal = 0;
  for (auto _ : state) {
    if (k == c.size()) {
      k = 0;
      mpc->reset();
    }
    const Call& call = c[k];
    const usv::mpc::NeighbourSet& set = sets[k++];
    if (callgrind) CALLGRIND_TOGGLE_COLLECT;
    const std::int64_t c0 = usv::bench::thread_cpu_ns();
    const std::int64_t t0 = now_ns();
    const usv::mpc::MpcStepReport r = mpc->step(call.chi, call.tau_prev, call.ref, usv::Disturbance::Zero(), set);
    const std::int64_t dt = now_ns() - t0;
    cpu.add(usv::bench::thread_cpu_ns() - c0);
    if (callgrind) {
      CALLGRIND_TOGGLE_COLLECT;
      ++collected.count;
    }
    state.SetIterationTime(1e-9 * static_cast<double>(dt));
    samples.add(dt);
    iterations += r.qp_iterations;
    rows += r.separation_rows;
    active += r.separation_active;
    slack += r.separation_slack > 1e-9 ? 1 : 0;
    not_optimal += r.qp_status == usv::qp::QpStatus::kOptimal ? 0 : 1;
    ++steps;
  }
  samples.report(state);
  cpu.report(state, "cpu_");
  const double n = static_cast<double>(steps);
  state.counters["steps"] = n;
  state.counters["qp_iterations"] = static_cast<double>(iterations) / n;
  state.counters["rows"] = static_cast<double>(rows) / n;
  state.counters["active_rows"] = static_cast<double>(active) / n;
  state.counters["slack_steps"] = static_cast<double>(slack);
  state.counters["not_optimal"] = static_cast<double>(not_optimal);
}

/// The neighbour sets of both registrations: 0, 2 and 8 in range, 2 and 8 inside the buffer.
void neighbour_sets(benchmark::internal::Benchmark* b) {
  b->ArgNames({"neighbours", "close"})->Args({0, 0})->Args({2, 0})->Args({8, 0})->Args({2, 1})->Args({8, 1});
}

}  // namespace

BENCHMARK(BM_Separation_Step)->Apply(neighbour_sets)->UseManualTime()->Unit(benchmark::kMicrosecond);
// The same, exactly once over the 1000 recorded calls: the instruction counts under callgrind.
BENCHMARK(BM_Separation_Step)
    ->Name("BM_Separation_Replay1000")
    ->Apply(neighbour_sets)
    ->Iterations(1000)
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond);
