#pragma once
#include <array>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "formation/leader_path.hpp"
#include "model/vessel_params.hpp"
#include "model/vessel_types.hpp"

namespace usv::sim {

/// The fleet: one leader and 1 to kMaxFollowers followers, counted at run time; every per-vessel
/// array has room for the largest fleet (no heap in the control path).
inline constexpr int kMaxFollowers = 8;
inline constexpr int kMaxVessels = kMaxFollowers + 1;

/// Vessel names as used in every result file: vessel 0 is "leader", vessel j "follower<j>".
inline constexpr std::array<const char*, kMaxVessels> kVesselNames = {
    "leader", "follower1", "follower2", "follower3", "follower4", "follower5", "follower6", "follower7", "follower8"};

/// The article's three cases: a leader and two followers.
inline constexpr int kPaperCaseVessels = 3;

/// An array with every element set to `value` (Eigen's fixed-size types start uninitialized).
template <class T, std::size_t N>
std::array<T, N> filled(const T& value) {
  std::array<T, N> a;
  a.fill(value);
  return a;
}

/// A change of formation during the mission: from at_s on, follower j's slot is offsets_body_m[j].
struct Reconfiguration {
  double at_s = 0.0;
  std::array<Eigen::Vector2d, kMaxFollowers> offsets_body_m = filled<Eigen::Vector2d, kMaxFollowers>(Eigen::Vector2d::Zero());
};

/// Disturbance of paper.md section 6, scaled: d(t) = scale * d_paper(t).
struct DisturbanceModel {
  double scale = 1.0;
};

/// One simulated case: everything the article's Section 5 fixes, and our choices where it is silent.
struct Scenario {
  int case_id = 0;
  std::string title;
  LeaderPath leader_path;
  int followers = 2;                                             ///< 1 .. kMaxFollowers
  /// L_1 .. L_N in the leader's body frame
  std::array<Eigen::Vector2d, kMaxFollowers> offsets_body_m = filled<Eigen::Vector2d, kMaxFollowers>(Eigen::Vector2d::Zero());
  std::array<State, kMaxVessels> initial_states = filled<State, kMaxVessels>(State::Zero());
  std::optional<Reconfiguration> reconfigure;
  Eigen::Matrix<double, kStateDim, 1> q_diagonal = Eigen::Matrix<double, kStateDim, 1>::Ones();             ///< MPC state weight (used by Method 1)
  double duration_s = 100.0;
  double period_s = 0.1;             ///< control period h
  double max_substep_s = 0.01;       ///< plant RK4 substep upper bound
  double band_m = 0.5;               ///< eps of the convergence metrics
  double td_speed_factor_radps = 1.0;
  double td_trigger_m = 0.1;
  double separation_m = 2.5;         ///< d_safe of the separation rows (0: off; docs/separation.md)
  DisturbanceModel disturbance;
  std::array<VesselParams, kMaxVessels> vessels{};               ///< each vessel's model (Table 1 unless overridden)

  int vessel_count() const { return followers + 1; }
  /// Follower j's (0-based) slot at time t_s: the reconfiguration's from its time on.
  const Eigen::Vector2d& offset_at(int follower, double t_s) const {
    const auto j = static_cast<std::size_t>(follower);
    return reconfigure && t_s >= reconfigure->at_s ? reconfigure->offsets_body_m[j] : offsets_body_m[j];
  }
};

/// The article's case 1 (line), 2 (circle) or 3 (sine); nullopt for any other number.
std::optional<Scenario> paper_case(int case_id);

}  // namespace usv::sim
