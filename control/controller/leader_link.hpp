#pragma once
/// What a follower does as the leader's trajectory ages (fleet.md, "Link quality"; docs/link.md,
/// "Degradation"): it extrapolates the last trajectory it has while it is fresh enough, holds its
/// course and slows down once it is older than degraded_after_s, and enters the failsafe past
/// failsafe_after_s; each step back when a fresh trajectory arrives. One rule for the firmware
/// and the simulator.
#include <cstdint>

namespace usv::ctl {

struct LeaderLinkSettings {
  double degraded_after_s = 1.0;  ///< older than this: hold course and slow down
  double failsafe_after_s = 5.0;  ///< older than this (or none yet): the failsafe
};

/// Values pinned: they are reported in the status and the run summaries.
enum class LeaderLinkState : std::uint8_t {
  kFresh = 0,     ///< track the formation slot on the extrapolated trajectory
  kDegraded = 1,  ///< hold course and slow down (HoldCourse)
  kLost = 2,      ///< failsafe
};

/// The state for a trajectory of age age_s (seconds since the leader sent it; negative ages,
/// a sender clock ahead, count as fresh); `have` false: no trajectory yet.
constexpr LeaderLinkState leader_link_state(bool have, double age_s, const LeaderLinkSettings& s) {
  if (!have || !(age_s <= s.failsafe_after_s)) return LeaderLinkState::kLost;
  if (age_s > s.degraded_after_s) return LeaderLinkState::kDegraded;
  return LeaderLinkState::kFresh;
}

}  // namespace usv::ctl
