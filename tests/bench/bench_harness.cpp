#include "bench_harness.hpp"

namespace usv::bench {

namespace {

FormationRun record_run(const sim::Scenario& s) {
  FormationRun r;
  r.scenario = s;
  sim::NmpcMethod method(nmpc_options());
  const sim::RunResult result = sim::run_simulation(r.scenario, method);
  std::array<Input, sim::kMaxVessels> applied = sim::filled<Input, sim::kMaxVessels>(Input::Zero());
  for (const sim::StepRecord& rec : result.records) {
    r.t_s.push_back(rec.t_s);
    r.states.push_back(rec.state);
    r.applied.push_back(applied);
    applied = rec.tau;
  }
  return r;
}

}  // namespace

const FormationRun& fleet_run(int followers) {
  static std::array<std::unique_ptr<FormationRun>, sim::kMaxFollowers + 1> runs;
  std::unique_ptr<FormationRun>& slot = runs[static_cast<std::size_t>(followers)];
  if (!slot) {
    sim::Scenario s = *sim::paper_case(3);
    const std::array<Eigen::Vector2d, sim::kMaxFollowers> offsets = {
        Eigen::Vector2d(0.0, 5.0),   Eigen::Vector2d(0.0, -5.0),  Eigen::Vector2d(0.0, 10.0),  Eigen::Vector2d(0.0, -10.0),
        Eigen::Vector2d(-5.0, 5.0), Eigen::Vector2d(-5.0, -5.0), Eigen::Vector2d(-5.0, 10.0), Eigen::Vector2d(-5.0, -10.0)};
    s.followers = followers;
    for (int j = 0; j < followers; ++j) {
      s.offsets_body_m[static_cast<std::size_t>(j)] = offsets[static_cast<std::size_t>(j)];
      const Eigen::Vector2d start = Eigen::Vector2d(s.initial_states[0][kX], s.initial_states[0][kY]) +
                                    offsets[static_cast<std::size_t>(j)] + Eigen::Vector2d(1.0, 1.0);
      s.initial_states[static_cast<std::size_t>(j + 1)] = state_at_rest(start.x(), start.y());
    }
    slot = std::make_unique<FormationRun>(record_run(s));
  }
  return *slot;
}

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
