#include <gtest/gtest.h>

#include <cmath>

#include "can/geodetic.hpp"
#include "firmware_configs.hpp"
#include "sensor_inputs.hpp"

namespace usv::fw {
namespace {

using can::FailsafeReason;
constexpr std::int64_t kNsPerMs = 1000000;

FirmwareConfig config() {
  FirmwareConfig c;
  c.origin_latitude_deg = sim::kOriginLatitudeDeg;
  c.origin_longitude_deg = sim::kOriginLongitudeDeg;
  return c;
}

can::PositionRapid position_at(double x_m, double y_m) {
  double lat = 0.0, lon = 0.0;
  can::local_to_geodetic(can::GeoOrigin{sim::kOriginLatitudeDeg, sim::kOriginLongitudeDeg}, x_m, y_m, lat, lon);
  can::PositionRapid p;
  p.latitude_deg = lat;
  p.longitude_deg = lon;
  return p;
}

void feed_all(SensorInputs& s, std::int64_t t_ns, double x_m = 3.0, double yaw_rad = 0.5) {
  s.on_position(position_at(x_m, -2.0), t_ns);
  can::Attitude a;
  a.yaw_rad = yaw_rad;
  a.roll_rad = 0.1;
  s.on_attitude(a, t_ns);
  can::RateOfTurn r;
  r.rate_radps = 0.2 * std::cos(0.1);
  s.on_rate_of_turn(r, t_ns);
  can::SpeedComponents v;
  v.water_longitudinal_mps = 1.2;
  v.water_transverse_mps = -0.1;
  s.on_speed(v, t_ns);
  can::RollRate p;
  p.roll_rate_radps = -0.05;
  s.on_roll_rate(p, t_ns);
}

TEST(SensorInputs, AssemblesTheStateFromFreshSamples) {
  SensorInputs s(config());
  State chi;
  EXPECT_EQ(s.assemble(0, chi), FailsafeReason::kPositionStale);  // nothing received yet
  feed_all(s, 0);
  ASSERT_EQ(s.assemble(100 * kNsPerMs, chi), FailsafeReason::kNone);
  EXPECT_NEAR(chi[kX], 3.0, 1e-6);
  EXPECT_NEAR(chi[kY], -2.0, 1e-6);
  EXPECT_DOUBLE_EQ(chi[kPhi], 0.1);
  EXPECT_DOUBLE_EQ(chi[kPsi], 0.5);
  EXPECT_DOUBLE_EQ(chi[kU], 1.2);
  EXPECT_DOUBLE_EQ(chi[kV], -0.1);
  EXPECT_DOUBLE_EQ(chi[kP], -0.05);
  EXPECT_NEAR(chi[kR], 0.2, 1e-12);  // body yaw rate from the heading rate
}

TEST(SensorInputs, EachStaleSensorIsNamedAfterItsTimeout) {
  const FirmwareConfig c = config();
  SensorInputs s(c);
  feed_all(s, 0);
  State chi;
  EXPECT_EQ(s.assemble(350 * kNsPerMs, chi), FailsafeReason::kNone);
  EXPECT_EQ(s.assemble(351 * kNsPerMs, chi), FailsafeReason::kPositionStale);
  s.on_position(position_at(3.1, -2.0), 340 * kNsPerMs);
  EXPECT_EQ(s.assemble(351 * kNsPerMs, chi), FailsafeReason::kAttitudeStale);
}

TEST(SensorInputs, NotAvailableOutOfRangeAndImplausibleSamplesAreRejected) {
  SensorInputs s(config());
  feed_all(s, 0);
  State chi;
  can::PositionRapid absent;  // a GNSS without a fix sends not-available
  s.on_position(absent, 100 * kNsPerMs);
  EXPECT_EQ(s.assemble(100 * kNsPerMs, chi), FailsafeReason::kSensorNotFinite);
  s.on_position(position_at(3.1, -2.0), 200 * kNsPerMs);
  EXPECT_EQ(s.assemble(200 * kNsPerMs, chi), FailsafeReason::kNone);
  s.on_position(position_at(40.0, -2.0), 300 * kNsPerMs);  // a 37 m jump in 0.1 s
  EXPECT_EQ(s.assemble(300 * kNsPerMs, chi), FailsafeReason::kSensorOutOfRange);
  EXPECT_NEAR(chi[kX], 3.1, 1e-6);  // the state keeps the last accepted fix
  can::SpeedComponents fast;
  fast.water_longitudinal_mps = 12.0;
  fast.water_transverse_mps = 0.0;
  s.on_speed(fast, 300 * kNsPerMs);
  can::Attitude rolled;
  rolled.yaw_rad = 0.5;
  rolled.roll_rad = 1.2;
  s.on_attitude(rolled, 300 * kNsPerMs);
  EXPECT_EQ(s.rejected(), 4u);
}

TEST(SensorInputs, TheHeadingStaysContinuousAcrossPi) {
  SensorInputs s(config());
  feed_all(s, 0, 3.0, 3.1);
  can::Attitude a;
  a.yaw_rad = -3.1;  // crossed +pi: 0.083 rad later
  a.roll_rad = 0.1;
  s.on_attitude(a, 100 * kNsPerMs);
  State chi;
  ASSERT_EQ(s.assemble(100 * kNsPerMs, chi), FailsafeReason::kNone);
  EXPECT_NEAR(chi[kPsi], 2.0 * M_PI - 3.1, 1e-12);
}

}  // namespace
}  // namespace usv::fw
