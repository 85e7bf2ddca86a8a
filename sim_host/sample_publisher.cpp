#include "sample_publisher.hpp"

#include <cstdio>

namespace usv::sim {

void SamplePublisher::reset(const SensingOptions& options, const Scenario& scenario) {
  vessels_ = scenario.vessel_count();
  counters_.fill(SamplePublisherCounters{});
  for (int i = 0; i < kMaxVessels; ++i) {
    models_[static_cast<std::size_t>(i)].reset();
    if (i >= vessels_) continue;
    // The same sensors, seeds and truth as the offline run's (VesselSensing).
    auto model = std::make_unique<plant::SensorModel>(options.profile, options.seed, i);
    model->set_gnss_outage(options.gnss_outage_start_s, options.gnss_outage_end_s);
    model->observe(0.0, scenario.initial_states[static_cast<std::size_t>(i)]);
    models_[static_cast<std::size_t>(i)] = std::move(model);
  }
}

void SamplePublisher::observe(double t_s, const std::array<State, kMaxVessels>& states) {
  for (int i = 0; i < vessels_; ++i) models_[static_cast<std::size_t>(i)]->observe(t_s, states[static_cast<std::size_t>(i)]);
}

std::string SamplePublisher::counters_json(const std::array<std::string, kMaxVessels>& names) const {
  std::string json;
  std::array<char, 320> buf{};
  for (int i = 0; i < vessels_; ++i) {
    const SamplePublisherCounters& c = counters_[static_cast<std::size_t>(i)];
    const plant::SensorModel& m = *models_[static_cast<std::size_t>(i)];
    (void)std::snprintf(buf.data(), buf.size(),
                  "%s\"%s\": {\"samples_published\": %ld, \"samples_withheld\": %ld, \"frames_sent\": %ld, "
                  "\"samples_dropped\": %u, \"queue_overflows\": %u}",
                  i == 0 ? "" : ", ", names[static_cast<std::size_t>(i)].c_str(), c.samples_published,
                  c.samples_withheld, c.frames_sent, m.samples_dropped(), m.queue_overflows());
    json += buf.data();
  }
  return json;
}

}  // namespace usv::sim
