#pragma once
/// The separation rows' view of the fleet (docs/separation.md, "Wiring"): every other vessel's
/// latest state beacon as an mpc::NeighbourPrediction, aged by the GNSS time since its sender sent
/// it. Shared by the firmware loop and the simulator's runs, with or without a link. No heap.
#include <array>
#include <cstdint>

#include "fleet_link_client.hpp"
#include "mpc/separation.hpp"

namespace usv::fleet {

static_assert(link::kBeaconMaxPoints == mpc::kNeighbourMaxPoints, "a neighbour holds a beacon's points");
static_assert(link::kMaxVessels - 1 == mpc::kMaxNeighbours, "every other vessel of a full fleet is a neighbour");

/// One beacon of vessel `id`, sent at sent_gnss_ns, seen at now_gnss_ns. A vessel in failsafe
/// drifts (no plan: its points are not used); one that is not tracking will not yield (leader role).
mpc::NeighbourPrediction neighbour_from_beacon(const link::StateBeacon& beacon, std::uint8_t id, bool leader,
                                               std::int64_t sent_gnss_ns, std::int64_t now_gnss_ns);

/// The neighbours of vessel own_id: every vessel i < vessel_count but own_id whose beacons[i] has
/// arrived, in increasing id (a neighbour keeps its slot, and so its warm start). A neighbour
/// heard from once stays, its region growing with its age (the MPC never drops it).
void neighbours_from_beacons(const std::array<NeighbourBeacon, link::kMaxVessels>& beacons, int vessel_count,
                             std::uint8_t own_id, std::uint8_t leader_id, std::int64_t now_gnss_ns,
                             mpc::NeighbourSet& out);

}  // namespace usv::fleet
