#include "fleet_link_client.hpp"

#include <cmath>

#include "model/vessel_model.hpp"

namespace usv::fleet {

namespace {

link::ReceiverConfig receiver_config(const FleetLinkSettings& s) {
  link::ReceiverConfig c;
  c.own_id = s.own_id;
  c.leader_id = s.leader_id;
  c.fleet_id = s.fleet_id;
  c.vessel_count = s.vessel_count;
  c.max_age_s = s.max_age_s;
  c.max_future_s = s.max_future_s;
  return c;
}

}  // namespace

link::StateBeacon state_beacon(const State& chi, link::VesselMode mode, const ctl::PredictedPath* path) {
  link::StateBeacon b;
  b.x_m = chi[kX];
  b.y_m = chi[kY];
  const Eigen::Vector2d v = earth_velocity_mps(chi);
  b.vx_mps = v.x();
  b.vy_mps = v.y();
  b.heading_rad = chi[kPsi];
  b.mode = mode;
  b.count = 0;
  if (path != nullptr) {
    b.stride_s = path->stride_s;
    b.count = path->count;
    for (int i = 0; i < b.count; ++i) {
      const Eigen::Vector2d& p = path->points_m[static_cast<std::size_t>(i)];
      b.points[static_cast<std::size_t>(i)] = link::PredictedPosition{p.x(), p.y()};
    }
  }
  return b;
}

link::StateBeacon as_carried(const link::StateBeacon& beacon) {
  std::array<std::uint8_t, link::kMaxDatagramBytes> bytes{};
  std::size_t length = 0;
  link::StateBeacon decoded;
  if (link::encode_payload(beacon, bytes.data(), bytes.size(), length) != link::EncodeStatus::kOk ||
      link::decode_payload(bytes.data(), length, decoded) != link::DecodeStatus::kOk) {
    return beacon;
  }
  return decoded;
}

link::LeaderTrajectory to_link(const ctl::LeaderBroadcast& b) {
  link::LeaderTrajectory t;
  t.time_s = b.time_s;
  t.stride_steps = b.stride_steps;
  t.count = b.count;
  for (std::size_t i = 0; i < t.points.size(); ++i) {
    const ctl::BroadcastPoint& p = b.points[i];
    t.points[i] = link::TrajectoryPoint{p.x_m,     p.y_m,         p.vx_mps,       p.vy_mps,
                                        p.ax_mps2, p.ay_mps2,     p.heading_rad, p.heading_rate_radps,
                                        p.heading_accel_radps2};
  }
  return t;
}

ctl::LeaderBroadcast from_link(const link::LeaderTrajectory& t) {
  ctl::LeaderBroadcast b;
  b.time_s = t.time_s;
  b.stride_steps = t.stride_steps;
  b.count = t.count;
  for (std::size_t i = 0; i < b.points.size(); ++i) {
    const link::TrajectoryPoint& p = t.points[i];
    b.points[i] = ctl::BroadcastPoint{p.x_m,     p.y_m,         p.vx_mps,       p.vy_mps,
                                      p.ax_mps2, p.ay_mps2,     p.heading_rad, p.heading_rate_radps,
                                      p.heading_accel_radps2};
  }
  return b;
}

FleetLinkClient::FleetLinkClient(hal::FleetLink& link, const link::FleetKey& key, const FleetLinkSettings& settings,
                                 std::uint64_t first_sequence)
    : link_(link),
      settings_(settings),
      sender_(key, link::SenderConfig{settings.fleet_id, settings.own_id}, first_sequence),
      receiver_(key, receiver_config(settings)) {}

void FleetLinkClient::receive(std::int64_t now_gnss_ns) {
  int n = 0;
  for (; n < settings_.max_datagrams_per_cycle; ++n) {
    if (link_.receive(rx_) != hal::LinkStatus::kOk) break;
    ++counters_.received;
    if (receiver_.accept(rx_.data.data(), rx_.length, now_gnss_ns, received_) == link::ReceiveStatus::kAccepted) {
      take(received_);
    }
  }
  if (n == settings_.max_datagrams_per_cycle) ++counters_.drain_limit_hits;
}

void FleetLinkClient::take(const link::Received& r) {
  const std::int64_t sent_ns = r.header.send_time_ns;
  if (r.header.type == link::MessageType::kStateBeacon) {
    NeighbourBeacon& n = beacons_[r.header.sender_id];
    // Datagrams may arrive out of order: a beacon older than the one held is not news.
    if (!n.have || sent_ns > n.sent_gnss_ns) n = NeighbourBeacon{true, sent_ns, r.beacon};
    return;
  }
  const ctl::LeaderBroadcast b = from_link(r.trajectory);
  if (!ctl::broadcast_valid(b)) {
    ++counters_.trajectories_invalid;
    return;
  }
  if (taken_ && sent_ns <= trajectory_sent_ns_) return;  // an older one overtaken in the air
  take_trajectory(b, sent_ns);
}

/// A trajectory that continues the held one is taken; one that does not is held as a candidate
/// and counted; the next that continues the candidate is taken (the leader really jumped, or the
/// held one was the bad one). Elapsed times by the senders' GNSS stamps.
void FleetLinkClient::take_trajectory(const ctl::LeaderBroadcast& b, std::int64_t sent_ns) {
  const double h = settings_.period_s;
  const auto elapsed_s = [sent_ns](std::int64_t since_ns) { return 1e-9 * static_cast<double>(sent_ns - since_ns); };
  const bool continues = !taken_ || ctl::broadcasts_consistent(trajectory_, b, h, elapsed_s(trajectory_sent_ns_));
  const bool continues_candidate =
      candidate_held_ && ctl::broadcasts_consistent(candidate_, b, h, elapsed_s(candidate_sent_ns_));
  if (continues || continues_candidate) {
    trajectory_ = b;
    trajectory_sent_ns_ = sent_ns;
    taken_ = true;
    candidate_held_ = false;
    ++counters_.trajectories_taken;
    return;
  }
  ++counters_.leader_discontinuities;
  candidate_ = b;
  candidate_sent_ns_ = sent_ns;
  candidate_held_ = true;
}

double FleetLinkClient::trajectory_age_s(std::int64_t now_gnss_ns) const {
  return 1e-9 * static_cast<double>(now_gnss_ns - trajectory_sent_ns_);
}

ctl::LeaderLinkState FleetLinkClient::leader_state(std::int64_t now_gnss_ns) const {
  return ctl::leader_link_state(taken_, trajectory_age_s(now_gnss_ns), settings_.leader);
}

void FleetLinkClient::send(const std::uint8_t* data, std::size_t length) {
  switch (link_.send(data, length)) {
    case hal::LinkStatus::kOk: ++counters_.sent; break;
    case hal::LinkStatus::kBusy: ++counters_.send_busy; break;
    default: ++counters_.send_errors; break;
  }
}

void FleetLinkClient::send_trajectory(const ctl::LeaderBroadcast& broadcast, std::int64_t now_gnss_ns) {
  std::size_t length = 0;
  if (sender_.build(to_link(broadcast), now_gnss_ns, tx_.data(), tx_.size(), length) != link::EncodeStatus::kOk) {
    ++counters_.encode_errors;
    return;
  }
  send(tx_.data(), length);
}

void FleetLinkClient::send_beacon(const link::StateBeacon& beacon, std::int64_t now_gnss_ns) {
  std::size_t length = 0;
  if (sender_.build(beacon, now_gnss_ns, tx_.data(), tx_.size(), length) != link::EncodeStatus::kOk) {
    ++counters_.encode_errors;
    return;
  }
  send(tx_.data(), length);
}

}  // namespace usv::fleet
