#pragma once
/// One vessel's whole controller, wired once for the firmware loop, the offline simulator,
/// lock-step and HIL: the disturbance observer, the leader's or a follower's controller at the
/// horizon the period and variant call for, the previous input, the d_hat policy and the guard
/// that never lets a non-finite command out. Fixed-size, no heap after construction, no exceptions.
#include <cstdint>
#include <optional>
#include <variant>

#include <Eigen/Core>

#include "controller/controller_settings.hpp"
#include "controller/follower_controller.hpp"
#include "controller/hold_course.hpp"
#include "controller/leader_broadcast.hpp"
#include "controller/leader_controller.hpp"
#include "estimation/vessel_ekf.hpp"
#include "observer/disturbance_observer.hpp"

namespace usv::ctl {

/// The prediction and control horizons a vessel plans (Np steps, Nc moves).
struct Horizon {
  int prediction_steps = kOursHorizon;
  int control_moves = kOursHorizon;
};

/// Which horizon a vessel plans at a control period: Table 2's 7 steps for the article's
/// variant; ours keeps a 2 s prediction, with 40 steps and 20 moves below kFinePeriodS
/// (docs/mpc.md, horizon). The one rule for every program.
constexpr Horizon horizon_for(ControllerVariant variant, double period_s) {
  if (variant == ControllerVariant::kArticle) return {kArticleHorizon, kArticleHorizon};
  if (period_s < kFinePeriodS) return {kFineHorizon, kFineControlHorizon};
  return {kOursHorizon, kOursHorizon};
}

/// The observer gain multiple of Table 2 a variant uses unless told otherwise (docs/mpc.md), on
/// the exact state or (estimated) on the onboard estimator's.
constexpr double default_observer_gain_scale(ControllerVariant variant, bool estimated = false) {
  if (variant != ControllerVariant::kOurs) return 1.0;
  return estimated ? kOursObserverGainScaleEstimated : kOursObserverGainScale;
}

/// Table 2's observer gains with lambda1 and lambda2 multiplied by scale.
inline ObserverGains observer_gains_scaled(double scale) {
  ObserverGains g;
  g.lambda1 *= scale;
  g.lambda2 *= scale;
  return g;
}

struct VesselControllerSettings {
  FormationControlSettings control;
  bool leader = true;                                        ///< false: a follower
  Eigen::Vector2d offset_body_m = Eigen::Vector2d::Zero();   ///< followers: L_j in the leader's body frame
  std::optional<OffsetChange> offset_change;                 ///< followers: a formation change
  bool use_observer = true;                                  ///< false: d_hat = 0 (the observer still runs)
  ObserverGains observer_gains = observer_gains_scaled(kOursObserverGainScale);
  /// The onboard estimator (docs/estimation.md): its measurements are pushed (push_measurement)
  /// and it is advanced (advance_estimator) before each step, whose chi is then its estimate.
  /// nullopt: chi is the measured state itself (ideal sensors, the article's setting).
  std::optional<est::EkfSettings> estimator;
};

/// Positions a vessel predicts for itself over its horizon, at a fixed stride (the state beacon).
inline constexpr int kPredictedPathPoints = 21;
struct PredictedPath {
  double stride_s = 0.1;  ///< time between points; point i is (i + 1) * stride_s after the step
  int count = 0;          ///< valid points, 0 .. kPredictedPathPoints
  std::array<Eigen::Vector2d, kPredictedPathPoints> points_m{};
};

/// What one step did.
struct VesselStep {
  Input tau = Input::Zero();                  ///< the command (zero when the controller's was not finite)
  State desired = State::Zero();              ///< the desired state tracked at this step
  Disturbance estimate = Disturbance::Zero(); ///< d_hat the MPC used
  mpc::MpcStepReport mpc;
  bool non_finite_replaced = false;           ///< the controller's command was not finite: zero sent
  bool held_course = false;                   ///< the degraded behaviour (hold()) made the command
};

class VesselController {
 public:
  /// Start-up: sizes are fixed at compile time, the horizon is chosen here (horizon_for).
  explicit VesselController(const VesselControllerSettings& settings);

  /// Entering tracking (start-up, or after a failsafe): the observer starts at chi, the previous
  /// input is zero, the controller forgets its warm start and references.
  void restart(const State& chi);

