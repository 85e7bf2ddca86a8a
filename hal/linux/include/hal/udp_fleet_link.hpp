#pragma once
/// FleetLink over UDP/IPv4 (the fleet's radio as an IP network): non-blocking, one datagram to
/// every unicast peer or to one multicast group. Start-up (open, add_peer) may allocate and
/// returns one-line errors; send and receive never allocate, block or throw (docs/link.md).
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "hal/fleet_link.hpp"

namespace usv::hal {

/// Addresses are numeric IPv4 (dotted quad): no name lookup, which could block.
struct UdpLinkOptions {
  std::string bind_address = "0.0.0.0";  ///< local address to receive on (unicast mode)
  std::uint16_t port = 0;                ///< local port; 0: an ephemeral one (local_port())
  std::vector<std::pair<std::string, std::uint16_t>> peers;  ///< unicast list, address and port
  /// Instead of peers: send to and join this group (224.0.0.0/4); the socket is then bound to
  /// bind_address:multicast_port with SO_REUSEADDR, so several links of one host can share it.
  /// Give bind_address the group itself to receive only the group's datagrams.
  std::string multicast_group;
  std::uint16_t multicast_port = 0;             ///< the group's port (required with a group)
  std::string multicast_interface = "0.0.0.0";  ///< local interface address for the group
                                                ///< (IP_MULTICAST_IF and the join); 0.0.0.0:
                                                ///< the kernel's route
  int ttl = 1;            ///< multicast TTL, 0..255 (0: this host only); unicast keeps the default
  bool loopback = false;  ///< multicast loop (IP_MULTICAST_LOOP), for tests on one host: every
                          ///< link of the host that joined, the sender too, gets a copy
};

/// Run-time counters; they only grow. A send to n peers counts n datagrams.
struct UdpLinkCounters {
  std::uint64_t sent = 0;       ///< datagrams the kernel accepted (per peer)
  std::uint64_t received = 0;   ///< datagrams returned by receive()
  std::uint64_t tx_busy = 0;    ///< EAGAIN / ENOBUFS on send (per peer): retry next cycle
  std::uint64_t tx_errors = 0;  ///< other send failures (per peer)
  std::uint64_t rx_errors = 0;  ///< receive failures other than "nothing pending"
  std::uint64_t too_long = 0;   ///< send() calls refused above kMaxDatagramBytes
  std::uint64_t truncated = 0;  ///< received datagrams above kMaxDatagramBytes, dropped
};

/// Per destination (a unicast peer, or the group).
struct UdpPeerCounters {
  std::uint64_t sent = 0;
  std::uint64_t tx_busy = 0;
  std::uint64_t tx_errors = 0;
};

class UdpFleetLink final : public FleetLink {
 public:
  static constexpr std::size_t kMaxPeers = 16;
  /// Oversize datagrams receive() skips per call before answering kEmpty (bounds the call).
  static constexpr int kMaxSkippedPerReceive = 16;

  UdpFleetLink() = default;
  ~UdpFleetLink() override;
  UdpFleetLink(const UdpFleetLink&) = delete;  // owns the socket
  UdpFleetLink& operator=(const UdpFleetLink&) = delete;
  UdpFleetLink(UdpFleetLink&&) = delete;
  UdpFleetLink& operator=(UdpFleetLink&&) = delete;

  /// Opens, binds (and joins the group); false with a one-line reason (e.g. "bad peer address
  /// '10.0.0.x' (a numeric IPv4 address expected)") and the link closed on failure. Reopening
  /// closes the previous socket first. Peers may be none at first (add_peer later).
  bool open(const UdpLinkOptions& options, std::string& error);
  /// Start-up: one more unicast peer (not in multicast mode, at most kMaxPeers, port not 0).
  bool add_peer(const std::string& address, std::uint16_t port, std::string& error);
  void close();

  /// To every peer, each tried even when one fails; kOk when all accepted it, otherwise the
  /// first failure (kBusy for EAGAIN / ENOBUFS, kDown for an unreachable network, kError).
  /// kDown when not open or without any destination; kTooLong above kMaxDatagramBytes.
  LinkStatus send(const std::uint8_t* data, std::size_t length) override;
  /// Next datagram, stamped on CLOCK_MONOTONIC at its arrival in the kernel (SO_TIMESTAMPNS,
  /// shifted from the wall clock; the time of the read when no stamp comes). kEmpty when nothing
  /// is pending; a datagram above kMaxDatagramBytes is counted truncated and dropped.
  LinkStatus receive(ReceivedDatagram& out) override;

  bool is_open() const { return fd_ >= 0; }
  /// The bound port (the kernel's choice when options.port was 0); 0 when closed.
  std::uint16_t local_port() const { return local_port_; }
  /// Destinations of send(): the unicast peers, or 1 (the group).
  std::size_t peer_count() const { return peer_count_; }
  const UdpLinkCounters& counters() const { return counters_; }
  /// Out of range: all zeros.
  const UdpPeerCounters& peer_counters(std::size_t index) const;

 private:
  /// A destination in network byte order, so that send() builds its sockaddr without lookups.
  struct Destination {
    std::uint32_t address_be = 0;
    std::uint16_t port_be = 0;
  };

  bool fail(std::string& error, const std::string& reason);

  int fd_ = -1;
  std::uint16_t local_port_ = 0;
  bool multicast_ = false;
  std::array<Destination, kMaxPeers> peers_{};
  std::size_t peer_count_ = 0;
  std::array<UdpPeerCounters, kMaxPeers> peer_counters_{};
  UdpLinkCounters counters_{};
  UdpPeerCounters zero_peer_counters_{};
};

}  // namespace usv::hal
