#include <gtest/gtest.h>

#include <random>

#include "alloc_counter.hpp"
#include "formation/desired_state.hpp"
#include "formation/leader_path.hpp"
#include "mpc/qih_mpc.hpp"
#include "mpc_test_reference.hpp"
#include "test_linalg.hpp"

namespace usv::mpc {
namespace {

constexpr int kNp = 7;
constexpr int kNc = 7;
using Mpc = QihMpc<kNp, kNc>;

MpcSettings case1_settings(Linearization lin) {
  MpcSettings s;
  s.q_diagonal << 1000, 1000, 1000, 1000, 100, 100, 100, 100;
  s.linearization = lin;
  return s;
}

Mpc::Reference line_reference(double t0) {
  return test::reference_along<kNp>(LeaderPath::line(Eigen::Vector2d(0.0, 4.0), Eigen::Vector2d(0.8, 0.32)), t0);
}

State perturbed(const State& x, std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  State out = x;
  out[kX] += 0.5 * n(rng);
  out[kY] += 0.5 * n(rng);
  out[kPhi] += 0.02 * n(rng);
  out[kPsi] += 0.2 * n(rng);
  out[kU] += 0.1 * n(rng);
  out[kV] += 0.05 * n(rng);
  out[kR] += 0.05 * n(rng);
  return out;
}

class Condensing : public ::testing::TestWithParam<Linearization> {};

TEST_P(Condensing, CondensedCostAndConstraintsEqualADirectRollout) {
  const VesselParams params;
  const MpcSettings settings = case1_settings(GetParam());
  Mpc mpc(params, settings);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const Mpc::Reference ref = line_reference(5.0 + trial);
    const State chi = perturbed(ref.chi[0], rng);
    const Input tau_prev(12.0 + 5 * uni(rng), 0.3 * uni(rng), 2.0 * uni(rng));
    const Disturbance d_hat(uni(rng), uni(rng), 0.1 * uni(rng), 0.5 * uni(rng));
    mpc.step(chi, tau_prev, ref, d_hat);
    const Mpc::Problem& qp = mpc.last_problem();
    for (int k = 0; k < 10; ++k) {
      Mpc::Decision u;
      for (int i = 0; i < Mpc::kDecision; ++i) u[i] = 3.0 * uni(rng);
      // Direct rollout of the incremental model x(s+1) = A x(s) + B tau(s) + c(s).
      State x = chi;
      Input tau = tau_prev;
      double cost = 0.0;
      const Eigen::Matrix<double, kStateDim, kStateDim> q = settings.q_diagonal.asDiagonal();
      for (int s = 0; s < kNp; ++s) {
        if (s < kNc) {
          const Input dtau = u.segment<kInputDim>(kInputDim * s);
          cost += dtau.dot(settings.r_diagonal.cwiseProduct(dtau));
          tau += dtau;
          // Absolute input = row s of the cumulative-sum constraints.
          EXPECT_LT((qp.A.middleRows<kInputDim>(kInputDim * s) * u - (tau - tau_prev)).norm(), 1e-12);
        }
        x = mpc.model_a() * x + mpc.model_b() * tau + mpc.model_c()[s];
        if (s + 1 < kNp) {
          const State e = x - ref.chi[s + 1];
          cost += e.dot(q * e);
        }
      }
      Eigen::Matrix<double, kXiDim, 1> xi;
      xi << x - ref.chi[kNp], tau - ref.tau[kNp - 1];
      cost += xi.dot(mpc.terminal_weight() * xi);
      // Constant part: the cost at U = 0.
      State x0 = chi;
      double cost0 = 0.0;
      for (int s = 0; s < kNp; ++s) {
        x0 = mpc.model_a() * x0 + mpc.model_b() * tau_prev + mpc.model_c()[s];
        if (s + 1 < kNp) cost0 += (x0 - ref.chi[s + 1]).dot(q * (x0 - ref.chi[s + 1]));
      }
      Eigen::Matrix<double, kXiDim, 1> xi0;
      xi0 << x0 - ref.chi[kNp], tau_prev - ref.tau[kNp - 1];
      cost0 += xi0.dot(mpc.terminal_weight() * xi0);
      const double condensed = 0.5 * u.dot(qp.H * u) + qp.g.dot(u) + cost0;
      EXPECT_NEAR(condensed, cost, 1e-9 * std::max(1.0, std::abs(cost))) << "trial " << trial;
      EXPECT_LT((mpc.free_response()[kNp] + mpc.sensitivity(kNp) * u - x).norm(), 1e-9);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(BothLinearizations, Condensing,
                         ::testing::Values(Linearization::kCurrentState, Linearization::kDesired));

TEST(TerminalIngredients, ResidualsStabilityAndConsistencyOnTheVesselModel) {
  const VesselParams params;
  Mpc mpc(params, case1_settings(Linearization::kCurrentState));
  const Mpc::Reference ref = line_reference(10.0);
  const MpcStepReport report = mpc.step(ref.chi[0], ref.tau[0], ref, Disturbance::Zero());
  ASSERT_EQ(report.dare_status, MatrixEquationStatus::kConverged);
  ASSERT_EQ(report.lyapunov_status, MatrixEquationStatus::kConverged);
  const auto& a = mpc.augmented_a();
  const auto& b = mpc.augmented_b();
  const auto& k = mpc.terminal_gain();
  const auto& p = mpc.terminal_weight();
  Eigen::Matrix<double, kXiDim, kXiDim> q_bar = Eigen::Matrix<double, kXiDim, kXiDim>::Identity();
  q_bar.diagonal().head<kStateDim>() = case1_settings(Linearization::kCurrentState).q_diagonal;
  const Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  const Eigen::Matrix<double, kXiDim, kXiDim> closed = a + b * k;
  // Lyapunov residual (Eq. 14, mu = 1) ...
  const Eigen::Matrix<double, kXiDim, kXiDim> lyap = closed.transpose() * p * closed - p + q_bar + k.transpose() * r * k;
  EXPECT_LT(lyap.norm() / p.norm(), 1e-9);
  // ... the DARE residual of the same P (mu = 1 makes them one matrix) ...
  const Eigen::Matrix<double, kXiDim, kXiDim> dare =
      a.transpose() * p * a - p - a.transpose() * p * b * (r + b.transpose() * p * b).inverse() * b.transpose() * p * a + q_bar;
  EXPECT_LT(dare.norm() / p.norm(), 1e-9);
  // ... and a stable closed loop.
  const double rho = usv::test::spectral_radius(closed);
  EXPECT_LT(rho, 1.0);
}

TEST(TerminalIngredients, TerminalLawRespectsTheLimitsOnTheEllipsoid) {
  const VesselParams params;
  const MpcSettings settings = case1_settings(Linearization::kCurrentState);
  Mpc mpc(params, settings);
  const Mpc::Reference ref = line_reference(10.0);
  mpc.step(ref.chi[0], ref.tau[0], ref, Disturbance::Zero());
  const double a = mpc.terminal_level();
  ASSERT_GT(a, 0.0);
  const Eigen::LLT<Eigen::Matrix<double, kXiDim, kXiDim>> llt(mpc.terminal_weight());
  const Eigen::Matrix<double, kXiDim, kXiDim> l_inv_t =
      llt.matrixU().solve(Eigen::Matrix<double, kXiDim, kXiDim>::Identity());  // maps the unit sphere onto P
  std::mt19937_64 rng(2);
  std::normal_distribution<double> n(0.0, 1.0);
  const Input& tau_ref = ref.tau[kNp - 1];
  for (int trial = 0; trial < 2000; ++trial) {
    Eigen::Matrix<double, kXiDim, 1> z;
    for (int i = 0; i < kXiDim; ++i) z[i] = n(rng);
    const Eigen::Matrix<double, kXiDim, 1> xi = std::sqrt(a) * l_inv_t * z.normalized();
    ASSERT_NEAR(xi.dot(mpc.terminal_weight() * xi), a, 1e-9 * a);
    const Input dtau = mpc.terminal_gain() * xi;
    const Input tau = tau_ref + xi.tail<kInputDim>() + dtau;
    for (int i = 0; i < kInputDim; ++i) {
      EXPECT_LE(std::abs(dtau[i]), settings.limits.dtau_max[i] * (1 + 1e-9));
      EXPECT_LE(tau[i], settings.limits.tau_max[i] + 1e-9);
      EXPECT_GE(tau[i], settings.limits.tau_min[i] - 1e-9);
    }
  }
}

TEST(QihMpc, StepsWithoutHeapAllocation) {
  const VesselParams params;
  Mpc mpc(params, case1_settings(Linearization::kCurrentState));
  std::mt19937_64 rng(5);
  std::array<Mpc::Reference, 8> refs;
  for (int i = 0; i < 8; ++i) refs[i] = line_reference(3.0 * i);
  usv::test::AllocationCounter counter;
  Eigen::internal::set_is_malloc_allowed(false);
  Input tau = refs[0].tau[0];
  int optimal = 0;
  for (int k = 0; k < 2000; ++k) {
    const Mpc::Reference& ref = refs[static_cast<std::size_t>(k % 8)];
    const MpcStepReport r = mpc.step(perturbed(ref.chi[0], rng), tau, ref, Disturbance::Zero());
    optimal += r.qp_status == qp::QpStatus::kOptimal ? 1 : 0;
    tau = r.tau;
  }
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(counter.allocations(), 0u);
  EXPECT_EQ(optimal, 2000);
}

TEST(QihMpc, AppliedInputRespectsTheLimitsFromAnyStart) {
  const VesselParams params;
  const MpcSettings settings = case1_settings(Linearization::kCurrentState);
  Mpc mpc(params, settings);
  std::mt19937_64 rng(9);
  const Mpc::Reference ref = line_reference(20.0);
  for (int k = 0; k < 300; ++k) {
    State chi = perturbed(ref.chi[0], rng);
    chi[kX] += 10.0 * std::sin(k);  // far from the reference: many active limits
    const Input prev(50.0 * (k % 3) / 2.0, -10.0 + (k % 21), -10.0 + (k % 11) * 2.0);
    const MpcStepReport r = mpc.step(chi, prev, ref, Disturbance::Zero());
    EXPECT_TRUE(within_input_limits(settings.limits, r.tau, prev, 1e-7)) << r.tau.transpose() << " from " << prev.transpose();
  }
}

}  // namespace
}  // namespace usv::mpc
