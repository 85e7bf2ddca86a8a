// Our leader's start-up transition (docs/mpc.md, "Feasible references during the leader's start-up
// transient"): the reference it tracks closes a gap across the path by the transition reference
// and a gap along it by the time shift, each at the closing acceleration from rest and never
// faster, and leaves the other axis the path's. Read from the reference's positions by second
// differences, against the closed form of the trapezoid's first phase.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "controller/leader_controller.hpp"
#include "controller_test_support.hpp"

namespace usv::ctl {
namespace {

constexpr int kOursNp = kOursHorizon;
constexpr double kClosingAccelMps2 = TransitionSettings{}.closing_accel_mps2;
using OursLeader = LeaderController<kOursNp>;

// Along x at 0.8 m/s from the origin.
FormationControlSettings ours_on_a_line() {
  return test::line_settings(ControllerVariant::kOurs, Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(0.8, 0.0));
}

struct ReferenceAccel {
  double largest = 0.0;   ///< of |second difference| / h^2 over the horizon
  double first = 0.0;     ///< the first one (s = 1)
};

/// The reference's acceleration along one axis (0: x, along the path; 1: y, across it).
ReferenceAccel reference_accel(const OursLeader& leader, int axis, double h_s) {
  const auto& chi = leader.reference().chi;
  ReferenceAccel e;
  for (int s = 1; s < kOursNp; ++s) {
    const double a = (chi[s + 1][axis] - 2.0 * chi[s][axis] + chi[s - 1][axis]) / (h_s * h_s);
    if (s == 1) e.first = a;
    e.largest = std::max(e.largest, std::abs(a));
  }
  return e;
}

/// The reference's accelerations after the first step of a leader at rest at chi0.
struct FirstReference {
  ReferenceAccel along;   ///< x, the path's direction
  ReferenceAccel across;  ///< y
};

FirstReference first_reference_from(const State& chi0) {
  const FormationControlSettings s = ours_on_a_line();
  OursLeader leader(s);
  leader.reset(chi0);
  (void)leader.step(0.0, chi0, Input::Zero(), Disturbance::Zero());
  return {reference_accel(leader, kX, s.period_s), reference_accel(leader, kY, s.period_s)};
}

TEST(LeaderTransition, ClosesAGapAcrossThePathAtTheClosingAcceleration) {
  // 4.5 m to the side of the path's start: D = 4.5 - a t^2 / 2 in the first phase (0.8 m/s is
  // reached after 4 s, beyond the horizon).
  const FirstReference r = first_reference_from(test::at_rest(0.0, 4.5));
  EXPECT_NEAR(r.across.first, -kClosingAccelMps2, 1e-6);
  EXPECT_LE(r.across.largest, kClosingAccelMps2 + 1e-6);
  // On a line, closing across leaves the along-track motion the path's.
  EXPECT_LE(r.along.largest, 1e-6);
}

TEST(LeaderTransition, ClosesAGapAlongThePathAtTheClosingAcceleration) {
  // 3 m ahead of the path's start, on it: the time shift slows the reference from the path's
  // 0.8 m/s towards 40 % of it at the closing acceleration (0.48 m/s to shed: 2.4 s at 0.2 m/s^2,
  // beyond the horizon).
  const FirstReference r = first_reference_from(test::at_rest(3.0, 0.0));
  EXPECT_NEAR(r.along.first, -kClosingAccelMps2, 1e-6);
  EXPECT_LE(r.along.largest, kClosingAccelMps2 + 1e-6);
  EXPECT_LE(r.across.largest, 1e-6);
}

}  // namespace
}  // namespace usv::ctl
