#pragma once
// The estimator's test bench: the article's case 1 leader (x_d = 0.8 t, y_d = 0.4 x_d + 4, start
// at (3, 10) at rest) driven by the PID tracker on the TRUE state, the truth integrated with
// rk4_step at 5 ms under the article's disturbance plus a white force noise, gyro biases doing a
// random walk, and the standard sensor set sampled from the truth with its noise and latency.
// The filter under test is stepped at 10 ms; d_hat is either
//  - matched: the article's disturbance minus a surge and sway error e drawn as the filter's
//    process noise model says (Gauss-Markov, a random walk while the filter dead-reckons), so that
//    d - d_hat is e plus the white force noise, exactly what the filter assumes; or
//  - the disturbance observer running on the filter's output velocities, as on the vessel
//    (holding while the filter dead-reckons).
// No heap after construction (the truth history is reserved), so the allocation test can use it.
#include <array>
#include <cstdint>
#include <functional>
#include <random>
#include <vector>

#include "estimation/time_ordered_buffer.hpp"
#include "estimation/vessel_ekf.hpp"
#include "formation/desired_state.hpp"
#include "formation/input_limits.hpp"
#include "formation/leader_path.hpp"
#include "model/vessel_params.hpp"
#include "observer/disturbance_observer.hpp"
#include "pid/pid_tracker.hpp"

namespace usv::est::test {

inline constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

/// The article's disturbance (paper.md section 6).
Disturbance article_disturbance(double t_s);

/// One sensor stream: its kind(s), rate, phase, latency and noise.
struct SensorStream {
  double rate_hz = 10.0;
  double phase_s = 0.0;    ///< first sample time (on the 5 ms truth grid)
  double latency_s = 0.0;  ///< receive time - measurement time (the caller knows it exactly)
  double sigma = 0.0;      ///< 1-sigma of the white noise of each value (unit of the value)
  bool enabled = true;
};

/// The sensors of the test vessel at RTK-like accuracies (docs/estimation.md, "Tests").
struct SensorSet {
  SensorStream gnss_position{10.0, 0.0, 0.06, 0.015};           // x, y (m); 129025
  SensorStream gnss_velocity{10.0, 0.0, 0.10, 0.05};            // SOG, COG from the noisy velocity (m/s per axis); 129026
  SensorStream heading{10.0, 0.025, 0.05, 0.3 * kDegToRad};     // 127250, dual-antenna compass (rad)
  SensorStream attitude_roll{20.0, 0.01, 0.01, 0.2 * kDegToRad};  // 127257 (rad)
  SensorStream attitude_yaw{20.0, 0.01, 0.01, 1.0 * kDegToRad};   // 127257, AHRS yaw (rad)
  SensorStream rate_of_turn{20.0, 0.015, 0.01, 0.0};            // sigma from the gyro density below
  SensorStream roll_rate{20.0, 0.015, 0.01, 0.0};
  SensorStream speed_log{10.0, 0.035, 0.02, 0.05, false};        // 130578 u, v (m/s), off by default
  /// Gyro white noise density (rad/s/sqrt(Hz)): 0.015 deg/s/sqrt(Hz); a sample at f Hz has
  /// sigma = density sqrt(f).
  double gyro_density_radps_rthz = 0.015 * kDegToRad;
  /// Noise floor of the COG value besides the velocity noise (rad).
  double cog_floor_rad = 0.001;
};

struct RunConfig {
  std::uint64_t seed = 1;
  double duration_s = 100.0;
  /// The white noise of the truth: force PSDs and bias random walks, and the model of d_hat's
  /// error e in the matched mode (defaults: the filter's).
  ProcessNoise truth_noise{};
  /// 1-sigma of the initial gyro biases (rad/s), drawn per run (default: the filter's P0).
  double initial_bias_sigma_radps = 0.01;
  /// true: d_hat from the disturbance observer on the filter's output; false: the article's d.
  bool observer_d_hat = false;
  SensorSet sensors{};
  /// The GNSS position error's slow part, added to every fix: a first-order Gauss-Markov process
  /// per axis of this stationary sigma (m; 0: none) and correlation time (s), started stationary.
  double gnss_wander_sigma_m = 0.0;
  double gnss_wander_time_s = 60.0;
  /// GNSS (position, SOG, COG) silent for measurement times in [start, end).
  double gnss_outage_start_s = 1e300;
  double gnss_outage_end_s = -1e300;
};

/// The truth, the sensors and the filter's inputs; the filter is the caller's.
class CaseOneRun {
 public:
  CaseOneRun(const RunConfig& config, const VesselParams& params = VesselParams{});

  /// Called on every measurement before it is pushed; return false to drop it. May change it.
  std::function<bool(Measurement&)> tamper;

  /// Advances 10 ms: the truth, the sensors, the pushes, filter.step(). False at the end of the run.
  bool advance(VesselEkf& filter);

  double time_s() const { return now_s_; }
  static constexpr double kFilterStepS = 0.01;
  static constexpr double kTruthStepS = 0.0025;
  /// The true [chi; b_p; b_r; e_u; e_v; w_x; w_y] at time t_s (a multiple of the truth step,
  /// within the run so far); e is d - d_hat without the white part (zero in the observer mode),
  /// w the GNSS wander.
  EkfVector truth_at(double t_s) const;
  /// The last step's push results.
  int pushes_refused() const { return pushes_refused_; }
  /// d_hat handed to the filter in the last step.
  const Disturbance& last_d_hat() const { return d_hat_; }
  /// tau applied during the last step.
  const Input& last_tau() const { return tau_; }

 private:
  struct Pending {
    double time_s = 0.0;  ///< receive time (the buffer's order)
    Measurement m;
  };
  void sample_sensors(double t_s);
  void queue(MeasurementKind kind, double t_s, double value, double sigma, const SensorStream& stream,
             double variance);
  bool due(const SensorStream& stream, double t_s) const;

  RunConfig config_;
  VesselParams params_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  LeaderPath path_;
  DesiredStateGenerator generator_;
  PidTracker pid_;
  InputLimits limits_{};
  DisturbanceObserver observer_;
  State chi_ = State::Zero();
  Eigen::Vector2d bias_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d force_error_ = Eigen::Vector2d::Zero();  ///< e_u, e_v (N), matched mode
  Eigen::Vector2d wander_m_ = Eigen::Vector2d::Zero();     ///< w_x, w_y (m)
  EkfVector truth_now() const;
  bool filter_dead_reckoning_ = false;  ///< VesselEkf::process_noise_held(): the truth's e and moments follow it
  Input tau_ = Input::Zero();
  Input tau_previous_ = Input::Zero();
  Disturbance d_hat_ = Disturbance::Zero();
  double now_s_ = 0.0;
  long step_ = 0;
  bool observer_started_ = false;
  bool was_dead_reckoning_ = false;
  int pushes_refused_ = 0;
  std::vector<EkfVector> history_;  ///< truth at every 5 ms, reserved
  TimeOrderedBuffer<Pending, 256> pending_;
};

/// Normal quantile (Acklam's rational approximation, relative error below 1.2e-9).
double normal_quantile(double p);
/// Chi-square quantile with k degrees of freedom (Wilson-Hilferty).
double chi_square_quantile(double p, double k);

/// Normalized estimation error squared of the horizon estimate against the truth over the 10
/// estimated states (the consider states are not estimated), psi wrapped.
double nees(const EkfVector& estimate, const EkfMatrix& covariance, const EkfVector& truth);

}  // namespace usv::est::test
