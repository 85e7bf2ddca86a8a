#pragma once
/// Each vessel's simulated sensors (plant::SensorModel, docs/sensing.md) put on its bus as real
/// NMEA 2000 frames at the plant substep each sample is received: the one piece lock-step and HIL
/// share, so both publish the same samples, from the same seeds as the offline run, at the same
/// simulation times.
#include <array>
#include <memory>
#include <string>

#include "plant_bus.hpp"
#include "scenario.hpp"
#include "sensing.hpp"

namespace usv::sim {

/// What the publisher did for one vessel.
struct SamplePublisherCounters {
  long samples_published = 0;
  long samples_withheld = 0;  ///< left out by the caller's filter (lock-step's outage faults)
  long frames_sent = 0;       ///< frames the bus took (PlantBus::publish_sample)
};

class SamplePublisher {
 public:
  /// One model per vessel of the scenario (heap here, at start-up only), with the offline run's
  /// seeds (VesselSensing), the outage, and the truth at t = 0.
  void reset(const SensingOptions& options, const Scenario& scenario);

  /// The plants' truth at t_s (every substep, increasing).
  void observe(double t_s, const std::array<State, kMaxVessels>& states);

  /// Every sample of every vessel received by t_s, oldest first, on bus_of(i) (a plant::PlantBus&)
  /// unless withhold(i, sample); then published(i, sample, frames sent).
  template <class BusOf, class Withhold, class Published>
  void publish_received(double t_s, BusOf&& bus_of, Withhold&& withhold, Published&& published) {
    plant::SensorSample sample;
    for (int i = 0; i < vessels_; ++i) {
      plant::SensorModel& model = *models_[static_cast<std::size_t>(i)];
      SamplePublisherCounters& c = counters_[static_cast<std::size_t>(i)];
      while (model.pop_received(t_s, sample)) {
        if (withhold(i, sample)) {
          ++c.samples_withheld;
          continue;
        }
        plant::PlantBus& bus = bus_of(i);
        const int frames = bus.publish_sample(i, sample);
        ++c.samples_published;
        c.frames_sent += frames;
        published(i, sample, frames);
      }
    }
  }

  bool active() const { return vessels_ > 0; }
  int vessels() const { return vessels_; }
  const plant::SensorModel& model(int vessel) const { return *models_[static_cast<std::size_t>(vessel)]; }
  const SamplePublisherCounters& counters(int vessel) const { return counters_[static_cast<std::size_t>(vessel)]; }

  /// Per vessel, as JSON members of metrics.json's "sensing" object (names: the vessels').
  std::string counters_json(const std::array<std::string, kMaxVessels>& names) const;

 private:
  std::array<std::unique_ptr<plant::SensorModel>, kMaxVessels> models_;
  std::array<SamplePublisherCounters, kMaxVessels> counters_{};
  int vessels_ = 0;
};

}  // namespace usv::sim
