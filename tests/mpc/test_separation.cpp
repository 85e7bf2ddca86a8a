// Separation rows of QihMpc (control/mpc/separation.hpp, docs/separation.md), against
// independent truths: the geometry of each row computed from the positions, the QP rows against a
// direct rollout of the prediction model, the KKT conditions of the solved QP, the hard-constrained
// QP (exact penalty), closed loops with the vessel model, and today's MPC bit for bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <random>

#include "alloc_counter.hpp"
#include "formation/leader_path.hpp"
#include "model/vessel_model.hpp"
#include "mpc/qih_mpc.hpp"
#include "mpc/separation.hpp"
#include "mpc_test_reference.hpp"

namespace usv::mpc {
namespace {

constexpr int kNp = 20;
using Mpc = QihMpc<kNp, kNp>;
using Steps = SeparationSteps<kNp>;
constexpr double kH = 0.1;

MpcSettings settings_for(VesselRole role) {
  MpcSettings s;
  s.q_diagonal << 1000, 1000, 1000, 1000, 100, 100, 100, 100;  // case 1's weights
  s.linearization = Linearization::kCurrentState;
  s.terminal_reuse = TerminalReuse{true, 0.05, 0.01, 0.01, 0.0};
  s.separation.role = role;
  return s;
}

Mpc::Reference line_reference(const Eigen::Vector2d& origin, const Eigen::Vector2d& velocity, double t0) {
  return test::reference_along<kNp>(LeaderPath::line(origin, velocity), t0, kH);
}

/// The state beacon of a vessel after its step: its state now, its predicted positions at
/// (i + 1) h (the link's StateBeacon: the plan through the vessel model), as the firmware fills it.
NeighbourPrediction beacon_of(const Mpc& mpc, const State& chi, std::uint8_t id, VesselRole role, double age_s) {
  NeighbourPrediction n;
  n.id = id;
  n.role = role;
  n.position_m = chi.head<2>();
  n.velocity_mps = earth_velocity_mps(chi);
  n.age_s = age_s;
  n.stride_s = kH;
  n.count = kNp < kNeighbourMaxPoints ? kNp : kNeighbourMaxPoints;
  for (int i = 0; i < n.count; ++i) n.points[static_cast<std::size_t>(i)] = mpc.predicted_positions_m()[static_cast<std::size_t>(i + 1)];
  return n;
}

/// This vessel's plan in the row tests: along x at 0.8 m/s from the origin.
using Plan = std::array<Eigen::Vector2d, kNp + 1>;
Plan straight_plan() {
  Plan plan;
  for (int k = 0; k <= kNp; ++k) plan[static_cast<std::size_t>(k)] = Eigen::Vector2d(0.8 * kH * k, 0.0);
  return plan;
}

/// The rows of build_separation_rows, all slots.
using Rows = std::array<SeparationRow, static_cast<std::size_t>(kMaxNeighbours * Steps::kCount)>;

/// A neighbour moving at constant velocity from p0 (its beacon predicts exactly that).
NeighbourPrediction straight_neighbour(const Eigen::Vector2d& p0, const Eigen::Vector2d& v, std::uint8_t id, VesselRole role,
                                       double age_s = 0.0) {
  NeighbourPrediction n;
  n.id = id;
  n.role = role;
  n.position_m = p0;
  n.velocity_mps = v;
  n.age_s = age_s;
  n.stride_s = kH;
  n.count = kNeighbourMaxPoints;
  for (int i = 0; i < n.count; ++i) n.points[static_cast<std::size_t>(i)] = p0 + (i + 1) * kH * v;
  return n;
}

State perturbed(const State& x, std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  State out = x;
  out[kX] += 0.3 * n(rng);
  out[kY] += 0.3 * n(rng);
  out[kPsi] += 0.1 * n(rng);
  out[kU] += 0.1 * n(rng);
  out[kV] += 0.03 * n(rng);
  out[kR] += 0.03 * n(rng);
  return out;
}

/// Random neighbours around the vessel's path (fixed seed by the caller).
NeighbourSet random_neighbours(std::mt19937_64& rng, const State& chi, int count) {
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  NeighbourSet set;
  set.count = count;
  for (int j = 0; j < count; ++j) {
    const double ahead = 1.0 + 3.0 * uni(rng);
    const double angle = 2.0 * kPi * uni(rng);
    const double r = 2.5 + 5.0 * uni(rng);
    const Eigen::Vector2d own_ahead = chi.head<2>() + ahead * earth_velocity_mps(chi);
    const Eigen::Vector2d p0 = own_ahead + r * Eigen::Vector2d(std::cos(angle), std::sin(angle));
    const Eigen::Vector2d v = 1.2 * (uni(rng) - 0.5) * Eigen::Vector2d(std::cos(2 * angle), std::sin(2 * angle)) -
                              0.3 * Eigen::Vector2d(std::cos(angle), std::sin(angle));
    set.items[static_cast<std::size_t>(j)] =
        straight_neighbour(p0, v, static_cast<std::uint8_t>(j + 1), uni(rng) < 0.2 ? VesselRole::kLeader : VesselRole::kFollower,
                           0.3 * uni(rng));
  }
  return set;
}

TEST(Separation, NeighbourPositionInterpolatesItsPredictionAndExtrapolatesBeyondIt) {
  NeighbourPrediction n;
  n.position_m = Eigen::Vector2d(1.0, 2.0);
  n.velocity_mps = Eigen::Vector2d(3.0, 0.0);
  EXPECT_TRUE(neighbour_position_at(n, 0.5).isApprox(Eigen::Vector2d(2.5, 2.0)));  // no points: velocity
  n.stride_s = 0.2;
  n.count = 2;
  n.points[0] = Eigen::Vector2d(1.0, 3.0);
  n.points[1] = Eigen::Vector2d(2.0, 3.0);
  EXPECT_TRUE(neighbour_position_at(n, 0.0).isApprox(Eigen::Vector2d(1.0, 2.0)));
  EXPECT_TRUE(neighbour_position_at(n, 0.1).isApprox(Eigen::Vector2d(1.0, 2.5)));
  EXPECT_TRUE(neighbour_position_at(n, 0.3).isApprox(Eigen::Vector2d(1.5, 3.0)));
  EXPECT_TRUE(neighbour_position_at(n, 0.6).isApprox(Eigen::Vector2d(3.0, 3.0)));  // last segment's velocity
  EXPECT_TRUE(neighbour_position_at(n, -1.0).isApprox(Eigen::Vector2d(1.0, 2.0)));
}

TEST(Separation, RowStepsAreBoundedAndSkipTheStepThatUDoesNotMove) {
  static_assert(SeparationSteps<7>::kCount == 6 && SeparationSteps<7>::step(0) == 2 && SeparationSteps<7>::step(5) == 7);
  static_assert(SeparationSteps<20>::kCount == 19 && SeparationSteps<20>::step(18) == 20);
  static_assert(SeparationSteps<40>::kCount == 20 && SeparationSteps<40>::step(0) == 2 && SeparationSteps<40>::step(19) == 40);
  EXPECT_DOUBLE_EQ(separation_slack_weight<20>(2, 0.5), 1.0);
  EXPECT_DOUBLE_EQ(separation_slack_weight<20>(20, 0.5), 0.5);
}

TEST(Separation, WhoYieldsAndStaleNeighboursGrow) {
  const double d = 2.5;
  EXPECT_EQ(separation_share(VesselRole::kFollower, VesselRole::kLeader, 10.0, d).share, 1.0);
  EXPECT_EQ(separation_share(VesselRole::kFollower, VesselRole::kLeader, 10.0, d).anchor, 1.0);
  EXPECT_EQ(separation_share(VesselRole::kFollower, VesselRole::kFollower, 1.0, d).share, 0.5);
  EXPECT_FALSE(separation_share(VesselRole::kLeader, VesselRole::kFollower, 2.6, d).rows);
  EXPECT_TRUE(separation_share(VesselRole::kLeader, VesselRole::kFollower, 2.4, d).rows);

  SeparationSettings s;
  const Plan plan = straight_plan();
  NeighbourSet set;
  set.count = 2;
  set.items[0] = straight_neighbour(Eigen::Vector2d(0.0, 3.0), Eigen::Vector2d(0.8, 0.0), 1, VesselRole::kFollower, 0.4);
  set.items[1] = straight_neighbour(Eigen::Vector2d(0.0, -3.0), Eigen::Vector2d(0.8, 0.0), 2, VesselRole::kLeader, 0.0);
  Rows rows;
  std::uint32_t yielding = 0;
  const int used = build_separation_rows<kNp>(s, plan[0], plan, kH, set, rows, yielding);
  EXPECT_EQ(used, 2 * Steps::kCount);
  // Each follower keeps half of d_safe plus the planning margin, against the leader all of it.
  const double m = s.planning_margin_m;
  EXPECT_GT(m, 0.0);
  EXPECT_LE(s.margin_speed_mps * kH, m + 1e-12) << "at h = 0.1 s the margin is planning_margin_m";
  // 0.4 s old: the acceleration bound (0.128 m) is the smaller one.
  EXPECT_NEAR(rows[0].buffer_m, 0.5 * (d + m) + 0.5 * s.stale_acceleration_mps2 * 0.4 * 0.4, 1e-12);
  EXPECT_LT(0.5 * s.stale_acceleration_mps2 * 0.4 * 0.4, 0.4 * s.stale_speed_mps);
  EXPECT_NEAR(rows[Steps::kCount].buffer_m, d + m, 1e-12);
  EXPECT_EQ(rows[2 * Steps::kCount].neighbour, -1);
  // A lost neighbour (NaN or huge age) keeps the largest region, it never vanishes.
  for (const double age : {std::nan(""), 1e9}) {
    NeighbourSet lost = set;
    lost.items[0].age_s = age;
    EXPECT_EQ(build_separation_rows<kNp>(s, plan[0], plan, kH, lost, rows, yielding), 2 * Steps::kCount);
    EXPECT_NEAR(rows[0].buffer_m, 0.5 * (d + m) + kMaxNeighbourAgeS * s.stale_speed_mps, 1e-9);
  }

  // The leader: no rows against a fresh follower 3 m away, rows once its prediction is within
  // d_safe + margin (2.8 m), whatever the beacon's age.
  s.role = VesselRole::kLeader;
  NeighbourSet one;
  one.count = 1;
  const auto follower_at = [](double y_m, double age_s) {
    return straight_neighbour(Eigen::Vector2d(0.0, y_m), Eigen::Vector2d(0.8, 0.0), 2, VesselRole::kFollower, age_s);
  };
  one.items[0] = follower_at(-3.0, 0.0);
  EXPECT_EQ(build_separation_rows<kNp>(s, plan[0], plan, kH, one, rows, yielding), 0);
  one.items[0] = follower_at(-2.0, 0.0);
  EXPECT_EQ(build_separation_rows<kNp>(s, plan[0], plan, kH, one, rows, yielding), Steps::kCount);
  EXPECT_EQ(yielding, 1U << 2);
  // Hysteresis: having yielded, the leader keeps its rows up to 2.8 + 1 m.
  one.items[0] = follower_at(-3.7, 0.0);
  EXPECT_EQ(build_separation_rows<kNp>(s, plan[0], plan, kH, one, rows, yielding), Steps::kCount);
  one.items[0] = follower_at(-3.9, 0.0);
  EXPECT_EQ(build_separation_rows<kNp>(s, plan[0], plan, kH, one, rows, yielding), 0);
  EXPECT_EQ(yielding, 0U);
  // A stale follower does not trigger earlier: 2 s old (growth 3.2 m) at 3 m, no rows; within
  // 2.8 m, rows whose buffer carries the growth.
  one.items[0] = follower_at(-3.0, 2.0);
  EXPECT_EQ(build_separation_rows<kNp>(s, plan[0], plan, kH, one, rows, yielding), 0);
  one.items[0] = follower_at(-2.0, 2.0);
  EXPECT_EQ(build_separation_rows<kNp>(s, plan[0], plan, kH, one, rows, yielding), Steps::kCount);
  EXPECT_NEAR(rows[0].buffer_m, 0.5 * (d + m) + stale_growth_m(s, 2.0), 1e-9);
  yielding = 0;
  // Out of the relevance range: no rows.
  set.items[1] = straight_neighbour(Eigen::Vector2d(0.0, -9.0), Eigen::Vector2d(0.8, 0.0), 2, VesselRole::kFollower);
  s.role = VesselRole::kFollower;
  set.count = 1;
  set.items[0] = set.items[1];
  EXPECT_EQ(build_separation_rows<kNp>(s, plan[0], plan, kH, set, rows, yielding), 0);
}

TEST(Separation, AStaleNeighboursRegionGrowsByTheSmallerOfItsSpeedAndAccelerationBounds) {
  // growth(age) = min(v age, a age^2 / 2): quadratic for a beacon a few periods old, linear (top
  // speed) for a long-lost one; never shrinking with age.
  SeparationSettings s;
  const Plan plan = straight_plan();
  Rows rows;
  std::uint32_t yielding = 0;
  NeighbourSet set;
  set.count = 1;
  double previous = -1.0;
  const double crossover_s = 2.0 * s.stale_speed_mps / s.stale_acceleration_mps2;
  for (const double age : {0.0, 0.1, 0.3, 1.0, 2.0, crossover_s, 4.0, 10.0}) {
    set.items[0] = straight_neighbour(Eigen::Vector2d(0.0, 2.0), Eigen::Vector2d(0.8, 0.0), 1, VesselRole::kLeader, age);
    ASSERT_GT(build_separation_rows<kNp>(s, plan[0], plan, kH, set, rows, yielding), 0) << age;
    const double growth = rows[0].buffer_m - (s.separation_m + s.planning_margin_m);
    const double expected = age < crossover_s ? 0.5 * s.stale_acceleration_mps2 * age * age : s.stale_speed_mps * age;
    EXPECT_NEAR(growth, expected, 1e-9) << age;
    EXPECT_GE(growth, previous) << age;
    previous = growth;
  }
}

TEST(Separation, TheMarginCoversWhatAPairClosesInOnePeriod) {
  // At h = 0.2 s the margin is margin_speed_mps x h (0.6 m), not planning_margin_m (0.3 m).
  SeparationSettings s;
  std::array<Eigen::Vector2d, kNp + 1> plan;
  for (int k = 0; k <= kNp; ++k) plan[static_cast<std::size_t>(k)] = Eigen::Vector2d(0.8 * 0.2 * k, 0.0);
  Rows rows;
  std::uint32_t yielding = 0;
  NeighbourSet set;
  set.count = 1;
  set.items[0] = straight_neighbour(Eigen::Vector2d(0.0, 3.0), Eigen::Vector2d(0.8, 0.0), 1, VesselRole::kLeader);
  for (int k = 0; k < kNeighbourMaxPoints; ++k) set.items[0].points[static_cast<std::size_t>(k)] = Eigen::Vector2d(0.8 * 0.2 * (k + 1), 3.0);
  set.items[0].stride_s = 0.2;
  ASSERT_GT(build_separation_rows<kNp>(s, plan[0], plan, 0.2, set, rows, yielding), 0);
  EXPECT_NEAR(rows[0].buffer_m, s.separation_m + s.margin_speed_mps * 0.2, 1e-12);
  EXPECT_GT(s.margin_speed_mps * 0.2, s.planning_margin_m);
}

TEST(Separation, TheLastRowKeepsTheCoastingDistanceOfAClosingPair) {
  // Own plan along x at 0.8 m/s; a follower ahead on the same line, coming at 0.8 m/s (closing
  // 1.6 m/s) or going away at 1.6 m/s (opening 0.8 m/s). Only the last row step's buffer grows, by
  // braking_time_s times its share of the closing speed.
  SeparationSettings s;
  ASSERT_GT(s.braking_time_s, 0.0);
  const Plan plan = straight_plan();
  Rows rows;
  std::uint32_t yielding = 0;
  NeighbourSet set;
  set.count = 1;
  const double shared = 0.5 * (s.separation_m + std::max(s.planning_margin_m, s.margin_speed_mps * kH));
  for (const double v : {-0.8, 1.6}) {
    // Start so that the pair is 4 m apart at the last row step.
    const double x0 = 0.8 * kH * kNp + 4.0 - v * kH * kNp;
    set.items[0] = straight_neighbour(Eigen::Vector2d(x0, 0.0), Eigen::Vector2d(v, 0.0), 1, VesselRole::kFollower);
    build_separation_rows<kNp>(s, plan[0], plan, kH, set, rows, yielding);
    const SeparationRow& last = rows[static_cast<std::size_t>(Steps::kCount - 1)];
    ASSERT_EQ(last.neighbour, 0);
    ASSERT_EQ(last.step, kNp);
    const double closing = 0.8 - v;
    const double expected = shared + (closing > 0.0 ? 0.5 * s.braking_time_s * closing : 0.0);
    EXPECT_NEAR(last.buffer_m, expected, 1e-9) << "neighbour velocity " << v;
    for (int t = 0; t + 1 < Steps::kCount; ++t) {
      const SeparationRow& r = rows[static_cast<std::size_t>(t)];
      if (r.neighbour >= 0) {
        EXPECT_NEAR(r.buffer_m, shared, 1e-12) << t;
      }
    }
  }
}

/// Positions of an explicit midpoint (RK2) rollout of the vessel model at h from chi under the
/// inputs tau[0 .. Np] (the truth the rows are corrected to), s = 0 .. Np.
std::array<Eigen::Vector2d, kNp + 1> model_positions(const VesselParams& params, const State& chi,
                                                     const std::array<Input, kNp>& tau, const Disturbance& d_hat) {
  std::array<Eigen::Vector2d, kNp + 1> p;
  State x = chi;
  p[0] = x.head<2>();
  for (int s = 0; s < kNp; ++s) {
    const Input& t = tau[static_cast<std::size_t>(s)];
    const State mid = x + 0.5 * kH * vessel_dynamics(params, x, t, d_hat);
    x = x + kH * vessel_dynamics(params, mid, t, d_hat);
    p[static_cast<std::size_t>(s + 1)] = x.head<2>();
  }
  return p;
}

/// Positions of the prediction model x(s+1) = A x(s) + B tau(s) + c(s) under the inputs tau.
std::array<Eigen::Vector2d, kNp + 1> ltv_positions(const Mpc& mpc, const State& chi, const std::array<Input, kNp>& tau) {
  std::array<Eigen::Vector2d, kNp + 1> p;
  State x = chi;
  p[0] = x.head<2>();
  for (int s = 0; s < kNp; ++s) {
    x = mpc.model_a() * x + mpc.model_b() * tau[static_cast<std::size_t>(s)] + mpc.model_c()[static_cast<std::size_t>(s)];
    p[static_cast<std::size_t>(s + 1)] = x.head<2>();
  }
  return p;
}

TEST(Separation, EachQpRowIsTheSignedDistanceOfTheModelsPositionToItsPlane) {
  // Every row, from the primitives alone: the previous plan's inputs shifted by one step, rolled
  // out through the vessel model (p_hat) and through the LTV model (their difference corrects the
  // row); the neighbour's position (exact for a straight neighbour); the normal toward it, or the
  // last one whose plan position kept the row (the line of sight first); the plane
  // n' x <= n' (p_hat + anchor (q - p_hat)) - buffer. At a random U the QP row's value must be
  // n' (LTV position under U + correction) - plane.
  const VesselParams params;
  auto mpc = std::make_unique<Mpc>(params, settings_for(VesselRole::kFollower));
  const SeparationSettings sep = settings_for(VesselRole::kFollower).separation;
  std::mt19937_64 rng(19);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  int checked = 0;
  int kept_normals = 0;
  int relaxed = 0;
  for (int trial = 0; trial < 30; ++trial) {
    const Mpc::Reference ref = line_reference(Eigen::Vector2d(0.0, 4.0), Eigen::Vector2d(0.8, 0.32), 3.0 + trial);
    const State chi = perturbed(ref.chi[0], rng);
    const Input tau_prev(12.0 + 5 * uni(rng), 0.3 * uni(rng), 2.0 * uni(rng));
    const Disturbance d_hat(uni(rng), uni(rng), 0.1 * uni(rng), 0.5 * uni(rng));
    const NeighbourSet set = random_neighbours(rng, chi, 1 + trial % kMaxNeighbours);
    const std::array<Input, kNp + 1> previous = mpc->predicted_inputs();
    const bool had_plan = trial > 0;
    const MpcStepReport r = mpc->step(chi, tau_prev, ref, d_hat, set);
    if (!had_plan) continue;
    std::array<Input, kNp> shifted;
    for (int s = 0; s < kNp; ++s) shifted[static_cast<std::size_t>(s)] = previous[static_cast<std::size_t>(s + 1)];
    const std::array<Eigen::Vector2d, kNp + 1> p_hat = model_positions(params, chi, shifted, d_hat);
    const std::array<Eigen::Vector2d, kNp + 1> p_ltv = ltv_positions(*mpc, chi, shifted);
    // A random U and the LTV positions under it.
    Mpc::Decision u;
    for (int i = 0; i < Mpc::kDecision; ++i) u[i] = 2.0 * uni(rng);
    std::array<Input, kNp> tau_u;
    Input tau = tau_prev;
    for (int s = 0; s < kNp; ++s) {
      tau += u.segment<kInputDim>(kInputDim * s);
      tau_u[static_cast<std::size_t>(s)] = tau;
    }
    const std::array<Eigen::Vector2d, kNp + 1> x_u = ltv_positions(*mpc, chi, tau_u);
    const auto& qp = mpc->last_separation_problem();
    for (int j = 0; j < set.count; ++j) {
      const NeighbourPrediction& n = set.items[static_cast<std::size_t>(j)];
      const bool leader = n.role == VesselRole::kLeader;
      const double anchor = leader ? 1.0 : 0.5;
      const double margin = std::max(sep.planning_margin_m, sep.margin_speed_mps * kH);
      const double growth = std::min(n.age_s * sep.stale_speed_mps, 0.5 * sep.stale_acceleration_mps2 * n.age_s * n.age_s);
      const double buffer = anchor * (sep.separation_m + margin) + growth;
      const Eigen::Vector2d sight = n.position_m + n.age_s * n.velocity_mps - chi.head<2>();
      Eigen::Vector2d normal = sight.normalized();
      for (int t = 0; t < Steps::kCount; ++t) {
        const int step = Steps::step(t);
        const auto k_s = static_cast<std::size_t>(step);
        const Eigen::Vector2d q = n.position_m + (n.age_s + kH * step) * n.velocity_mps;
        const Eigen::Vector2d dq = q - p_hat[k_s];
        if (dq.norm() * anchor >= buffer) {
          normal = dq.normalized();
        } else {
          ++kept_normals;
        }
        const int row = j * Steps::kCount + t;
        const SeparationRow& sr = mpc->separation_rows()[static_cast<std::size_t>(row)];
        if (sr.neighbour < 0) continue;
        EXPECT_EQ(sr.step, step);
        // The last row also keeps the pair's coasting distance (its share of the closing speed).
        double row_buffer = buffer;
        if (t == Steps::kCount - 1) {
          const Eigen::Vector2d own_v = (p_hat[k_s] - p_hat[k_s - 1]) / kH;
          const double closing = normal.dot(own_v - n.velocity_mps);
          if (closing > 0.0) row_buffer += anchor * sep.braking_time_s * closing;
        }
        const double plane = normal.dot(p_hat[k_s] + anchor * dq) - row_buffer;
        const Eigen::Vector2d corrected = x_u[k_s] + (p_hat[k_s] - p_ltv[k_s]);
        const double truth = normal.dot(corrected) - plane;
        const int k = Mpc::kDecision + row;
        // A row held at its least violation (its neighbour's rows set the slack) is that much looser.
        const double value = qp.A.row(k).head<Mpc::kDecision>().dot(u) - qp.ubA[k] + sr.relaxed_m;
        EXPECT_NEAR(value, truth, 1e-9 * (1.0 + std::abs(truth))) << "trial " << trial << " row " << row;
        if (sr.relaxed_m > 0.0) ++relaxed;
        EXPECT_DOUBLE_EQ(qp.A(k, Mpc::kSlack),
                         sr.relaxed_m > 0.0 ? 0.0 : -separation_slack_weight<kNp>(step, sep.slack_weight_last));
        ++checked;
      }
    }
    EXPECT_EQ(r.separation_rows > 0, r.separation_rows == [&] {
      int used = 0;
      for (const SeparationRow& sr : mpc->separation_rows()) used += sr.neighbour >= 0 ? 1 : 0;
      return used;
    }());
  }
  EXPECT_GT(checked, 500);
  EXPECT_GT(kept_normals, 0) << "no row kept its normal: that branch is untested";
  RecordProperty("relaxed_rows", std::to_string(relaxed));
}

/// The beacon points are the plan through the vessel model: the applied inputs (then held),
/// rolled out at h from the state the step planned from.
TEST(Separation, TheBeaconPathIsThePlanThroughTheVesselModel) {
  const VesselParams params;
  auto mpc = std::make_unique<Mpc>(params, settings_for(VesselRole::kFollower));
  std::mt19937_64 rng(23);
  const Mpc::Reference ref = line_reference(Eigen::Vector2d(0.0, 4.0), Eigen::Vector2d(0.8, 0.32), 3.0);
  const State chi = perturbed(ref.chi[0], rng);
  const Input tau_prev(12.0, 0.1, 1.0);
  const Disturbance d_hat(0.4, -0.2, 0.01, 0.1);
  mpc->step(chi, tau_prev, ref, d_hat);
  std::array<Input, kNp> tau;
  for (int s = 0; s < kNp; ++s) tau[static_cast<std::size_t>(s)] = mpc->predicted_inputs()[static_cast<std::size_t>(s)];
  const std::array<Eigen::Vector2d, kNp + 1> truth = model_positions(params, chi, tau, d_hat);
  double ltv_off = 0.0;
  for (int s = 0; s <= kNp; ++s) {
    const auto k = static_cast<std::size_t>(s);
    EXPECT_LT((mpc->predicted_positions_m()[k] - truth[k]).norm(), 1e-12) << "step " << s;
    ltv_off = std::max(ltv_off, (mpc->predicted_states()[k].head<2>() - truth[k]).norm());
  }
  EXPECT_GT(ltv_off, 1e-3) << "the LTV prediction is not the model's: the test would not tell them apart";
}

/// KKT conditions of the QP with rows at the solver's answer, from the problem data alone.
template <class Problem, class Solver>
void expect_kkt(const Problem& qp, const Solver& solver) {
  const auto& x = solver.x();
  const auto stationarity = (qp.H * x + qp.g + solver.bound_multipliers() + qp.A.transpose() * solver.row_multipliers()).eval();
  const double scale = 1.0 + qp.g.template lpNorm<Eigen::Infinity>();
  EXPECT_LT(stationarity.template lpNorm<Eigen::Infinity>(), 1e-9 * scale);
  const auto ax = (qp.A * x).eval();
  const double tol = 1e-7;
  for (int i = 0; i < x.size(); ++i) {
    EXPECT_GE(x[i], qp.lb[i] - tol);
    EXPECT_LE(x[i], qp.ub[i] + tol);
    const double l = solver.bound_multipliers()[i];
    if (l > 0) {
      EXPECT_NEAR(x[i], qp.ub[i], tol);
    }
    if (l < 0) {
      EXPECT_NEAR(x[i], qp.lb[i], tol);
    }
  }
  for (int r = 0; r < ax.size(); ++r) {
    EXPECT_GE(ax[r], qp.lbA[r] - tol * (1 + std::abs(qp.lbA[r])));
    EXPECT_LE(ax[r], qp.ubA[r] + tol * (1 + std::abs(qp.ubA[r])));
    const double l = solver.row_multipliers()[r];
    if (l > 0) {
      EXPECT_NEAR(ax[r], qp.ubA[r], tol * (1 + std::abs(qp.ubA[r])));
    }
    if (l < 0) {
      EXPECT_NEAR(ax[r], qp.lbA[r], tol * (1 + std::abs(qp.lbA[r])));
    }
  }
}

TEST(Separation, RandomCasesSolveTheQpWithRowsToItsKktPointAndThePenaltyIsExact) {
  const VesselParams params;
  const MpcSettings settings = settings_for(VesselRole::kFollower);
  auto mpc = std::make_unique<Mpc>(params, settings);
  auto hard = std::make_unique<Mpc::SeparationSolver>();
  auto hard_qp = std::make_unique<Mpc::SeparationProblem>();
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  int with_rows = 0, active = 0, compared = 0, slack = 0, plain = 0, relaxed = 0;
  double worst_multiplier_sum = 0.0;
  // 400 cases: the braking term of the last rows makes most random encounters infeasible held hard.
  for (int trial = 0; trial < 400; ++trial) {
    const Mpc::Reference ref = line_reference(Eigen::Vector2d(0.0, 4.0), Eigen::Vector2d(0.8, 0.32), 2.0 + 0.5 * trial);
    const State chi = perturbed(ref.chi[0], rng);
    const Input tau_prev(12.0 + 5 * uni(rng), 0.3 * uni(rng), 2.0 * uni(rng));
    const NeighbourSet set = random_neighbours(rng, chi, 1 + trial % kMaxNeighbours);
    if (trial % 10 == 0) mpc->reset();
    const MpcStepReport r = mpc->step(chi, tau_prev, ref, Disturbance::Zero(), set);
    ASSERT_EQ(r.qp_status, qp::QpStatus::kOptimal) << "trial " << trial;
    ASSERT_FALSE(r.fallback);
    if (r.separation_rows == 0) continue;
    ++with_rows;
    active += r.separation_active > 0 ? 1 : 0;
    EXPECT_EQ(r.separation_qp_solved, r.separation_active > 0 || r.separation_slack > 0.0 || r.separation_qp_solved);
    if (r.separation_qp_solved) {
      expect_kkt(mpc->last_separation_problem(), mpc->separation_solver());
    } else {
      // Today's QP's solution kept every row: its KKT point, and the rows hold at it.
      expect_kkt(mpc->last_problem(), mpc->solver());
      const auto& sq = mpc->last_separation_problem();
      for (int row = 0; row < Mpc::kSeparationRows; ++row) {
        const int k = Mpc::kDecision + row;
        EXPECT_LE(sq.A.row(k).head<Mpc::kDecision>().dot(mpc->last_decision()), sq.ubA[k] + 1e-9);
      }
      ++plain;
    }
    // The same rows held hard (sigma fixed at 0): where that QP is feasible, the exact penalty
    // gives its solution and sigma = 0, since rho exceeds the weighted sum of its multipliers.
    *hard_qp = mpc->last_separation_problem();
    hard_qp->ub[Mpc::kSlack] = 0.0;
    if (hard->solve(*hard_qp) != qp::QpStatus::kOptimal) {
      EXPECT_GT(r.separation_slack, 0.0);
      ++slack;
      continue;
    }
    // (Weighted by each row's slack coefficient: 0 for a row held at its least violation.)
    double sum = 0.0;
    for (int row = 0; row < Mpc::kSeparationRows; ++row) {
      sum += std::abs(hard->row_multipliers()[Mpc::kDecision + row]) *
             std::abs(hard_qp->A(Mpc::kDecision + row, Mpc::kSlack));
    }
    worst_multiplier_sum = std::max(worst_multiplier_sum, sum);
    ASSERT_LT(sum, settings.separation.slack_penalty);
    EXPECT_LE(mpc->separation_solver().x()[Mpc::kSlack] * (r.separation_qp_solved ? 1.0 : 0.0), 1e-9);
    if (r.separation_relaxed_neighbours == 0) {
      EXPECT_LE(r.separation_slack, 1e-9);
    }
    relaxed += r.separation_relaxed_neighbours > 0 ? 1 : 0;
    EXPECT_LT((mpc->last_decision() - hard->x().head<Mpc::kDecision>()).template lpNorm<Eigen::Infinity>(), 1e-6);
    ++compared;
  }
  EXPECT_GT(with_rows, 100);
  EXPECT_GT(active, 20);
  EXPECT_GT(compared, 50);
  RecordProperty("worst_multiplier_sum", std::to_string(worst_multiplier_sum));
  RecordProperty("infeasible_hard", std::to_string(slack));
  RecordProperty("relaxed_then_feasible", std::to_string(relaxed));
  std::printf("with rows %d (today's QP kept them %d), active %d, compared %d (of them relaxed first %d), infeasible "
              "hard %d, largest weighted multiplier sum %.3g\n", with_rows, plain, active, compared, relaxed, slack,
              worst_multiplier_sum);
}

TEST(Separation, WithoutNeighboursInRangeTheStepIsTodaysBitForBit) {
  const VesselParams params;
  const MpcSettings settings = settings_for(VesselRole::kFollower);
  auto a = std::make_unique<Mpc>(params, settings);
  auto b = std::make_unique<Mpc>(params, settings);
  auto c = std::make_unique<Mpc>(params, settings);
  NeighbourSet none;
  NeighbourSet far;
  far.count = 3;
  for (int j = 0; j < 3; ++j) {
    far.items[static_cast<std::size_t>(j)] =
        straight_neighbour(Eigen::Vector2d(200.0 + 30 * j, -100.0), Eigen::Vector2d(0.0, 1.0), static_cast<std::uint8_t>(j), VesselRole::kLeader);
  }
  std::mt19937_64 rng(3);
  Input ta = Input(10.0, 0.0, 0.0), tb = ta, tc = ta;
  for (int k = 0; k < 300; ++k) {
    const Mpc::Reference ref = line_reference(Eigen::Vector2d(0.0, 4.0), Eigen::Vector2d(0.8, 0.32), 0.1 * k);
    const State chi = perturbed(ref.chi[0], rng);
    const MpcStepReport ra = a->step(chi, ta, ref, Disturbance::Zero());
    const MpcStepReport rb = b->step(chi, tb, ref, Disturbance::Zero(), none);
    const MpcStepReport rc = c->step(chi, tc, ref, Disturbance::Zero(), far);
    ASSERT_EQ(rc.separation_rows, 0);
    ASSERT_EQ(std::memcmp(ra.tau.data(), rb.tau.data(), sizeof(double) * kInputDim), 0) << k;
    ASSERT_EQ(std::memcmp(ra.tau.data(), rc.tau.data(), sizeof(double) * kInputDim), 0) << k;
    ASSERT_EQ(ra.qp_iterations, rc.qp_iterations);
    for (int s = 0; s < kNp + 2; ++s) {
      ASSERT_EQ(std::memcmp(a->predicted_states()[static_cast<std::size_t>(s)].data(),
                            c->predicted_states()[static_cast<std::size_t>(s)].data(), sizeof(double) * kStateDim), 0);
    }
    ta = ra.tau;
    tb = rb.tau;
    tc = rc.tau;
  }
}

/// One vessel of a closed loop: its MPC, its plant state, its path.
struct LoopVessel {
  std::unique_ptr<Mpc> mpc;
  State chi;
  Input tau = Input::Zero();
  LeaderPath path;
  std::uint8_t id = 0;
  VesselRole role = VesselRole::kFollower;
};

/// Closed loop of vessels exchanging beacons one period old (age h), the plant integrated by RK4
/// at 10 ms; returns the smallest centre distance over every substep. Every QP must be solved.
double closed_loop(std::vector<LoopVessel>& fleet, double duration_s, int* slack_steps = nullptr) {
  const VesselParams params;
  double closest = 1e9;
  std::vector<NeighbourPrediction> beacons(fleet.size());
  std::vector<bool> have(fleet.size(), false);
  const int steps = static_cast<int>(std::lround(duration_s / kH));
  for (int k = 0; k < steps; ++k) {
    const double t = k * kH;
    std::vector<NeighbourPrediction> next(fleet.size());
    for (std::size_t i = 0; i < fleet.size(); ++i) {
      LoopVessel& v = fleet[i];
      NeighbourSet set;
      for (std::size_t j = 0; j < fleet.size(); ++j) {
        if (j == i) continue;
        NeighbourPrediction n = have[j] ? beacons[j] : NeighbourPrediction{};
        if (!have[j]) {
          n.id = fleet[j].id;
          n.role = fleet[j].role;
          n.position_m = fleet[j].chi.head<2>();
          n.velocity_mps = earth_velocity_mps(fleet[j].chi);
        }
        set.items[static_cast<std::size_t>(set.count++)] = n;
      }
      const Mpc::Reference ref = test::reference_along<kNp>(v.path, t, kH);
      const MpcStepReport r = v.mpc->step(v.chi, v.tau, ref, Disturbance::Zero(), set);
      EXPECT_EQ(r.qp_status, qp::QpStatus::kOptimal) << "vessel " << i << " t " << t;
      EXPECT_FALSE(r.fallback);
      if (slack_steps != nullptr && r.separation_slack > 1e-9) ++*slack_steps;
      v.tau = r.tau;
      next[i] = beacon_of(*v.mpc, v.chi, v.id, v.role, kH);
    }
    beacons = next;
    std::fill(have.begin(), have.end(), true);
    for (int sub = 0; sub < 10; ++sub) {
      for (LoopVessel& v : fleet) v.chi = rk4_step(params, v.chi, v.tau, DisturbanceSource{}, t + 0.01 * sub, 0.01);
      for (std::size_t i = 0; i < fleet.size(); ++i) {
        for (std::size_t j = i + 1; j < fleet.size(); ++j) {
          closest = std::min(closest, (fleet[i].chi.head<2>() - fleet[j].chi.head<2>()).norm());
        }
      }
    }
  }
  return closest;
}

LoopVessel vessel_on(const LeaderPath& path, std::uint8_t id, VesselRole role) {
  LoopVessel v;
  v.mpc = std::make_unique<Mpc>(VesselParams{}, settings_for(role));
  v.path = path;
  const Mpc::Reference ref = test::reference_along<kNp>(path, 0.0, kH);
  v.chi = ref.chi[0];
  v.tau = ref.tau[0];
  v.id = id;
  v.role = role;
  return v;
}

TEST(Separation, TwoVesselsHeadOnKeepTheSafetyDistanceAndPass) {
  for (const VesselRole second : {VesselRole::kFollower, VesselRole::kLeader}) {
    std::vector<LoopVessel> fleet;
    // Paths 0.4 m apart, head on: without rows they would pass 0.4 m from each other at t = 15 s.
    fleet.push_back(vessel_on(LeaderPath::line(Eigen::Vector2d(-12.0, 0.2), Eigen::Vector2d(0.8, 0.0)), 1, VesselRole::kFollower));
    fleet.push_back(vessel_on(LeaderPath::line(Eigen::Vector2d(12.0, -0.2), Eigen::Vector2d(-0.8, 0.0)), 2, second));
    const double closest = closed_loop(fleet, 35.0);
    EXPECT_GE(closest, 2.5) << "second vessel leader: " << (second == VesselRole::kLeader);
    // Resolved: each got past the other and back near its path.
    EXPECT_GT(fleet[0].chi[kX], 5.0);
    EXPECT_LT(fleet[1].chi[kX], -5.0);
    std::printf("head-on (second %s): closest %.3f m, end y %.2f / %.2f m\n",
                second == VesselRole::kLeader ? "leader" : "follower", closest, fleet[0].chi[kY], fleet[1].chi[kY]);
  }
}

TEST(Separation, CrossingPathsKeepTheSafetyDistance) {
  for (const VesselRole second : {VesselRole::kFollower, VesselRole::kLeader}) {
    std::vector<LoopVessel> fleet;
    // At right angles, both at the crossing point at t = 12.5 s.
    fleet.push_back(vessel_on(LeaderPath::line(Eigen::Vector2d(-10.0, 0.0), Eigen::Vector2d(0.8, 0.0)), 1, VesselRole::kFollower));
    fleet.push_back(vessel_on(LeaderPath::line(Eigen::Vector2d(0.0, -10.0), Eigen::Vector2d(0.0, 0.8)), 2, second));
    const double closest = closed_loop(fleet, 30.0);
    EXPECT_GE(closest, 2.5);
    std::printf("crossing (second %s): closest %.3f m\n", second == VesselRole::kLeader ? "leader" : "follower", closest);
  }
}

TEST(Separation, ThreeVesselsMeetingAtOnePoint) {
  std::vector<LoopVessel> fleet;
  fleet.push_back(vessel_on(LeaderPath::line(Eigen::Vector2d(-10.0, 0.0), Eigen::Vector2d(0.8, 0.0)), 1, VesselRole::kFollower));
  fleet.push_back(vessel_on(LeaderPath::line(Eigen::Vector2d(0.3, -10.0), Eigen::Vector2d(0.0, 0.8)), 2, VesselRole::kFollower));
  fleet.push_back(vessel_on(LeaderPath::line(Eigen::Vector2d(-0.3, 10.0), Eigen::Vector2d(0.0, -0.8)), 3, VesselRole::kLeader));
  const double closest = closed_loop(fleet, 30.0);
  EXPECT_GE(closest, 2.5);
  std::printf("three meeting: closest %.3f m\n", closest);
}

TEST(Separation, VesselsStartedInsideTheBufferGetASolvedQpAndSeparate) {
  // Two followers 1 m apart on parallel paths 1 m apart: the rows cannot hold at first.
  std::vector<LoopVessel> fleet;
  fleet.push_back(vessel_on(LeaderPath::line(Eigen::Vector2d(0.0, 0.5), Eigen::Vector2d(0.8, 0.0)), 1, VesselRole::kFollower));
  fleet.push_back(vessel_on(LeaderPath::line(Eigen::Vector2d(0.0, -0.5), Eigen::Vector2d(0.8, 0.0)), 2, VesselRole::kFollower));
  int slack_steps = 0;
  closed_loop(fleet, 15.0, &slack_steps);
  EXPECT_GT(slack_steps, 0);  // the defined answer was needed ...
  const double end = (fleet[0].chi.head<2>() - fleet[1].chi.head<2>()).norm();
  EXPECT_GE(end, 2.5 - 1e-3);  // ... and they are apart
  std::printf("started 1 m apart: %d steps with slack, distance at 15 s %.3f m\n", slack_steps, end);

  // A follower 1 m from the leader's path: the follower takes the whole buffer.
  const VesselParams params;
  auto mpc = std::make_unique<Mpc>(params, settings_for(VesselRole::kFollower));
  const LeaderPath path = LeaderPath::line(Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(0.8, 0.0));
  State chi = test::reference_along<kNp>(path, 0.0, kH).chi[0];
  Input tau = test::reference_along<kNp>(path, 0.0, kH).tau[0];
  double first_slack = 0.0;
  for (int k = 0; k < 150; ++k) {
    const double t = k * kH;
    NeighbourSet set;
    set.count = 1;
    set.items[0] = straight_neighbour(Eigen::Vector2d(0.8 * t, 1.0), Eigen::Vector2d(0.8, 0.0), 0, VesselRole::kLeader);
    const MpcStepReport r = mpc->step(chi, tau, test::reference_along<kNp>(path, t, kH), Disturbance::Zero(), set);
    ASSERT_EQ(r.qp_status, qp::QpStatus::kOptimal) << t;
    ASSERT_FALSE(r.fallback);
    if (k == 0) first_slack = r.separation_slack;
    tau = r.tau;
    for (int sub = 0; sub < 10; ++sub) chi = rk4_step(params, chi, tau, DisturbanceSource{}, t + 0.01 * sub, 0.01);
  }
  EXPECT_GT(first_slack, 0.0);
  EXPECT_LE(chi[kY], 1.0 - 2.5 + 0.05);  // on its side of the leader, the whole buffer away
  std::printf("follower 1 m from the leader: first slack %.3f, y at 15 s %.3f m\n", first_slack, chi[kY]);
}

TEST(Separation, StepsWithEightNeighboursWithoutHeapAllocation) {
  const VesselParams params;
  auto mpc = std::make_unique<Mpc>(params, settings_for(VesselRole::kFollower));
  std::mt19937_64 rng(7);
  std::array<Mpc::Reference, 4> refs;
  std::array<NeighbourSet, 4> sets;
  for (int i = 0; i < 4; ++i) {
    refs[static_cast<std::size_t>(i)] = line_reference(Eigen::Vector2d(0.0, 4.0), Eigen::Vector2d(0.8, 0.32), 3.0 * i);
    sets[static_cast<std::size_t>(i)] = random_neighbours(rng, refs[static_cast<std::size_t>(i)].chi[0], kMaxNeighbours);
  }
  usv::test::AllocationCounter counter;
  Eigen::internal::set_is_malloc_allowed(false);
  Input tau = refs[0].tau[0];
  int optimal = 0, rows = 0;
  for (int k = 0; k < 400; ++k) {
    const auto i = static_cast<std::size_t>(k % 4);
    const MpcStepReport r = mpc->step(perturbed(refs[i].chi[0], rng), tau, refs[i], Disturbance::Zero(), sets[i]);
    optimal += r.qp_status == qp::QpStatus::kOptimal ? 1 : 0;
    rows += r.separation_rows > 0 ? 1 : 0;
    tau = r.tau;
  }
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(counter.allocations(), 0u);
  EXPECT_EQ(optimal, 400);
  EXPECT_EQ(rows, 400);
}

}  // namespace
}  // namespace usv::mpc
