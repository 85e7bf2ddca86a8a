#pragma once
/// The onboard estimator: an extended Kalman filter on the 4-DOF vessel model that fuses
/// asynchronous, delayed scalar measurements into the 8 states the MPC uses plus the roll- and
/// yaw-rate gyro biases (docs/estimation.md).
///
/// The split with the disturbance observer: the filter does NOT estimate the current or any
/// force disturbance. The disturbance observer (control/observer/) keeps running, on the
/// velocities this filter estimates, and its estimate d_hat (N, N, N m, N m; in this simulator it
/// contains the current's effect, which acts as a force) is a known input of the filter's process
/// model, like tau; the process noise (EkfSettings::process_noise) covers d_hat's error: white,
/// plus two consider states for its slow surge and sway part, whose uncertainty the filter
/// carries but which it never estimates (ekf_state.hpp). Two estimators of the same force would
/// fight. While the filter dead-reckons (EstimatorHealthReport::dead_reckoning) the observer must
/// hold its estimate (DisturbanceObserver::hold), and the filter's model of d_hat's error
/// switches to a drift away from the held value.
///
/// Delayed fusion (the PX4 EKF2 design): the filter state lives at the fusion horizon, a fixed
/// fusion_delay_s behind the present. Measurements are pushed with their measurement time
/// (receive time minus the sensor's latency) into a time-ordered buffer of fixed capacity; each
/// step() advances the horizon over the elapsed steps, propagating the model to each buffered
/// measurement's exact time and fusing it there, one scalar at a time (no matrix inverse,
/// Joseph-form covariance, a chi-square gate per scalar). An output predictor then carries the
/// horizon's mean to the present over the inputs kept since (the model, no correction needed).
/// Fixed size, no heap after construction, no exceptions, every loop bounded (by the buffer
/// capacities and max_step_s / max_substep_s).
#include <array>
#include <cstdint>

#include "estimation/ekf_settings.hpp"
#include "estimation/ekf_state.hpp"
#include "estimation/estimator_health.hpp"
#include "estimation/measurement.hpp"
#include "estimation/process_model.hpp"
#include "estimation/time_ordered_buffer.hpp"
#include "model/vessel_params.hpp"
#include "model/vessel_types.hpp"

namespace usv::est {

/// Outcome of push(). Pinned values.
enum class PushStatus : std::uint8_t {
  kAccepted = 0,    ///< buffered; fused (or gated) when the horizon reaches its time
  kNotStarted = 1,  ///< reset() has not started the clock
  kInvalid = 2,     ///< unknown kind, non-finite time or value, variance not finite and > 0
  kTooOld = 3,      ///< time before the fusion horizon (latency above fusion_delay_s)
  kFromFuture = 4,  ///< time more than max_future_s after the present
  kBufferFull = 5,  ///< the measurement buffer holds kMeasurementCapacity items
};

/// Outcome of step(). Pinned values.
enum class StepStatus : std::uint8_t {
  kOk = 0,
  kNotStarted = 1,      ///< reset() has not started the clock; nothing done
  kBadStep = 2,         ///< dt_s not in (0, max_step_s]; nothing done
  kNotFiniteInput = 3,  ///< tau or d_hat not finite; nothing done
  kDiverged = 4,        ///< the estimate became non-finite or a variance non-positive: the filter
                        ///< dropped it and initializes again from the next fixes
};

/// Per-kind counters; all but consecutive_rejections only grow.
struct KindCounters {
  std::uint32_t fused = 0;                ///< passed the gate and fused
  std::uint32_t rejected_by_gate = 0;     ///< NIS above the gate: not fused
  std::uint32_t resets = 0;               ///< the measured state reset after a run of rejections
  std::uint32_t skipped = 0;              ///< SOG / COG below their minimum ground speed
  std::uint32_t bad_innovation = 0;       ///< innovation variance not finite or not positive
  std::uint32_t used_for_initialization = 0;  ///< consumed while waiting for the first fixes
  std::uint32_t refused_invalid = 0;      ///< push() kInvalid
  std::uint32_t refused_too_old = 0;      ///< push() kTooOld
  std::uint32_t refused_future = 0;       ///< push() kFromFuture
  std::uint32_t refused_buffer_full = 0;  ///< push() kBufferFull
  std::uint32_t consecutive_rejections = 0;  ///< the current run of gate rejections (not monotonic)
  double nis_sum = 0.0;  ///< sum of the NIS of the fused measurements: mean NIS = nis_sum / fused
};

/// Counters of the filter as a whole; they only grow.
struct FilterCounters {
  std::uint32_t initializations = 0;    ///< estimates started from the first fixes
  std::uint32_t divergence_resets = 0;  ///< step() kDiverged
  std::uint32_t steps_refused = 0;      ///< step() kBadStep or kNotFiniteInput
  std::uint32_t unknown_kind = 0;       ///< push() kInvalid for a kind value outside the enum
  /// The step buffer was full: the oldest step was processed before it was fusion_delay_s old
  /// (the caller steps more often than kStepCapacity per fusion_delay_s).
  std::uint32_t horizon_forced = 0;
};

/// The work of one step() call: what bounds its time (VesselEkf::work_bound()).
struct StepWork {
  int horizon_steps = 0;        ///< kept steps the fusion horizon moved over
  int measurements = 0;         ///< measurements taken from the buffer (fused, gated, skipped or initializing)
  int covariance_substeps = 0;  ///< propagate() calls: 14-state mean and covariance, the costly part
  int correction_substeps = 0;  ///< propagate_correction() calls: the output predictor's correction, 8-vector
  int output_substeps = 0;      ///< propagate_mean() calls of the output predictor, 8 states
};

class VesselEkf {
 public:
  static constexpr int kMeasurementCapacity = 64;  ///< measurements waiting for the horizon
  static constexpr int kStepCapacity = 64;          ///< steps between the horizon and the present

