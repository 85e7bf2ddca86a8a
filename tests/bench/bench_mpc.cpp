// MPC and formation benchmarks on the closed-loop run of case 3 (bench_harness.hpp).
//   BM_MPC_Step/<vessel>     one QihMpc<20, 20>::step of that vessel, the recorded calls in order
//   BM_MPC_Stages/<vessel>   the same step cut into its stages (counters: per-stage p50 in us)
//   BM_Formation_NmpcStep    sim::NmpcMethod::step: three vessels + observers + TD
//   BM_Formation_FirmwareCycle  three fw::VesselApp::step on the in-memory bus (FormationRig)
// Each reports counters p50_us, p99_us, max_us over the steps of the run (bench_timing.hpp), and
// the step, formation and firmware ones cpu_p50_us .. cpu_max_us of the thread's CPU time per step;
// Google Benchmark's own time is the mean step time (manual timing: the bookkeeping between
// steps is not counted).
#include <benchmark/benchmark.h>

#include <memory>

#include "bench_harness.hpp"
#include "bench_timing.hpp"
#include "common/angles.hpp"
#include "formation_rig.hpp"
#include "hal/simulated_clock.hpp"

namespace usv::mpc {

/// The stages of QihMpc::step, one call each, in the order step() runs them (the friend hook
/// declared in qih_mpc.hpp). Together they do exactly what step() does; BM_MPC_Stages checks
/// that its inputs come out the same as the recorded run's.
template <int Np, int Nc>
struct QihMpcStageAccess<QihMpc<Np, Nc>> {
  using Mpc = QihMpc<Np, Nc>;
  using Reference = typename Mpc::Reference;
  using WorkingSet = typename Mpc::Solver::WorkingSet;

  static void wrap_reference(const State& chi, Reference& ref) {
    const double turns = std::round((chi[kPsi] - ref.chi[0][kPsi]) / (2.0 * kPi));
    for (State& x : ref.chi) x[kPsi] += 2.0 * kPi * turns;
  }
  static void terminal(Mpc& m, const Reference& ref, MpcStepReport& r) { m.terminal_ingredients(ref, r); }
  static void linearize(Mpc& m, const State& chi, const Input& tau_prev, const Reference& ref, const Disturbance& d) {
    m.prediction_model(chi, tau_prev, ref, d);
  }
  static void condense(Mpc& m, const State& chi, const Input& tau_prev, const Reference& ref) {
    m.condense(chi, tau_prev, ref);
  }
  static WorkingSet shift(const Mpc& m) { return m.shifted_working_set(); }
  static bool solve(Mpc& m, const WorkingSet& ws) {
    return m.solver_.solve(m.problem_, ws, m.settings_.qp) == qp::QpStatus::kOptimal;
  }
  /// The rest of step(): accept the solution (or the terminal law), predict, terminal check.
  static void finish(Mpc& m, bool solved, const State& chi, const Input& tau_prev, const Reference& ref,
                     MpcStepReport& report) {
    report.qp_status = m.solver_.status();
    report.qp_iterations = m.solver_.iterations();
    typename Mpc::Decision u = Mpc::Decision::Zero();
    if (solved) {
      u = m.solver_.x();
      m.working_set_ = m.solver_.working_set();
      report.dtau = u.template head<kInputDim>();
      report.tau = tau_prev + report.dtau;
    } else {
      m.working_set_.clear();
      Eigen::Matrix<double, kXiDim, 1> xi0;
      xi0 << chi - ref.chi[0], tau_prev - ref.tau[0];
      xi0[kPsi] = wrap_angle_rad(xi0[kPsi]);
      report.tau = apply_input_limits(m.settings_.limits, tau_prev + m.gain_ * xi0, tau_prev);
      report.dtau = report.tau - tau_prev;
      report.fallback = true;
      u.template head<kInputDim>() = report.dtau;
    }
    m.predict(tau_prev, u, ref);
    const Eigen::Matrix<double, kXiDim, 1> xi_n = m.terminal_state(ref);
    report.terminal_value = xi_n.dot(m.terminal_weight_ * xi_n);
    report.terminal_level = m.terminal_level_;
    report.terminal_inside = report.terminal_value <= m.terminal_level_;
  }
};

}  // namespace usv::mpc

