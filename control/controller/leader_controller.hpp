#pragma once
/// The leader's side of Method 1: track the mission path (through a feasible transition while far
/// from it), then publish the assumed trajectory the followers build their slots from.
#include <array>
#include <cmath>

#include "common/angles.hpp"
#include "controller/controller_settings.hpp"
#include "controller/leader_broadcast.hpp"
#include "controller/reference_builder.hpp"
#include "formation/formation_geometry.hpp"
#include "formation/path_time_shift.hpp"
#include "formation/tracking_differentiator.hpp"
#include "formation/transition_reference.hpp"

namespace usv::ctl {

/// Np prediction steps, Nc control moves (Nc <= Np; beyond Nc the input is held).
template <int Np, int Nc = Np>
class LeaderController {
 public:
  using Mpc = mpc::QihMpc<Np, Nc>;
  static constexpr int kStride = broadcast_stride(Np);
  static_assert(Np % kStride == 0, "the broadcast points must land on horizon steps");

  explicit LeaderController(const FormationControlSettings& settings)
      : settings_(settings),
        generator_(settings.vessel, desired_settings_of(settings)),
        true_generator_(settings.vessel, desired_settings_of(settings)),
        mpc_(settings.vessel, mpc_settings_of(settings, mpc::VesselRole::kLeader)),
        differentiator_(settings.td_speed_factor_radps, settings.period_s) {}

  /// Before the first step, and after a failsafe (no warm start, references restart from chi0).
  void reset(const State& chi0) {
    first_ = true;
    references_shared_ = true;
    transition_ = TransitionReference();
    shift_ = PathTimeShift();
    differentiator_.reset(chi0[kPsi], 0.0);
    mpc_.reset();
  }

