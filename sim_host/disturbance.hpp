#pragma once
#include "model/vessel_model.hpp"
#include "scenario.hpp"

namespace usv::sim {

/// The disturbance of paper.md section 6 (the same on every vessel), times model.scale:
///   d_u = 4 sin(0.5 t) + cos(0.2 t) - sin(0.1 t)        (N)
///   d_v = 3 sin(0.2 t) - sin(0.15 t)                    (N)
///   d_p = sin(0.1 t) - sin(0.05 t)                      (N m)
///   d_r = 2 sin(0.4 t) + sin(0.3 t)                     (N m)
Disturbance paper_disturbance(const DisturbanceModel& model, double t_s);

/// Adapter for the integrator; `model` must outlive the returned source.
DisturbanceSource disturbance_source(const DisturbanceModel& model);

}  // namespace usv::sim
