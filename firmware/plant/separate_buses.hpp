#pragma once
/// Every vessel on its own in-memory CAN bus and the fleet link between them, as at sea
/// (docs/link.md, "Topology"): for the programs that stand in for the vessels (lock-step, the
/// native HIL test, the loop benchmark's rig). Vessel i has its own bus (the plant's end and the
/// vessel's end), its own clock (the truth's clock with an offset and a drift: vessel computers
/// do not agree on the time), its own endpoint of the in-memory link and the fleet's key; its GNSS
/// receiver tells it the true time on its bus (PGN 126992, once a second), which is all the link
/// needs to age datagrams. No frame of one vessel's bus reaches another's: the buses are separate
/// objects. Construction allocates (start-up); nothing after it does.
#include <array>
#include <cstdint>
#include <memory>

#include "hal/clock.hpp"
#include "hal/memory_can_network.hpp"
#include "hal/memory_fleet_link.hpp"
#include "link/fleet_key.hpp"
#include "plant_bus.hpp"

namespace usv::plant {

/// The GNSS time of the simulation's time 0: 2025-06-15T15:06:40Z.
inline constexpr std::int64_t kGnssEpochNs = 1'750'000'000'000'000'000;
inline constexpr int kMaxSeparateVessels = 9;

/// A vessel computer's monotonic clock: the truth's time plus an offset, drifting. It never
/// sleeps (simulations step the vessels, they do not wait for them).
class VesselClock final : public hal::Clock {
 public:
  VesselClock(const hal::Clock& truth, std::int64_t offset_ns, double drift_ppm)
      : truth_(truth), offset_ns_(offset_ns), drift_ppm_(drift_ppm) {}
  std::int64_t now_ns() const override {
    const std::int64_t t = truth_.now_ns();
    return t + offset_ns_ + static_cast<std::int64_t>(static_cast<double>(t) * drift_ppm_ * 1e-6);
  }
  void sleep_until_ns(std::int64_t /*deadline_ns*/) override {}

 private:
  const hal::Clock& truth_;
  std::int64_t offset_ns_;
  double drift_ppm_;
};

/// The fleet key of a simulation, from its seed (offline runs, lock-step, the HIL's plant): never
/// a vessel's, whose key comes from its key file (docs/link.md, "Key file").
void simulation_fleet_key(std::uint64_t seed, link::FleetKey& key);

struct SeparateBusesOptions {
  int vessels = 3;                 ///< 1 .. kMaxSeparateVessels
  std::uint64_t seed = 1;          ///< the key's bytes and the link's random numbers
  double origin_latitude_deg = 0.0;
  double origin_longitude_deg = 0.0;
  std::array<std::int64_t, kMaxSeparateVessels> clock_offset_ns{};  ///< vessel clock minus truth at 0
  std::array<double, kMaxSeparateVessels> clock_drift_ppm{};
  /// One more link endpoint, the air: what anyone in radio range hears and may send (the
  /// lock-step link faults). Whoever enables it drains it every cycle (drain_air), or its
  /// receive queue holds the link's shared payload store.
  bool air = false;
};

class SeparateBuses {
 public:
  static constexpr std::size_t kPlantEndpoint = 0;
  static constexpr std::size_t kVesselEndpoint = 1;

  /// truth: the simulation's clock (outlives this object). vessels is clamped to
  /// [1, kMaxSeparateVessels].
  SeparateBuses(const hal::Clock& truth, const SeparateBusesOptions& options);

  int vessels() const { return vessels_; }
  const hal::Clock& vessel_clock(int i) const { return *clocks_[index(i)]; }
  hal::CanBus& vessel_bus(int i) { return buses_[index(i)]->endpoint(kVesselEndpoint); }
  hal::FleetLink& vessel_link(int i) { return link_->endpoint(index(i)); }
  /// The air's endpoint (SeparateBusesOptions::air), link endpoint vessels(); without it a link
  /// that answers kDown.
  hal::FleetLink& air_link() { return link_->endpoint(air_ ? static_cast<std::size_t>(vessels_) : hal::MemoryLinkNetwork::kMaxEndpoints); }
  bool has_air() const { return air_; }
  const link::FleetKey& key() const { return key_; }
  hal::MemoryCanNetwork& bus_network(int i) { return *buses_[index(i)]; }
  const hal::MemoryCanNetwork& bus_network(int i) const { return *buses_[index(i)]; }
  hal::MemoryLinkNetwork& link_network() { return *link_; }
  const hal::MemoryLinkNetwork& link_network() const { return *link_; }
  /// The plant's end of vessel i's bus; vessel i is registered there as plant index i.
  PlantBus& plant(int i) { return *plants_[index(i)]; }
  const PlantBus& plant(int i) const { return *plants_[index(i)]; }
  /// Registers vessel i's addresses on its bus (and strangers, at other plant indices, on it).
  bool add_vessel(int i, std::uint8_t sensor_address, std::uint8_t controller_address) {
    return plants_[index(i)]->add_vessel(i, sensor_address, controller_address);
  }

  /// Each vessel's GNSS receiver sends the time (126992) once a second: at the first call and
  /// whenever a whole second of truth time has passed since its last one.
  void publish_time_if_due();

 private:
  std::size_t index(int i) const { return static_cast<std::size_t>(i < 0 ? 0 : (i >= vessels_ ? vessels_ - 1 : i)); }

  const hal::Clock& truth_;
  int vessels_ = 1;
  bool air_ = false;
  link::FleetKey key_;
  std::unique_ptr<hal::MemoryLinkNetwork> link_;
  std::array<std::unique_ptr<VesselClock>, kMaxSeparateVessels> clocks_;
  std::array<std::unique_ptr<hal::MemoryCanNetwork>, kMaxSeparateVessels> buses_;
  std::array<std::unique_ptr<PlantBus>, kMaxSeparateVessels> plants_;
  bool time_published_ = false;
  std::int64_t next_time_ns_ = 0;
};

}  // namespace usv::plant
