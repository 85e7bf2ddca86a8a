#pragma once
/// Workloads shared by usv-bench and usv-bench-driver: the closed-loop run of case 3 with Method 1
/// (usv-sim's NmpcMethod, ours), replayed through the real controllers so that every MPC call of
/// every vessel (state, previous input, reference, disturbance estimate) is recorded. Replaying
/// the recorded calls in order through a fresh QihMpc reproduces the original run exactly (same
/// warm starts), so a benchmark times the work the controller really did, step by step.
#include <array>
#include <memory>
#include <optional>
#include <vector>

#include "controller/follower_controller.hpp"
#include "controller/leader_controller.hpp"
#include "disturbance.hpp"
#include "formation_method.hpp"
#include "model/vessel_model.hpp"
#include "mpc/separation.hpp"
#include "nmpc_method.hpp"
#include "observer/disturbance_observer.hpp"
#include "scenario.hpp"
#include "simulation.hpp"

namespace usv::bench {

/// One call of QihMpc<Np, Np>::step.
template <int Np>
struct MpcCall {
  State chi = State::Zero();
  Input tau_prev = Input::Zero();
  mpc::MpcReference<Np> ref{};
  Disturbance d_hat = Disturbance::Zero();
  Input tau = Input::Zero();  ///< what the original run applied (a replay must reproduce it)
};

/// The closed-loop run of case 3 at the control instants.
struct FormationRun {
  sim::Scenario scenario;
  std::vector<double> t_s;
  std::vector<std::array<State, sim::kMaxVessels>> states;
  std::vector<std::array<Input, sim::kMaxVessels>> applied;  ///< the argument `applied` of step()
};

inline sim::NmpcOptions nmpc_options() {
  sim::NmpcOptions o;
  o.variant = sim::NmpcVariant::kOurs;
  o.observer_gains = ctl::observer_gains_scaled(ctl::default_observer_gain_scale(o.variant));
  return o;
}

/// Case 3 with Method 1 as `usv-sim run --case 3 --method nmpc` runs it (Np = 20); computed once.
const FormationRun& formation_run();

/// Case 3 with `followers` followers (1 .. 8): case 3's two, then abreast at 10 m and a second
/// rank 5 m astern; each starts at rest 1 m off its slot. The closed-loop run of Method 1,
/// computed once per size (the fleet benchmark replays it).
const FormationRun& fleet_run(int followers);

/// The three controllers and observers as ctl::VesselController drives them, with every MPC call
/// exposed (the benchmarks replay them one stage at a time).
template <int Np>
struct FormationControllers {
  std::optional<ctl::LeaderController<Np>> leader;
  std::array<std::optional<ctl::FollowerController<Np>>, sim::kMaxFollowers> followers;
  std::array<std::optional<DisturbanceObserver>, sim::kMaxVessels> observers;
  int followers_count = 0;
  bool started = false;
  double last_t_s = 0.0;

  explicit FormationControllers(const sim::Scenario& s) : followers_count(s.followers) {
    const sim::NmpcOptions o = nmpc_options();
    ctl::FormationControlSettings c;
    c.vessel = s.vessels[0];
    c.variant = o.variant;
    c.q_diagonal = s.q_diagonal;
    c.period_s = s.period_s;
    c.leader_path = s.leader_path;
    c.td_speed_factor_radps = s.td_speed_factor_radps;
    c.td_trigger_m = s.td_trigger_m;
    leader.emplace(c);
    leader->reset(s.initial_states[0]);
    for (int j = 0; j < followers_count; ++j) {
      followers[static_cast<std::size_t>(j)].emplace(c, s.offsets_body_m[static_cast<std::size_t>(j)]);
      followers[static_cast<std::size_t>(j)]->reset();
    }
    for (int i = 0; i <= followers_count; ++i) {
      observers[static_cast<std::size_t>(i)].emplace(s.vessels[static_cast<std::size_t>(i)], o.observer_gains);
      observers[static_cast<std::size_t>(i)]->reset(s.initial_states[static_cast<std::size_t>(i)]);
    }
  }

