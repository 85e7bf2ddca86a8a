// Structured condensing (condensing.hpp) against the dense textbook construction, and the
// heading rotation and reuse of the terminal ingredients (heading_rotation.hpp, qih_mpc.hpp)
// against a direct solve at the vessel's heading.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "formation/desired_state.hpp"
#include "formation/leader_path.hpp"
#include "model/vessel_model.hpp"
#include "mpc/condensing.hpp"
#include "mpc/qih_mpc.hpp"
#include "mpc_test_reference.hpp"

namespace usv::mpc {
namespace {

template <int Rows, int Cols>
Eigen::Matrix<double, Rows, Cols> random_matrix(std::mt19937_64& rng, double scale) {
  std::uniform_real_distribution<double> uni(-scale, scale);
  Eigen::Matrix<double, Rows, Cols> m;
  for (int i = 0; i < Rows; ++i)
    for (int j = 0; j < Cols; ++j) m(i, j) = uni(rng);
  return m;
}

/// H and g from explicit sensitivity matrices dx(s)/dU, built by simulating unit increments
/// (dynamic-size: the truth needs no speed, and keeps this file quick to compile).
void dense_condensing(int np, int nc, const StateJacobian& a, const InputJacobian& b, const State& q, const Input& r,
                      const Eigen::MatrixXd& p, const std::vector<State>& free_error, const Input& tau_error,
                      Eigen::MatrixXd& h, Eigen::VectorXd& g) {
  const int nu = 3 * nc;
  std::vector<Eigen::MatrixXd> sens(static_cast<std::size_t>(np + 1), Eigen::MatrixXd::Zero(kStateDim, nu));
  for (int col = 0; col < nu; ++col) {
    // Response of x to a unit increment in decision `col` (tau held from its step on).
    State x = State::Zero();
    Input tau = Input::Zero();
    for (int s = 0; s < np; ++s) {
      if (col / 3 == s) tau[col % 3] = 1.0;
      x = a * x + b * tau;
      sens[static_cast<std::size_t>(s + 1)].col(col) = x;
    }
  }
  h = Eigen::MatrixXd::Zero(nu, nu);
  g = Eigen::VectorXd::Zero(nu);
  const Eigen::MatrixXd qm = q.asDiagonal();
  for (int s = 1; s < np; ++s) {
    const Eigen::MatrixXd& ss = sens[static_cast<std::size_t>(s)];
    h += ss.transpose() * qm * ss;
    g += ss.transpose() * qm * free_error[static_cast<std::size_t>(s)];
  }
  Eigen::MatrixXd xi_sens = Eigen::MatrixXd::Zero(kXiDim, nu);
  xi_sens.topRows(kStateDim) = sens[static_cast<std::size_t>(np)];
  for (int i = 0; i < nc; ++i) xi_sens.block(kStateDim, 3 * i, 3, 3).setIdentity();
  Eigen::VectorXd xi_free(kXiDim);
  xi_free << free_error[static_cast<std::size_t>(np)], tau_error;
  h += xi_sens.transpose() * p * xi_sens;
  g += xi_sens.transpose() * p * xi_free;
  for (int i = 0; i < nc; ++i) h.block(3 * i, 3 * i, 3, 3) += Eigen::Matrix3d(r.asDiagonal());
  h *= 2.0;
  g *= 2.0;
}

template <int Np, int Nc>
void expect_structured_equals_dense(unsigned seed) {
  std::mt19937_64 rng(seed);
  for (int trial = 0; trial < 10; ++trial) {
    const StateJacobian a = StateJacobian::Identity() + random_matrix<8, 8>(rng, 0.15);
    const InputJacobian b = random_matrix<8, 3>(rng, 0.5);
    const State q = random_matrix<8, 1>(rng, 1.0).cwiseAbs() * 100.0;
    const Input r = random_matrix<3, 1>(rng, 1.0).cwiseAbs() + Input::Constant(0.1);
    const Eigen::Matrix<double, kXiDim, kXiDim> l = random_matrix<kXiDim, kXiDim>(rng, 1.0);
    const Eigen::Matrix<double, kXiDim, kXiDim> p =
        l * l.transpose() + Eigen::Matrix<double, kXiDim, kXiDim>::Identity();
    std::array<State, Np + 1> e;
    for (State& x : e) x = random_matrix<8, 1>(rng, 2.0);
    const Input tau_error = random_matrix<3, 1>(rng, 5.0);
    Eigen::MatrixXd h_dense;
    Eigen::VectorXd g_dense;
    dense_condensing(Np, Nc, a, b, q, r, p, std::vector<State>(e.begin(), e.end()), tau_error, h_dense, g_dense);
    Eigen::Matrix<double, 3 * Nc, 3 * Nc> h;
    Eigen::Matrix<double, 3 * Nc, 1> g;
    std::array<InputJacobian, Np + 1> s;
    step_responses<Np>(a, b, s);
    condensed_cost<Np, Nc>(s, q, r, p, e, tau_error, h, g);
    EXPECT_LT((h - h_dense).norm(), 1e-10 * h_dense.norm()) << "trial " << trial;
    EXPECT_LT((g - g_dense).norm(), 1e-10 * g_dense.norm()) << "trial " << trial;
    EXPECT_EQ((h - h.transpose()).norm(), 0.0);
  }
}

TEST(StructuredCondensing, EqualsTheDenseConstructionWithFullControlHorizon) {
  expect_structured_equals_dense<7, 7>(3);
  expect_structured_equals_dense<20, 20>(4);
}

TEST(StructuredCondensing, EqualsTheDenseConstructionWithMoveBlocking) {
  expect_structured_equals_dense<12, 5>(5);
  expect_structured_equals_dense<40, 20>(6);
  expect_structured_equals_dense<6, 1>(7);
}

constexpr int kCondensingNp = 7;
using Mpc = QihMpc<kCondensingNp, kCondensingNp>;

Mpc::Reference circle_reference(double t0, double speed_scale) {
  return test::reference_along<kCondensingNp>(LeaderPath::circle(Eigen::Vector2d(0.0, 0.0), 8.0, 0.1 * speed_scale, 0.0), t0);
}

MpcSettings settings_with(TerminalReuse reuse) {
  MpcSettings s;
  s.q_diagonal << 1000, 1000, 2000, 1000, 100, 100, 100, 100;
  s.terminal_reuse = reuse;
  return s;
}

TEST(TerminalRotation, EqualsTheDirectSolveAtTheVesselsHeading) {
  const VesselParams params;
  Mpc mpc(params, settings_with(TerminalReuse{}));
  for (double t0 : {3.0, 40.0, 90.0, 150.0}) {  // headings all around the circle
    const Mpc::Reference ref = circle_reference(t0, 1.0);
    const MpcStepReport report = mpc.step(ref.chi[0], ref.tau[0], ref, Disturbance::Zero());
    ASSERT_TRUE(report.terminal_recomputed);
    // Direct: the augmented model linearized at the reference itself, heading included.
    State lin = ref.chi[0];
    lin[kPhi] = 0.0;  // max_linearization_roll_rad = 0
    lin[kU] = std::max(lin[kU], 0.2);
    const StateJacobian ad = StateJacobian::Identity() + 0.1 * vessel_state_jacobian(params, lin);
    Eigen::Matrix<double, kXiDim, kXiDim> phi = Eigen::Matrix<double, kXiDim, kXiDim>::Zero();
    phi.topLeftCorner<8, 8>() = ad;
    phi.topRightCorner<8, 3>() = 0.1 * vessel_input_jacobian(params);
    phi.bottomRightCorner<3, 3>().setIdentity();
    Eigen::Matrix<double, kXiDim, 3> m;
    m << 0.1 * vessel_input_jacobian(params), Eigen::Matrix3d::Identity();
    EXPECT_LT((mpc.augmented_a() - phi).norm(), 1e-13 * phi.norm());
    EXPECT_LT((mpc.augmented_b() - m).norm(), 1e-15);
    Eigen::Matrix<double, kXiDim, kXiDim> q_bar = Eigen::Matrix<double, kXiDim, kXiDim>::Identity();
    q_bar.diagonal().head<8>() = settings_with(TerminalReuse{}).q_diagonal;
    Eigen::Matrix<double, kXiDim, kXiDim> x;
    Eigen::Matrix<double, 3, kXiDim> k;
    const MatrixEquationStatus status = solve_dare<kXiDim, 3>(phi, m, q_bar, Eigen::Matrix3d::Identity(), x, k);
    ASSERT_EQ(status, MatrixEquationStatus::kConverged);
    EXPECT_LT((mpc.terminal_weight() - x).norm(), 1e-9 * x.norm()) << "t0 " << t0;
    EXPECT_LT((mpc.terminal_gain() - k).norm(), 1e-9 * k.norm()) << "t0 " << t0;
  }
}

TEST(TerminalReuse, RecomputesOnlyWhenTheLinearizationPointMovesBeyondTheTolerance) {
  const VesselParams params;
  TerminalReuse reuse;
  reuse.enabled = true;
  reuse.speed_mps = 0.01;
  reuse.rate_radps = 0.002;
  reuse.roll_rad = 0.002;
  Mpc mpc(params, settings_with(reuse));
  const Mpc::Reference ref = circle_reference(10.0, 1.0);
  EXPECT_TRUE(mpc.step(ref.chi[0], ref.tau[0], ref, Disturbance::Zero()).terminal_recomputed);
  // Further along the circle: another heading, same speeds and rates: reused, and rotated right.
  const Mpc::Reference later = circle_reference(30.0, 1.0);
  const MpcStepReport reused = mpc.step(later.chi[0], later.tau[0], later, Disturbance::Zero());
  EXPECT_FALSE(reused.terminal_recomputed);
  Mpc fresh(params, settings_with(TerminalReuse{}));
  fresh.step(later.chi[0], later.tau[0], later, Disturbance::Zero());
  EXPECT_LT((mpc.terminal_weight() - fresh.terminal_weight()).norm(), 1e-9 * fresh.terminal_weight().norm());
  EXPECT_DOUBLE_EQ(mpc.terminal_level(), fresh.terminal_level());
  // A faster circle moves u and r beyond the tolerance: recomputed.
  const Mpc::Reference faster = circle_reference(30.0, 1.5);
  EXPECT_TRUE(mpc.step(faster.chi[0], faster.tau[0], faster, Disturbance::Zero()).terminal_recomputed);
  // reset() forgets them.
  mpc.reset();
  EXPECT_TRUE(mpc.step(faster.chi[0], faster.tau[0], faster, Disturbance::Zero()).terminal_recomputed);
}

TEST(TerminalReuse, DisabledRecomputesAtEveryStep) {
  const VesselParams params;
  Mpc mpc(params, settings_with(TerminalReuse{}));
  const Mpc::Reference ref = circle_reference(10.0, 1.0);
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(mpc.step(ref.chi[0], ref.tau[0], ref, Disturbance::Zero()).terminal_recomputed);
}

}  // namespace
}  // namespace usv::mpc
