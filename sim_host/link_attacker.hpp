#pragma once
/// Someone in radio range of the fleet (the lock-step faults link-forge and link-replay,
/// docs/link.md, "Attacks"): it hears every datagram on the air and sends its own. It has no key
/// (its trajectories are signed with a key of its own), except for the insider's wrong-role
/// datagrams, signed with the fleet's key as a follower would. Start-up allocates; listen, forge
/// and replay do not.
#include <array>
#include <cstdint>
#include <vector>

#include "controller/leader_broadcast.hpp"
#include "hal/fleet_link.hpp"
#include "link/fleet_key.hpp"
#include "link/link_sender.hpp"

namespace usv::sim {

struct AttackerCounters {
  long heard = 0, recorded = 0;
  long forged_sent = 0, replayed_sent = 0, send_failures = 0;
};

class LinkAttacker {
 public:
  /// air: the link endpoint of the air; fleet_key: the fleet's (for the insider's datagrams only).
  LinkAttacker(hal::FleetLink& air, const link::FleetKey& fleet_key, std::uint16_t fleet_id, int vessels);

  /// Drains what the air heard (bounded), recording the leader's trajectory datagrams.
  void listen();
  /// One round of forged datagrams stamped now_gnss_ns, each aimed at moving the followers'
  /// reference `displaced` (the leader's trajectory shifted): signed with a wrong key as the
  /// leader; a recorded one with a bit flipped; a truncated one; one from a sender outside the
  /// fleet; and the insider's, signed with the fleet's key by a follower (wrong role).
  void forge(const ctl::LeaderBroadcast& displaced, std::int64_t now_gnss_ns);
  /// Sends recorded leader datagrams again: the newest (at once) and one recorded about 2 s ago.
  void replay();

  const AttackerCounters& counters() const { return counters_; }

 private:
  struct Recorded {
    std::array<std::uint8_t, hal::kMaxDatagramBytes> bytes{};
    std::size_t length = 0;
  };
  static constexpr std::size_t kRecorded = 32;  ///< 3.2 s of the leader's 10 Hz trajectory

  void send(const std::uint8_t* data, std::size_t length, bool replayed);
  const Recorded* recorded(std::size_t age) const;

  hal::FleetLink& air_;
  link::FleetKey own_key_;
  link::LinkSender as_leader_;      ///< the attacker's key, the leader's id
  link::LinkSender as_follower_;    ///< the fleet's key, follower 1's id (an insider)
  int vessels_;
  std::vector<Recorded> ring_;
  std::size_t recorded_total_ = 0;
  hal::ReceivedDatagram rx_{};
  std::array<std::uint8_t, hal::kMaxDatagramBytes> tx_{};
  AttackerCounters counters_{};
};

}  // namespace usv::sim
