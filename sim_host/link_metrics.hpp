#pragma once
/// The fleet link's counters in metrics.json (docs/link.md, "Counters"): what every vessel's end
/// accepted and refused, and what the in-memory network lost, for offline and lock-step runs.
#include <array>
#include <string>

#include "fleet_link_client.hpp"
#include "hal/memory_fleet_link.hpp"
#include "scenario.hpp"

namespace usv::sim {

/// The ", \"link\": {...}" tail: per vessel (clients[i], nullptr: the vessel had no link yet) its
/// receiver's and client's counters, and the network's totals.
std::string link_metrics_json(const std::array<const fleet::FleetLinkClient*, kMaxVessels>& clients, int vessels,
                              const std::array<std::string, kMaxVessels>& names,
                              const hal::MemoryLinkNetwork& network, const std::string& spec);

}  // namespace usv::sim
