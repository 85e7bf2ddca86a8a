#pragma once
/// Whether the estimate is good enough to steer by: the verdict the firmware's failsafe reads.
#include <array>
#include <cstdint>

#include "estimation/ekf_settings.hpp"
#include "estimation/ekf_state.hpp"

namespace usv::est {

/// The verdict, in the order it is decided (the first that applies). Pinned values.
enum class EstimatorHealth : std::uint8_t {
  kUninitialized = 0,      ///< no estimate: waiting for the first fixes (also after a divergence reset)
  kHealthy = 1,            ///< usable
  kPositionUncertain = 2,  ///< position 1-sigma above EkfSettings::position_sigma_limit_m
  kSensorStale = 3,        ///< a required kind has not been fused for its SensorSettings::timeout_s
};

/// The verdict and the figures it was made from, at the fusion horizon.
struct EstimatorHealthReport {
  EstimatorHealth status = EstimatorHealth::kUninitialized;
  double position_sigma_m = 0.0;   ///< semi-major axis of the 1-sigma position ellipse (m)
  double heading_sigma_rad = 0.0;  ///< sqrt P(psi, psi)
  double surge_sigma_mps = 0.0;    ///< sqrt P(u, u)
  double sway_sigma_mps = 0.0;     ///< sqrt P(v, v)
  /// Bit kind_index(k) set: kind k is required and has not been fused for its timeout.
  std::uint32_t stale_kinds = 0;
  /// Longest time since a required kind was last fused (s; since initialization if never).
  double oldest_required_age_s = 0.0;
  /// Time since the last fusion of a kind that observes position or velocity (GNSS position,
  /// SOG, COG, speed through water, log) (s; since initialization if never).
  double velocity_aid_age_s = 0.0;
  /// velocity_aid_age_s > EkfSettings::dead_reckoning_after_s: the velocities are the model's
  /// prediction only. The disturbance observer must then hold its estimate
  /// (DisturbanceObserver::hold) instead of updating on them (docs/estimation.md).
  bool dead_reckoning = false;

  /// True when the estimate may be steered by.
  bool usable() const { return status == EstimatorHealth::kHealthy; }
};

/// The latest time a kind that observes_velocity() was fused (s).
double last_velocity_aid_s(const std::array<double, kMeasurementKindCount>& last_fused_s);

/// Semi-major axis of the 1-sigma ellipse of the x-y block of p (m): the square root of the
/// larger eigenvalue, (a + c) / 2 + sqrt(((a - c) / 2)^2 + b^2) for [[a, b], [b, c]].
double position_sigma_m(const EkfMatrix& p);

/// The verdict at time now_s (the horizon) from the covariance and the time each kind was last
/// fused (s; the initialization time for kinds not fused since).
EstimatorHealthReport assess_health(bool initialized, const EkfMatrix& p,
                                    const std::array<double, kMeasurementKindCount>& last_fused_s, double now_s,
                                    const EkfSettings& settings);

}  // namespace usv::est
