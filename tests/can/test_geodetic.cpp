// Local tangent plane: against an independent long-double ECEF -> ENU, round trips, distortion bound.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "can/geodetic.hpp"

namespace usv::can {
namespace {

constexpr long double kPi = 3.141592653589793238462643383279502884L;
constexpr long double kA = 6378137.0L, kF = 1.0L / 298.257223563L;

struct Enu {
  long double e, n, u;
};

// Reference: textbook ECEF of both points (height 0), rotated into the origin's ENU frame.
Enu reference_enu(double lat0_deg, double lon0_deg, double lat_deg, double lon_deg) {
  const long double e2 = kF * (2.0L - kF);
  auto ecef = [&](long double lat, long double lon, long double out[3]) {
    const long double n = kA / std::sqrt(1.0L - e2 * std::sin(lat) * std::sin(lat));
    out[0] = n * std::cos(lat) * std::cos(lon);
    out[1] = n * std::cos(lat) * std::sin(lon);
    out[2] = n * (1.0L - e2) * std::sin(lat);
  };
  const long double la0 = static_cast<long double>(lat0_deg) * kPi / 180.0L;
  const long double lo0 = static_cast<long double>(lon0_deg) * kPi / 180.0L;
  long double p0[3], p[3];
  ecef(la0, lo0, p0);
  ecef(static_cast<long double>(lat_deg) * kPi / 180.0L, static_cast<long double>(lon_deg) * kPi / 180.0L, p);
  const long double d[3] = {p[0] - p0[0], p[1] - p0[1], p[2] - p0[2]};
  Enu r;
  r.e = -std::sin(lo0) * d[0] + std::cos(lo0) * d[1];
  r.n = -std::sin(la0) * std::cos(lo0) * d[0] - std::sin(la0) * std::sin(lo0) * d[1] + std::cos(la0) * d[2];
  r.u = std::cos(la0) * std::cos(lo0) * d[0] + std::cos(la0) * std::sin(lo0) * d[1] + std::sin(la0) * d[2];
  return r;
}

TEST(CanGeodetic, MatchesExactEnuAndRoundTripsOverTenKilometres) {
  std::mt19937 rng(20250917);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const GeoOrigin origins[] = {{0.0, 0.0}, {45.0, 7.5}, {60.17, 24.94}, {-33.9, 151.2}, {70.0, -179.95}};
  double worst_enu = 0, worst_round = 0, worst_inverse_deg = 0, worst_distortion = 0;
  for (const GeoOrigin& o : origins) {
    for (int k = 0; k < 400; ++k) {
      // A point of the 10 km square about the origin (radius up to 14.1 km).
      const double north = 10000.0 * unit(rng), east = 10000.0 * unit(rng);
      double lat = 0, lon = 0;
      local_to_geodetic(o, north, east, lat, lon);
      double n2 = 0, e2 = 0;
      geodetic_to_local(o, lat, lon, n2, e2);
      worst_round = std::fmax(worst_round, std::hypot(n2 - north, e2 - east));
      const Enu ref = reference_enu(o.latitude_deg, o.longitude_deg, lat, lon);
      worst_enu = std::fmax(worst_enu, static_cast<double>(std::hypot(ref.n - static_cast<long double>(n2), ref.e - static_cast<long double>(e2))));
      // Plane distance against the straight (chord) distance to the surface point.
      const long double chord = std::sqrt(ref.n * ref.n + ref.e * ref.e + ref.u * ref.u);
      worst_distortion = std::fmax(worst_distortion, static_cast<double>(chord - std::hypot(ref.n, ref.e)));
      // Geodetic -> local -> geodetic.
      double lat3 = 0, lon3 = 0;
      local_to_geodetic(o, n2, e2, lat3, lon3);
      worst_inverse_deg = std::fmax(worst_inverse_deg, std::fmax(std::fabs(lat3 - lat), std::fabs(lon3 - lon)));
    }
  }
  EXPECT_LT(worst_enu, 1e-6);         // forward is the exact ENU (to rounding)
  EXPECT_LT(worst_round, 1e-6);       // inverse error bound, metres (docs/can.md)
  EXPECT_LT(worst_inverse_deg, 1e-11);
  EXPECT_LT(worst_distortion, 0.02);  // dropped "up" component shortens distances by < 2 cm
}

TEST(CanGeodetic, AxesPointNorthAndEast) {
  const GeoOrigin o{45.0, 10.0};
  double n = 0, e = 0;
  geodetic_to_local(o, 45.001, 10.0, n, e);
  EXPECT_NEAR(n, 111.13, 0.05);  // one millidegree of latitude at 45 deg
  EXPECT_NEAR(e, 0.0, 1e-6);
  geodetic_to_local(o, 45.0, 10.001, n, e);
  EXPECT_NEAR(e, 78.85, 0.05);
  EXPECT_GT(n, 0.0);  // the parallel curves away from the tangent plane's east axis
  EXPECT_LT(n, 1e-3);
  geodetic_to_local(o, 45.0, 10.0, n, e);
  EXPECT_EQ(n, 0.0);
  EXPECT_EQ(e, 0.0);
}

}  // namespace
}  // namespace usv::can
