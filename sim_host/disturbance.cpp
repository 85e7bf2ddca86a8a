#include "disturbance.hpp"

#include <cmath>

namespace usv::sim {

Disturbance paper_disturbance(const DisturbanceModel& model, double t) {
  Disturbance d;
  d[kDu] = 4.0 * std::sin(0.5 * t) + std::cos(0.2 * t) - std::sin(0.1 * t);
  d[kDv] = 3.0 * std::sin(0.2 * t) - std::sin(0.15 * t);
  d[kDp] = std::sin(0.1 * t) - std::sin(0.05 * t);
  d[kDr] = 2.0 * std::sin(0.4 * t) + std::sin(0.3 * t);
  return model.scale * d;
}

DisturbanceSource disturbance_source(const DisturbanceModel& model) {
  DisturbanceSource source;
  source.context = &model;
  source.evaluate = [](const void* context, double t_s) {
    return paper_disturbance(*static_cast<const DisturbanceModel*>(context), t_s);
  };
  return source;
}

}  // namespace usv::sim
