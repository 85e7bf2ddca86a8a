#pragma once
/// A follower's side of Method 1: its slot from the leader's broadcast trajectory (through a
/// feasible transition while far from it), then one MPC step.
#include <array>
#include <optional>

#include "controller/controller_settings.hpp"
#include "controller/leader_broadcast.hpp"
#include "controller/reference_builder.hpp"
#include "formation/formation_geometry.hpp"
#include "formation/transition_reference.hpp"

namespace usv::ctl {

/// A formation change: from mission time at_s on, the follower's slot is offset_body_m.
struct OffsetChange {
  double at_s = 0.0;
  Eigen::Vector2d offset_body_m = Eigen::Vector2d::Zero();
};

/// Np prediction steps, Nc control moves (Nc <= Np; beyond Nc the input is held).
template <int Np, int Nc = Np>
class FollowerController {
 public:
  using Mpc = mpc::QihMpc<Np, Nc>;

  FollowerController(const FormationControlSettings& settings, const Eigen::Vector2d& offset_body_m,
                     const std::optional<OffsetChange>& change = std::nullopt)
      : settings_(settings),
        offset_body_m_(offset_body_m),
        change_(change),
        generator_(settings.vessel, desired_settings_of(settings)),
        mpc_(settings.vessel, mpc_settings_of(settings, mpc::VesselRole::kFollower)) {}

  /// Before the first step, and after a failsafe.
  void reset() {
    first_ = true;
    transition_ = TransitionReference();
    mpc_.reset();
  }

  /// One control step at mission time t_s from a valid broadcast (broadcast_valid()); neighbours:
  /// the other vessels' predictions for the separation rows (nullptr: none).
  mpc::MpcStepReport step(double t_s, const State& chi, const Input& tau_prev, const Disturbance& d_hat,
                          const LeaderBroadcast& leader, const mpc::NeighbourSet* neighbours = nullptr) {
    const double h = settings_.period_s;
    std::array<PathKinematics, Np + 1> slot;
    // The slot over the horizon: after a formation change the changed one, so the plan sees it coming.
    for (int s = 0; s <= Np; ++s) {
      const double ts = t_s + s * h;
      slot[s] = formation_slot(pose_at(leader, h, ts), change_ && ts >= change_->at_s ? change_->offset_body_m
                                                                                        : offset_body_m_);
    }
    const Eigen::Vector2d pos(chi[kX], chi[kY]);
    if (settings_.variant == ControllerVariant::kOurs) {
      if (!transition_.active(t_s) && (pos - slot[0].pos_m).norm() > transition_.settings().trigger_distance_m) {
        transition_.start(t_s, pos, slot[0], evaluate_path(settings_.leader_path, t_s).vel_mps);
      }
      if (transition_.active(t_s)) {
        for (int s = 0; s <= Np; ++s) slot[s] = transition_.apply(t_s + s * h, slot[s]);
      }
    }
    build_reference<Np>(generator_, first_, slot, d_hat, chi[kPsi], h, ref_);
    first_ = false;
    return neighbours != nullptr ? mpc_.step(chi, tau_prev, ref_, d_hat, *neighbours)
                                 : mpc_.step(chi, tau_prev, ref_, d_hat);
  }

  const State& desired() const { return ref_.chi[0]; }
  /// The whole desired trajectory the MPC tracked at the last step (benchmarks replay it).
  const typename Mpc::Reference& reference() const { return ref_; }
  const Mpc& mpc() const { return mpc_; }

 private:
  FormationControlSettings settings_;
  Eigen::Vector2d offset_body_m_;
  std::optional<OffsetChange> change_;
  bool first_ = true;
  DesiredStateGenerator generator_;
  Mpc mpc_;
  TransitionReference transition_;
  typename Mpc::Reference ref_{};
};

}  // namespace usv::ctl
