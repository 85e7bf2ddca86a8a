#pragma once
#include <array>
#include <optional>

#include "formation/desired_state.hpp"
#include "formation/follower_reference.hpp"
#include "formation_method.hpp"
#include "pid/pid_tracker.hpp"

namespace usv::sim {

/// Method 2: every vessel runs a PidTracker; the leader tracks its path, the followers their slots
/// about the leader's measured pose, rotated with the tracking-differentiated heading (Eq. 7-9,
/// the switch softened as PidFormationGains says).
class PidMethod final : public FormationMethod {
 public:
  explicit PidMethod(const PidFormationGains& gains = {});
  std::string name() const override { return "pid"; }
  bool has_disturbance_estimate() const override { return false; }
  void reset(const Scenario& scenario) override;
  void step(double t_s, const std::array<State, kMaxVessels>& states,
            const std::array<Input, kMaxVessels>& applied, std::array<VesselCommand, kMaxVessels>& out) override;

 private:
  PidFormationGains gains_;
  Scenario scenario_;
  bool first_step_ = true;
  std::array<std::optional<DesiredStateGenerator>, kMaxVessels> generators_;
  std::array<std::optional<PidTracker>, kMaxVessels> trackers_;
  std::array<std::optional<FollowerReference>, kMaxFollowers> follower_refs_;
};

}  // namespace usv::sim
