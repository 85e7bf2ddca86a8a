#include "nmpc_method.hpp"

#include <cstdio>

namespace usv::sim {

void NmpcMethod::reset(const Scenario& scenario) {
  short_.reset();
  long_.reset();
  fine_.reset();
  if (options_.variant == NmpcVariant::kArticle) {
    short_.emplace(options_);
    short_->reset(scenario);
  } else if (scenario.period_s < ctl::kFinePeriodS) {
    fine_.emplace(options_);
    fine_->reset(scenario);
  } else {
    long_.emplace(options_);
    long_->reset(scenario);
  }
}

void NmpcMethod::step(double t_s, const std::array<State, kVesselCount>& states,
                      const std::array<Input, kVesselCount>& applied, std::array<VesselCommand, kVesselCount>& out) {
  if (fine_) {
    fine_->step(t_s, states, applied, out);
  } else if (long_) {
    long_->step(t_s, states, applied, out);
  } else {
    short_->step(t_s, states, applied, out);
  }
}

void NmpcMethod::after_substep(const std::array<State, kVesselCount>& states,
                               const std::array<Input, kVesselCount>& applied, double dt_s) {
  if (fine_) {
    fine_->after_substep(states, applied, dt_s);
  } else if (long_) {
    long_->after_substep(states, applied, dt_s);
  } else {
    short_->after_substep(states, applied, dt_s);
  }
}

std::string NmpcMethod::extra_metrics_json(const std::array<std::string, kVesselCount>& names) const {
  char buf[96];
  std::snprintf(buf, sizeof buf, ", \"horizon\": %d, \"control_horizon\": %d", horizon(),
                fine_ ? ctl::kFineControlHorizon : horizon());
  const std::string body = fine_   ? fine_->extra_metrics_json(names)
                           : long_ ? long_->extra_metrics_json(names)
                                   : short_->extra_metrics_json(names);
  return body + buf;
}

const NmpcStats& NmpcMethod::stats(int vessel) const {
  return fine_ ? fine_->stats(vessel) : (long_ ? long_->stats(vessel) : short_->stats(vessel));
}

}  // namespace usv::sim
