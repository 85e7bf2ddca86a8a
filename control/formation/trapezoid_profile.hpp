#pragma once
/// A distance closed from its start to 0 under a speed and an acceleration bound: accelerate,
/// cruise, decelerate (triangular when too short to cruise), starting and ending at rest. The
/// transitions of docs/mpc.md close their gaps with it.
namespace usv {

class TrapezoidProfile {
 public:
  /// From start_m (>= 0) to 0 with |D'| <= speed, |D''| <= accel (both > 0).
  void set(double start_m, double speed, double accel);
  /// D, D', D'' at tau_s after the start: start_m before it, 0 after the end.
  void at(double tau_s, double& d, double& d_rate, double& d_accel) const;
  double duration_s() const { return duration_s_; }

 private:
  double start_m_ = 0.0;
  double speed_ = 0.0;
  double accel_ = 0.0;
  double accel_time_s_ = 0.0;
  double duration_s_ = 0.0;
};

}  // namespace usv