  /// One control step at mission time t_s; fills broadcast() for the followers.
  /// neighbours: the other vessels' predictions for the separation rows (nullptr: none).
  mpc::MpcStepReport step(double t_s, const State& chi, const Input& tau_prev, const Disturbance& d_hat,
                          const mpc::NeighbourSet* neighbours = nullptr) {
    const bool ours = settings_.variant == ControllerVariant::kOurs;
    const double h = settings_.period_s;
    const VesselParams& params = settings_.vessel;

    std::array<PathKinematics, Np + 1> true_path;
    for (int s = 0; s <= Np; ++s) true_path[s] = evaluate_path(settings_.leader_path, t_s + s * h);
    const Eigen::Vector2d pos(chi[kX], chi[kY]);
    const double distance_m = (pos - true_path[0].pos_m).norm();
    std::array<PathKinematics, Np + 1> path = true_path;
    bool in_transition = false;
    if (ours) {
      const bool active = transition_.active(t_s) || shift_.active(t_s);
      if (!active && distance_m > transition_.settings().trigger_distance_m) {
        // The gap along the path is closed by a time shift, which keeps the path's heading; the
        // rest, across it, by the transition reference about the shifted point.
        const double speed_mps = true_path[0].vel_mps.norm();
        const double along_m =
            speed_mps > 1e-6 ? (pos - true_path[0].pos_m).dot(true_path[0].vel_mps) / speed_mps : 0.0;
        shift_.start(t_s, along_m, speed_mps);
        const PathKinematics shifted = shift_.apply(t_s, settings_.leader_path);
        transition_.start(t_s, pos, shifted, shifted.vel_mps);
      }
      in_transition = transition_.active(t_s) || shift_.active(t_s);
      if (in_transition) {
        for (int s = 0; s <= Np; ++s) {
          const double ts = t_s + s * h;
          path[s] = transition_.apply(ts, shift_.active(ts) ? shift_.apply(ts, settings_.leader_path) : true_path[s]);
        }
      }
    }
    if (in_transition) references_shared_ = false;
    typename Mpc::Reference true_ref;
    std::array<double, Np + 1> true_yaw_accel{};
    if (references_shared_) {
      // Same path, same generator state: one pass gives both references.
      build_reference<Np>(generator_, first_, path, d_hat, chi[kPsi], h, ref_, &true_yaw_accel);
      true_ref = ref_;
      true_generator_ = generator_;
    } else {
      build_reference<Np>(generator_, first_, path, d_hat, chi[kPsi], h, ref_);
      build_reference<Np>(true_generator_, first_, true_path, d_hat, chi[kPsi], h, true_ref, &true_yaw_accel);
      // After a transition both follow the true path and their sway ODE contracts: once the two
      // states agree to 1e-10 they are joined again (the MPC's reference moves by that much).
      if (!in_transition && generator_.agrees_with(true_generator_, kRejoinTolerance)) {
        generator_ = true_generator_;
        references_shared_ = true;
      }
    }

    mpc::MpcStepReport report =
        neighbours != nullptr ? mpc_.step(chi, tau_prev, ref_, d_hat, *neighbours) : mpc_.step(chi, tau_prev, ref_, d_hat);

    // The assumed trajectory over the horizon (Eq. 5-6).
    std::array<State, Np + 1> assumed_states;
    std::array<Input, Np + 1> assumed_inputs;
    if (ours) {
      for (int s = 0; s <= Np; ++s) {
        assumed_states[s] = mpc_.predicted_states()[s];
        assumed_inputs[s] = mpc_.predicted_inputs()[s];
      }
    } else if (first_) {
      assumed_states[0] = chi;
      for (int s = 0; s <= Np; ++s) {
        assumed_inputs[s] = ref_.tau[s];
        if (s < Np) assumed_states[s + 1] = assumed_states[s] + h * vessel_dynamics(params, assumed_states[s], ref_.tau[s], d_hat);
      }
    } else {
      for (int s = 0; s <= Np; ++s) {
        assumed_states[s] = previous_states_[s + 1];
        assumed_inputs[s] = previous_inputs_[s < Np ? s + 1 : Np];
      }
    }
    previous_states_ = mpc_.predicted_states();
    previous_inputs_ = mpc_.predicted_inputs();

    // The heading that rotates the offsets: Eq. 7-9 (article) or the leader's desired heading
    // while it is outside the beta band (ours, paper.md section 9 point 2).
    TrackingDifferentiator td = differentiator_;
    broadcast_.time_s = t_s;
    broadcast_.stride_steps = kStride;
    broadcast_.count = Np / kStride + 1;
    for (int s = 0; s <= Np; ++s) {
      const State& sl = assumed_states[s];
      const State sl_dot = vessel_dynamics(params, sl, assumed_inputs[s], d_hat);
      LeaderPose pose;
      pose.motion.pos_m = Eigen::Vector2d(sl[kX], sl[kY]);
      pose.motion.vel_mps = earth_velocity_mps(sl);
      pose.motion.acc_mps2 = earth_acceleration_mps2(sl, sl_dot);
      const double raw_rate = sl[kR] * std::cos(sl[kPhi]);
      const double raw_accel = sl_dot[kR] * std::cos(sl[kPhi]) - sl[kR] * sl[kP] * std::sin(sl[kPhi]);
      const TrackingDifferentiator::Output smooth = td.step(sl[kPsi]);
      if (s == 0) differentiator_ = td;  // carry the differentiator by one control step
      bool use_alternative = false;
      double alt_heading = 0.0;
      double alt_rate = 0.0;
      double alt_accel = 0.0;
      if (ours) {
        use_alternative = use_smoothed_heading(distance_m, settings_.td_trigger_m);
        alt_heading = unwrap_near_rad(true_ref.chi[s][kPsi], sl[kPsi]);
        alt_rate = true_ref.chi[s][kR];
        alt_accel = true_yaw_accel[s];
      } else {
        use_alternative = use_smoothed_heading((pose.motion.pos_m - true_path[s].pos_m).norm(), settings_.td_trigger_m);
        alt_heading = unwrap_near_rad(smooth.heading_rad, sl[kPsi]);
        alt_rate = smooth.rate_radps;
        alt_accel = smooth.accel_radps2;
      }
      pose.heading_rad = use_alternative ? alt_heading : sl[kPsi];
      pose.heading_rate_radps = use_alternative ? alt_rate : raw_rate;
      pose.heading_accel_radps2 = use_alternative ? alt_accel : raw_accel;
      if (s % kStride == 0) broadcast_.points[s / kStride] = point_of(pose);
    }
    first_ = false;
    return report;
  }

  const LeaderBroadcast& broadcast() const { return broadcast_; }
  /// The desired state tracked at the last step.
  const State& desired() const { return ref_.chi[0]; }
  /// The whole desired trajectory the MPC tracked at the last step (benchmarks replay it).
  const typename Mpc::Reference& reference() const { return ref_; }
  const Mpc& mpc() const { return mpc_; }

 private:
  static constexpr double kRejoinTolerance = 1e-10;

  FormationControlSettings settings_;
  bool first_ = true;
  bool references_shared_ = true;  ///< generator_ and true_generator_ are one (no transition apart)
  DesiredStateGenerator generator_;
  DesiredStateGenerator true_generator_;
  Mpc mpc_;
  TransitionReference transition_;
  PathTimeShift shift_;
  TrackingDifferentiator differentiator_;
  typename Mpc::Reference ref_{};
  std::array<State, Np + 2> previous_states_{};
  std::array<Input, Np + 1> previous_inputs_{};
  LeaderBroadcast broadcast_{};
};

}  // namespace usv::ctl