  /// One formation step; calls[i] receives vessel i's MPC call.
  void step(double t_s, const std::array<State, sim::kMaxVessels>& x, const std::array<Input, sim::kMaxVessels>& u,
            std::array<MpcCall<Np>, sim::kMaxVessels>& calls) {
    for (int i = 0; i <= followers_count; ++i) {
      const auto k = static_cast<std::size_t>(i);
      if (started) observers[k]->update(x[k], u[k], t_s - last_t_s);
      calls[k].chi = x[k];
      calls[k].tau_prev = u[k];
      calls[k].d_hat = observers[k]->estimate();
    }
    started = true;
    last_t_s = t_s;
    calls[0].tau = leader->step(t_s, x[0], u[0], calls[0].d_hat).tau;
    calls[0].ref = leader->reference();
    for (int j = 0; j < followers_count; ++j) {
      const auto k = static_cast<std::size_t>(j + 1);
      ctl::FollowerController<Np>& f = *followers[static_cast<std::size_t>(j)];
      calls[k].tau = f.step(t_s, x[k], u[k], calls[k].d_hat, leader->broadcast()).tau;
      calls[k].ref = f.reference();
    }
  }
};

/// Every MPC call of vessel i in the closed-loop run of case 3 (Np = kOursHorizon); computed once.
const std::array<std::vector<MpcCall<ctl::kOursHorizon>>, sim::kMaxVessels>& formation_calls();

/// The leader alone on case 3's path with horizon Np (any Np: no broadcast), starting on the
/// path at its desired state: path -> references (build_reference) -> QihMpc<Np, Np> -> RK4 plant
/// with the article's disturbance, observer estimate fed back. Records every MPC call.
template <int Np>
std::vector<MpcCall<Np>> leader_calls(int steps) {
  const sim::Scenario s = *sim::paper_case(3);
  const sim::NmpcOptions o = nmpc_options();
  ctl::FormationControlSettings c;
  c.vessel = s.vessels[0];
  c.q_diagonal = s.q_diagonal;
  c.period_s = s.period_s;
  c.leader_path = s.leader_path;
  const double h = s.period_s;
  DesiredStateGenerator generator(s.vessels[0], ctl::desired_settings_of(c));
  auto mpc = std::make_unique<mpc::QihMpc<Np, Np>>(s.vessels[0], ctl::mpc_settings_of(c));
  DisturbanceObserver observer(s.vessels[0], o.observer_gains);
  const DisturbanceSource disturbance = sim::disturbance_source(s.disturbance);
  std::vector<MpcCall<Np>> calls;
  calls.reserve(static_cast<std::size_t>(steps));
  State x = generator.reset(evaluate_path(s.leader_path, 0.0), Disturbance::Zero(), 0.0).chi;
  observer.reset(x);
  Input u = Input::Zero();
  for (int k = 0; k < steps; ++k) {
    const double t = k * h;
    if (k > 0) observer.update(x, u, h);
    MpcCall<Np> call;
    call.chi = x;
    call.tau_prev = u;
    call.d_hat = observer.estimate();
    std::array<PathKinematics, Np + 1> path;
    for (int q = 0; q <= Np; ++q) path[static_cast<std::size_t>(q)] = evaluate_path(s.leader_path, t + q * h);
    ctl::build_reference<Np>(generator, k == 0, path, call.d_hat, x[kPsi], h, call.ref);
    call.tau = mpc->step(call.chi, call.tau_prev, call.ref, call.d_hat).tau;
    calls.push_back(call);
    u = call.tau;
    for (int q = 0; q < 10; ++q) x = rk4_step(s.vessels[0], x, u, disturbance, t + q * 0.1 * h, 0.1 * h);
  }
  return calls;
}

/// Neighbours for the separation benchmarks (BM_MPC_Separation, usv-bench-driver --what sepN):
/// `count` followers around the vessel at chi, 3.2 m to 5.3 m away at spread bearings, moving
/// with its earth velocity, their beacons one period old (age h, 21 points at stride h). Rows
/// at every step, a few of them active (the replayed plan moves toward the nearest ones).
inline mpc::NeighbourSet separation_neighbours(const State& chi, int count, double h) {
  mpc::NeighbourSet set;
  set.count = count < mpc::kMaxNeighbours ? count : mpc::kMaxNeighbours;
  const Eigen::Vector2d v = earth_velocity_mps(chi);
  for (int j = 0; j < set.count; ++j) {
    mpc::NeighbourPrediction& n = set.items[static_cast<std::size_t>(j)];
    const double bearing = chi[kPsi] + 0.8 + 2.0 * 3.141592653589793 * j / mpc::kMaxNeighbours;
    const double r = 3.2 + 0.3 * j;
    n.id = static_cast<std::uint8_t>(j + 1);
    n.role = mpc::VesselRole::kFollower;
    n.position_m = chi.head<2>() + r * Eigen::Vector2d(std::cos(bearing), std::sin(bearing)) - h * v;
    n.velocity_mps = v;
    n.age_s = h;
    n.stride_s = h;
    n.count = mpc::kNeighbourMaxPoints;
    for (int i = 0; i < n.count; ++i) n.points[static_cast<std::size_t>(i)] = n.position_m + (i + 1) * h * v;
  }
  return set;
}

}  // namespace usv::bench
