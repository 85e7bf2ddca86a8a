#include "estimation/measurement_model.hpp"

#include <cmath>

#include "common/angles.hpp"

namespace usv::est {

double ground_speed_mps(const EkfVector& s) {
  const double v_level = s[kV] * std::cos(s[kPhi]);
  return std::hypot(s[kU], v_level);
}

namespace {

ScalarModel direct(const EkfVector& s, int index) {
  ScalarModel m;
  m.value = s[index];
  m.jacobian[index] = 1.0;
  return m;
}

/// A fix is the position plus the receiver's wander (a consider state, whose mean is 0).
ScalarModel gnss_position(const EkfVector& s, int position, int wander) {
  ScalarModel m;
  m.value = s[position] + s[wander];
  m.jacobian[position] = 1.0;
  m.jacobian[wander] = 1.0;
  return m;
}

}  // namespace

ScalarModel measurement_model(MeasurementKind kind, const EkfVector& s) {
  switch (kind) {
    case MeasurementKind::kPositionNorth:
      return gnss_position(s, kX, kGnssWanderX);
    case MeasurementKind::kPositionEast:
      return gnss_position(s, kY, kGnssWanderY);
    case MeasurementKind::kHeading:
    case MeasurementKind::kAttitudeYaw:
      return direct(s, kPsi);
    case MeasurementKind::kAttitudeRoll:
      return direct(s, kPhi);
    case MeasurementKind::kSpeedThroughWater:
    case MeasurementKind::kLogSurge:
      return direct(s, kU);
    case MeasurementKind::kLogSway:
      return direct(s, kV);
    case MeasurementKind::kRateOfTurn: {
      ScalarModel m;
      const double cph = std::cos(s[kPhi]);
      m.value = s[kR] * cph + s[kBiasR];
      m.jacobian[kPhi] = -s[kR] * std::sin(s[kPhi]);
      m.jacobian[kR] = cph;
      m.jacobian[kBiasR] = 1.0;
      return m;
    }
    case MeasurementKind::kRollRate: {
      ScalarModel m;
      m.value = s[kP] + s[kBiasP];
      m.jacobian[kP] = 1.0;
      m.jacobian[kBiasP] = 1.0;
      return m;
    }
    case MeasurementKind::kSpeedOverGround:
    case MeasurementKind::kCourseOverGround: {
      // The earth velocity is [u, v cos(phi)] turned by psi, so its length does not depend on
      // psi and its direction is psi + atan2(v cos(phi), u).
      ScalarModel m;
      const double u = s[kU];
      const double v = s[kV];
      const double cph = std::cos(s[kPhi]);
      const double sph = std::sin(s[kPhi]);
      const double w = v * cph;  // the level sway component
      const double speed_sq = u * u + w * w;
      if (!(speed_sq > 0.0)) {
        m.defined = false;
        return m;
      }
      if (kind == MeasurementKind::kSpeedOverGround) {
        const double speed = std::sqrt(speed_sq);
        m.value = speed;
        m.jacobian[kU] = u / speed;
        m.jacobian[kV] = w * cph / speed;
        m.jacobian[kPhi] = -w * v * sph / speed;
      } else {
        m.value = wrap_angle_rad(s[kPsi] + std::atan2(w, u));
        m.jacobian[kPsi] = 1.0;
        m.jacobian[kU] = -w / speed_sq;
        m.jacobian[kV] = u * cph / speed_sq;
        m.jacobian[kPhi] = -u * v * sph / speed_sq;
      }
      return m;
    }
  }
  ScalarModel unknown;
  unknown.defined = false;
  return unknown;
}

}  // namespace usv::est
