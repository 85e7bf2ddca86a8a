#include "separate_buses.hpp"

#include <algorithm>

#include "hal/sim_random.hpp"

namespace usv::plant {

namespace {
constexpr std::int64_t kSecondNs = 1'000'000'000;
static_assert(kMaxSeparateVessels + 1 <= static_cast<int>(hal::MemoryLinkNetwork::kMaxEndpoints),
              "every vessel and the air have a link endpoint");
}  // namespace

void simulation_fleet_key(std::uint64_t seed, link::FleetKey& key) {
  hal::sim::SplitMix64 random(seed ^ 0x6b65792d666c6565ULL);
  std::array<std::uint8_t, link::kKeyBytes> bytes{};
  for (std::size_t k = 0; k < bytes.size(); k += 8) {
    std::uint64_t word = random.next();
    for (std::size_t b = 0; b < 8 && k + b < bytes.size(); ++b, word >>= 8) bytes[k + b] = static_cast<std::uint8_t>(word);
  }
  key.set(bytes.data());
}

SeparateBuses::SeparateBuses(const hal::Clock& truth, const SeparateBusesOptions& options)
    : truth_(truth), vessels_(std::clamp(options.vessels, 1, kMaxSeparateVessels)), air_(options.air) {
  simulation_fleet_key(options.seed, key_);
  link_ = std::make_unique<hal::MemoryLinkNetwork>(truth, static_cast<std::size_t>(vessels_ + (air_ ? 1 : 0)),
                                                   options.seed);
  for (int i = 0; i < vessels_; ++i) {
    const auto k = static_cast<std::size_t>(i);
    clocks_[k] = std::make_unique<VesselClock>(truth, options.clock_offset_ns[k], options.clock_drift_ppm[k]);
    buses_[k] = std::make_unique<hal::MemoryCanNetwork>(*clocks_[k], 2, options.seed + 1000u * (k + 1));
    plants_[k] = std::make_unique<PlantBus>(buses_[k]->endpoint(kPlantEndpoint), options.origin_latitude_deg,
                                            options.origin_longitude_deg);
  }
}

void SeparateBuses::publish_time_if_due() {
  const std::int64_t now = truth_.now_ns();
  if (time_published_ && now < next_time_ns_) return;
  time_published_ = true;
  next_time_ns_ = now + kSecondNs;
  for (int i = 0; i < vessels_; ++i) plants_[static_cast<std::size_t>(i)]->publish_time(i, kGnssEpochNs + now);
}

}  // namespace usv::plant
