#pragma once
/// The along-path part of the leader's transition (docs/mpc.md, "The leader's transition"): a
/// leader ahead of or behind its desired point along the path tracks the path itself at a
/// shifted time, ref(t) = P(t + T(t)), with T closed from the gap's time to 0. The reference stays
/// on the path, so its course is the path's: the leader does not swing its heading to lose or
/// gain ground, and the followers' slots, which rotate with it, do not swing either.
#include "formation/leader_path.hpp"
#include "formation/path_kinematics.hpp"
#include "formation/transition_reference.hpp"
#include "formation/trapezoid_profile.hpp"

namespace usv {

class PathTimeShift {
 public:
  explicit PathTimeShift(const TransitionSettings& settings = {}) : settings_(settings) {}

  /// Starts at t_s for a vessel along_m ahead (> 0) or behind (< 0) of the desired point along
  /// the path, whose speed there is path_speed_mps. Ahead, the reference slows to no less than
  /// min_along_speed_fraction of the path speed; behind, it runs at most closing_speed_mps faster;
  /// the change of its speed is at most closing_accel_mps2. No shift when the path is at rest.
  void start(double t_s, double along_m, double path_speed_mps);

  /// True while t_s is within the profile.
  bool active(double t_s) const { return t_s >= t_on_s_ && t_s < t_on_s_ + profile_.duration_s(); }

  /// The shift T (s) and its first two derivatives at t_s (0 outside the profile).
  void shift(double t_s, double& shift_s, double& rate, double& accel_ps) const;

  /// The reference at t_s: the path at t_s + T with the chain rule's derivatives (the jerk
  /// without the terms in T''', which is impulsive at the profile's corners).
  PathKinematics apply(double t_s, const LeaderPath& path) const;

  double duration_s() const { return profile_.duration_s(); }

 private:
  TransitionSettings settings_;
  double t_on_s_ = 0.0;
  double sign_ = 1.0;  ///< +1: the reference starts ahead in time (the vessel is ahead)
  TrapezoidProfile profile_;  ///< |T| (s) closed to 0
};

}  // namespace usv
