#include "estimation_sim.hpp"

#include <Eigen/Cholesky>
#include <cmath>

#include "common/angles.hpp"
#include "estimation/consistency.hpp"
#include "model/vessel_model.hpp"

namespace usv::est::test {

Disturbance article_disturbance(double t) {
  Disturbance d;
  d[kDu] = 4.0 * std::sin(0.5 * t) + std::cos(0.2 * t) - std::sin(0.1 * t);
  d[kDv] = 3.0 * std::sin(0.2 * t) - std::sin(0.15 * t);
  d[kDp] = std::sin(0.1 * t) - std::sin(0.05 * t);
  d[kDr] = 2.0 * std::sin(0.4 * t) + std::sin(0.3 * t);
  return d;
}

namespace {

/// The truth's disturbance over one 5 ms substep: the article's plus a held noise force.
struct NoisyDisturbance {
  Disturbance noise = Disturbance::Zero();
};

Disturbance noisy(const void* context, double t_s) {
  return article_disturbance(t_s) + static_cast<const NoisyDisturbance*>(context)->noise;
}

}  // namespace

CaseOneRun::CaseOneRun(const RunConfig& config, const VesselParams& params)
    : config_(config),
      params_(params),
      rng_(config.seed),
      path_(LeaderPath::line(Eigen::Vector2d(0.0, 4.0), Eigen::Vector2d(0.8, 0.32))),
      generator_(params),
      pid_(params, PidGains{}, InputLimits{}, 0.1),
      observer_(params, ObserverGains{}) {
  chi_ = state_at_rest(3.0, 10.0, 0.0);
  bias_ << config.initial_bias_sigma_radps * normal_(rng_), config.initial_bias_sigma_radps * normal_(rng_);
  if (!config.observer_d_hat) {
    force_error_ << config.truth_noise.surge_error_sigma_n * normal_(rng_),
        config.truth_noise.sway_error_sigma_n * normal_(rng_);
  }
  // Drawn only when there is a wander, so that the runs without one keep their random sequence.
  if (config.gnss_wander_sigma_m > 0.0) {
    wander_m_ << config.gnss_wander_sigma_m * normal_(rng_), config.gnss_wander_sigma_m * normal_(rng_);
  }
  history_.reserve(static_cast<std::size_t>(std::ceil(config.duration_s / kTruthStepS)) + 4);
  history_.push_back(truth_now());
  sample_sensors(0.0);
}

EkfVector CaseOneRun::truth_now() const {
  EkfVector s;
  s << chi_, bias_, force_error_, wander_m_;
  return s;
}

EkfVector CaseOneRun::truth_at(double t_s) const {
  const auto k = static_cast<std::size_t>(std::llround(t_s / kTruthStepS));
  return history_[std::min(k, history_.size() - 1)];
}

bool CaseOneRun::due(const SensorStream& stream, double t_s) const {
  if (!stream.enabled || t_s < stream.phase_s - 1e-9) return false;
  const double k = (t_s - stream.phase_s) * stream.rate_hz;
  return std::abs(k - std::round(k)) < 1e-6;
}

void CaseOneRun::queue(MeasurementKind kind, double t_s, double value, double sigma, const SensorStream& stream,
                       double variance) {
  Pending p;
  p.time_s = t_s + stream.latency_s;
  p.m.kind = kind;
  p.m.time_s = t_s;
  p.m.value = value + sigma * normal_(rng_);
  p.m.variance = variance;
  pending_.insert(p);
}

void CaseOneRun::sample_sensors(double t) {
  const SensorSet& s = config_.sensors;
  const bool gnss = !(t >= config_.gnss_outage_start_s && t < config_.gnss_outage_end_s);
  const auto sq = [](double x) { return x * x; };
  if (gnss && due(s.gnss_position, t)) {
    const double var = sq(s.gnss_position.sigma);
    queue(MeasurementKind::kPositionNorth, t, chi_[kX] + wander_m_[0], s.gnss_position.sigma, s.gnss_position, var);
    queue(MeasurementKind::kPositionEast, t, chi_[kY] + wander_m_[1], s.gnss_position.sigma, s.gnss_position, var);
  }
  if (gnss && due(s.gnss_velocity, t)) {
    // The receiver's velocity with white noise per axis; SOG and COG are computed from it.
    const Eigen::Vector2d v = earth_velocity_mps(chi_) +
                              s.gnss_velocity.sigma * Eigen::Vector2d(normal_(rng_), normal_(rng_));
    queue(MeasurementKind::kSpeedOverGround, t, v.norm(), 0.0, s.gnss_velocity, sq(s.gnss_velocity.sigma));
    queue(MeasurementKind::kCourseOverGround, t, std::atan2(v.y(), v.x()), s.cog_floor_rad, s.gnss_velocity,
          sq(s.cog_floor_rad));
  }
  if (due(s.heading, t)) {
    queue(MeasurementKind::kHeading, t, wrap_angle_rad(chi_[kPsi]), s.heading.sigma, s.heading, sq(s.heading.sigma));
  }
  if (due(s.attitude_roll, t)) {
    queue(MeasurementKind::kAttitudeRoll, t, chi_[kPhi], s.attitude_roll.sigma, s.attitude_roll,
          sq(s.attitude_roll.sigma));
  }
  if (due(s.attitude_yaw, t)) {
    queue(MeasurementKind::kAttitudeYaw, t, wrap_angle_rad(chi_[kPsi]), s.attitude_yaw.sigma, s.attitude_yaw,
          sq(s.attitude_yaw.sigma));
  }
  if (due(s.rate_of_turn, t)) {
    const double sigma = s.gyro_density_radps_rthz * std::sqrt(s.rate_of_turn.rate_hz);
    queue(MeasurementKind::kRateOfTurn, t, chi_[kR] * std::cos(chi_[kPhi]) + bias_[1], sigma, s.rate_of_turn,
          sq(sigma));
  }
  if (due(s.roll_rate, t)) {
    const double sigma = s.gyro_density_radps_rthz * std::sqrt(s.roll_rate.rate_hz);
    queue(MeasurementKind::kRollRate, t, chi_[kP] + bias_[0], sigma, s.roll_rate, sq(sigma));
  }
  if (due(s.speed_log, t)) {
    queue(MeasurementKind::kLogSurge, t, chi_[kU], s.speed_log.sigma, s.speed_log, sq(s.speed_log.sigma));
    queue(MeasurementKind::kLogSway, t, chi_[kV], s.speed_log.sigma, s.speed_log, sq(s.speed_log.sigma));
  }
}

bool CaseOneRun::advance(VesselEkf& filter) {
  if (now_s_ >= config_.duration_s - 1e-9) return false;
  const double t = now_s_;
  if (step_ % 10 == 0) {
    // The PID leader on the true state at 10 Hz (the control does not depend on the filter).
    const PathKinematics kin = evaluate_path(path_, t);
    const DesiredState& desired =
        step_ == 0 ? generator_.reset(kin, Disturbance::Zero(), chi_[kPsi])
                   : generator_.advance(kin, Disturbance::Zero(), 0.1);
    tau_ = pid_.step(chi_, tau_, desired);
  }
  if (config_.observer_d_hat) {
    if (filter.initialized()) {
      // The integration contract (docs/estimation.md): the observer holds its estimate while the
      // filter dead-reckons and on the step it stops (re-anchoring at the corrected velocities).
      const bool dead_reckoning = filter.health().dead_reckoning;
      if (!observer_started_) {
        observer_.reset(filter.state());
        observer_started_ = true;
      } else if (dead_reckoning || was_dead_reckoning_) {
        observer_.hold(filter.state());
      } else {
        observer_.update(filter.state(), tau_previous_, kFilterStepS);
      }
      was_dead_reckoning_ = dead_reckoning;
      d_hat_ = observer_.estimate();
    }
  } else {
    d_hat_ = article_disturbance(t + 0.5 * kFilterStepS);
    d_hat_[kDu] -= force_error_[0];
    d_hat_[kDv] -= force_error_[1];
    filter_dead_reckoning_ = filter.process_noise_held();
  }
  tau_previous_ = tau_;
  const ProcessNoise& q = config_.truth_noise;
  // Matched mode: while the filter's model is the held one (dead reckoning and
  // held_noise_after_s after it), so are the truth's white moments and e.
  const bool held = !config_.observer_d_hat && filter_dead_reckoning_;
  const Disturbance force_sigma(std::sqrt(q.surge_force_psd_n2s / kTruthStepS),
                                std::sqrt(q.sway_force_psd_n2s / kTruthStepS),
                                std::sqrt((held ? q.roll_moment_held_psd_n2m2s : q.roll_moment_psd_n2m2s) / kTruthStepS),
                                std::sqrt((held ? q.yaw_moment_held_psd_n2m2s : q.yaw_moment_psd_n2m2s) / kTruthStepS));
  const int substeps = static_cast<int>(std::lround(kFilterStepS / kTruthStepS));
  for (int sub = 0; sub < substeps; ++sub) {
    const double t0 = t + sub * kTruthStepS;
    NoisyDisturbance nd;
    for (int i = 0; i < kDisturbanceDim; ++i) nd.noise[i] = force_sigma[i] * normal_(rng_);
    DisturbanceSource source;
    source.evaluate = &noisy;
    source.context = &nd;
    chi_ = rk4_step(params_, chi_, tau_, source, t0, kTruthStepS);
    bias_[0] += std::sqrt(q.roll_gyro_bias_psd_rad2ps3 * kTruthStepS) * normal_(rng_);
    bias_[1] += std::sqrt(q.yaw_gyro_bias_psd_rad2ps3 * kTruthStepS) * normal_(rng_);
    if (!config_.observer_d_hat) {
      if (filter_dead_reckoning_) {
        // The observer holds: the disturbance drifts away from the held value.
        force_error_[0] += std::sqrt(q.surge_held_drift_psd_n2ps * kTruthStepS) * normal_(rng_);
        force_error_[1] += std::sqrt(q.sway_held_drift_psd_n2ps * kTruthStepS) * normal_(rng_);
      } else {
        // Gauss-Markov, discretized exactly.
        const double decay = std::exp(-kTruthStepS / q.force_error_time_s);
        const double keep = std::sqrt(1.0 - decay * decay);
        force_error_[0] = decay * force_error_[0] + keep * q.surge_error_sigma_n * normal_(rng_);
        force_error_[1] = decay * force_error_[1] + keep * q.sway_error_sigma_n * normal_(rng_);
      }
    }
    if (config_.gnss_wander_sigma_m > 0.0) {
      // The wander, discretized exactly.
      const double wander_decay = std::exp(-kTruthStepS / config_.gnss_wander_time_s);
      wander_m_ = wander_decay * wander_m_ + std::sqrt(1.0 - wander_decay * wander_decay) *
                                                 config_.gnss_wander_sigma_m *
                                                 Eigen::Vector2d(normal_(rng_), normal_(rng_));
    }
    history_.push_back(truth_now());
    sample_sensors(t0 + kTruthStepS);
  }
  pushes_refused_ = 0;
  while (!pending_.empty() && pending_.front().time_s <= t + kFilterStepS + 1e-9) {
    Measurement m = pending_.front().m;
    pending_.pop_front();
    if (tamper && !tamper(m)) continue;
    if (filter.push(m) != PushStatus::kAccepted) ++pushes_refused_;
  }
  filter.step(kFilterStepS, tau_, d_hat_);
  now_s_ = t + kFilterStepS;
  ++step_;
  return true;
}

double normal_quantile(double p) {
  // Acklam's algorithm: rational approximations in the centre and the two tails.
  static const double a[] = {-3.969683028665376e+01, 2.209460984245205e+02, -2.759285104469687e+02,
                             1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  static const double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                             6.680131188771972e+01,  -1.328068155288572e+01};
  static const double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                             -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  static const double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                             3.754408661907416e+00};
  const double low = 0.02425;
  if (p < low) {
    const double q = std::sqrt(-2.0 * std::log(p));
    return (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
           ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  }
  if (p > 1.0 - low) {
    const double q = std::sqrt(-2.0 * std::log(1.0 - p));
    return -(((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
           ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  }
  const double q = p - 0.5;
  const double r = q * q;
  return (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
         (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
}

double chi_square_quantile(double p, double k) {
  const double z = normal_quantile(p);
  const double h = 2.0 / (9.0 * k);
  const double cube = 1.0 - h + z * std::sqrt(h);
  return k * cube * cube * cube;
}

double nees(const EkfVector& estimate, const EkfMatrix& covariance, const EkfVector& truth) {
  return estimated_states_nees(estimate, covariance, truth.head<kEstimatedDim>());
}

}  // namespace usv::est::test
