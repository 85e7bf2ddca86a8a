#pragma once

namespace usv {

inline constexpr double kPi = 3.14159265358979323846;

/// Wraps an angle to (-pi, pi] (rad). Non-finite input is returned unchanged.
double wrap_angle_rad(double angle_rad);

/// Returns `angle_rad` shifted by a multiple of 2 pi so that it is within pi of `reference_rad`.
double unwrap_near_rad(double angle_rad, double reference_rad);

}  // namespace usv
