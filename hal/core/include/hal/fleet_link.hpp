#pragma once
/// The radio link between vessels as the firmware loop uses it: whole datagrams, non-blocking,
/// every peer at once (UDP over Wi-Fi or a telemetry radio on the vessel; memory in tests).
#include <array>
#include <cstddef>
#include <cstdint>

namespace usv::hal {

/// Largest datagram the link carries (payload bytes): the 211-byte trajectory and a beacon fit.
inline constexpr std::size_t kMaxDatagramBytes = 512;

enum class LinkStatus : std::uint8_t {
  kOk = 0,       ///< datagram sent (to every peer) or received
  kEmpty = 1,    ///< receive: nothing pending
  kBusy = 2,     ///< send: transmit buffer full (EAGAIN/ENOBUFS); retry next cycle
  kDown = 3,     ///< link not open, no destination, or the network is unreachable
  kTooLong = 4,  ///< send: length above kMaxDatagramBytes; nothing sent
  kError = 5,    ///< any other failure; the implementation counts the detail
};

/// Lower-case name ("ok", "empty", "busy", "down", "too_long", "error"); never null.
const char* to_string(LinkStatus status);

struct ReceivedDatagram {
  std::array<std::uint8_t, kMaxDatagramBytes> data{};
  std::size_t length = 0;           ///< valid bytes of data
  std::int64_t receive_time_ns = 0;  ///< when it arrived, on the receiver's clock
};

class FleetLink {
 public:
  virtual ~FleetLink() = default;
  /// Non-blocking: to every peer. kTooLong above kMaxDatagramBytes (a null data with a non-zero
  /// length is kError); a length of 0 sends an empty datagram.
  virtual LinkStatus send(const std::uint8_t* data, std::size_t length) = 0;
  /// Non-blocking; kEmpty when nothing is pending. `out` is written only on kOk.
  virtual LinkStatus receive(ReceivedDatagram& out) = 0;

 protected:
  /// Copies only as a whole implementation, never sliced to the interface.
  FleetLink() = default;
  FleetLink(const FleetLink&) = default;
  FleetLink& operator=(const FleetLink&) = default;
  FleetLink(FleetLink&&) = default;
  FleetLink& operator=(FleetLink&&) = default;
};

}  // namespace usv::hal