namespace {

using usv::bench::formation_calls;
using usv::bench::formation_run;
using usv::bench::now_ns;
using usv::bench::Samples;
constexpr int kNp = usv::ctl::kOursHorizon;
using Mpc = usv::mpc::QihMpc<kNp, kNp>;
using Stages = usv::mpc::QihMpcStageAccess<Mpc>;

std::unique_ptr<Mpc> make_mpc() {
  const usv::sim::Scenario& s = formation_run().scenario;
  usv::ctl::FormationControlSettings c;
  c.vessel = s.vessels[0];
  c.q_diagonal = s.q_diagonal;
  c.period_s = s.period_s;
  return std::make_unique<Mpc>(s.vessels[0], usv::ctl::mpc_settings_of(c));
}

void BM_MPC_Step(benchmark::State& state) {
  const int vessel = static_cast<int>(state.range(0));
  const auto& calls = formation_calls()[static_cast<std::size_t>(vessel)];
  auto mpc = make_mpc();
  Samples samples, cpu;
  std::size_t k = 0;
  long mismatches = 0, iterations = 0, steps = 0;
  for (auto _ : state) {
    if (k == calls.size()) {
      k = 0;
      mpc->reset();  // the run starts again without a warm start, as it did
    }
    const auto& c = calls[k++];
    const std::int64_t c0 = usv::bench::thread_cpu_ns();
    const std::int64_t t0 = now_ns();
    const usv::mpc::MpcStepReport r = mpc->step(c.chi, c.tau_prev, c.ref, c.d_hat);
    const std::int64_t dt = now_ns() - t0;
    cpu.add(usv::bench::thread_cpu_ns() - c0);
    state.SetIterationTime(1e-9 * static_cast<double>(dt));
    samples.add(dt);
    mismatches += (r.tau == c.tau) ? 0 : 1;
    iterations += r.qp_iterations;
    ++steps;
  }
  samples.report(state);
  cpu.report(state, "cpu_");
  state.counters["qp_iterations"] = static_cast<double>(iterations) / static_cast<double>(steps);
  state.counters["mismatches"] = static_cast<double>(mismatches);
}

void BM_MPC_Stages(benchmark::State& state) {
  const int vessel = static_cast<int>(state.range(0));
  const auto& calls = formation_calls()[static_cast<std::size_t>(vessel)];
  auto mpc = make_mpc();
  Samples wrap, terminal, linearize, condense, shift, solve, finish;
  std::size_t k = 0;
  long mismatches = 0;
  for (auto _ : state) {
    if (k == calls.size()) {
      k = 0;
      mpc->reset();
    }
    const auto& c = calls[k++];
    usv::mpc::MpcStepReport report;
    const std::int64_t t0 = now_ns();
    Mpc::Reference ref = c.ref;
    Stages::wrap_reference(c.chi, ref);
    const std::int64_t t1 = now_ns();
    Stages::terminal(*mpc, ref, report);
    const std::int64_t t2 = now_ns();
    Stages::linearize(*mpc, c.chi, c.tau_prev, ref, c.d_hat);
    const std::int64_t t3 = now_ns();
    Stages::condense(*mpc, c.chi, c.tau_prev, ref);
    const std::int64_t t4 = now_ns();
    const Stages::WorkingSet ws = Stages::shift(*mpc);
    const std::int64_t t5 = now_ns();
    const bool solved = Stages::solve(*mpc, ws);
    const std::int64_t t6 = now_ns();
    Stages::finish(*mpc, solved, c.chi, c.tau_prev, ref, report);
    const std::int64_t t7 = now_ns();
    state.SetIterationTime(1e-9 * static_cast<double>(t7 - t0));
    wrap.add(t1 - t0);
    terminal.add(t2 - t1);
    linearize.add(t3 - t2);
    condense.add(t4 - t3);
    shift.add(t5 - t4);
    solve.add(t6 - t5);
    finish.add(t7 - t6);
    mismatches += (report.tau == c.tau) ? 0 : 1;
  }
  state.counters["0_wrap_p50_us"] = wrap.quantile_us(0.5);
  state.counters["1_terminal_p50_us"] = terminal.quantile_us(0.5);
  state.counters["2_linearize_p50_us"] = linearize.quantile_us(0.5);
  state.counters["3_condense_p50_us"] = condense.quantile_us(0.5);
  state.counters["4_shift_p50_us"] = shift.quantile_us(0.5);
  state.counters["5_qp_p50_us"] = solve.quantile_us(0.5);
  state.counters["6_predict_p50_us"] = finish.quantile_us(0.5);
  state.counters["1_terminal_p99_us"] = terminal.quantile_us(0.99);
  state.counters["3_condense_p99_us"] = condense.quantile_us(0.99);
  state.counters["5_qp_p99_us"] = solve.quantile_us(0.99);
  state.counters["mismatches"] = static_cast<double>(mismatches);
}

void BM_Formation_NmpcStep(benchmark::State& state) {
  const usv::bench::FormationRun& run = formation_run();
  auto formation = std::make_unique<usv::sim::NmpcMethod>(usv::bench::nmpc_options());
  formation->reset(run.scenario);
  std::array<usv::sim::VesselCommand, usv::sim::kMaxVessels> out;
  Samples samples, cpu;
  std::size_t k = 0;
  for (auto _ : state) {
    if (k == run.t_s.size()) {
      k = 0;
      formation->reset(run.scenario);
    }
    const std::int64_t c0 = usv::bench::thread_cpu_ns();
    const std::int64_t t0 = now_ns();
    formation->step(run.t_s[k], run.states[k], run.applied[k], out);
    const std::int64_t dt = now_ns() - t0;
    cpu.add(usv::bench::thread_cpu_ns() - c0);
    ++k;
    state.SetIterationTime(1e-9 * static_cast<double>(dt));
    samples.add(dt);
    benchmark::DoNotOptimize(out);
  }
  samples.report(state);
  cpu.report(state, "cpu_");
}

// The formation step of fleets of 2, 4 and 8 followers (fleet_run): the step and its cost per
// vessel (the p50 divided by the vessels), which stays flat when nothing grows with the fleet
// but the number of controllers.
void BM_Formation_Fleet(benchmark::State& state) {
  const usv::bench::FormationRun& run = usv::bench::fleet_run(static_cast<int>(state.range(0)));
  auto formation = std::make_unique<usv::sim::NmpcMethod>(usv::bench::nmpc_options());
  formation->reset(run.scenario);
  std::array<usv::sim::VesselCommand, usv::sim::kMaxVessels> out;
  Samples samples;
  std::size_t k = 0;
  for (auto _ : state) {
    if (k == run.t_s.size()) {
      k = 0;
      formation->reset(run.scenario);
    }
    const std::int64_t t0 = now_ns();
    formation->step(run.t_s[k], run.states[k], run.applied[k], out);
    const std::int64_t dt = now_ns() - t0;
    ++k;
    state.SetIterationTime(1e-9 * static_cast<double>(dt));
    samples.add(dt);
    benchmark::DoNotOptimize(out);
  }
  samples.report(state);
  const double vessels = static_cast<double>(run.scenario.vessel_count());
  state.counters["vessels"] = vessels;
  state.counters["per_vessel_p50_us"] = samples.quantile_us(0.5) / vessels;
  state.counters["per_vessel_p99_us"] = samples.quantile_us(0.99) / vessels;
}

void BM_Formation_FirmwareCycle(benchmark::State& state) {
  usv::hal::SimulatedClock clock;
  std::string error;
  std::unique_ptr<usv::fw::FormationRig> rig = usv::fw::FormationRig::create(clock, error);
  if (!rig) {
    state.SkipWithError(error.c_str());
    return;
  }
  const auto period_ns = static_cast<std::int64_t>(std::llround(rig->period_s() * 1e9));
  auto cycle = [&] {
    rig->publish_sensors();
    for (int i = 0; i < usv::fw::FormationRig::kVessels; ++i) rig->step_vessel(i);
    rig->collect_commands();
    rig->advance_plant(rig->period_s());
    clock.advance_ns(period_ns);
  };
  for (int k = 0; k < 30; ++k) cycle();  // start-up: sensors fresh, failsafe hold over, tracking
  Samples samples, cpu;
  long solved = 0;
  for (auto _ : state) {
    rig->publish_sensors();
    const std::int64_t c0 = usv::bench::thread_cpu_ns();
    const std::int64_t t0 = now_ns();
    for (int i = 0; i < usv::fw::FormationRig::kVessels; ++i) solved += rig->step_vessel(i).solved ? 1 : 0;
    const std::int64_t dt = now_ns() - t0;
    cpu.add(usv::bench::thread_cpu_ns() - c0);
    rig->collect_commands();
    rig->advance_plant(rig->period_s());
    clock.advance_ns(period_ns);
    state.SetIterationTime(1e-9 * static_cast<double>(dt));
    samples.add(dt);
  }
  samples.report(state);
  cpu.report(state, "cpu_");
  state.counters["solved_fraction"] =
      static_cast<double>(solved) / (3.0 * static_cast<double>(state.iterations()));
}

BENCHMARK(BM_MPC_Step)->ArgName("vessel")->DenseRange(0, 2)->UseManualTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_MPC_Stages)->ArgName("vessel")->DenseRange(0, 2)->UseManualTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Formation_NmpcStep)->UseManualTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Formation_Fleet)->ArgName("followers")->Arg(2)->Arg(4)->Arg(8)->UseManualTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Formation_FirmwareCycle)->UseManualTime()->Unit(benchmark::kMicrosecond);

}  // namespace
