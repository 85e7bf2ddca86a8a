#pragma once
/// Separation between the vessels of a fleet: buffered Voronoi cells (Zhou, Wang, Bandyopadhyay,
/// Schwager, IEEE RA-L 2017) on the neighbours' predicted positions, as linear rows of the
/// condensed QP of QihMpc (docs/separation.md). This header holds the data a vessel receives about
/// its neighbours and the geometry of the rows; QihMpc turns each row into a QP row on U.
/// Fixed-size: no heap, no exceptions, every loop bounded by a compile-time constant.
#include <Eigen/Core>

#include <array>
#include <cmath>
#include <cstdint>

namespace usv::mpc {

/// Neighbours a vessel can keep rows for: the fleet link's kMaxVessels - 1 (hal/link/messages.hpp;
/// control/ does not include hal/, the integration static_asserts the two agree).
inline constexpr int kMaxNeighbours = 8;
/// Predicted positions of one neighbour: the fleet link's kBeaconMaxPoints.
inline constexpr int kNeighbourMaxPoints = 21;
/// At most this many predicted steps of a horizon carry separation rows (a longer horizon puts
/// them on every second step, ...): the row count stays bounded whatever Np.
inline constexpr int kMaxSeparationSteps = 20;

/// Ages beyond this count as this (a NaN age too): the buffer of a lost neighbour keeps growing
/// to age times the speed bound, 138 m at the defaults, and is never dropped by the MPC.
inline constexpr double kMaxNeighbourAgeS = 60.0;

/// Who yields: followers yield to the leader, followers share between themselves.
enum class VesselRole : std::uint8_t {
  kLeader = 0,
  kFollower = 1,
};

/// What this vessel knows about one neighbour: the content of its last state beacon.
struct NeighbourPrediction {
  std::uint8_t id = 0;                                     ///< vessel id (keeps the warm start when slots move)
  VesselRole role = VesselRole::kFollower;
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();    ///< at the beacon's send time t0 (x north, y east)
  Eigen::Vector2d velocity_mps = Eigen::Vector2d::Zero();  ///< earth frame, at t0
  double age_s = 0.0;                                      ///< now - t0, >= 0 (a negative age counts as 0)
  double stride_s = 0.1;                                   ///< points[i] is the position at t0 + (i + 1) stride_s
  int count = 0;                                           ///< valid points, 0 .. kNeighbourMaxPoints
  std::array<Eigen::Vector2d, kNeighbourMaxPoints> points{};  ///< predicted positions
};

/// The neighbours of one step (the first `count` entries are used).
struct NeighbourSet {
  int count = 0;                                           ///< 0 .. kMaxNeighbours
  std::array<NeighbourPrediction, kMaxNeighbours> items{};
};

/// Settings of the separation rows (docs/separation.md).
struct SeparationSettings {
  VesselRole role = VesselRole::kFollower;  ///< this vessel's role
  double separation_m = 2.5;                ///< d_safe, centre to centre
  /// The rows keep the pair d_safe plus this apart at the row steps: what the model's prediction,
  /// the beacons' age and quantization and the motion between control instants take off it.
  double planning_margin_m = 0.3;
  /// ... and at least this times the control period: how far a pair closes between two plans at
  /// twice the cruise speed (at h = 0.2 s, 0.6 m; at h <= 0.1 s the 0.3 m above).
  double margin_speed_mps = 3.0;
  /// A neighbour's region grows by age_s times this: a bound on how fast it can leave the
  /// positions it broadcast (the vessel's top speed: 50 N against the surge damping, 2.25 m/s).
  double stale_speed_mps = 2.3;
  /// ... and by half this times the age squared, whichever is smaller: two admissible input
  /// sequences from one state part at most this fast (50 N of surge on 33 kg, 1.5 m/s^2).
  double stale_acceleration_mps2 = 1.6;
  /// A neighbour gets rows at the predicted steps where it is closer to this vessel's predicted
  /// position than its whole buffer plus this margin: a plan deviates from the previous one by
  /// far less than 3 m within one period, and the rows beyond it could not be active.
  double relevance_margin_m = 3.0;
  /// Exact (L1) penalty rho on the slack of the separation rows, per metre (docs/separation.md:
  /// rho must exceed the sum of the rows' multipliers of the hard-constrained QP).
  double slack_penalty = 1e7;
  /// Quadratic weight on the slack (keeps the QP strictly convex; no effect on exactness).
  double slack_weight = 1e3;
  /// Slack coefficient of the last row step (the first has 1, linear between): when the rows
  /// cannot all hold, the plan may stay at most 1 / this times deeper in the buffer than its
  /// least violation mid-horizon, and must recover to this fraction of the first row's violation
  /// by the end of the horizon (docs/separation.md).
  double slack_weight_last = 0.5;
  /// A leader that yields to a follower keeps yielding until it is this much farther than d_safe
  /// (no switching of the rows on and off from one step to the next).
  double leader_hysteresis_m = 1.0;
  /// The last row step's buffer grows by this times the pair's closing speed there (times the
  /// share): a vessel that cannot reverse coasts to a stop (Table 1: from 1 m/s in about 2.2 m).
  double braking_time_s = 2.0;
};

/// Position of a neighbour tau_s after its beacon's send time: piecewise linear through its
/// position at t0 and its predicted points; before the first point and without points, its
/// beacon velocity; beyond the last point, the last segment's velocity.
inline Eigen::Vector2d neighbour_position_at(const NeighbourPrediction& n, double tau_s) {
  const int count = n.count < 0 ? 0 : (n.count > kNeighbourMaxPoints ? kNeighbourMaxPoints : n.count);
  if (!(tau_s > 0.0)) tau_s = 0.0;
  if (count == 0 || !(n.stride_s > 0.0)) return n.position_m + tau_s * n.velocity_mps;
  const double u = tau_s / n.stride_s;  // knots at u = 0 (position_m), 1 (points[0]), ..., count
  if (u >= static_cast<double>(count)) {
    const Eigen::Vector2d& last = n.points[static_cast<std::size_t>(count - 1)];
    const Eigen::Vector2d before = count >= 2 ? n.points[static_cast<std::size_t>(count - 2)] : n.position_m;
    return last + (u - static_cast<double>(count)) * (last - before);
  }
  const int k = static_cast<int>(u);  // 0 .. count - 1
  const double f = u - static_cast<double>(k);
  const Eigen::Vector2d a = k == 0 ? n.position_m : n.points[static_cast<std::size_t>(k - 1)];
  const Eigen::Vector2d& b = n.points[static_cast<std::size_t>(k)];
  return a + f * (b - a);
}

/// The predicted steps that carry rows: every `stride`-th step from step 2 on (step 1's position
/// does not depend on U: x(1) = x(0) + h B tau and B has no position rows).
template <int Np>
struct SeparationSteps {
  static constexpr int kStride = (Np + kMaxSeparationSteps - 1) / kMaxSeparationSteps;
  static constexpr int kFirst = kStride >= 2 ? 1 : 2;           ///< in units of kStride
  static constexpr int kCount = Np / kStride - kFirst + 1;      ///< rows per neighbour
  static constexpr int step(int t) { return kStride * (kFirst + t); }
  static_assert(kCount >= 1 && kCount <= kMaxSeparationSteps, "horizon too short for separation rows");
};

/// One separation row in position space: n' p_s <= offset - slack_weight * sigma.
struct SeparationRow {
  int neighbour = -1;                                  ///< index into NeighbourSet::items, -1: unused
  int step = 0;                                        ///< predicted step s
  Eigen::Vector2d normal = Eigen::Vector2d::UnitX();   ///< unit vector from own toward the neighbour
  double offset_m = 0.0;                               ///< n' p_s <= offset_m (shrunk plane)
  double buffer_m = 0.0;                               ///< this vessel's share of the buffer at this row
  double weight = 1.0;                                 ///< coefficient of the slack
  /// The QP holds the row at n' p_s <= offset + relaxed_m - weight * sigma: positive when this
  /// neighbour's rows could not hold and were held at their least violation (QihMpc) so that
  /// they do not loosen the other neighbours' rows.
  double relaxed_m = 0.0;
};

/// Share of d_safe this vessel keeps against a neighbour and where the plane is anchored:
/// plane offset n' (p_hat + anchor (q - p_hat)), then shrunk by share * d_safe.
struct SeparationShare {
  bool rows = true;     ///< false: no rows (a leader against a follower outside d_safe)
  double anchor = 0.5;  ///< 0.5: the bisector; 1: the neighbour's own predicted position
  double share = 0.5;   ///< fraction of d_safe this vessel takes
};

/// Who yields (fleet.md, Separation): a follower takes the whole buffer against the leader (plane
/// at the leader's predicted position); the leader keeps its path (no rows) unless the follower
/// is closer than trigger_m (now, or at a predicted step: its plan could not keep clear), then
/// both share; followers share equally. distance_m: the smallest of those distances.
inline SeparationShare separation_share(VesselRole own, VesselRole other, double distance_m, double trigger_m) {
  if (own == VesselRole::kFollower && other == VesselRole::kLeader) return {true, 1.0, 1.0};
  if (own == VesselRole::kLeader && other == VesselRole::kFollower) return {distance_m < trigger_m, 0.5, 0.5};
  return {true, 0.5, 0.5};
}

/// Slack weight of the row at step s: 1 at the first row step, falling linearly to `last` at
/// step Np. When the rows cannot all hold, the penalty minimizes the largest violation divided by
/// this weight (docs/separation.md).
template <int Np>
constexpr double separation_slack_weight(int s, double last) {
  const int first = SeparationSteps<Np>::step(0);
  const int span = Np - first;
  if (span <= 0) return 1.0;
  const double f = static_cast<double>(s - first) / static_cast<double>(span);
  return 1.0 - f * (1.0 - last);
}

/// The rows of one step, in slots: row (j, t) = neighbour j (its index in `neighbours`), row
/// step t (SeparationSteps). own_plan[s] is this vessel's predicted position at step s (the
/// previous plan shifted, or the free response), own_now its measured position, period_s = h.
/// Unused rows (neighbour out of range, beyond the set, or a leader's row against a distant
/// follower) get neighbour = -1. yielding: bit i set when this vessel (a leader) yields to the
/// neighbour of id i (i < 32), kept across steps by the caller for the hysteresis. Returns the
/// number of used rows.
/// How far a neighbour can be from its prediction after age_s: no faster than its top speed,
/// and, since its prediction starts from the same state, no more than half the largest
/// acceleration difference times age squared (the smaller bound).
inline double stale_growth_m(const SeparationSettings& settings, double age_s) {
  const double by_speed = age_s * settings.stale_speed_mps;
  const double by_acceleration = 0.5 * settings.stale_acceleration_mps2 * age_s * age_s;
  return by_acceleration < by_speed ? by_acceleration : by_speed;
}

/// Slot of row (neighbour j, row step t) in the rows array.
template <int Np>
constexpr std::size_t separation_row_slot(int j, int t) {
  return static_cast<std::size_t>(j) * static_cast<std::size_t>(SeparationSteps<Np>::kCount) +
         static_cast<std::size_t>(t);
}

/// At the horizon's end the pair must also be able to stop: neither vessel can reverse, so this
/// vessel's share (anchor) of the distance their closing speed along `normal` covers in
/// braking_time_s, from the plan's last step s and the neighbour's prediction (0 when opening).
template <int Np>
double braking_buffer_m(const SeparationSettings& settings, const std::array<Eigen::Vector2d, Np + 1>& own_plan,
                        const NeighbourPrediction& n, double age, double period_s, int s, double anchor,
                        const Eigen::Vector2d& normal) {
  if (!(settings.braking_time_s > 0.0)) return 0.0;
  const Eigen::Vector2d& p = own_plan[static_cast<std::size_t>(s)];
  const Eigen::Vector2d q = neighbour_position_at(n, age + period_s * static_cast<double>(s));
  const Eigen::Vector2d own_v = (p - own_plan[static_cast<std::size_t>(s - 1)]) / period_s;
  const Eigen::Vector2d q_v = (q - neighbour_position_at(n, age + period_s * static_cast<double>(s - 1))) / period_s;
  const double closing = normal.dot(own_v - q_v);
  return closing > 0.0 && std::isfinite(closing) ? anchor * settings.braking_time_s * closing : 0.0;
}

template <int Np>
int build_separation_rows(const SeparationSettings& settings, const Eigen::Vector2d& own_now,
                          const std::array<Eigen::Vector2d, Np + 1>& own_plan, double period_s,
                          const NeighbourSet& neighbours,
                          std::array<SeparationRow, static_cast<std::size_t>(kMaxNeighbours * SeparationSteps<Np>::kCount)>& rows,
                          std::uint32_t& yielding) {
  using Steps = SeparationSteps<Np>;
  const double d_safe = settings.separation_m > 0.0 ? settings.separation_m : 0.0;
  const int count = neighbours.count < 0 ? 0 : (neighbours.count > kMaxNeighbours ? kMaxNeighbours : neighbours.count);
  int used = 0;
  for (int j = 0; j < kMaxNeighbours; ++j) {
    for (int t = 0; t < Steps::kCount; ++t) {
      SeparationRow& row = rows[separation_row_slot<Np>(j, t)];
      row = SeparationRow{};
      row.step = Steps::step(t);
    }
    if (j >= count) continue;
    const NeighbourPrediction& n = neighbours.items[static_cast<std::size_t>(j)];
    // A NaN or huge age counts as kMaxNeighbourAgeS: the region stays large, it never vanishes.
    const double age = n.age_s <= 0.0 ? 0.0 : (n.age_s < kMaxNeighbourAgeS ? n.age_s : kMaxNeighbourAgeS);
    const double growth = stale_growth_m(settings, age);
    const Eigen::Vector2d q_now = neighbour_position_at(n, age);
    if (!q_now.allFinite() || !std::isfinite(growth)) continue;
    // The smallest distance to the follower, now or at a predicted step.
    double closest = (q_now - own_now).norm();
    for (int t = 0; t < Steps::kCount; ++t) {
      const int s = Steps::step(t);
      const double dist = (neighbour_position_at(n, age + period_s * static_cast<double>(s)) -
                           own_plan[static_cast<std::size_t>(s)]).norm();
      closest = dist < closest ? dist : closest;
    }
    const std::uint32_t bit = n.id < 32 ? (std::uint32_t{1} << n.id) : 0U;
    const bool was_yielding = (yielding & bit) != 0U;
    // The margin: planning_margin_m, or what the pair can close in one period, whichever is larger.
    // The leader takes its share once the tracking follower's prediction comes closer than d_safe
    // plus the margin (d_safe alone came too late), its buffer then growing with the beacon's age.
    // Not the growth in the trigger: under bursty loss a 1.7 s old beacon of a follower in its
    // slot 5 m away made the leader leave its path (docs/separation.md, "The leader's trigger").
    const double per_period = settings.margin_speed_mps * period_s;
    const double margin = settings.planning_margin_m > per_period ? settings.planning_margin_m : per_period;
    const double trigger = d_safe + margin + (was_yielding ? settings.leader_hysteresis_m : 0.0);
    const SeparationShare share = separation_share(settings.role, n.role, closest, trigger);
    if (settings.role == VesselRole::kLeader && n.role == VesselRole::kFollower) {
      yielding = share.rows ? (yielding | bit) : (yielding & ~bit);
    }
    if (!share.rows) continue;
    const double buffer = share.share * (d_safe + margin) + growth;
    // The plane's normal at a step where the previous plan keeps its row: from the plan toward the
    // neighbour. Where it does not (the plan runs into or through the neighbour), that direction
    // is meaningless (behind the neighbour it points back and the row would pull the vessel
    // through); the last trusted normal is kept instead, starting from the line of sight now.
    const Eigen::Vector2d sight = q_now - own_now;
    Eigen::Vector2d trusted = sight.norm() > 1e-9 ? Eigen::Vector2d(sight / sight.norm()) : Eigen::Vector2d::UnitX();
    const double kept_m = buffer / share.anchor;  // p_hat keeps the row at distances from here on
    for (int t = 0; t < Steps::kCount; ++t) {
      const int s = Steps::step(t);
      const Eigen::Vector2d& p = own_plan[static_cast<std::size_t>(s)];
      const Eigen::Vector2d q = neighbour_position_at(n, age + period_s * static_cast<double>(s));
      const Eigen::Vector2d dq = q - p;
      const double dist = dq.norm();
      if (!std::isfinite(dist)) continue;
      if (dist >= kept_m && dist > 1e-9) trusted = dq / dist;
      // The last row's buffer also holds the pair's braking distance.
      double row_buffer = buffer;
      if (t == Steps::kCount - 1) {
        row_buffer += braking_buffer_m<Np>(settings, own_plan, n, age, period_s, s, share.anchor, trusted);
      }
      if (dist > d_safe + growth + (row_buffer - buffer) + settings.relevance_margin_m) continue;
      SeparationRow& row = rows[separation_row_slot<Np>(j, t)];
      row.neighbour = j;
      row.normal = trusted;
      row.buffer_m = row_buffer;
      row.offset_m = trusted.dot(p) + share.anchor * trusted.dot(dq) - row_buffer;
      row.weight = separation_slack_weight<Np>(s, settings.slack_weight_last);
      ++used;
    }
  }
  return used;
}

}  // namespace usv::mpc
