#pragma once
/// What one vessel's formation controller needs to know, whichever vessel it runs on.
#include <Eigen/Core>

#include "formation/desired_state.hpp"
#include "formation/leader_path.hpp"
#include "mpc/qih_mpc.hpp"

namespace usv::ctl {

/// Where Method 1 departs from the article's literal method (docs/mpc.md).
enum class ControllerVariant {
  kOurs,     ///< linearized at the current state, feasible transition references, leader's current prediction
  kArticle,  ///< the article's literal choices: linearized at the desired point, TD-smoothed assumed heading
};

struct FormationControlSettings {
  VesselParams vessel;
  ControllerVariant variant = ControllerVariant::kOurs;
  Eigen::Matrix<double, kStateDim, 1> q_diagonal = Eigen::Matrix<double, kStateDim, 1>::Ones();
  double period_s = 0.1;
  LeaderPath leader_path;             ///< the leader's mission; followers use it for the nominal velocity
  double td_speed_factor_radps = 1.0;
  double td_trigger_m = 0.1;
  /// d_safe of the separation rows (docs/separation.md), centre to centre; they act only in a
  /// step given neighbours (VesselController::step), and 0 turns them off.
  double separation_m = 2.5;
};

/// Np = Nc of Table 2, used by the article's variant.
inline constexpr int kArticleHorizon = 7;
/// Np = Nc of our variant (docs/mpc.md): with 0.7 s a vessel that starts pointing away from its
/// slot swings its heading in a limit cycle under the torque limits; 2 s lets it plan the turn.
inline constexpr int kOursHorizon = 20;

/// Our variant at control periods below kFinePeriodS: the same 2 s prediction (Np = 40 at
/// h = 0.05 s) with 20 control moves, so the QP keeps its size (docs/mpc.md, horizon).
inline constexpr int kFineHorizon = 40;
inline constexpr int kFineControlHorizon = 20;
inline constexpr double kFinePeriodS = 0.075;

/// Our observer gains are this multiple of Table 2's (docs/mpc.md: the estimation error of the
/// fast surge disturbance falls 3x, leader MSSE halves).
inline constexpr double kOursObserverGainScale = 3.0;
/// The same on the onboard estimator's velocities (docs/sensing.md, "Observer gain"): with the
/// `rtk` sensors, 3x turns their noise into a d_hat the followers chase (case 1 follower MSSE
/// 0.19 m); 1.5x measured best of 1, 1.5, 2 and 3 over the three cases.
inline constexpr double kOursObserverGainScaleEstimated = 1.5;

/// Our bound on the desired drift angle (docs/mpc.md); the article has none.
inline constexpr double kOursMaxDriftRad = 0.5;

/// Our variant reuses the terminal ingredients while the terminal linearization point stays
/// this close to where they were computed (docs/mpc.md, terminal ingredients).
inline constexpr mpc::TerminalReuse kOursTerminalReuse{true, 0.05, 0.01, 0.01, 0.0};

/// ... and holds the prediction model's Jacobian, with the condensed Hessian and its factor, while
/// the current state stays this close to where it was formed (docs/mpc.md, prediction reuse).
inline constexpr mpc::PredictionReuse kOursPredictionReuse{true, 0.05, 0.01, 0.01, 0.01};

/// Our followers weigh their position errors this many times the case's Q (x and y), and their
/// surge and sway velocity errors this many times (u and v); the leader keeps Table 2's Q
/// (docs/mpc.md, "Follower weights"). A follower is measured against a slot that moves with the
/// leader's actual heading and position; with Table 2's weights its MSSE was up to 1.8 x the
/// article's, 4 x brings five of the six below it. 3 x on u, v damps the approach (case 2's
/// follower 1 overshot 1.46 m with 10 x on x, y alone). Stiffer followers break the standing
/// link and lock-step equivalence bounds (docs/mpc.md, "Follower weights").
inline constexpr double kOursFollowerPositionWeightScale = 4.0;
inline constexpr double kOursFollowerVelocityWeightScale = 3.0;

inline DesiredStateSettings desired_settings_of(const FormationControlSettings& s) {
  DesiredStateSettings d;
  if (s.variant == ControllerVariant::kOurs) d.max_drift_rad = kOursMaxDriftRad;
  return d;
}

/// The MPC settings of a vessel: role says who yields in the separation rows, and (our variant)
/// whether the follower weights apply.
inline mpc::MpcSettings mpc_settings_of(const FormationControlSettings& s,
                                        mpc::VesselRole role = mpc::VesselRole::kFollower) {
  mpc::MpcSettings m;
  m.separation.role = role;
  m.separation.separation_m = s.separation_m;
  m.q_diagonal = s.q_diagonal;
  if (s.variant == ControllerVariant::kOurs && role == mpc::VesselRole::kFollower) {
    m.q_diagonal[kX] *= kOursFollowerPositionWeightScale;
    m.q_diagonal[kY] *= kOursFollowerPositionWeightScale;
    m.q_diagonal[kU] *= kOursFollowerVelocityWeightScale;
    m.q_diagonal[kV] *= kOursFollowerVelocityWeightScale;
  }
  m.period_s = s.period_s;
  m.linearization = s.variant == ControllerVariant::kOurs ? mpc::Linearization::kCurrentState
                                                          : mpc::Linearization::kDesired;
  if (s.variant == ControllerVariant::kOurs) {
    m.terminal_reuse = kOursTerminalReuse;
    m.prediction_reuse = kOursPredictionReuse;
  }
  return m;
}

}  // namespace usv::ctl
