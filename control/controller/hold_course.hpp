#pragma once
/// The degraded behaviour of a follower that has lost the leader (leader_link.hpp): hold the
/// heading it had when the link went stale, level the roll, and slow down to a low steerage speed,
/// within the input limits and their rates. No plan, no formation: it keeps the vessel on a
/// predictable straight line that the leader (and the separation rows of its neighbours) can
/// anticipate, until the link returns or the failsafe stops it.
#include "formation/input_limits.hpp"
#include "model/vessel_params.hpp"
#include "model/vessel_types.hpp"

namespace usv::ctl {

struct HoldCourseSettings {
  double speed_mps = 0.3;          ///< steerage speed it slows down to (surge, through the water)
  double surge_gain_n_per_mps = 40.0;
  double heading_gain_nm_per_rad = 6.0;
  double yaw_damping_nm_per_radps = 8.0;
  double roll_damping_nm_per_radps = 0.5;
};

class HoldCourse {
 public:
  HoldCourse(const VesselParams& params, const HoldCourseSettings& settings = {}, const InputLimits& limits = {});

  /// Entering the degraded state: the heading to hold is the one it has now.
  void start(const State& chi);
  /// One step: the command from the measured state and the previous command (its rates bound).
  Input step(const State& chi, const Input& tau_prev) const;

  double heading_rad() const { return heading_rad_; }

 private:
  VesselParams params_;
  HoldCourseSettings settings_;
  InputLimits limits_;
  double heading_rad_ = 0.0;
};

}  // namespace usv::ctl
