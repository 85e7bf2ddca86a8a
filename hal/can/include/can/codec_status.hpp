#pragma once
// Result of every codec call: the codec never throws and never aborts.
#include <cstdint>

namespace usv::can {

enum class CodecStatus : std::uint8_t {
  kOk,
  kWrongPgn,       // identifier / message PGN mismatch, or a PGN this call does not handle
  kBadLength,      // payload too short, fast-packet length 0 or > 223, frame too short
  kBadHeader,      // proprietary manufacturer / industry header mismatch
  kOutOfRange,     // encode: value not representable (never clamped); decode: raw not usable
  kNotFinite,      // encode: NaN or infinity
  kIncomplete,     // fast-packet: still collecting (or a duplicate frame ignored)
  kBufferFull,     // output frame buffer too small
  kSequenceError,  // fast-packet: lost, out-of-order or orphan frame; that message is discarded
};

// Lower-case name ("ok", "wrong_pgn", ...); never null.
const char* to_string(CodecStatus status);

}  // namespace usv::can
