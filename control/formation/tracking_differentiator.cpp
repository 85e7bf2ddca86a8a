#include "formation/tracking_differentiator.hpp"

#include "common/angles.hpp"

namespace usv {

TrackingDifferentiator::TrackingDifferentiator(double speed_factor_radps, double step_s)
    : alpha_radps_(speed_factor_radps), step_s_(step_s) {}

void TrackingDifferentiator::reset(double heading_rad, double rate_radps) {
  heading_rad_ = heading_rad;
  rate_radps_ = rate_radps;
}

TrackingDifferentiator::Output TrackingDifferentiator::output(double input_heading_rad) const {
  const double alpha = alpha_radps_;
  Output out;
  out.heading_rad = heading_rad_;
  out.rate_radps = rate_radps_;
  out.accel_radps2 = -alpha * alpha * wrap_angle_rad(heading_rad_ - input_heading_rad) - 2.0 * alpha * rate_radps_;
  return out;
}

TrackingDifferentiator::Output TrackingDifferentiator::step(double input_heading_rad) {
  const Output out = output(input_heading_rad);
  heading_rad_ = out.heading_rad + step_s_ * out.rate_radps;
  rate_radps_ = out.rate_radps + step_s_ * out.accel_radps2;
  return out;
}

}  // namespace usv
