#pragma once
/// The plant's side of a vessel bus, for every program that stands in for the vessels (lock-step,
/// HIL, the loop benchmark's rig): it publishes each vessel's sensor frames with that vessel's
/// own SID and fast-packet counters and says what it encoded (the truth for independent
/// decoders), and it classifies and validates what the controllers send back. One definition,
/// so the three stand-ins accept and refuse the same frames. No heap, no exceptions.
#include <array>
#include <cstdint>

#include "can/status_messages.hpp"
#include "hal/can_bus.hpp"
#include "model/vessel_types.hpp"
#include "plant_frames.hpp"
#include "sensor_model.hpp"

namespace usv::plant {

using fw::SensorSelection;

/// Vessels (and strangers: a source no controller listens to) one adapter serves.
inline constexpr int kMaxPlantVessels = 12;

/// What one publication of a vessel's sensors put on the bus.
struct PublishedSensors {
  int frames_sent = 0;
  int frames_busy = 0;         ///< the bus could not take them (ENOBUFS)
  int frames_down = 0;         ///< the interface was down
  int frames_failed = 0;       ///< any other send error
  int encode_failures = 0;     ///< messages the codec could not represent (left out)
  std::uint8_t sid = 0;        ///< the SID of 127257, 127251 and the roll rate
  std::uint8_t fast_sequence = 0;  ///< the 3-bit sequence of the 130578 fast-packet
  SensorSelection selection;   ///< which messages went out
  fw::SensorValues values;     ///< what was given to the codec (the truth of an independent decode)
};

/// What a received frame was.
enum class FrameKind : std::uint8_t {
  kCommand = 0,          ///< a valid force command from a vessel's controller: `tau`
  kStatus = 1,           ///< a valid status frame from a vessel's controller: `status`
  kCommandRejected = 2,  ///< a force command that does not decode, or a field absent or not finite
  kStatusRejected = 3,   ///< a status frame that does not decode
  kIgnored = 4,          ///< another source, or another PGN (thruster and rudder orders)
};

struct ReceivedFromVessel {
  FrameKind kind = FrameKind::kIgnored;
  int vessel = -1;              ///< the vessel whose controller sent it (-1 for kIgnored from a stranger)
  Input tau = Input::Zero();    ///< kCommand
  can::ControllerStatus status; ///< kStatus
  std::int64_t receive_time_ns = 0;
};

struct PlantBusCounters {
  long frames_sent = 0, send_busy = 0, send_down = 0, send_errors = 0;
  long frames_received = 0, frames_ignored = 0;
  long commands_accepted = 0, commands_rejected = 0, status_accepted = 0, status_rejected = 0;
  long sensor_encode_failures = 0;
};

class PlantBus {
 public:
  /// bus: the plant's end of the vessel bus; the origin of the local north/east frame.
  PlantBus(hal::CanBus& bus, double origin_latitude_deg, double origin_longitude_deg);

  /// Registers vessel `index` (0 .. kMaxPlantVessels - 1): its sensors' source address and its
  /// controller's (0xFF: no controller, a stranger). False when the index is out of range.
  bool add_vessel(int index, std::uint8_t sensor_address, std::uint8_t controller_address);

  /// Encodes and sends the sensor frames of vessel `index` for the state chi, then advances its
  /// counters. Nothing is sent for an unregistered index.
  PublishedSensors publish(int index, const State& chi, const SensorSelection& select = {});

  /// Encodes and sends one sample of vessel `index`'s simulated sensors (SensorModel) with its
  /// SID and fast-packet counters; returns the frames sent. Nothing for an unregistered index.
  int publish_sample(int index, const SensorSample& sample);

  /// Sends vessel `index`'s GNSS time (PGN 126992 from its sensors' address): what its receiver
  /// says the time is, gnss_unix_ns. kOutOfRange-like failures count as encode failures.
  hal::CanStatus publish_time(int index, std::int64_t gnss_unix_ns);

  /// Receives one frame: false when nothing is pending.
  bool receive(ReceivedFromVessel& out);

  const PlantBusCounters& counters() const { return counters_; }
  /// Another use of the bus's send (the stand-in's own frames) counted like the sensors'.
  hal::CanStatus send(const hal::CanFrame& frame);

 private:
  struct Vessel {
    bool registered = false;
    std::uint8_t sensor_address = 0, controller_address = 0xFF;  ///< 0xFF: no controller
    std::uint8_t sid = 0, fast_sequence = 0;                      ///< the next publication's counters
  };
  int vessel_of_controller(std::uint8_t source) const;

  hal::CanBus& bus_;
  double origin_latitude_deg_;
  double origin_longitude_deg_;
  std::array<Vessel, kMaxPlantVessels> vessels_{};
  PlantBusCounters counters_{};
};

}  // namespace usv::plant
