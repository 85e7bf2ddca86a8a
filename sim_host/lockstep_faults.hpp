#pragma once
/// Faults the lock-step harness injects (`usv-sim lockstep --fault SPEC`, docs/firmware.md).
#include <optional>
#include <string>

namespace usv::sim {

enum class FaultKind {
  kDrop,            ///< drop PERCENT of all frames
  kCorrupt,         ///< flip one bit in PERCENT of the frames to the vessels
  kDuplicateFast,   ///< duplicate PERCENT of the fast-packet frames
  kGnssOutage,      ///< no 129025 position
  kAttitudeOutage,  ///< no 127257 attitude
  kLeaderOutage,    ///< the leader's trajectory broadcast does not reach the followers
  kUnknownSource,   ///< sensor frames with wild values from an address nobody listens to
  kNan,             ///< position and attitude sent as not-available (what a sensor sends for NaN)
  kLinkForge,       ///< someone in radio range sends forged datagrams (wrong key, spoofed leader, ...)
  kLinkReplay,      ///< someone in radio range records the leader's datagrams and sends them again later
  kLinkBlackout,    ///< the whole fleet link is silent
};

struct LockstepFault {
  FaultKind kind = FaultKind::kDrop;
  double percent = 0.0;     ///< drop, corrupt, duplicate-fast
  double start_s = 0.0;
  double duration_s = 1e9;  ///< the whole run unless given
  int vessel = -1;          ///< sensor faults: one vessel, or -1 for all
  double end_s() const { return start_s + duration_s; }
};

/// Parses one SPEC:
///   drop:PCT[:START:DUR]  corrupt:PCT[:START:DUR]  duplicate-fast:PCT[:START:DUR]
///   gnss-outage:START:DUR[:VESSEL]  attitude-outage:START:DUR[:VESSEL]  nan:START:DUR[:VESSEL]
///   leader-outage:START:DUR  unknown-source:START:DUR
///   link-forge:START:DUR  link-replay:START:DUR  link-blackout:START:DUR
std::optional<LockstepFault> parse_fault(const std::string& spec, std::string& error);

const char* to_string(FaultKind kind);

}  // namespace usv::sim
