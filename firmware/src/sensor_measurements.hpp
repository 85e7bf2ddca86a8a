#pragma once
/// The vessel's sensor frames as the estimator's scalar measurements (docs/sensing.md): decoded
/// from their NMEA 2000 messages, stamped with their measurement time (receive time minus the
/// sensor's declared latency) and their declared variance. The one decoding of the firmware's
/// loop and of the offline simulator, so that both fuse the same numbers. No heap, no exceptions.
#include <array>
#include <cstdint>

#include "can/codec.hpp"
#include "can/geodetic.hpp"
#include "can/reassembler.hpp"
#include "estimation/ekf_settings.hpp"
#include "estimation/measurement.hpp"
#include "hal/can_frame.hpp"

namespace usv::fw {

/// What the vessel's configuration says of its sensors: each stream's latency (s) and 1-sigma.
/// A 129029's fix type applies to the 129025 positions received within this time after it (s).
inline constexpr double kFixTypeTimeoutS = 3.0;
/// A 129025 received within this time of a 129029 is the same fix (s): a receiver sends both
/// within a few milliseconds, fixes are at least 50 ms apart.
inline constexpr double kSameFixS = 0.02;

struct SensorDeclarations {
  double gnss_latency_s = 0.06;
  /// 1-sigma of a 129029 position per axis (m), by its method field (0 no fix: not fused).
  std::array<double, 16> position_sigma_by_method_m = {0.0, 2.5, 1.0, 1.0, 0.012, 0.3, 0.0, 0.0,
                                                       0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  /// 129025 without a 129029 (its fix type) in the last kFixTypeTimeoutS.
  double position_rapid_sigma_m = 1.0;
  /// The position error's slow part, per axis (the sigmas above are its white part): stationary
  /// sigma (m) and correlation time (s) of a first-order Gauss-Markov process. 0: white only.
  double gnss_wander_sigma_m = 0.0;
  double gnss_wander_time_s = 60.0;
  double velocity_sigma_mps = 0.05;       ///< 129026: SOG, and COG's velocity term (EkfSettings)
  double cog_floor_rad = 0.001;           ///< 129026: COG's variance besides the velocity term
  double heading_latency_s = 0.05;
  double heading_sigma_rad = 0.3 * 3.14159265358979323846 / 180.0;
  double attitude_latency_s = 0.01;
  double roll_sigma_rad = 0.2 * 3.14159265358979323846 / 180.0;
  double attitude_yaw_sigma_rad = 1.0 * 3.14159265358979323846 / 180.0;
  double rate_of_turn_latency_s = 0.01;
  double rate_of_turn_sigma_radps = 0.001;
  double roll_rate_latency_s = 0.01;
  double roll_rate_sigma_radps = 0.001;
  double water_speed_latency_s = 0.05;
  double water_speed_sigma_mps = 0.1;
  double log_latency_s = 0.02;
  double log_sigma_mps = 0.05;
  // What the estimator needs besides (fw::ekf_settings).
  double gnss_rate_hz = 10.0;                  ///< dead reckoning after five periods without a fix
  double gyro_bias_sigma_radps = 0.0035;       ///< initial 1-sigma of each gyro's bias
  double gyro_bias_walk_psd_rad2ps3 = 1e-8;    ///< its random walk
  /// Health: failsafe above this position 1-sigma (m). 1 m: two vessels at the separation rows'
  /// 2.5 m, each 1 sigma off towards the other, still keep their 0.5 m half-beams apart.
  double position_sigma_limit_m = 1.0;
  bool heading_sensor = true;                  ///< 127250 present (else 127257's yaw is required)
  bool attitude_sensor = true;                 ///< 127257
  bool rate_of_turn_sensor = true;             ///< 127251
  bool roll_rate_sensor = true;                ///< the proprietary roll rate
};

/// The estimator's settings for these sensors at control period period_s: the fusion horizon
/// behind the slowest latency, steps up to two periods, COG's velocity noise, the health limit,
/// the gyro bias model, and which kinds are required (docs/estimation.md).
est::EkfSettings ekf_settings(const SensorDeclarations& declarations, double period_s);

/// What a frame was.
enum class SensorFrameResult : std::uint8_t {
  kMeasurements = 0,  ///< 1 or 2 measurements
  kIncomplete = 1,    ///< a fast-packet frame of a message not yet complete
  kDecodeError = 2,   ///< the codec or the reassembler refused it
  kNotAvailable = 3,  ///< the message says it has no valid value (or no GNSS fix)
  kNotSensor = 4,     ///< not a sensor PGN this decoder knows
  kDuplicate = 5,     ///< a 129025 of the fix a 129029 has just given: not fused twice
};

class SensorFrameDecoder {
 public:
  using Measurements = std::array<est::Measurement, 2>;

  SensorFrameDecoder(const SensorDeclarations& declarations, const can::GeoOrigin& origin)
      : declarations_(declarations), origin_(origin) {}

  /// One frame received at rx_ns (the reassembler's clock), rx_s on the estimator's clock: the
  /// measurements it completes go to out[0 .. count).
  SensorFrameResult decode(const hal::CanFrame& frame, std::int64_t rx_ns, double rx_s, Measurements& out, int& count);

  /// A complete message's payload (pgn already known).
  SensorFrameResult decode_message(std::uint32_t pgn, const std::uint8_t* payload, std::size_t length, double rx_s,
                                   Measurements& out, int& count);

  const SensorDeclarations& declarations() const { return declarations_; }
  const can::FastPacketReassembler& reassembler() const { return reassembler_; }

 private:
  SensorDeclarations declarations_;
  can::GeoOrigin origin_;
  can::FastPacketReassembler reassembler_;
  /// 129029's latest fix type and when it was received (rx_s).
  std::uint8_t method_ = 0;
  double method_rx_s_ = -1e300;
};

}  // namespace usv::fw
