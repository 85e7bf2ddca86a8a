// Measurement functions h(s) of every scalar kind: Jacobians against central differences, and the
// values against the sensors' own definitions computed another way (the model's earth velocity
// and heading rate).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "common/angles.hpp"
#include "estimation/measurement_model.hpp"
#include "model/vessel_model.hpp"

namespace usv::est {
namespace {

// The pinned values of the kinds (they index settings and counters and may be logged).
static_assert(kind_index(MeasurementKind::kPositionNorth) == 0 && kind_index(MeasurementKind::kPositionEast) == 1 &&
              kind_index(MeasurementKind::kHeading) == 2 && kind_index(MeasurementKind::kAttitudeRoll) == 3 &&
              kind_index(MeasurementKind::kAttitudeYaw) == 4 && kind_index(MeasurementKind::kRateOfTurn) == 5 &&
              kind_index(MeasurementKind::kRollRate) == 6 && kind_index(MeasurementKind::kSpeedOverGround) == 7 &&
              kind_index(MeasurementKind::kCourseOverGround) == 8 &&
              kind_index(MeasurementKind::kSpeedThroughWater) == 9 && kind_index(MeasurementKind::kLogSurge) == 10 &&
              kind_index(MeasurementKind::kLogSway) == 11 && kMeasurementKindCount == 12);

EkfVector random_ekf_state(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  EkfVector s;
  s << 50 * uni(rng), 50 * uni(rng), 0.4 * uni(rng), 4.0 * uni(rng), 0.1 + 1.5 * std::abs(uni(rng)), 0.5 * uni(rng),
      0.5 * uni(rng), 0.5 * uni(rng), 0.01 * uni(rng), 0.01 * uni(rng), 2.0 * uni(rng), 2.0 * uni(rng), 0.1 * uni(rng),
      0.1 * uni(rng);
  return s;
}

TEST(MeasurementModel, JacobiansMatchCentralDifferences) {
  std::mt19937_64 rng(20);
  for (int trial = 0; trial < 300; ++trial) {
    const EkfVector s = random_ekf_state(rng);
    for (int k = 0; k < kMeasurementKindCount; ++k) {
      const auto kind = static_cast<MeasurementKind>(k);
      const ScalarModel model = measurement_model(kind, s);
      ASSERT_TRUE(model.defined);
      EkfRow numeric;
      for (int j = 0; j < kEkfStateDim; ++j) {
        const double step = 1e-6 * std::max(1.0, std::abs(s[j]));
        EkfVector plus = s;
        EkfVector minus = s;
        plus[j] += step;
        minus[j] -= step;
        double difference = measurement_model(kind, plus).value - measurement_model(kind, minus).value;
        if (is_angle_kind(kind)) difference = wrap_angle_rad(difference);
        numeric[j] = difference / (2.0 * step);
      }
      EXPECT_LT((model.jacobian - numeric).norm(), 1e-7 * std::max(1.0, numeric.norm()))
          << "kind " << k << " trial " << trial << "\nanalytic " << model.jacobian << "\nnumeric  " << numeric;
    }
  }
}

TEST(MeasurementModel, ValuesAreWhatTheSensorsMeasure) {
  // SOG and COG are the length and direction of the model's earth velocity, the rate of turn is
  // the model's heading rate psi' plus the yaw gyro bias: computed here from vessel_model.hpp.
  const VesselParams params;
  std::mt19937_64 rng(21);
  for (int trial = 0; trial < 100; ++trial) {
    const EkfVector s = random_ekf_state(rng);
    const State chi = s.head<kStateDim>();
    const Eigen::Vector2d ground = earth_velocity_mps(chi);
    EXPECT_NEAR(measurement_model(MeasurementKind::kSpeedOverGround, s).value, ground.norm(), 1e-12);
    EXPECT_NEAR(ground_speed_mps(s), ground.norm(), 1e-12);
    EXPECT_NEAR(wrap_angle_rad(measurement_model(MeasurementKind::kCourseOverGround, s).value -
                               std::atan2(ground.y(), ground.x())),
                0.0, 1e-12);
    const State chi_dot = vessel_dynamics(params, chi, Input::Zero(), Disturbance::Zero());
    EXPECT_NEAR(measurement_model(MeasurementKind::kRateOfTurn, s).value, chi_dot[kPsi] + s[kBiasR], 1e-12);
    EXPECT_NEAR(measurement_model(MeasurementKind::kRollRate, s).value, chi_dot[kPhi] + s[kBiasP], 1e-12);
    // A fix is the position plus the receiver's wander (a consider state).
    EXPECT_EQ(measurement_model(MeasurementKind::kPositionNorth, s).value, s[kX] + s[kGnssWanderX]);
    EXPECT_EQ(measurement_model(MeasurementKind::kPositionEast, s).value, s[kY] + s[kGnssWanderY]);
    EXPECT_EQ(measurement_model(MeasurementKind::kHeading, s).value, s[kPsi]);
    EXPECT_EQ(measurement_model(MeasurementKind::kAttitudeYaw, s).value, s[kPsi]);
    EXPECT_EQ(measurement_model(MeasurementKind::kAttitudeRoll, s).value, s[kPhi]);
    EXPECT_EQ(measurement_model(MeasurementKind::kSpeedThroughWater, s).value, s[kU]);
    EXPECT_EQ(measurement_model(MeasurementKind::kLogSurge, s).value, s[kU]);
    EXPECT_EQ(measurement_model(MeasurementKind::kLogSway, s).value, s[kV]);
  }
}

TEST(MeasurementModel, GroundTrackIsUndefinedAtRest) {
  EkfVector s = EkfVector::Zero();
  s[kPsi] = 0.7;
  EXPECT_FALSE(measurement_model(MeasurementKind::kSpeedOverGround, s).defined);
  EXPECT_FALSE(measurement_model(MeasurementKind::kCourseOverGround, s).defined);
  EXPECT_TRUE(measurement_model(MeasurementKind::kHeading, s).defined);
  EXPECT_FALSE(measurement_model(static_cast<MeasurementKind>(200), s).defined);
}

}  // namespace
}  // namespace usv::est
