#pragma once
// Local tangent plane (north, east) about an origin on the WGS-84 ellipsoid (docs/can.md).
namespace usv::can {

struct GeoOrigin {
  double latitude_deg = 0, longitude_deg = 0;
};

// Exact east-north-up projection of the surface point (height 0) onto the origin's tangent plane.
void geodetic_to_local(const GeoOrigin& origin, double latitude_deg, double longitude_deg,
                       double& x_north_m, double& y_east_m);
// Inverse of geodetic_to_local by a fixed number of fixed-point iterations (round trip < 1 um at 10 km).
void local_to_geodetic(const GeoOrigin& origin, double x_north_m, double y_east_m, double& latitude_deg,
                       double& longitude_deg);

}  // namespace usv::can
