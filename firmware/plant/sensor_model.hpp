#pragma once
/// The sensors of one simulated vessel (docs/sensing.md): what its GNSS receiver, compass, AHRS
/// and logs report of the plant's true state, with white noise, a slowly wandering GNSS error,
/// gyro biases doing a random walk, their own rates, phases and latencies, dropouts, GNSS
/// outages and the GNSS fix type. Quantization is not modelled here: the samples are encoded
/// into their NMEA 2000 frames (sensor_sample_frames) and decoded like the real ones.
/// Seeded: the same profile, seed and truth give the same samples. No heap after construction.
#include <array>
#include <cstdint>
#include <random>

#include "can/codec.hpp"
#include "can/geodetic.hpp"
#include "estimation/time_ordered_buffer.hpp"
#include "model/vessel_types.hpp"

namespace usv::plant {

/// One sensor stream: its rate, latency (measurement to frame on the bus), white noise and the
/// fraction of its samples lost.
struct SensorStreamProfile {
  double rate_hz = 10.0;
  double latency_s = 0.0;
  double sigma = 0.0;             ///< 1-sigma white noise of each value, in the value's unit
  double dropout_fraction = 0.0;  ///< probability that a sample is lost, independently, [0, 1)
  bool enabled = true;
};

inline constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

/// A vessel's sensor set and its qualities (docs/sensing.md, "Sensor profiles"). The defaults
/// are the `rtk` profile: multi-band RTK GNSS, dual-antenna compass, MEMS AHRS, no log.
struct SensorProfile {
  /// The position fixes, x and y (m); sigma is the white part per axis. Each fix goes out as
  /// 129029 (1e-16 deg, with the fix type) at gnss_position_data_rate_hz at most, and as 129025
  /// (1e-7 deg: 1.1 cm of latitude) every time, as receivers do (docs/sensing.md).
  SensorStreamProfile gnss_position{10.0, 0.06, 0.006};
  double gnss_position_data_rate_hz = 10.0;
  double gnss_wander_sigma_m = 0.006;  ///< slowly correlated error per axis: stationary sigma (m)
  double gnss_wander_time_s = 60.0;    ///< its correlation time (s)
  std::uint8_t gnss_method = 4;        ///< 129029 method: 4 RTK fixed, 5 RTK float, 2 DGNSS, 1 GNSS fix
  /// 129026 COG and SOG from the receiver's velocity; sigma per velocity axis (m/s).
  SensorStreamProfile gnss_velocity{10.0, 0.06, 0.05};
  SensorStreamProfile heading{10.0, 0.05, 0.3 * kDegToRad};  ///< 127250 (rad)
  SensorStreamProfile attitude{20.0, 0.01, 0.2 * kDegToRad}; ///< 127257; sigma: roll (rad)
  double attitude_yaw_sigma_rad = 1.0 * kDegToRad;           ///< 127257 yaw (rad)
  SensorStreamProfile rate_of_turn{20.0, 0.01, 0.0};         ///< 127251; sigma from the density
  SensorStreamProfile roll_rate{20.0, 0.01, 0.0};            ///< proprietary roll rate
  double gyro_density_radps_rthz = 0.015 * kDegToRad;        ///< white noise density (rad/s/sqrt(Hz))
  double gyro_bias_sigma_radps = 0.2 * kDegToRad;            ///< initial bias per gyro, drawn per run
  double gyro_bias_walk_psd_rad2ps3 = 1e-8;                  ///< bias random walk ((rad/s)^2 / s)
  SensorStreamProfile water_speed{2.0, 0.05, 0.1, 0.0, false};  ///< 128259 paddle wheel, u (m/s)
  SensorStreamProfile speed_log{10.0, 0.02, 0.05, 0.0, false};  ///< 130578 two-axis log, u and v (m/s)
  /// The vessel's estimator: unhealthy when its position 1-sigma exceeds this (m).
  double position_sigma_limit_m = 1.0;
};

/// The messages a sensor sample becomes.
enum class SensorMessage : std::uint8_t {
  kPositionRapid, ///< 129025: a = x (m), b = y (m)
  kGnssPosition,  ///< 129029: a = x (m), b = y (m), method
  kCogSog,        ///< 129026: a = COG (rad), b = SOG (m/s)
  kHeading,       ///< 127250: a = heading (rad)
  kAttitude,      ///< 127257: a = yaw (rad), b = roll (rad)
  kRateOfTurn,    ///< 127251: a = heading rate (rad/s)
  kRollRate,      ///< proprietary: a = roll rate (rad/s)
  kWaterSpeed,    ///< 128259: a = u (m/s)
  kSpeedLog,      ///< 130578: a = u, b = v (m/s)
};

/// One sample as its sensor reports it, before encoding.
struct SensorSample {
  SensorMessage message = SensorMessage::kPositionRapid;
  double measured_s = 0.0;  ///< time the values refer to
  double received_s = 0.0;  ///< time the frame is on the bus: measured_s + the stream's latency
  double a = 0.0;
  double b = 0.0;
  std::uint8_t method = 0;
};

class SensorModel {
 public:
  static constexpr int kQueueCapacity = 128;