  /// One control step at mission time t_s with the measurement chi, dt_s after the previous
  /// step (not used by the first step after restart()). Followers pass the leader's broadcast
  /// (broadcast_valid()); the leader passes nullptr. neighbours: the other vessels' predictions
  /// (their state beacons: fleet::neighbours_from_beacons), for the separation rows; nullptr or a
  /// separation_m of 0: no rows. No heap.
  const VesselStep& step(double t_s, const State& chi, double dt_s, const LeaderBroadcast* leader,
                         const mpc::NeighbourSet* neighbours = nullptr);

  /// The degraded behaviour instead of a step (a follower whose leader's trajectory is too old,
  /// leader_link.hpp): HoldCourse from the heading at the first hold() since the last step() or
  /// restart(); the observer, the previous input and the finite guard as in step(). No heap.
  const VesselStep& hold(const State& chi, double dt_s);

  /// With an estimator: starts its clock at time_s (no estimate until its first fixes are
  /// fused). False without an estimator or with settings it refuses. No heap.
  bool start_estimator(double time_s);
  /// With an estimator: buffers one measurement (est::VesselEkf::push); kNotStarted without one.
  est::PushStatus push_measurement(const est::Measurement& measurement);
  /// With an estimator: advances it by dt_s under the command of the last step (or zero) and the
  /// observer's estimate, and returns its health (EstimatorHealth::kUninitialized without one).
  /// A step() or hold() after it uses est::VesselEkf::state() as chi; while the estimator
  /// dead-reckons (and on the step it stops) the observer holds d_hat instead of updating on
  /// predicted velocities (DisturbanceObserver::hold). No heap.
  est::EstimatorHealthReport advance_estimator(double dt_s);
  /// The estimator, or nullptr without one.
  const est::VesselEkf* estimator() const { return ekf_ ? &*ekf_ : nullptr; }

  /// The positions the last step() predicted (empty after hold() or restart()): every
  /// horizon step, or every second one of a horizon longer than kPredictedPathPoints - 1.
  const PredictedPath& predicted_path() const { return path_; }

  bool is_leader() const { return settings_.leader; }
  const Horizon& horizon() const { return horizon_; }
  /// The leader's assumed trajectory after its last step (leader only).
  const LeaderBroadcast& broadcast() const;
  const VesselStep& last() const { return last_; }
  /// Steps whose command was replaced because it was not finite, since construction.
  std::uint32_t non_finite_commands() const { return non_finite_commands_; }
  const DisturbanceObserver& observer() const { return observer_; }

  /// Calls f(mpc) with the MPC of whichever horizon runs (the QP dump, benchmarks).
  template <class F>
  void visit_mpc(F&& f) const {
    std::visit(
        [&f](const auto& c) {
          if constexpr (!std::is_same_v<std::decay_t<decltype(c)>, std::monostate>) f(c.mpc());
        },
        controller_);
  }

 private:
  VesselControllerSettings settings_;
  Horizon horizon_;
  std::variant<std::monostate, LeaderController<kArticleHorizon>, FollowerController<kArticleHorizon>,
               LeaderController<kOursHorizon>, FollowerController<kOursHorizon>,
               LeaderController<kFineHorizon, kFineControlHorizon>,
               FollowerController<kFineHorizon, kFineControlHorizon>>
      controller_;
  DisturbanceObserver observer_;
  HoldCourse hold_course_;
  bool holding_ = false;
  PredictedPath path_{};
  Input tau_prev_ = Input::Zero();
  bool restarted_ = true;
  VesselStep last_{};
  std::uint32_t non_finite_commands_ = 0;

  std::optional<est::VesselEkf> ekf_;
  bool observer_holding_ = false;  ///< the estimator dead-reckoned at the previous step
  /// The health of the last advance_estimator() said dead reckoning (kept so that the step
  /// after it does not assess the health a second time).
  bool estimator_dead_reckoning_ = false;

  /// The observer's update of a step at chi: held while the estimator dead-reckons and on the
  /// step after (re-anchored at the corrected velocities), else the article's update.
  void update_observer(const State& chi, double dt_s);
  void finish(VesselStep& r);
  void record_path();
};

}  // namespace usv::ctl
