#include "formation/input_limits.hpp"

#include <algorithm>
#include <cmath>

namespace usv {

Input apply_input_limits(const InputLimits& limits, const Input& tau_cmd, const Input& tau_prev) {
  Input out;
  for (int i = 0; i < kInputDim; ++i) {
    const double cmd = std::isfinite(tau_cmd[i]) ? tau_cmd[i] : tau_prev[i];
    const double stepped = tau_prev[i] + std::clamp(cmd - tau_prev[i], -limits.dtau_max[i], limits.dtau_max[i]);
    out[i] = std::clamp(stepped, limits.tau_min[i], limits.tau_max[i]);
  }
  return out;
}

bool within_input_limits(const InputLimits& limits, const Input& tau, const Input& tau_prev, double tol) {
  for (int i = 0; i < kInputDim; ++i) {
    if (!std::isfinite(tau[i]) || tau[i] < limits.tau_min[i] - tol || tau[i] > limits.tau_max[i] + tol ||
        std::abs(tau[i] - tau_prev[i]) > limits.dtau_max[i] + tol) {
      return false;
    }
  }
  return true;
}

}  // namespace usv
