#include "estimation/vessel_ekf.hpp"

#include <algorithm>
#include <cmath>

#include "common/angles.hpp"
#include "model/vessel_model.hpp"
#include "estimation/measurement_model.hpp"
#include "estimation/process_model.hpp"
#include "estimation/scalar_update.hpp"

namespace usv::est {

namespace {

/// Times closer than this are the same instant (s): a measurement at the horizon is fused there.
constexpr double kTimeEpsilonS = 1e-9;

constexpr std::size_t at(MeasurementKind kind) { return static_cast<std::size_t>(kind_index(kind)); }

bool positive_finite(double x) { return std::isfinite(x) && x > 0.0; }
bool non_negative_finite(double x) { return std::isfinite(x) && x >= 0.0; }

/// Substeps of at most max_substep_s covering duration_s (>= 1).
int substeps_for(double duration_s, double max_substep_s) {
  const double n = std::ceil(duration_s / max_substep_s - 1e-9);
  return n < 1.0 ? 1 : static_cast<int>(n);
}

/// The state a kind measures directly (or the bias it resets), -1 for SOG and COG.
int measured_state(MeasurementKind kind) {
  switch (kind) {
    case MeasurementKind::kPositionNorth:
      return kX;
    case MeasurementKind::kPositionEast:
      return kY;
    case MeasurementKind::kHeading:
    case MeasurementKind::kAttitudeYaw:
      return kPsi;
    case MeasurementKind::kAttitudeRoll:
      return kPhi;
    case MeasurementKind::kRateOfTurn:
      return kBiasR;
    case MeasurementKind::kRollRate:
      return kBiasP;
    case MeasurementKind::kSpeedThroughWater:
    case MeasurementKind::kLogSurge:
      return kU;
    case MeasurementKind::kLogSway:
      return kV;
    case MeasurementKind::kSpeedOverGround:
    case MeasurementKind::kCourseOverGround:
      return -1;
  }
  return -1;
}

}  // namespace

VesselEkf::VesselEkf(const VesselParams& params, const EkfSettings& settings)
    : settings_(settings), model_(make_process_model(params, settings.process_noise)) {}

bool VesselEkf::settings_valid(const EkfSettings& s) {
  const ProcessNoise& q = s.process_noise;
  const InitialSigmas& i = s.initial;
  bool ok = positive_finite(s.fusion_delay_s) && non_negative_finite(s.max_future_s) && positive_finite(s.max_step_s) &&
            positive_finite(s.max_substep_s) && s.max_step_s / s.max_substep_s <= 1000.0 &&
            non_negative_finite(s.cog_min_speed_mps) && non_negative_finite(s.cog_velocity_sigma_mps) &&
            non_negative_finite(s.sog_min_speed_mps) && positive_finite(s.position_sigma_limit_m) &&
            non_negative_finite(s.dead_reckoning_after_s) && non_negative_finite(s.held_noise_after_s);
  ok = ok && non_negative_finite(q.surge_force_psd_n2s) && non_negative_finite(q.sway_force_psd_n2s) &&
       non_negative_finite(q.roll_moment_psd_n2m2s) && non_negative_finite(q.yaw_moment_psd_n2m2s) &&
       non_negative_finite(q.roll_moment_held_psd_n2m2s) && non_negative_finite(q.yaw_moment_held_psd_n2m2s) &&
       non_negative_finite(q.roll_gyro_bias_psd_rad2ps3) && non_negative_finite(q.yaw_gyro_bias_psd_rad2ps3) &&
       non_negative_finite(q.position_psd_m2ps) && non_negative_finite(q.surge_error_sigma_n) &&
       non_negative_finite(q.sway_error_sigma_n) && positive_finite(q.force_error_time_s) &&
       non_negative_finite(q.surge_held_drift_psd_n2ps) && non_negative_finite(q.sway_held_drift_psd_n2ps) &&
       non_negative_finite(q.gnss_wander_sigma_m) && positive_finite(q.gnss_wander_time_s);
  ok = ok && positive_finite(i.position_m) && positive_finite(i.roll_rad) && positive_finite(i.heading_rad) &&
       positive_finite(i.surge_mps) && positive_finite(i.sway_mps) && positive_finite(i.roll_rate_radps) &&
       positive_finite(i.yaw_rate_radps) && positive_finite(i.gyro_bias_radps);
  for (const SensorSettings& k : s.sensors) {
    ok = ok && positive_finite(k.gate_nis) && k.reset_after_rejections >= 0 && positive_finite(k.timeout_s) &&
         (k.reset_after_rejections == 0 || positive_finite(k.reset_variance));
  }
  return ok;
}

StepWork VesselEkf::work_bound(const EkfSettings& settings) {
  const int substeps = substeps_for(settings.max_step_s, settings.max_substep_s);
  StepWork w;
  w.horizon_steps = kStepCapacity + 1;
  w.measurements = kMeasurementCapacity;
  w.covariance_substeps = (kStepCapacity + 1) * substeps + kMeasurementCapacity;
  w.correction_substeps = kStepCapacity * substeps;
  w.output_substeps = kStepCapacity * substeps;
  return w;
}

bool VesselEkf::reset(double time_s) {
  started_ = std::isfinite(time_s) && settings_valid(settings_);
  initialized_ = false;
  outputs_valid_ = false;
  correction_pending_ = false;
  work_ = StepWork{};
  now_s_ = started_ ? time_s : 0.0;
  horizon_s_ = now_s_;
  s_.setZero();
  p_.setZero();
  output_.setZero();
  measurements_.clear();
  steps_.clear();
  first_fixes_ = FirstFixes{};
  last_fused_s_.fill(now_s_);
  aid_resumed_s_ = -1e300;
  for (KindCounters& c : kind_counters_) c.consecutive_rejections = 0;
  return started_;
}

PushStatus VesselEkf::push(const Measurement& m) {
  if (!started_) {
    return PushStatus::kNotStarted;
  }
  if (kind_index(m.kind) < 0 || kind_index(m.kind) >= kMeasurementKindCount) {
    ++filter_counters_.unknown_kind;
    return PushStatus::kInvalid;
  }
  KindCounters& c = kind_counters_[at(m.kind)];
  if (!std::isfinite(m.time_s) || !std::isfinite(m.value) || !positive_finite(m.variance)) {
    ++c.refused_invalid;
    return PushStatus::kInvalid;
  }
  if (m.time_s < horizon_s_ - kTimeEpsilonS) {
    ++c.refused_too_old;
    return PushStatus::kTooOld;
  }
  if (m.time_s > now_s_ + settings_.max_future_s + kTimeEpsilonS) {
    ++c.refused_future;
    return PushStatus::kFromFuture;
  }
  if (!measurements_.insert(m)) {
    ++c.refused_buffer_full;
    return PushStatus::kBufferFull;
  }
  return PushStatus::kAccepted;
}

StepStatus VesselEkf::step(double dt_s, const Input& tau, const Disturbance& d_hat) {
  work_ = StepWork{};
  if (!started_) {
    return StepStatus::kNotStarted;
  }
  if (!(dt_s > 0.0 && dt_s <= settings_.max_step_s)) {
    ++filter_counters_.steps_refused;
    return StepStatus::kBadStep;
  }
  if (!tau.allFinite() || !d_hat.allFinite()) {
    ++filter_counters_.steps_refused;
    return StepStatus::kNotFiniteInput;
  }
  if (steps_.full()) {
    ++filter_counters_.horizon_forced;
    advance_horizon();
  }
  StepRecord record;
  record.time_s = now_s_ + dt_s;
  record.dt_s = dt_s;
  record.tau = tau;
  record.d_hat = d_hat;
  // The output predictor: one model step from the present.
  if (initialized_ && outputs_valid_) {
    const int n = substeps_for(dt_s, settings_.max_substep_s);
    State chi = output_;
    for (int i = 0; i < n; ++i) chi = propagate_mean(model_.params, chi, tau, d_hat, dt_s / n);
    work_.output_substeps += n;
    record.output = chi;
  }
  steps_.insert(record);
  now_s_ = record.time_s;
  const double horizon_target_s = now_s_ - settings_.fusion_delay_s + kTimeEpsilonS;
  while (!steps_.empty() && steps_.front().time_s <= horizon_target_s) {
    advance_horizon();
  }
  carry_correction();
  StepStatus status = StepStatus::kOk;
  if (initialized_ && !estimate_is_sound()) {
    // Nothing of a non-finite estimate can be kept: start again from the next fixes.
    initialized_ = false;
    first_fixes_ = FirstFixes{};
    s_.setZero();
    p_.setZero();
    outputs_valid_ = false;
    correction_pending_ = false;
    ++filter_counters_.divergence_resets;
    status = StepStatus::kDiverged;
  }
  predict_output();
  return status;
}

void VesselEkf::advance_horizon() {
  const StepRecord record = steps_.front();
  steps_.pop_front();
  ++work_.horizon_steps;
  double t_s = horizon_s_;
  while (!measurements_.empty() && measurements_.front().time_s <= record.time_s + kTimeEpsilonS) {
    const Measurement m = measurements_.front();
    measurements_.pop_front();
    ++work_.measurements;
    if (m.time_s > t_s + kTimeEpsilonS) {
      propagate_horizon(record, m.time_s - t_s);
      t_s = m.time_s;
    }
    fuse(m, t_s);
  }
  if (record.time_s > t_s + kTimeEpsilonS) {
    propagate_horizon(record, record.time_s - t_s);
  }
  horizon_s_ = record.time_s;
  correction_pending_ = initialized_ && outputs_valid_;
  if (correction_pending_) {
    // The horizon's correction of the output predictor's state at this time; it supersedes a
    // pending one (which the record's output did not get, so this one contains it).
    pending_correction_ = State(s_.head<kStateDim>()) - record.output;
  }
}

void VesselEkf::carry_correction() {
  if (!correction_pending_) {
    return;
  }
  correction_pending_ = false;
  State delta = pending_correction_;
  if (!initialized_ || !outputs_valid_ || delta == State::Zero()) {
    return;
  }
  // Carried over the later steps by the model linearized at the horizon: delta(k+1) = Phi_k delta(k).
  SparseEntries<kStateDim> a;
  a.assign(vessel_state_jacobian(model_.params, s_.head<kStateDim>()));
  for (int k = 0; k < steps_.size(); ++k) {
    StepRecord& later = steps_[k];
    const int n = substeps_for(later.dt_s, settings_.max_substep_s);
    for (int i = 0; i < n; ++i) propagate_correction(a, later.dt_s / n, delta);
    work_.correction_substeps += n;
    later.output += delta;
  }
}

bool VesselEkf::dead_reckoning_at(double t_s) const {
  return t_s - last_velocity_aid_s(last_fused_s_) > settings_.dead_reckoning_after_s;
}

bool VesselEkf::noise_held_at(double t_s) const {
  return dead_reckoning_at(t_s) || t_s - aid_resumed_s_ < settings_.held_noise_after_s;
}

void VesselEkf::propagate_horizon(const StepRecord& record, double duration_s) {
  if (!initialized_) {
    return;
  }
  const int n = substeps_for(duration_s, settings_.max_substep_s);
  const double h = duration_s / n;
  const bool held = noise_held_at(horizon_s_);
  for (int i = 0; i < n; ++i) propagate(model_, held, record.tau, record.d_hat, h, s_, p_);
  work_.covariance_substeps += n;
}

void VesselEkf::fuse(const Measurement& m, double t_s) {
  KindCounters& c = kind_counters_[at(m.kind)];
  if (!initialized_) {
    first_fixes_.value[at(m.kind)] = m.value;
    first_fixes_.variance[at(m.kind)] = m.variance;
    first_fixes_.seen[at(m.kind)] = true;
    ++c.used_for_initialization;
    initialize_from_fixes(t_s);
    return;
  }
  const ScalarModel model = measurement_model(m.kind, s_);
  double variance = m.variance;
  if (m.kind == MeasurementKind::kSpeedOverGround || m.kind == MeasurementKind::kCourseOverGround) {
    const double speed_mps = ground_speed_mps(s_);
    const double min_speed_mps = m.kind == MeasurementKind::kSpeedOverGround ? settings_.sog_min_speed_mps
                                                                             : settings_.cog_min_speed_mps;
    if (!model.defined || !(speed_mps >= min_speed_mps) || !(speed_mps > 0.0)) {
      ++c.skipped;
      return;
    }
    if (m.kind == MeasurementKind::kCourseOverGround) {
      const double angle_sigma_rad = settings_.cog_velocity_sigma_mps / speed_mps;
      variance += angle_sigma_rad * angle_sigma_rad;
    }
  }
  double innovation = m.value - model.value;
  if (is_angle_kind(m.kind)) {
    innovation = wrap_angle_rad(innovation);
  }
  const SensorSettings& sensor = settings_.sensor(m.kind);
  ScalarUpdateReport report;
  switch (fuse_scalar<kEkfStateDim, kConsiderDim>(s_, p_, model.jacobian, innovation, variance, sensor.gate_nis,
                                                   report)) {
    case ScalarUpdateStatus::kFused:
      note_aid(m.kind, t_s);
      ++c.fused;
      c.nis_sum += report.nis;
      c.consecutive_rejections = 0;
      last_fused_s_[at(m.kind)] = t_s;
      break;
    case ScalarUpdateStatus::kRejectedByGate:
      ++c.rejected_by_gate;
      ++c.consecutive_rejections;
      if (sensor.reset_after_rejections > 0 &&
          c.consecutive_rejections >= static_cast<std::uint32_t>(sensor.reset_after_rejections) &&
          measured_state(m.kind) >= 0) {
        reset_measured_state(m);
        note_aid(m.kind, t_s);
        ++c.resets;
        c.consecutive_rejections = 0;
        last_fused_s_[at(m.kind)] = t_s;
      }
      break;
    case ScalarUpdateStatus::kBadInnovation:
      ++c.bad_innovation;
      break;
  }
}

void VesselEkf::note_aid(MeasurementKind kind, double t_s) {
  if (observes_velocity(kind) && dead_reckoning_at(t_s)) {
    aid_resumed_s_ = t_s;
  }
}

void VesselEkf::reset_measured_state(const Measurement& m) {
  const int i = measured_state(m.kind);
  switch (m.kind) {
    case MeasurementKind::kHeading:
    case MeasurementKind::kAttitudeYaw:
      s_[i] = unwrap_near_rad(m.value, s_[kPsi]);
      break;
    case MeasurementKind::kRateOfTurn:
      s_[i] = m.value - s_[kR] * std::cos(s_[kPhi]);
      break;
    case MeasurementKind::kRollRate:
      s_[i] = m.value - s_[kP];
      break;
    default:
      s_[i] = m.value;
      break;
  }
  // The state starts afresh: no correlation with the others, a large variance.
  forget(i, settings_.sensor(m.kind).reset_variance);
  if (m.kind == MeasurementKind::kPositionNorth || m.kind == MeasurementKind::kPositionEast) {
    // A position that far off was carried there by a wrong velocity (dead reckoning on a stale
    // d_hat): forget u and v too, or SOG and COG stay gated out and the position drifts off again.
    const InitialSigmas& sigma = settings_.initial;
    forget(kU, sigma.surge_mps * sigma.surge_mps);
    forget(kV, sigma.sway_mps * sigma.sway_mps);
  }
}

void VesselEkf::forget(int i, double variance) {
  p_.row(i).setZero();
  p_.col(i).setZero();
  p_(i, i) = variance;
}

bool VesselEkf::initialize_from_fixes(double t_s) {
  const FirstFixes& f = first_fixes_;
  const auto seen = [&f](MeasurementKind k) { return f.seen[at(k)]; };
  const auto value = [&f](MeasurementKind k) { return f.value[at(k)]; };
  const bool heading = seen(MeasurementKind::kHeading) || seen(MeasurementKind::kAttitudeYaw);
  if (!seen(MeasurementKind::kPositionNorth) || !seen(MeasurementKind::kPositionEast) || !heading) {
    return false;
  }
  s_.setZero();
  s_[kX] = value(MeasurementKind::kPositionNorth);
  s_[kY] = value(MeasurementKind::kPositionEast);
  s_[kPsi] = seen(MeasurementKind::kHeading) ? value(MeasurementKind::kHeading) : value(MeasurementKind::kAttitudeYaw);
  if (seen(MeasurementKind::kAttitudeRoll)) s_[kPhi] = value(MeasurementKind::kAttitudeRoll);
  const double cos_roll = std::cos(s_[kPhi]);
  const bool roll_rate = seen(MeasurementKind::kRollRate);
  const bool rate_of_turn = seen(MeasurementKind::kRateOfTurn) && cos_roll > 0.1;
  if (roll_rate) s_[kP] = value(MeasurementKind::kRollRate);
  if (rate_of_turn) s_[kR] = value(MeasurementKind::kRateOfTurn) / cos_roll;
  const double sog = value(MeasurementKind::kSpeedOverGround);
  if (seen(MeasurementKind::kSpeedOverGround) && seen(MeasurementKind::kCourseOverGround) &&
      sog >= settings_.cog_min_speed_mps && cos_roll > 0.1) {
    // The earth velocity seen from the hull: [u, v cos(phi)] = sog [cos(cog - psi), sin(cog - psi)].
    const double beta = value(MeasurementKind::kCourseOverGround) - s_[kPsi];
    s_[kU] = sog * std::cos(beta);
    s_[kV] = sog * std::sin(beta) / cos_roll;
  } else {
    if (seen(MeasurementKind::kLogSurge)) {
      s_[kU] = value(MeasurementKind::kLogSurge);
    } else if (seen(MeasurementKind::kSpeedThroughWater)) {
      s_[kU] = value(MeasurementKind::kSpeedThroughWater);
    }
    if (seen(MeasurementKind::kLogSway)) s_[kV] = value(MeasurementKind::kLogSway);
  }
  const InitialSigmas& i = settings_.initial;
  const ProcessNoise& q = settings_.process_noise;
  EkfVector sigma;
  sigma << i.position_m, i.position_m, i.roll_rad, i.heading_rad, i.surge_mps, i.sway_mps, i.roll_rate_radps,
      i.yaw_rate_radps, i.gyro_bias_radps, i.gyro_bias_radps, q.surge_error_sigma_n, q.sway_error_sigma_n,
      q.gnss_wander_sigma_m, q.gnss_wander_sigma_m;
  p_ = sigma.cwiseAbs2().asDiagonal();
  // A rate taken from its gyro carries the gyro's bias: with p = z_p (b_p = 0) the errors are
  // e_p = -b_p - n and e_b = b_p, so Var(e_p) = sigma_b^2 + R and Cov(e_p, e_b) = -sigma_b^2
  // (likewise r = z_r / cos(phi)). A diagonal P0 would ignore that the two errors cancel in the
  // measurement and stay overconfident in the bias for tens of seconds.
  // Likewise the position taken from a fix carries the fix's wander w: e_x = w + n, e_w = -w.
  const double wander_var = q.gnss_wander_sigma_m * q.gnss_wander_sigma_m;
  p_(kX, kX) += wander_var;
  p_(kY, kY) += wander_var;
  p_(kX, kGnssWanderX) = p_(kGnssWanderX, kX) = -wander_var;
  p_(kY, kGnssWanderY) = p_(kGnssWanderY, kY) = -wander_var;
  const double bias_var = i.gyro_bias_radps * i.gyro_bias_radps;
  if (roll_rate) {
    p_(kP, kP) = bias_var + f.variance[at(MeasurementKind::kRollRate)];
    p_(kP, kBiasP) = p_(kBiasP, kP) = -bias_var;
  }
  if (rate_of_turn) {
    p_(kR, kR) = (bias_var + f.variance[at(MeasurementKind::kRateOfTurn)]) / (cos_roll * cos_roll);
    p_(kR, kBiasR) = p_(kBiasR, kR) = -bias_var / cos_roll;
  }
  last_fused_s_.fill(t_s);
  aid_resumed_s_ = -1e300;
  for (KindCounters& c : kind_counters_) c.consecutive_rejections = 0;
  initialized_ = true;
  outputs_valid_ = false;
  ++filter_counters_.initializations;
  return true;
}

void VesselEkf::predict_output() {
  if (!initialized_) {
    output_.setZero();
    outputs_valid_ = false;
    return;
  }
  if (!outputs_valid_) {
    rerun_output();
  }
  output_ = steps_.empty() ? State(s_.head<kStateDim>()) : steps_[steps_.size() - 1].output;
}

void VesselEkf::rerun_output() {
  State chi = s_.head<kStateDim>();
  for (int k = 0; k < steps_.size(); ++k) {
    StepRecord& record = steps_[k];
    const int n = substeps_for(record.dt_s, settings_.max_substep_s);
    const double h = record.dt_s / n;
    for (int i = 0; i < n; ++i) chi = propagate_mean(model_.params, chi, record.tau, record.d_hat, h);
    work_.output_substeps += n;
    record.output = chi;
  }
  outputs_valid_ = true;
}

bool VesselEkf::estimate_is_sound() const {
  return s_.allFinite() && p_.allFinite() && p_.diagonal().head<kEstimatedDim>().minCoeff() > 0.0 &&
         p_.diagonal().tail<kConsiderDim>().minCoeff() >= 0.0;
}

EstimatorHealthReport VesselEkf::health() const {
  return assess_health(initialized_, p_, last_fused_s_, horizon_s_, settings_);
}

}  // namespace usv::est
