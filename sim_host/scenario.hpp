#pragma once
#include <array>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "formation/leader_path.hpp"
#include "model/vessel_params.hpp"
#include "model/vessel_types.hpp"

namespace usv::sim {

inline constexpr int kVesselCount = 3;     ///< leader + two followers
inline constexpr int kFollowerCount = kVesselCount - 1;

/// Vessel names as used in every result file.
inline constexpr std::array<const char*, kVesselCount> kVesselNames = {"leader", "follower1", "follower2"};

/// Disturbance of paper.md section 6, scaled: d(t) = scale * d_paper(t).
struct DisturbanceModel {
  double scale = 1.0;
};

/// One simulated case: everything the article's Section 5 fixes, and our choices where it is silent.
struct Scenario {
  int case_id = 0;
  std::string title;
  LeaderPath leader_path;
  std::array<Eigen::Vector2d, kFollowerCount> offsets_body_m;  ///< L_1, L_2 in the leader's body frame
  std::array<State, kVesselCount> initial_states;
  Eigen::Matrix<double, kStateDim, 1> q_diagonal;             ///< MPC state weight (used by Method 1)
  double duration_s = 100.0;
  double period_s = 0.1;             ///< control period h
  double max_substep_s = 0.01;       ///< plant RK4 substep upper bound
  double band_m = 0.5;               ///< eps of the convergence metrics
  double td_speed_factor_radps = 1.0;
  double td_trigger_m = 0.1;
  DisturbanceModel disturbance;
  VesselParams vessel;
};

/// The article's case 1 (line), 2 (circle) or 3 (sine); nullopt for any other number.
std::optional<Scenario> paper_case(int case_id);

}  // namespace usv::sim