  /// The most work one step() call can do with these settings, S = ceil(max_step_s /
  /// max_substep_s) substeps per step: the horizon moves over at most kStepCapacity + 1 steps
  /// (one forced when the step buffer is full), takes at most kMeasurementCapacity
  /// measurements, propagates the covariance over at most (kStepCapacity + 1) S substeps plus
  /// one per measurement (a measurement splits a substep), carries one correction over at most
  /// kStepCapacity S substeps, and runs the output model over at most kStepCapacity S substeps
  /// (after an initialization; one step's S otherwise).
  static StepWork work_bound(const EkfSettings& settings);

  /// Does not start the clock: call reset() first.
  VesselEkf(const VesselParams& params, const EkfSettings& settings);

  /// True when every setting is usable: positive delays, steps, substeps (max_step_s /
  /// max_substep_s <= 1000), variances, sigmas and limits, non-negative PSDs, gate_nis > 0.
  static bool settings_valid(const EkfSettings& settings);

  /// Starts (or restarts) the clock at time_s with no estimate and empty buffers. The filter
  /// initializes itself at the horizon from the first fixes: it needs north and east position and
  /// a heading (127250 or attitude yaw); roll, rates and SOG / COG (or a log) are used when they
  /// have been seen. Counters are kept. False (and stopped) when time_s is not finite or
  /// settings_valid() is false.
  bool reset(double time_s);

  /// Buffers one measurement for fusion at its time (measurement.time_s). Refusals are counted
  /// per kind (KindCounters::refused_*).
  PushStatus push(const Measurement& measurement);

  /// Advances the present by dt_s, during which tau (N, N m, N m) was applied and d_hat (the
  /// disturbance observer's estimate, N, N, N m, N m) held. Then moves the fusion horizon to the
  /// last step at least fusion_delay_s old, fusing the measurements up to it in time order, and
  /// predicts the output to the present. Bounded: at most kStepCapacity steps, kMeasurementCapacity
  /// fusions, and per step ceil(max_step_s / max_substep_s) substeps plus one per fusion time.
  /// The output predictor advances the present by one model step and adds the horizon's
  /// correction carried to the present by the linearized model (the PX4 EKF2 scheme with the
  /// transition in place of a complementary filter); after (re)initialization it runs the model
  /// from the horizon over every kept step once.
  StepStatus step(double dt_s, const Input& tau, const Disturbance& d_hat);