  /// vessel: its index, which spreads the streams' phases between vessels and seeds apart.
  SensorModel(const SensorProfile& profile, std::uint64_t seed, int vessel);

  /// GNSS (position, COG and SOG) silent for measurement times in [start_s, end_s).
  void set_gnss_outage(double start_s, double end_s) {
    outage_start_s_ = start_s;
    outage_end_s_ = end_s;
  }

  /// The truth at time t_s (the plant's substep grid, increasing): advances the error processes
  /// and queues the samples of every stream due at or before t_s (taken at t_s). Samples that
  /// find the queue full are counted and lost.
  void observe(double t_s, const State& chi);

  /// The oldest queued sample received at or before now_s; false when there is none.
  bool pop_received(double now_s, SensorSample& out);

  const SensorProfile& profile() const { return profile_; }
  /// The true gyro biases [b_p, b_r] (rad/s) now.
  const Eigen::Vector2d& gyro_bias_radps() const { return bias_radps_; }
  std::uint32_t samples_dropped() const { return dropped_; }
  std::uint32_t queue_overflows() const { return overflows_; }

 private:
  struct Stream {
    const SensorStreamProfile* profile = nullptr;
    double next_s = 0.0;
  };
  enum StreamIndex : int { kPos, kVel, kHdg, kAtt, kRot, kRoll, kWater, kLog, kStreams };

  struct Queued {
    double time_s = 0.0;  ///< received_s: the queue's order
    SensorSample sample;
  };
  bool due(Stream& s, double t_s);
  void queue(SensorMessage message, const Stream& s, double t_s, double a, double b);
  double noise(double sigma) { return sigma * normal_(rng_); }

  SensorProfile profile_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  std::array<Stream, kStreams> streams_{};
  Eigen::Vector2d bias_radps_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d wander_m_ = Eigen::Vector2d::Zero();
  double last_s_ = 0.0;
  double next_position_data_s_ = 0.0;
  bool observed_ = false;
  double outage_start_s_ = 1e300;
  double outage_end_s_ = -1e300;
  est::TimeOrderedBuffer<Queued, kQueueCapacity> queue_;
  std::uint32_t dropped_ = 0;
  std::uint32_t overflows_ = 0;
};

/// The frames of one sample (at most kMaxSampleFrames: 129029 is a 7-frame fast packet); the
/// position is sent in geodetic coordinates about origin. Returns the count, 0 when the codec
/// cannot represent a value (counted in encode_failures).
inline constexpr int kMaxSampleFrames = 8;
int sensor_sample_frames(const SensorSample& sample, const can::GeoOrigin& origin, std::uint8_t source,
                         std::uint8_t sid, std::uint8_t fast_sequence,
                         std::array<hal::CanFrame, kMaxSampleFrames>& out, int& encode_failures);

}  // namespace usv::plant
