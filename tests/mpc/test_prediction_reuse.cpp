// The held prediction model (mpc_settings.hpp, PredictionReuse; qih_mpc.hpp): while the current
// state stays within the tolerances of the point where A was formed, A is that Jacobian turned to
// the current heading, the affine term stays exact at the current state, and the condensed Hessian
// is the earlier step's bit for bit, so the QP reuses its factor. The truths: the Jacobian and the
// step responses formed directly at the held point with the current heading, the one-step
// prediction of the model itself, and the Hessian condensed afresh from the current (turned)
// model, which the heading invariance makes equal to the held one.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "formation/leader_path.hpp"
#include "model/vessel_model.hpp"
#include "mpc/condensing.hpp"
#include "mpc/qih_mpc.hpp"
#include "mpc_test_reference.hpp"

namespace usv::mpc::held_model_test {
namespace {

constexpr int kNp = 20;
using Mpc = QihMpc<kNp, kNp>;
constexpr double kH = 0.1;
using HessianMatrix = Eigen::Matrix<double, Mpc::kDecision, Mpc::kDecision>;

MpcSettings held_settings(bool enabled = true) {
  MpcSettings s;
  s.q_diagonal << 1000, 1000, 1000, 1000, 100, 100, 100, 100;  // case 1's weights (x and y alike)
  s.linearization = Linearization::kCurrentState;
  s.terminal_reuse = TerminalReuse{true, 0.05, 0.01, 0.01, 0.0};
  s.prediction_reuse = PredictionReuse{enabled, 0.05, 0.01, 0.01, 0.01};
  return s;
}

/// A straight run along heading psi from the origin; the vessel a little off its desired state.
struct Case {
  Mpc::Reference ref;
  State chi;
};

Case along(double psi_rad, double surge_offset_mps) {
  const Eigen::Vector2d dir(std::cos(psi_rad), std::sin(psi_rad));
  Case c{test::reference_along<kNp>(LeaderPath::line(Eigen::Vector2d::Zero(), 1.0 * dir), 5.0, kH), State::Zero()};
  c.chi = c.ref.chi[0];
  c.chi.head<2>() += Eigen::Vector2d(-dir.y(), dir.x()) * 0.4;  // 0.4 m to port of the path
  c.chi[kU] += surge_offset_mps;
  c.chi[kR] += 0.004;
  return c;
}

bool same_bits(const HessianMatrix& a, const HessianMatrix& b) {
  return std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
}

TEST(PredictionReuse, AHeldModelIsTheHeldJacobianTurnedToTheHeadingWithAnExactFirstStep) {
  const VesselParams params;
  Mpc mpc(params, held_settings());
  const Case first = along(0.3, 0.0);
  const MpcStepReport r1 = mpc.step(first.chi, first.ref.tau[0], first.ref, Disturbance::Zero());
  EXPECT_FALSE(r1.model_held);
  const HessianMatrix h1 = mpc.last_problem().H;
  // The whole scene turned by 1.1 rad, 0.03 m/s faster: within the tolerances.
  const Case later = along(1.4, 0.03);
  const Input tau_prev = later.ref.tau[0] + Input(1.0, 0.0, 0.2);
  const Disturbance d(2.0, -1.0, 0.1, 0.3);
  const MpcStepReport r2 = mpc.step(later.chi, tau_prev, later.ref, d);
  ASSERT_TRUE(r2.model_held);
  EXPECT_FALSE(r2.terminal_recomputed);
  // A: the Jacobian at the first point (its u, v, p, r and roll) with the current heading.
  State point = first.chi;
  point[kPhi] = 0.0;  // max_linearization_roll_rad = 0
  point[kPsi] = later.chi[kPsi];
  const StateJacobian a = StateJacobian::Identity() + kH * vessel_state_jacobian(params, point);
  EXPECT_LT((mpc.model_a() - a).norm(), 1e-14 * a.norm());
  std::array<InputJacobian, kNp + 1> s;
  step_responses<kNp>(a, kH * vessel_input_jacobian(params), s);
  for (int n = 0; n <= kNp; ++n) {
    EXPECT_LT((mpc.step_responses()[static_cast<std::size_t>(n)] - s[static_cast<std::size_t>(n)]).norm(),
              1e-13 * (1.0 + s[static_cast<std::size_t>(n)].norm()))
        << n;
  }
  // The first predicted step under the previous input is the model's Euler step, exactly.
  State lin = later.chi;
  lin[kPhi] = 0.0;
  const State x1 = lin + kH * vessel_dynamics(params, lin, tau_prev, d) + (mpc.model_a() * (later.chi - lin));
  EXPECT_LT((mpc.free_response()[1] - x1).norm(), 1e-12 * x1.norm());
  // H: the first step's bits (the QP reused its factor), and what condensing the turned model anew gives.
  EXPECT_TRUE(same_bits(mpc.last_problem().H, h1));
  EXPECT_TRUE(mpc.solver().reused_hessian());
  HessianMatrix fresh;
  condensed_hessian<kNp, kNp>(mpc.step_responses(), held_settings().q_diagonal, held_settings().r_diagonal,
                              mpc.terminal_weight(), fresh);
  EXPECT_LT((fresh - h1).norm(), 1e-10 * h1.norm());
}

TEST(PredictionReuse, BeyondAToleranceTheJacobianIsFormedAtTheCurrentState) {
  const VesselParams params;
  Mpc mpc(params, held_settings());
  const Case first = along(0.3, 0.0);
  mpc.step(first.chi, first.ref.tau[0], first.ref, Disturbance::Zero());
  Case moved = along(0.3, 0.0);
  moved.chi[kR] += 0.02;  // r beyond rate_radps
  const MpcStepReport r = mpc.step(moved.chi, moved.ref.tau[0], moved.ref, Disturbance::Zero());
  EXPECT_FALSE(r.model_held);
  State lin = moved.chi;
  lin[kPhi] = 0.0;
  const StateJacobian a = StateJacobian::Identity() + kH * vessel_state_jacobian(params, lin);
  EXPECT_LT((mpc.model_a() - a).norm(), 1e-14 * a.norm());
  EXPECT_FALSE(mpc.solver().reused_hessian());
  // The heading relative to the terminal point's moved by more than heading_rad: formed again too.
  Case turned = moved;
  turned.chi[kPsi] += 0.05;
  EXPECT_TRUE(mpc.step(moved.chi, moved.ref.tau[0], moved.ref, Disturbance::Zero()).model_held);
  EXPECT_FALSE(mpc.step(turned.chi, turned.ref.tau[0], turned.ref, Disturbance::Zero()).model_held);
  // reset() forgets the held model.
  mpc.reset();
  EXPECT_FALSE(mpc.step(turned.chi, turned.ref.tau[0], turned.ref, Disturbance::Zero()).model_held);
}

TEST(PredictionReuse, OffOrWithXAndYWeighedDifferentlyTheModelIsNeverHeld) {
  const VesselParams params;
  MpcSettings unequal = held_settings();
  unequal.q_diagonal[kY] = 500.0;  // the Hessian would depend on the heading
  for (const MpcSettings& settings : {held_settings(false), unequal}) {
    Mpc mpc(params, settings);
    const Case c = along(0.3, 0.0);
    for (int i = 0; i < 3; ++i) {
      const MpcStepReport r = mpc.step(c.chi, c.ref.tau[0], c.ref, Disturbance::Zero());
      EXPECT_FALSE(r.model_held) << i;
    }
  }
}

}  // namespace
}  // namespace usv::mpc::held_model_test
