// WGS-84 local tangent plane: exact ECEF -> ENU of the surface point; inverse by fixed-point iteration.
#include "can/geodetic.hpp"

#include <cmath>
#include <numbers>

namespace usv::can {
namespace {

constexpr double kA = 6378137.0;                 // WGS-84 semi-major axis, m
constexpr double kF = 1.0 / 298.257223563;       // flattening
constexpr double kE2 = kF * (2.0 - kF);          // first eccentricity squared
constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr int kInverseIterations = 6;            // each gains a factor ~ distance / radius

struct Ecef {
  double x, y, z;
};

Ecef to_ecef(double lat_rad, double lon_rad) {
  const double s = std::sin(lat_rad);
  const double c = std::cos(lat_rad);
  const double n = kA / std::sqrt(1.0 - kE2 * s * s);  // prime-vertical radius of curvature
  return {n * c * std::cos(lon_rad), n * c * std::sin(lon_rad), n * (1.0 - kE2) * s};
}

void enu(const GeoOrigin& o, double lat_rad, double lon_rad, double& north, double& east) {
  const double lat0 = o.latitude_deg * kDegToRad;
  const double lon0 = o.longitude_deg * kDegToRad;
  const Ecef p0 = to_ecef(lat0, lon0);
  const Ecef p = to_ecef(lat_rad, lon_rad);
  const double dx = p.x - p0.x;
  const double dy = p.y - p0.y;
  const double dz = p.z - p0.z;
  const double sl = std::sin(lat0);
  const double cl = std::cos(lat0);
  const double so = std::sin(lon0);
  const double co = std::cos(lon0);
  east = -so * dx + co * dy;
  north = -sl * co * dx - sl * so * dy + cl * dz;
}

}  // namespace

void geodetic_to_local(const GeoOrigin& origin, double latitude_deg, double longitude_deg, double& x_north_m,
                       double& y_east_m) {
  enu(origin, latitude_deg * kDegToRad, longitude_deg * kDegToRad, x_north_m, y_east_m);
}

void local_to_geodetic(const GeoOrigin& origin, double x_north_m, double y_east_m, double& latitude_deg,
                       double& longitude_deg) {
  const double lat0 = origin.latitude_deg * kDegToRad;
  const double s = std::sin(lat0);
  const double w = std::sqrt(1.0 - kE2 * s * s);
  const double m0 = kA * (1.0 - kE2) / (w * w * w);   // meridian radius of curvature
  const double n0_cos = kA / w * std::cos(lat0);      // radius of the parallel
  double lat = lat0 + x_north_m / m0;
  double lon = origin.longitude_deg * kDegToRad + y_east_m / n0_cos;
  for (int i = 0; i < kInverseIterations; ++i) {
    double north = 0;
    double east = 0;
    enu(origin, lat, lon, north, east);
    lat += (x_north_m - north) / m0;
    lon += (y_east_m - east) / n0_cos;
  }
  latitude_deg = lat / kDegToRad;
  longitude_deg = lon / kDegToRad;
}

}  // namespace usv::can
