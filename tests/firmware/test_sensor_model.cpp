// The simulated sensors (firmware/plant/sensor_model.*) and their decoding into the estimator's
// measurements (firmware/src/sensor_measurements.*): sample statistics against the profile's
// numbers, rates, latencies, dropouts, outages, seeding, and the codec round trip.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "common/angles.hpp"
#include "model/vessel_model.hpp"
#include "sensor_measurements.hpp"
#include "sensor_model.hpp"

namespace usv::plant::sensor_model_test {
namespace {

constexpr double kTruthStepS = 0.01;
const can::GeoOrigin kOrigin{60.0, 25.0};

State moving_truth(double t_s) {
  // A steady straight run north-east at 1 m/s with a slow roll, as the model would not need.
  State chi = State::Zero();
  chi[kX] = 5.0 + 0.7071 * t_s;
  chi[kY] = -3.0 + 0.7071 * t_s;
  chi[kPsi] = 0.785398;
  chi[kU] = 1.0;
  chi[kPhi] = 0.02 * std::sin(0.3 * t_s);
  chi[kR] = 0.0;
  return chi;
}

struct Collected {
  std::vector<SensorSample> samples;
  std::vector<State> truth_at_sample;
};

Collected collect(SensorModel& model, double duration_s) {
  Collected c;
  const long steps = std::lround(duration_s / kTruthStepS);
  SensorSample s;
  std::vector<State> history;
  for (long k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) * kTruthStepS;
    history.push_back(moving_truth(t));
    model.observe(t, history.back());
    while (model.pop_received(t, s)) {
      c.samples.push_back(s);
      c.truth_at_sample.push_back(history[static_cast<std::size_t>(std::lround(s.measured_s / kTruthStepS))]);
    }
  }
  return c;
}

struct Stats {
  long n = 0;
  double mean = 0.0;
  double sd = 0.0;
};

template <class F>
Stats stats_of(const Collected& c, SensorMessage message, F error) {
  std::vector<double> e;
  for (std::size_t i = 0; i < c.samples.size(); ++i) {
    if (c.samples[i].message == message) e.push_back(error(c.samples[i], c.truth_at_sample[i]));
  }
  Stats s;
  s.n = static_cast<long>(e.size());
  for (double x : e) s.mean += x / static_cast<double>(e.size());
  for (double x : e) s.sd += (x - s.mean) * (x - s.mean) / static_cast<double>(e.size() - 1);
  s.sd = std::sqrt(s.sd);
  return s;
}

TEST(SensorModel, WhiteNoiseRatesAndLatenciesAreTheProfiles) {
  SensorProfile p;
  p.gnss_wander_sigma_m = 0.0;  // the white part alone
  p.gnss_position.sigma = 0.05;
  p.gyro_bias_walk_psd_rad2ps3 = 0.0;  // a constant bias to compare the mean against
  SensorModel model(p, 3, 0);
  const double duration_s = 400.0;
  const Collected c = collect(model, duration_s);
  const Stats x = stats_of(c, SensorMessage::kPositionRapid, [](const SensorSample& s, const State& t) { return s.a - t[kX]; });
  // 4000 samples: the sample sd is within 5 % of sigma (its relative error is 1.1 %).
  EXPECT_NEAR(x.n, p.gnss_position.rate_hz * duration_s, 2);
  EXPECT_NEAR(x.sd, 0.05, 0.05 * 0.05);
  EXPECT_NEAR(x.mean, 0.0, 4.0 * 0.05 / std::sqrt(static_cast<double>(x.n)));
  const Stats roll =
      stats_of(c, SensorMessage::kAttitude, [](const SensorSample& s, const State& t) { return s.b - t[kPhi]; });
  EXPECT_NEAR(roll.n, p.attitude.rate_hz * duration_s, 2);
  EXPECT_NEAR(roll.sd, p.attitude.sigma, 0.05 * p.attitude.sigma);
  const Stats heading = stats_of(c, SensorMessage::kHeading, [](const SensorSample& s, const State& t) {
    return wrap_angle_rad(s.a - t[kPsi]);
  });
  EXPECT_NEAR(heading.sd, p.heading.sigma, 0.05 * p.heading.sigma);
  // The gyro: white noise of density * sqrt(rate) about the bias the model says it has now.
  const Stats rot = stats_of(c, SensorMessage::kRateOfTurn, [](const SensorSample& s, const State& t) {
    return s.a - t[kR] * std::cos(t[kPhi]);
  });
  const double rot_sigma = p.gyro_density_radps_rthz * std::sqrt(p.rate_of_turn.rate_hz);
  EXPECT_NEAR(rot.sd, rot_sigma, 0.05 * rot_sigma);
  EXPECT_NEAR(rot.mean, model.gyro_bias_radps()[1], 4.0 * rot_sigma / std::sqrt(static_cast<double>(rot.n)));
  // SOG: the norm of a velocity with white noise per axis, about 1 m/s here.
  const Stats sog =
      stats_of(c, SensorMessage::kCogSog, [](const SensorSample& s, const State& t) { return s.b - t[kU]; });
  EXPECT_NEAR(sog.sd, p.gnss_velocity.sigma, 0.05 * p.gnss_velocity.sigma);
  for (const SensorSample& s : c.samples) {
    const double latency = s.message == SensorMessage::kGnssPosition || s.message == SensorMessage::kPositionRapid ||
                                   s.message == SensorMessage::kCogSog
                               ? p.gnss_position.latency_s
                           : s.message == SensorMessage::kHeading ? p.heading.latency_s
                                                                   : p.attitude.latency_s;
    ASSERT_NEAR(s.received_s - s.measured_s, latency, 1e-12);
  }
  EXPECT_EQ(model.queue_overflows(), 0u);
}

TEST(SensorModel, WanderIsCorrelatedWithTheProfilesSigma) {
  SensorProfile p;
  p.gnss_position.sigma = 0.0;
  p.gnss_wander_sigma_m = 1.0;
  p.gnss_wander_time_s = 20.0;
  SensorModel model(p, 5, 1);
  const Collected c = collect(model, 4000.0);
  std::vector<double> e;
  for (std::size_t i = 0; i < c.samples.size(); ++i) {
    if (c.samples[i].message == SensorMessage::kPositionRapid) e.push_back(c.samples[i].a - c.truth_at_sample[i][kX]);
  }
  double var = 0.0;
  for (double x : e) var += x * x / static_cast<double>(e.size());
  // 200 correlation times: the variance within 25 % of sigma^2 (its relative sd is about 10 %).
  EXPECT_NEAR(var, 1.0, 0.25);
  // Lag-one-correlation time (10 samples a second): exp(-0.1 / 20).
  double c1 = 0.0;
  for (std::size_t i = 1; i < e.size(); ++i) c1 += e[i] * e[i - 1] / static_cast<double>(e.size() - 1);
  EXPECT_NEAR(c1 / var, std::exp(-0.1 / 20.0), 0.01);
}

TEST(SensorModel, DropoutsOutagesAndSeeds) {
  SensorProfile p;
  p.heading.dropout_fraction = 0.2;
  SensorModel model(p, 7, 0);
  model.set_gnss_outage(10.0, 15.0);
  const Collected c = collect(model, 100.0);
  long headings = 0;
  for (const SensorSample& s : c.samples) {
    headings += s.message == SensorMessage::kHeading ? 1 : 0;
    const bool gnss = s.message == SensorMessage::kGnssPosition || s.message == SensorMessage::kPositionRapid ||
                      s.message == SensorMessage::kCogSog;
    EXPECT_FALSE(gnss && s.measured_s >= 10.0 && s.measured_s < 15.0) << s.measured_s;
  }
  // 1000 heading samples, 20 % lost: 800 +- 4 binomial sigma (12.6).
  EXPECT_NEAR(static_cast<double>(headings), 800.0, 51.0);
  EXPECT_EQ(model.samples_dropped(), 1000u - static_cast<std::uint32_t>(headings));
  long gnss_in_window = 0;
  for (const SensorSample& s : c.samples) {
    gnss_in_window += s.message == SensorMessage::kPositionRapid && s.measured_s >= 15.0 && s.measured_s < 20.0 ? 1 : 0;
  }
  EXPECT_EQ(gnss_in_window, 50);  // back at the end of the outage

  SensorModel same(p, 7, 0);
  same.set_gnss_outage(10.0, 15.0);
  const Collected again = collect(same, 100.0);
  ASSERT_EQ(again.samples.size(), c.samples.size());
  for (std::size_t i = 0; i < c.samples.size(); ++i) {
    ASSERT_EQ(again.samples[i].a, c.samples[i].a);
    ASSERT_EQ(again.samples[i].measured_s, c.samples[i].measured_s);
  }
  SensorModel other(p, 7, 1);
  const Collected apart = collect(other, 1.0);
  EXPECT_NE(apart.samples.front().a, c.samples.front().a);
}

TEST(SensorModel, FramesDecodeIntoTheMeasurementsAtTheirTimes) {
  SensorProfile p;
  p.speed_log.enabled = true;
  p.water_speed.enabled = true;
  SensorModel model(p, 11, 0);
  fw::SensorDeclarations d;
  d.gnss_latency_s = p.gnss_position.latency_s;
  d.heading_latency_s = p.heading.latency_s;
  d.attitude_latency_s = p.attitude.latency_s;
  d.rate_of_turn_latency_s = p.rate_of_turn.latency_s;
  d.roll_rate_latency_s = p.roll_rate.latency_s;
  d.water_speed_latency_s = p.water_speed.latency_s;
  d.log_latency_s = p.speed_log.latency_s;
  fw::SensorFrameDecoder decoder(d, kOrigin);
  std::array<int, est::kMeasurementKindCount> seen{};
  SensorSample s;
  std::array<hal::CanFrame, kMaxSampleFrames> frames{};
  int failures = 0;
  std::uint8_t sequence = 0;
  for (long k = 0; k <= 300; ++k) {
    const double t = static_cast<double>(k) * kTruthStepS;
    model.observe(t, moving_truth(t));
    while (model.pop_received(t, s)) {
      const int n = sensor_sample_frames(s, kOrigin, 0x10, 1, sequence, frames, failures);
      sequence = static_cast<std::uint8_t>((sequence + 1) & 7);
      ASSERT_GT(n, 0);
      const auto rx_ns = static_cast<std::int64_t>(std::llround(s.received_s * 1e9));
      int got = 0;
      for (int i = 0; i < n; ++i) {
        fw::SensorFrameDecoder::Measurements m{};
        int count = 0;
        const fw::SensorFrameResult r = decoder.decode(frames[static_cast<std::size_t>(i)], rx_ns, s.received_s, m, count);
        // 129025 after the 129029 of the same fix is a duplicate: the fix is fused once.
        if (s.message == SensorMessage::kPositionRapid) {
          ASSERT_EQ(r, fw::SensorFrameResult::kDuplicate);
        } else {
          ASSERT_TRUE(r == fw::SensorFrameResult::kMeasurements || r == fw::SensorFrameResult::kIncomplete);
        }
        for (int j = 0; j < count; ++j) {
          const est::Measurement& mj = m[static_cast<std::size_t>(j)];
          ++seen[static_cast<std::size_t>(est::kind_index(mj.kind))];
          ++got;
          EXPECT_NEAR(mj.time_s, s.measured_s, 1e-9);
          EXPECT_GT(mj.variance, 0.0);
          // The value the sensor reported, within its codec's resolution.
          switch (mj.kind) {
            case est::MeasurementKind::kPositionNorth: EXPECT_NEAR(mj.value, s.a, 1e-6); break;
            case est::MeasurementKind::kPositionEast: EXPECT_NEAR(mj.value, s.b, 1e-6); break;
            case est::MeasurementKind::kHeading: EXPECT_NEAR(wrap_angle_rad(mj.value - s.a), 0.0, 0.5e-4 + 1e-12); break;
            case est::MeasurementKind::kAttitudeYaw: EXPECT_NEAR(mj.value, s.a, 0.5e-4 + 1e-12); break;
            case est::MeasurementKind::kAttitudeRoll: EXPECT_NEAR(mj.value, s.b, 0.5e-4 + 1e-12); break;
            case est::MeasurementKind::kSpeedOverGround: EXPECT_NEAR(mj.value, s.b, 0.005 + 1e-12); break;
            case est::MeasurementKind::kCourseOverGround: EXPECT_NEAR(wrap_angle_rad(mj.value - s.a), 0.0, 0.5e-4 + 1e-12); break;
            case est::MeasurementKind::kRateOfTurn: EXPECT_NEAR(mj.value, s.a, 1.6e-8 + 1e-12); break;
            case est::MeasurementKind::kSpeedThroughWater: EXPECT_NEAR(mj.value, s.a, 0.005 + 1e-12); break;
            case est::MeasurementKind::kLogSurge: EXPECT_NEAR(mj.value, s.a, 0.0005 + 1e-12); break;
            case est::MeasurementKind::kLogSway: EXPECT_NEAR(mj.value, s.b, 0.0005 + 1e-12); break;
            default: break;
          }
        }
      }
      if (s.message != SensorMessage::kPositionRapid) {
        EXPECT_GT(got, 0);
      }
    }
  }
  EXPECT_EQ(failures, 0);
  for (int k = 0; k < est::kMeasurementKindCount; ++k) {
    EXPECT_GT(seen[static_cast<std::size_t>(k)], 0) << est::kind_name(static_cast<est::MeasurementKind>(k));
  }
}

TEST(SensorFrameDecoder, NoFixAndMagneticHeadingsAreNotFused) {
  fw::SensorFrameDecoder decoder(fw::SensorDeclarations{}, kOrigin);
  fw::SensorFrameDecoder::Measurements m{};
  int count = 0;
  std::array<hal::CanFrame, kMaxSampleFrames> frames{};
  int failures = 0;
  SensorSample s;
  s.message = SensorMessage::kGnssPosition;
  s.a = 1.0;
  s.b = 2.0;
  s.method = 0;  // no GNSS
  const int n = sensor_sample_frames(s, kOrigin, 0x10, 0, 0, frames, failures);
  fw::SensorFrameResult r = fw::SensorFrameResult::kIncomplete;
  for (int i = 0; i < n; ++i) r = decoder.decode(frames[static_cast<std::size_t>(i)], 0, 0.0, m, count);
  EXPECT_EQ(r, fw::SensorFrameResult::kNotAvailable);  // no fix
  EXPECT_EQ(count, 0);
  // 129025 of the same fix: a duplicate; of a later one within kFixTypeTimeoutS: no fix either;
  // after it, the declared default.
  s.message = SensorMessage::kPositionRapid;
  ASSERT_EQ(sensor_sample_frames(s, kOrigin, 0x10, 0, 0, frames, failures), 1);
  EXPECT_EQ(decoder.decode(frames[0], 0, 0.001, m, count), fw::SensorFrameResult::kDuplicate);
  EXPECT_EQ(decoder.decode(frames[0], 0, 1.0, m, count), fw::SensorFrameResult::kNotAvailable);
  EXPECT_EQ(count, 0);
  ASSERT_EQ(decoder.decode(frames[0], 0, 1.0 + fw::kFixTypeTimeoutS + 0.1, m, count),
            fw::SensorFrameResult::kMeasurements);
  ASSERT_EQ(count, 2);
  EXPECT_DOUBLE_EQ(m[0].variance, fw::SensorDeclarations{}.position_rapid_sigma_m * fw::SensorDeclarations{}.position_rapid_sigma_m);
  // An RTK fixed 129029: the next 129025 is fused with that fix type's sigma, 129029 itself not again.
  s.message = SensorMessage::kGnssPosition;
  s.method = 4;
  const int n4 = sensor_sample_frames(s, kOrigin, 0x10, 0, 1, frames, failures);
  for (int i = 0; i < n4; ++i) r = decoder.decode(frames[static_cast<std::size_t>(i)], 0, 5.0, m, count);
  EXPECT_EQ(r, fw::SensorFrameResult::kMeasurements);
  EXPECT_DOUBLE_EQ(m[0].variance, 0.012 * 0.012);
  s.message = SensorMessage::kPositionRapid;
  ASSERT_EQ(sensor_sample_frames(s, kOrigin, 0x10, 0, 0, frames, failures), 1);
  ASSERT_EQ(decoder.decode(frames[0], 0, 5.1, m, count), fw::SensorFrameResult::kMeasurements);
  EXPECT_DOUBLE_EQ(m[0].variance, 0.012 * 0.012);
  can::VesselHeading h;
  h.heading_rad = 1.0;
  h.reference = can::kHeadingReferenceMagnetic;
  can::Identifier id;
  id.pgn = can::kPgnVesselHeading;
  ASSERT_EQ(can::encode(h, id, frames[0]), can::CodecStatus::kOk);
  EXPECT_EQ(decoder.decode(frames[0], 0, 0.0, m, count), fw::SensorFrameResult::kNotAvailable);
  EXPECT_EQ(count, 0);
}

}  // namespace
}  // namespace usv::plant::sensor_model_test
