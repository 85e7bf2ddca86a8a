#pragma once
/// CanBus on a Linux SocketCAN interface (CAN_RAW, 29-bit identifiers, non-blocking).
#include <array>
#include <cstdint>
#include <string>

#include "hal/can_bus.hpp"

namespace usv::hal {

/// Error frames the kernel reported, by class (CAN_ERR_* of linux/can/error.h).
struct CanErrorCounters {
  std::uint32_t bus_off = 0;
  std::uint32_t error_passive = 0;   ///< controller reported error-passive (rx or tx)
  std::uint32_t error_warning = 0;
  std::uint32_t lost_arbitration = 0;
  std::uint32_t controller = 0;      ///< other controller problems (overflows, ...)
  std::uint32_t protocol = 0;
  std::uint32_t transceiver = 0;
  std::uint32_t no_ack = 0;
  std::uint32_t bus_error = 0;
  std::uint32_t restarted = 0;
  std::uint32_t other = 0;
};

struct SocketCanCounters {
  std::uint32_t sent = 0;
  std::uint32_t received = 0;
  std::uint32_t tx_busy = 0;        ///< ENOBUFS / EAGAIN on send: the caller retries next cycle
  std::uint32_t tx_errors = 0;
  std::uint32_t rx_errors = 0;
  std::uint32_t reopen_attempts = 0;
  std::uint32_t standard_frames = 0;  ///< 11-bit frames ignored (NMEA 2000 uses 29-bit only)
  CanErrorCounters errors;
};

struct SocketCanOptions {
  /// PGNs to receive (kernel filters on the PGN bits of the identifier); empty: everything.
  std::array<std::uint32_t, 16> pgns{};
  int pgn_count = 0;
  bool receive_timestamps = true;  ///< SO_TIMESTAMP; otherwise receive time is CLOCK_MONOTONIC at read
};

class SocketCanBus final : public CanBus {
 public:
  SocketCanBus() = default;
  ~SocketCanBus() override;
  SocketCanBus(const SocketCanBus&) = delete;  // owns the socket
  SocketCanBus& operator=(const SocketCanBus&) = delete;
  SocketCanBus(SocketCanBus&&) = delete;
  SocketCanBus& operator=(SocketCanBus&&) = delete;

  /// Opens and binds; false with a one-line reason (e.g. "no such CAN interface 'vcan0'") on failure.
  bool open(const std::string& interface_name, const SocketCanOptions& options, std::string& error);
  CanStatus send(const CanFrame& frame) override;
  CanStatus receive(ReceivedFrame& out) override;
  /// After kDown: tries once to reopen the interface (call at most once per cycle; non-blocking).
  bool try_reopen();
  bool is_open() const { return fd_ >= 0; }
  const SocketCanCounters& counters() const { return counters_; }

 private:
  bool open_socket(std::string* error);
  void close_socket();
  void count_error_frame(std::uint32_t can_id, const std::uint8_t* data);

  int fd_ = -1;
  std::array<char, 32> name_{};  ///< NUL-terminated interface name
  SocketCanOptions options_{};
  SocketCanCounters counters_{};
};

}  // namespace usv::hal
