// The MPC's safety nets: the terminal-law fallback when the QP is not solved, and the statuses of
// the matrix-equation solvers when they cannot converge (closed forms where they exist).
#include <gtest/gtest.h>

#include <cmath>

#include "common/angles.hpp"
#include "formation/leader_path.hpp"
#include "mpc/qih_mpc.hpp"
#include "mpc/riccati.hpp"
#include "mpc_test_reference.hpp"

namespace usv::mpc {
namespace {

using Mat1 = Eigen::Matrix<double, 1, 1>;

TEST(DarePaths, OneDoublingIsNotConvergedButStillReturnsAFiniteGain) {
  Mat1 x, k;
  EXPECT_EQ((solve_dare<1, 1>(Mat1(1.2), Mat1(0.5), Mat1(2.0), Mat1(0.7), x, k, 1)),
            MatrixEquationStatus::kNotConverged);
  EXPECT_TRUE(std::isfinite(x(0, 0)));
  EXPECT_TRUE(std::isfinite(k(0, 0)));
}

TEST(LyapunovPaths, TooFewDoublingsOrASpectralRadiusOfOneIsNotConverged) {
  // a = 0.9 I: P = q / (1 - 0.81) in closed form; three doublings (8 terms) are not enough.
  const Eigen::Matrix2d a = 0.9 * Eigen::Matrix2d::Identity();
  const Eigen::Matrix2d q = Eigen::Matrix2d::Identity();
  Eigen::Matrix2d p;
  EXPECT_EQ(solve_discrete_lyapunov<2>(a, q, p, 3), MatrixEquationStatus::kNotConverged);
  ASSERT_EQ(solve_discrete_lyapunov<2>(a, q, p), MatrixEquationStatus::kConverged);
  EXPECT_NEAR(p(0, 0), 1.0 / (1.0 - 0.81), 1e-12);
  EXPECT_NEAR(p(0, 1), 0.0, 1e-15);
  // a = I: the series q + q + ... diverges although every partial sum is finite.
  EXPECT_EQ(solve_discrete_lyapunov<2>(Eigen::Matrix2d::Identity(), q, p), MatrixEquationStatus::kNotConverged);
  // Spectral radius 1.01 overflows: not finite (never converged).
  EXPECT_EQ(solve_discrete_lyapunov<2>(1.01 * Eigen::Matrix2d::Identity(), q, p), MatrixEquationStatus::kNotFinite);
}

TEST(TerminalLevelPaths, RowsWithoutSpreadDoNotLimitAndANonPositiveBoundGivesZero) {
  // a = min_i b_i^2 / spread_i over the rows with a positive spread.
  Eigen::Vector3d spreads(0.0, 2.0, 8.0);
  Eigen::Vector3d bounds(1.0, 2.0, 2.0);
  EXPECT_DOUBLE_EQ(ellipsoid_level_from_spreads<3>(spreads, bounds), 0.5);  // min(4/2, 4/8)
  spreads << 0.0, 0.0, 0.0;
  EXPECT_EQ(ellipsoid_level_from_spreads<3>(spreads, bounds), __builtin_huge_val());
  spreads << 1.0, 2.0, 8.0;
  bounds << 1.0, 0.0, 2.0;
  EXPECT_EQ(ellipsoid_level_from_spreads<3>(spreads, bounds), 0.0);
}

constexpr int kPathsNp = 7;
using Mpc = QihMpc<kPathsNp, kPathsNp>;

TEST(QihMpcPaths, FallsBackToTheTerminalLawWhenTheQpIsNotSolved) {
  const VesselParams params;
  MpcSettings settings;
  settings.q_diagonal << 1000, 1000, 1000, 1000, 100, 100, 100, 100;
  const Mpc::Reference ref = test::reference_along<kPathsNp>(
      LeaderPath::line(Eigen::Vector2d(0.0, 4.0), Eigen::Vector2d(0.8, 0.32)), 10.0);
  State chi = ref.chi[0];
  chi[kX] += 8.0;  // far off: the unconstrained optimum violates the increment bounds
  chi[kPsi] += 2.0 * kPi + 0.3;  // another turn of the heading, which the law must unwrap
  const Input tau_prev = ref.tau[0] + Input(2.0, 0.2, -0.5);

  Mpc solved(params, settings);
  const MpcStepReport normal = solved.step(chi, tau_prev, ref, Disturbance::Zero());
  ASSERT_EQ(normal.qp_status, qp::QpStatus::kOptimal);
  ASSERT_FALSE(normal.fallback);
  ASSERT_GT(normal.qp_iterations, 0);  // the limits are active: a zero cap cannot solve it

  settings.qp.max_iterations = 0;
  Mpc capped(params, settings);
  const MpcStepReport r = capped.step(chi, tau_prev, ref, Disturbance::Zero());
  EXPECT_EQ(r.qp_status, qp::QpStatus::kIterationLimit);
  EXPECT_TRUE(r.fallback);
  // dtau = K xi(k), xi = (chi - chi_d, tau_prev - tau_d) with the heading error wrapped, then limited.
  Eigen::Matrix<double, kXiDim, 1> xi0;
  xi0 << chi - ref.chi[0], tau_prev - ref.tau[0];
  xi0[kPsi] = wrap_angle_rad(xi0[kPsi]);
  EXPECT_NEAR(xi0[kPsi], 0.3, 1e-12);
  const Input expected = apply_input_limits(settings.limits, tau_prev + capped.terminal_gain() * xi0, tau_prev);
  EXPECT_LE((r.tau - expected).lpNorm<Eigen::Infinity>(), 1e-9) << r.tau.transpose() << " vs " << expected.transpose();
  EXPECT_LE((r.dtau - (r.tau - tau_prev)).lpNorm<Eigen::Infinity>(), 1e-12);
  EXPECT_TRUE(within_input_limits(settings.limits, r.tau, tau_prev, 1e-9));
  EXPECT_LE((capped.predicted_inputs()[0] - r.tau).lpNorm<Eigen::Infinity>(), 1e-12);
  // The same terminal ingredients as the solved controller (they do not depend on the QP).
  EXPECT_LE((capped.terminal_gain() - solved.terminal_gain()).lpNorm<Eigen::Infinity>(), 1e-12);
}

}  // namespace
}  // namespace usv::mpc