  bool started() const { return started_; }
  /// True once the first fixes have initialized the estimate.
  bool initialized() const { return initialized_; }
  /// The present (s): the time of state().
  double time_s() const { return now_s_; }
  /// The fusion horizon (s): the time of horizon_state() and horizon_covariance().
  double horizon_time_s() const { return horizon_s_; }
  /// The 8 MPC states at the present (output predictor); zero until initialized. psi is not
  /// wrapped (continuous). Its uncertainty is about the horizon's grown by the delay.
  const State& state() const { return output_; }
  /// [b_p, b_r] (rad/s) at the horizon.
  Eigen::Vector2d gyro_bias_radps() const { return s_.segment<2>(kBiasP); }
  /// The full estimate at the horizon (the consider states e_u, e_v are always 0).
  const EkfVector& horizon_state() const { return s_; }
  /// Its covariance (14 x 14).
  const EkfMatrix& horizon_covariance() const { return p_; }
  /// True while the process model uses the held-observer noise at the horizon: dead reckoning,
  /// and held_noise_after_s after it.
  bool process_noise_held() const { return initialized_ && noise_held_at(horizon_s_); }
  /// The health verdict at the horizon (assess_health()).
  EstimatorHealthReport health() const;

  const KindCounters& counters(MeasurementKind kind) const {
    return kind_counters_[static_cast<std::size_t>(kind_index(kind))];
  }
  const FilterCounters& filter_counters() const { return filter_counters_; }
  /// The work of the last step() call (zero for a refused one).
  const StepWork& last_step_work() const { return work_; }
  const EkfSettings& settings() const { return settings_; }
  /// Measurements waiting for the horizon.
  int buffered_measurements() const { return measurements_.size(); }

 private:
  /// One step of the caller: the interval (time_s - dt_s, time_s] with its held inputs.
  struct StepRecord {
    double time_s = 0.0;  ///< end of the step (the buffer's order)
    double dt_s = 0.0;
    Input tau = Input::Zero();
    Disturbance d_hat = Disturbance::Zero();
    State output = State::Zero();  ///< the output predictor's state at time_s, 8
  };
  /// The latest value of each kind seen before initialization.
  struct FirstFixes {
    std::array<double, kMeasurementKindCount> value{};
    std::array<double, kMeasurementKindCount> variance{};
    std::array<bool, kMeasurementKindCount> seen{};
  };

  /// Moves the horizon over the oldest kept step (fusing what falls in it) and records the
  /// horizon's correction of the output predictor's state there (pending_correction_).
  void advance_horizon();
  /// Carries the pending correction over the kept steps (their output predictor's states), once
  /// per step() call however many steps the horizon moved over: a correction not carried is
  /// contained in the next one (the later outputs all descend from the uncorrected one).
  void carry_correction();
  void propagate_horizon(const StepRecord& record, double duration_s);
  /// True when no position or velocity measurement has been fused for dead_reckoning_after_s
  /// at time t_s: the observer holds d_hat, e drifts.
  bool dead_reckoning_at(double t_s) const;
  /// dead_reckoning_at(t_s), or less than held_noise_after_s since it ended.
  bool noise_held_at(double t_s) const;
  /// The model from the horizon over every kept step: the output predictor's states afresh.
  void rerun_output();
  void fuse(const Measurement& m, double t_s);
  void reset_measured_state(const Measurement& m);
  /// Records the end of a dead reckoning when kind aids velocity and t_s was in one.
  void note_aid(MeasurementKind kind, double t_s);
  /// State i loses its correlations and gets this variance.
  void forget(int i, double variance);
  bool initialize_from_fixes(double t_s);
  void predict_output();
  bool estimate_is_sound() const;

  EkfSettings settings_;
  ProcessModel model_;  ///< the parameters and the process noise intensities
  EkfVector s_ = EkfVector::Zero();  ///< estimate at the horizon, 14
  EkfMatrix p_ = EkfMatrix::Zero();  ///< its covariance, 14 x 14
  State output_ = State::Zero();     ///< the output predictor's state at the present, 8
  double now_s_ = 0.0;
  double horizon_s_ = 0.0;
  bool started_ = false;
  bool initialized_ = false;
  bool outputs_valid_ = false;  ///< the kept steps' output states follow the current horizon
  bool correction_pending_ = false;
  State pending_correction_ = State::Zero();  ///< horizon minus output at the horizon, 8
  StepWork work_;
  TimeOrderedBuffer<Measurement, kMeasurementCapacity> measurements_;
  TimeOrderedBuffer<StepRecord, kStepCapacity> steps_;
  FirstFixes first_fixes_;
  std::array<double, kMeasurementKindCount> last_fused_s_{};  ///< time each kind was last fused
  double aid_resumed_s_ = -1e300;  ///< the last time a dead reckoning ended (s)
  std::array<KindCounters, kMeasurementKindCount> kind_counters_{};
  FilterCounters filter_counters_;
};

}  // namespace usv::est
