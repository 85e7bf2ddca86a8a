#pragma once
// Fault rules for the in-memory CAN network: what to do to a delivery (drop, duplicate, corrupt,
// reorder, delay) and to which deliveries (identifier, PGN, time window, destination, predicate).
#include <cstddef>
#include <cstdint>
#include <limits>

#include "hal/can_frame.hpp"

namespace usv::hal {

struct FaultSettings {
  double drop_probability = 0.0;
  double duplicate_probability = 0.0;  // the frame arrives twice in a row
  double corrupt_probability = 0.0;    // one random bit of one data byte flipped
  double reorder_probability = 0.0;    // swapped with the next frame to the same endpoint
  std::int64_t delay_ns = 0;           // delivered no earlier than send time + delay_ns
};

// Plain function pointer + context rather than std::function: nothing to allocate or copy.
using CanFramePredicate = bool (*)(const CanFrame& frame, void* context);

inline constexpr std::uint32_t kAnyPgn = 0xFFFFFFFFU;
inline constexpr std::uint32_t kAllEndpoints = 0xFFFFFFFFU;

// Every condition must hold for the rule to apply; the defaults match every delivery.
struct FaultFilter {
  std::uint32_t id_mask = 0;    // applies when (id & id_mask) == id_value
  std::uint32_t id_value = 0;
  std::uint32_t pgn = kAnyPgn;  // NMEA 2000 PGN of the identifier, or kAnyPgn
  std::int64_t start_ns = std::numeric_limits<std::int64_t>::min();  // [start_ns, end_ns) on the
  std::int64_t end_ns = std::numeric_limits<std::int64_t>::max();    // network clock at send time
  std::uint32_t destination_mask = kAllEndpoints;  // bit i: deliveries to endpoint i
  CanFramePredicate predicate = nullptr;           // optional extra test
  void* predicate_context = nullptr;
};

struct FaultRule {
  FaultSettings settings;
  FaultFilter filter;
};

// Probabilities in [0, 1] (NaN refused), delay_ns >= 0, start_ns < end_ns.
bool fault_rule_valid(const FaultRule& rule);

bool fault_filter_matches(const FaultFilter& filter, const CanFrame& frame,
                          std::size_t destination, std::int64_t send_time_ns);

}  // namespace usv::hal
