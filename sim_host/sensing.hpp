#pragma once
/// The simulated sensors of `usv-sim --sensors PROFILE` (docs/sensing.md): the shipped profiles
/// (ideal, rtk, sbas) and profile files, what a vessel declares of its sensors (the decoder's
/// latencies and variances, the estimator's settings), and one vessel's sensors end to end:
/// truth -> plant::SensorModel -> NMEA 2000 frames -> fw::SensorFrameDecoder -> estimator.
#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include "controller/vessel_controller.hpp"
#include "estimation/ekf_settings.hpp"
#include "firmware_configs.hpp"
#include "sensor_measurements.hpp"
#include "sensor_model.hpp"

namespace usv::sim {

/// What --sensors, --sensor-seed and --gnss-outage select.
struct SensingOptions {
  std::string name = "rtk";  ///< the profile's name or file
  plant::SensorProfile profile{};
  std::uint64_t seed = 1;
  double gnss_outage_start_s = 1e300;  ///< every vessel's GNSS silent in [start, end)
  double gnss_outage_end_s = -1e300;
  bool has_outage() const { return gnss_outage_end_s > gnss_outage_start_s; }
};

/// The shipped profiles besides `ideal` (which has no sensor model: the exact state).
std::optional<plant::SensorProfile> shipped_profile(const std::string& name);

/// `ideal` (nullopt in `out`), a shipped profile, or a profile file (docs/sensing.md, "Profile
/// files"); false with the error naming the file, line and key.
bool sensing_profile(const std::string& name_or_path, std::optional<plant::SensorProfile>& out, std::string& error);

/// The vessel's declarations of a profile's sensors: what its configuration would say.
fw::SensorDeclarations declarations_for(const plant::SensorProfile& profile);
/// The estimator's settings for a profile's sensors at control period period_s.
est::EkfSettings ekf_settings_for(const plant::SensorProfile& profile, double period_s);

/// The local frame's geodetic origin of the simulated vessels: the lock-step rig's.
inline constexpr can::GeoOrigin kSimulationOrigin{kOriginLatitudeDeg, kOriginLongitudeDeg};

/// The estimator's counters as JSON members (no braces): the totals over every kind
/// ("fused", "rejected_by_gate", "resets", "refused"), the filter's own, and "by_kind".
std::string estimator_counters_json(const est::VesselEkf& ekf);

/// One vessel's sensors, from the truth to its estimator's measurements.
class VesselSensing {
 public:
  VesselSensing(const SensingOptions& options, int vessel);

  /// The truth at t_s (the plant's substeps, increasing).
  void observe(double t_s, const State& chi) { model_.observe(t_s, chi); }
  /// Every sample received by now_s, encoded and decoded, pushed into the controller's estimator:
  /// collect() then decode_into().
  void deliver(double now_s, ctl::VesselController& controller) {
    collect(now_s);
    decode_into(controller);
  }
  /// The sensors' side: the samples received by now_s encoded into their frames (a frame that
  /// finds the buffer full is lost and counted).
  void collect(double now_s);
  /// The vessel's side: the collected frames decoded and pushed into the controller's estimator.
  void decode_into(ctl::VesselController& controller);
  std::uint32_t frames_lost() const { return frames_lost_; }

  std::uint32_t frames() const { return frames_; }
  std::uint32_t encode_failures() const { return static_cast<std::uint32_t>(encode_failures_); }
  std::uint32_t decode_errors() const { return decode_errors_; }
  std::uint32_t pushes_refused() const { return pushes_refused_; }
  const plant::SensorModel& model() const { return model_; }

 private:
  static constexpr int kFrameCapacity = 512;  ///< two 0.2 s periods of every stream at 50 Hz
  struct PendingFrame {
    hal::CanFrame frame;
    double received_s = 0.0;
  };
  plant::SensorModel model_;
  fw::SensorFrameDecoder decoder_;
  std::array<PendingFrame, kFrameCapacity> frames_pending_{};
  int pending_count_ = 0;
  std::uint32_t frames_lost_ = 0;
  std::uint8_t sid_ = 0;
  std::uint8_t fast_sequence_ = 0;
  std::uint32_t frames_ = 0;
  int encode_failures_ = 0;
  std::uint32_t decode_errors_ = 0;
  std::uint32_t pushes_refused_ = 0;
};

}  // namespace usv::sim
