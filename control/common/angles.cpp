#include "common/angles.hpp"

#include <cmath>

namespace usv {

double wrap_angle_rad(double angle_rad) {
  if (!std::isfinite(angle_rad)) {
    return angle_rad;
  }
  // remainder() maps to [-pi, pi]; move -pi to +pi so the range is (-pi, pi].
  double wrapped = std::remainder(angle_rad, 2.0 * kPi);
  if (wrapped <= -kPi) {
    wrapped += 2.0 * kPi;
  }
  return wrapped;
}

double unwrap_near_rad(double angle_rad, double reference_rad) {
  return reference_rad + wrap_angle_rad(angle_rad - reference_rad);
}

}  // namespace usv
