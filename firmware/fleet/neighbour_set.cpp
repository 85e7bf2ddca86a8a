#include "neighbour_set.hpp"

namespace usv::fleet {

mpc::NeighbourPrediction neighbour_from_beacon(const link::StateBeacon& beacon, std::uint8_t id, bool leader,
                                               std::int64_t sent_gnss_ns, std::int64_t now_gnss_ns) {
  mpc::NeighbourPrediction n;
  n.id = id;
  n.role = leader || beacon.mode != link::VesselMode::kTracking ? mpc::VesselRole::kLeader : mpc::VesselRole::kFollower;
  n.position_m = Eigen::Vector2d(beacon.x_m, beacon.y_m);
  n.velocity_mps = Eigen::Vector2d(beacon.vx_mps, beacon.vy_mps);
  const std::int64_t age_ns = now_gnss_ns - sent_gnss_ns;
  n.age_s = age_ns > 0 ? static_cast<double>(age_ns) * 1e-9 : 0.0;
  n.stride_s = beacon.stride_s;
  n.count = beacon.mode == link::VesselMode::kFailsafe ? 0 : beacon.count;
  if (n.count < 0) n.count = 0;
  if (n.count > mpc::kNeighbourMaxPoints) n.count = mpc::kNeighbourMaxPoints;
  for (int p = 0; p < n.count; ++p) {
    const link::PredictedPosition& q = beacon.points[static_cast<std::size_t>(p)];
    n.points[static_cast<std::size_t>(p)] = Eigen::Vector2d(q.x_m, q.y_m);
  }
  return n;
}

void neighbours_from_beacons(const std::array<NeighbourBeacon, link::kMaxVessels>& beacons, int vessel_count,
                             std::uint8_t own_id, std::uint8_t leader_id, std::int64_t now_gnss_ns,
                             mpc::NeighbourSet& out) {
  out.count = 0;
  const int vessels = vessel_count < link::kMaxVessels ? vessel_count : link::kMaxVessels;
  for (int i = 0; i < vessels && out.count < mpc::kMaxNeighbours; ++i) {
    const NeighbourBeacon& b = beacons[static_cast<std::size_t>(i)];
    if (i == own_id || !b.have) continue;
    const auto id = static_cast<std::uint8_t>(i);
    out.items[static_cast<std::size_t>(out.count++)] =
        neighbour_from_beacon(b.beacon, id, id == leader_id, b.sent_gnss_ns, now_gnss_ns);
  }
}

}  // namespace usv::fleet
