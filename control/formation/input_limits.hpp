#pragma once
#include "model/vessel_types.hpp"

namespace usv {

/// Actuator limits of Table 2: absolute bounds and per-control-step increment bounds.
struct InputLimits {
  Input tau_min = Input(0.0, -10.0, -10.0);   ///< N, N m, N m
  Input tau_max = Input(50.0, 10.0, 10.0);    ///< N, N m, N m
  Input dtau_max = Input(10.0, 1.0, 4.0);     ///< per step; the lower increment bound is -dtau_max
};

/// The command closest to tau_cmd that respects both bounds from tau_prev (assumed inside the box):
/// the increment is clipped first, then the absolute value; both clips move toward tau_prev, so
/// the result satisfies both. Non-finite commands are replaced by tau_prev.
Input apply_input_limits(const InputLimits& limits, const Input& tau_cmd, const Input& tau_prev);

/// True when tau is inside the absolute bounds and within dtau_max of tau_prev (tolerance tol).
bool within_input_limits(const InputLimits& limits, const Input& tau, const Input& tau_prev, double tol = 1e-9);

}  // namespace usv
