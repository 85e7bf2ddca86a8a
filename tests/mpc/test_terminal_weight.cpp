// Eq. 14's terminal weight as compute_terminal_ingredients() returns it (mu times the DARE
// solution, checked by its residual) against an independent solve of the Lyapunov equation by
// Smith's doubling, over linearization points and values of mu.
#include <gtest/gtest.h>

#include <cmath>

#include "model/vessel_model.hpp"
#include "mpc/riccati.hpp"
#include "mpc/terminal_ingredients.hpp"

namespace usv::mpc {
namespace {

using XiMatrix = Eigen::Matrix<double, kXiDim, kXiDim>;

TEST(TerminalWeight, EqualsTheLyapunovSolutionByDoubling) {
  const VesselParams params;
  MpcSettings settings;
  settings.q_diagonal << 1000, 1000, 2000, 1000, 100, 100, 100, 100;
  for (const double mu : {1.0, 2.5, 0.4}) {
    settings.mu = mu;
    for (const double speed_mps : {0.2, 0.8, 1.5, 2.5}) {
      for (const double rate_radps : {-0.08, 0.0, 0.05}) {
        State lin = State::Zero();
        lin[kU] = speed_mps;
        lin[kV] = -0.1 * rate_radps;
        lin[kR] = rate_radps;
        lin[kPhi] = 0.5 * rate_radps;
        const TerminalIngredients ti = compute_terminal_ingredients(params, settings, lin);
        ASSERT_EQ(ti.dare_status, MatrixEquationStatus::kConverged);
        ASSERT_EQ(ti.lyapunov_status, MatrixEquationStatus::kConverged);
        const XiMatrix closed = ti.phi + ti.m * ti.gain;
        XiMatrix q_bar = XiMatrix::Identity();
        q_bar.diagonal().head<kStateDim>() = settings.q_diagonal;
        const Eigen::Matrix3d r = settings.r_diagonal.asDiagonal();
        XiMatrix direct;
        ASSERT_EQ(solve_discrete_lyapunov<kXiDim>(closed, mu * (q_bar + ti.gain.transpose() * r * ti.gain), direct),
                  MatrixEquationStatus::kConverged);
        EXPECT_LT((ti.weight - direct).norm(), 1e-8 * direct.norm())
            << "mu " << mu << " u " << speed_mps << " r " << rate_radps;
        EXPECT_TRUE(ti.weight_positive);
      }
    }
  }
}

TEST(TerminalWeight, FallsBackToTheDareSolutionWhenEq14CannotBeSolved) {
  // A non-finite mu: neither mu X nor the doubling gives a finite P, so P is the DARE solution
  // (the mu = 1 weight) and the failure is reported.
  const VesselParams params;
  MpcSettings settings;
  settings.mu = std::nan("");
  State lin = State::Zero();
  lin[kU] = 1.0;
  const TerminalIngredients ti = compute_terminal_ingredients(params, settings, lin);
  ASSERT_EQ(ti.dare_status, MatrixEquationStatus::kConverged);
  EXPECT_EQ(ti.lyapunov_status, MatrixEquationStatus::kNotFinite);
  settings.mu = 1.0;
  const TerminalIngredients reference = compute_terminal_ingredients(params, settings, lin);
  EXPECT_TRUE(ti.weight.allFinite());
  EXPECT_LT((ti.weight - reference.weight).norm(), 1e-12 * reference.weight.norm());
  EXPECT_TRUE(ti.weight_positive);
}

}  // namespace
}  // namespace usv::mpc
