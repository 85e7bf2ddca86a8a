#pragma once
// The CAN bus as the firmware loop uses it: non-blocking send and receive.
#include <cstdint>

#include "hal/can_frame.hpp"

namespace usv::hal {

enum class CanStatus : std::uint8_t {
  kOk,          // frame sent or received
  kEmpty,       // receive: nothing pending
  kBusy,        // send: transmit queue full (ENOBUFS/EAGAIN); retry next cycle
  kDown,        // interface down or missing
  kError,       // any other failure; the driver counts the detail
};

const char* to_string(CanStatus status);

struct ReceivedFrame {
  CanFrame frame;
  std::int64_t receive_time_ns = 0;  // on the bus owner's monotonic clock
};

class CanBus {
 public:
  virtual ~CanBus() = default;
  // Never blocks.
  virtual CanStatus send(const CanFrame& frame) = 0;
  // Never blocks; kEmpty when nothing is pending.
  virtual CanStatus receive(ReceivedFrame& out) = 0;

 protected:
  // Copies only as a whole implementation, never sliced to the interface.
  CanBus() = default;
  CanBus(const CanBus&) = default;
  CanBus& operator=(const CanBus&) = default;
  CanBus(CanBus&&) = default;
  CanBus& operator=(CanBus&&) = default;
};

}  // namespace usv::hal
