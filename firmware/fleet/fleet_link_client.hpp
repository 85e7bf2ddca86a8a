#pragma once
/// One vessel's end of the fleet link (docs/link.md, "The vessel's end"): every cycle it drains
/// the link (bounded), judges each datagram (link::LinkReceiver: tag, sender, role, replay, age),
/// keeps the latest leader trajectory that continues the one before (ctl::broadcasts_consistent)
/// and every neighbour's latest state beacon, each with its sender's GNSS send time; and it sends
/// this vessel's own datagrams. The firmware loop and the simulator's runs use this one class, so
/// a trajectory is accepted, held and aged the same way in both. No heap after construction.
#include <array>
#include <cstdint>

#include "controller/leader_broadcast.hpp"
#include "controller/leader_link.hpp"
#include "controller/vessel_controller.hpp"
#include "hal/fleet_link.hpp"
#include "link/link_receiver.hpp"
#include "link/link_sender.hpp"

namespace usv::fleet {

static_assert(link::kMaxDatagramBytes == hal::kMaxDatagramBytes, "one datagram size for codec and transport");
static_assert(link::kTrajectoryMaxPoints == ctl::kBroadcastMaxPoints, "a trajectory datagram holds a broadcast");

struct FleetLinkSettings {
  std::uint16_t fleet_id = 0;
  std::uint8_t own_id = 0;        ///< this vessel, 0 .. vessel_count - 1
  std::uint8_t leader_id = 0;
  std::uint8_t vessel_count = 3;
  double max_age_s = 5.0;         ///< datagrams sent longer ago are refused (kTooOld)
  double max_future_s = 0.25;     ///< clock disagreement tolerated
  double period_s = 0.1;          ///< the control period (trajectory continuity)
  ctl::LeaderLinkSettings leader;  ///< when the held trajectory is too old to follow
  int max_datagrams_per_cycle = 64;
};

/// A neighbour's latest beacon.
struct NeighbourBeacon {
  bool have = false;
  std::int64_t sent_gnss_ns = 0;
  link::StateBeacon beacon;
};

struct FleetLinkCounters {
  std::uint64_t sent = 0, send_busy = 0, send_errors = 0, encode_errors = 0;
  std::uint64_t received = 0;               ///< datagrams drained
  std::uint64_t trajectories_taken = 0;
  std::uint64_t trajectories_invalid = 0;   ///< accepted datagrams whose trajectory is not usable
  std::uint64_t leader_discontinuities = 0; ///< held back: they did not continue the last one
  std::uint64_t drain_limit_hits = 0;
};

class FleetLinkClient {
 public:
  /// `link` and `key` must outlive the client. first_sequence: link::sequence_start_from_gnss.
  FleetLinkClient(hal::FleetLink& link, const link::FleetKey& key, const FleetLinkSettings& settings,
                  std::uint64_t first_sequence);

  /// Drains and judges what arrived, at this vessel's GNSS time now_gnss_ns.
  void receive(std::int64_t now_gnss_ns);

  /// Sends the leader's trajectory / this vessel's beacon, stamped now_gnss_ns.
  void send_trajectory(const ctl::LeaderBroadcast& broadcast, std::int64_t now_gnss_ns);
  void send_beacon(const link::StateBeacon& beacon, std::int64_t now_gnss_ns);

  /// The held trajectory (valid when have_trajectory()), and when its sender sent it.
  bool have_trajectory() const { return taken_; }
  const ctl::LeaderBroadcast& trajectory() const { return trajectory_; }
  std::int64_t trajectory_sent_gnss_ns() const { return trajectory_sent_ns_; }
  /// Age of the held trajectory at now_gnss_ns, and what the follower does with it.
  double trajectory_age_s(std::int64_t now_gnss_ns) const;
  ctl::LeaderLinkState leader_state(std::int64_t now_gnss_ns) const;
  /// The mission time at now_gnss_ns by the held trajectory's clock: its point 0's time plus its age.
  double mission_time_s(std::int64_t now_gnss_ns) const { return trajectory_.time_s + trajectory_age_s(now_gnss_ns); }

  const NeighbourBeacon& neighbour(int vessel) const { return beacons_[static_cast<std::size_t>(vessel)]; }
  const std::array<NeighbourBeacon, link::kMaxVessels>& neighbours() const { return beacons_; }
  const link::ReceiverCounters& receiver_counters() const { return receiver_.counters(); }
  const FleetLinkCounters& counters() const { return counters_; }
  const FleetLinkSettings& settings() const { return settings_; }

 private:
  void take(const link::Received& r);
  void take_trajectory(const ctl::LeaderBroadcast& b, std::int64_t sent_ns);
  void send(const std::uint8_t* data, std::size_t length);

  hal::FleetLink& link_;
  FleetLinkSettings settings_;
  link::LinkSender sender_;
  link::LinkReceiver receiver_;
  ctl::LeaderBroadcast trajectory_{};
  std::int64_t trajectory_sent_ns_ = 0;
  bool taken_ = false;
  ctl::LeaderBroadcast candidate_{};   ///< a trajectory that did not continue trajectory_
  std::int64_t candidate_sent_ns_ = 0;
  bool candidate_held_ = false;
  std::array<NeighbourBeacon, link::kMaxVessels> beacons_{};
  hal::ReceivedDatagram rx_{};
  link::Received received_{};
  std::array<std::uint8_t, link::kMaxDatagramBytes> tx_{};
  FleetLinkCounters counters_{};
};

/// A vessel's state beacon: where it is (chi), how it moves, and where it expects to be (the
/// controller's predicted path; none when it did not plan this cycle, path == nullptr).
link::StateBeacon state_beacon(const State& chi, link::VesselMode mode, const ctl::PredictedPath* path);

/// The beacon as a receiver decodes it (the codec's quantization): what a run without a link
/// hands the neighbours, so that it plans what a run through an ideal link plans. A beacon the
/// codec refuses (not finite) comes back as it went in.
link::StateBeacon as_carried(const link::StateBeacon& beacon);

/// What a follower does with the leader's trajectory in each state of the link (docs/link.md,
/// "Degradation"): track it, hold its course (degraded), or stop (failsafe, zero commands).
enum class FollowerAction : std::uint8_t { kTrack, kHoldCourse, kStop };
constexpr FollowerAction follower_action(ctl::LeaderLinkState state) {
  return state == ctl::LeaderLinkState::kFresh      ? FollowerAction::kTrack
         : state == ctl::LeaderLinkState::kDegraded ? FollowerAction::kHoldCourse
                                                    : FollowerAction::kStop;
}

/// ctl::LeaderBroadcast and the datagram's trajectory, both ways (the same fields).
link::LeaderTrajectory to_link(const ctl::LeaderBroadcast& b);
ctl::LeaderBroadcast from_link(const link::LeaderTrajectory& t);

}  // namespace usv::fleet
