#pragma once
// Encoding and decoding of every message of our bus (layouts in docs/can.md).
// Encoders take the Identifier's priority, source and destination; its pgn must be 0 or the
// message's PGN (else kWrongPgn). `out` is written only on kOk. Decoders take the single-frame data
// or the reassembled fast-packet payload; the caller has already matched the PGN.
#include <cstddef>
#include <cstdint>

#include "can/codec_status.hpp"
#include "can/command_messages.hpp"
#include "can/fast_packet.hpp"
#include "can/gnss_messages.hpp"
#include "can/identifier.hpp"
#include "can/sensor_messages.hpp"
#include "can/status_messages.hpp"
#include "can/time_messages.hpp"
#include "can/trajectory_messages.hpp"
#include "hal/can_frame.hpp"

namespace usv::can {

// Single-frame messages.
CodecStatus encode(const PositionRapid& msg, const Identifier& id, hal::CanFrame& out);
CodecStatus encode(const Attitude& msg, const Identifier& id, hal::CanFrame& out);
CodecStatus encode(const RateOfTurn& msg, const Identifier& id, hal::CanFrame& out);
CodecStatus encode(const RollRate& msg, const Identifier& id, hal::CanFrame& out);
CodecStatus encode(const ForceCommand& msg, const Identifier& id, hal::CanFrame& out);
CodecStatus encode(const RudderOrder& msg, const Identifier& id, hal::CanFrame& out);
CodecStatus encode(const ThrusterControl& msg, const Identifier& id, hal::CanFrame& out);
CodecStatus encode(const ControllerStatus& msg, const Identifier& id, hal::CanFrame& out);
CodecStatus encode(const SystemTime& msg, const Identifier& id, hal::CanFrame& out);
CodecStatus encode(const VesselHeading& msg, const Identifier& id, hal::CanFrame& out);
CodecStatus encode(const CogSogRapid& msg, const Identifier& id, hal::CanFrame& out);
CodecStatus encode(const Speed& msg, const Identifier& id, hal::CanFrame& out);

// Fast-packet messages; sequence is the 3-bit fast-packet counter (0..7).
CodecStatus encode(const SpeedComponents& msg, const Identifier& id, std::uint8_t sequence,
                   FastPacketFrames& out);
CodecStatus encode(const LeaderTrajectory& msg, const Identifier& id, std::uint8_t sequence,
                   FastPacketFrames& out);
CodecStatus encode(const GnssPositionData& msg, const Identifier& id, std::uint8_t sequence,
                   FastPacketFrames& out);

// Payload-only encoders for the fast-packet messages (out must hold kFastPacketMaxBytes).
CodecStatus encode_payload(const SpeedComponents& msg, std::uint8_t* out, std::size_t& length);
CodecStatus encode_payload(const LeaderTrajectory& msg, std::uint8_t* out, std::size_t& length);
CodecStatus encode_payload(const GnssPositionData& msg, std::uint8_t* out, std::size_t& length);

// Decoders; `out` is written only on kOk.
CodecStatus decode(const std::uint8_t* payload, std::size_t length, PositionRapid& out);
CodecStatus decode(const std::uint8_t* payload, std::size_t length, Attitude& out);
CodecStatus decode(const std::uint8_t* payload, std::size_t length, RateOfTurn& out);
CodecStatus decode(const std::uint8_t* payload, std::size_t length, SpeedComponents& out);
CodecStatus decode(const std::uint8_t* payload, std::size_t length, RollRate& out);
CodecStatus decode(const std::uint8_t* payload, std::size_t length, ForceCommand& out);
CodecStatus decode(const std::uint8_t* payload, std::size_t length, RudderOrder& out);
CodecStatus decode(const std::uint8_t* payload, std::size_t length, ThrusterControl& out);
CodecStatus decode(const std::uint8_t* payload, std::size_t length, ControllerStatus& out);
CodecStatus decode(const std::uint8_t* payload, std::size_t length, SystemTime& out);
CodecStatus decode(const std::uint8_t* payload, std::size_t length, LeaderTrajectory& out);
CodecStatus decode(const std::uint8_t* payload, std::size_t length, VesselHeading& out);
CodecStatus decode(const std::uint8_t* payload, std::size_t length, CogSogRapid& out);
CodecStatus decode(const std::uint8_t* payload, std::size_t length, Speed& out);
// 129029: at least the 43-byte fixed part; reference stations beyond it are accepted, not read.
CodecStatus decode(const std::uint8_t* payload, std::size_t length, GnssPositionData& out);

}  // namespace usv::can
