#include "bench_harness.hpp"

namespace usv::bench {

/// Case 3 with Method 1 as `usv-sim run --case 3 --method nmpc` runs it (Np = 20).
const FormationRun& formation_run() {
  static const FormationRun run = [] {
    FormationRun r;
    r.scenario = *sim::paper_case(3);
    sim::NmpcMethod method(nmpc_options());
    const sim::RunResult result = sim::run_simulation(r.scenario, method);
    std::array<Input, sim::kMaxVessels> applied;
    applied.fill(Input::Zero());
    for (const sim::StepRecord& rec : result.records) {
      r.t_s.push_back(rec.t_s);
      r.states.push_back(rec.state);
      r.applied.push_back(applied);
      applied = rec.tau;
    }
    return r;
  }();
  return run;
}

/// Every MPC call of vessel i in the closed-loop run of case 3 (Np = kOursHorizon).
const std::array<std::vector<MpcCall<ctl::kOursHorizon>>, sim::kMaxVessels>& formation_calls() {
  using Calls = std::array<std::vector<MpcCall<ctl::kOursHorizon>>, sim::kMaxVessels>;
  static const Calls calls = [] {
    Calls c;
    const FormationRun& run = formation_run();
    auto controllers = std::make_unique<FormationControllers<ctl::kOursHorizon>>(run.scenario);
    std::array<MpcCall<ctl::kOursHorizon>, sim::kMaxVessels> step_calls;
    for (std::size_t k = 0; k < run.t_s.size(); ++k) {
      controllers->step(run.t_s[k], run.states[k], run.applied[k], step_calls);
      for (std::size_t i = 0; i < c.size(); ++i) c[i].push_back(step_calls[i]);
    }
    return c;
  }();
  return calls;
}

}  // namespace usv::bench
