#pragma once
/// The measurement functions h(s) of every scalar kind and their Jacobians dh/ds.
#include "estimation/ekf_state.hpp"
#include "estimation/measurement.hpp"

namespace usv::est {

/// h(s) and dh/ds of one scalar measurement at the state s.
struct ScalarModel {
  double value = 0.0;                 ///< h(s), in the kind's unit
  EkfRow jacobian = EkfRow::Zero();   ///< dh/ds, 1 x 14
  /// False where h is not differentiable: SOG and COG at zero ground speed (value and
  /// jacobian are then zero and the measurement must not be fused).
  bool defined = true;
};

/// Ground speed |[x', y']| = sqrt(u^2 + v^2 cos^2 phi) (m/s) of the state s.
double ground_speed_mps(const EkfVector& s);

/// The model of a measurement of `kind` (docs/estimation.md, "Measurement models"):
///   position north / east   x + w_x, y + w_y        (w: the GNSS wander, a consider state)
///   heading, attitude yaw   psi                      (compare wrapped)
///   attitude roll           phi
///   rate of turn            r cos(phi) + b_r         (the heading rate plus the yaw gyro bias)
///   roll rate               p + b_p
///   speed over ground       sqrt(u^2 + v^2 cos^2 phi)
///   course over ground      atan2(y', x') = psi + atan2(v cos(phi), u), in (-pi, pi]  (compare wrapped)
///   speed through water, log surge   u;   log sway   v
/// An unknown kind value gives defined = false.
ScalarModel measurement_model(MeasurementKind kind, const EkfVector& s);

}  // namespace usv::est
