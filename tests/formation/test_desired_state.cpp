#include <gtest/gtest.h>

#include <cmath>

#include "formation/desired_state.hpp"
#include "formation/formation_geometry.hpp"
#include "formation/leader_path.hpp"
#include "model/vessel_model.hpp"

namespace usv {
namespace {

// Starts a vessel exactly on its desired state and drives it open loop with tau_d (updated every
// 10 ms substep, held in between, no disturbance). Returns the largest position error over the run.
double open_loop_drift_m(const LeaderPath& path, double duration_s) {
  const VesselParams params;
  DesiredStateGenerator gen(params);
  const double dt = 0.01;
  DesiredState desired = gen.reset(evaluate_path(path, 0.0), Disturbance::Zero(), 0.0);
  State chi = desired.chi;
  double worst = 0.0;
  const int steps = static_cast<int>(std::lround(duration_s / dt));
  for (int k = 0; k < steps; ++k) {
    const double t = k * dt;
    // Hold the inputs of the substep's midpoint: second-order accurate for a varying tau_d.
    DesiredStateGenerator mid_gen = gen;
    const Input tau_mid = mid_gen.advance(evaluate_path(path, t + 0.5 * dt), Disturbance::Zero(), 0.5 * dt).tau;
    chi = rk4_step(params, chi, tau_mid, DisturbanceSource{}, t, dt);
    desired = gen.advance(evaluate_path(path, t + dt), Disturbance::Zero(), dt);
    worst = std::max(worst, std::hypot(chi[kX] - desired.chi[kX], chi[kY] - desired.chi[kY]));
  }
  return worst;
}

TEST(DesiredState, VesselDrivenWithTauDStaysOnTheLine) {
  const LeaderPath line = LeaderPath::line(Eigen::Vector2d(0.0, 4.0), Eigen::Vector2d(0.8, 0.32));
  EXPECT_LT(open_loop_drift_m(line, 10.0), 0.01);
}

TEST(DesiredState, VesselDrivenWithTauDStaysOnTheCircle) {
  const LeaderPath circle = LeaderPath::circle(Eigen::Vector2d(25.0, 25.0), 25.0, 0.04, 0.0);
  EXPECT_LT(open_loop_drift_m(circle, 10.0), 0.01);
}

TEST(DesiredState, VesselDrivenWithTauDStaysOnTheSine) {
  // Varying curvature: only an integrated sway is a trajectory of the plant (paper.md section 2).
  const LeaderPath sine = LeaderPath::sine(Eigen::Vector2d(0.0, 10.0), 0.75, 5.0, 0.075, 0.0);
  EXPECT_LT(open_loop_drift_m(sine, 10.0), 0.01);
}

TEST(DesiredState, SteadySwaySolvesTheSwayEquation) {
  const VesselParams p;
  for (double r : {-0.1, -0.04, 0.0, 0.04, 0.1}) {
    for (double dv : {-3.0, 0.0, 2.0}) {
      const double v = steady_sway_mps(p, 1.0, r, dv, 1.2);
      const double u = std::sqrt(1.0 - v * v);
      EXPECT_NEAR(-p.m11() * u * r - (p.y_v_kgps + p.y_vv_kgpm * std::abs(v)) * v + dv, 0.0, 1e-9);
    }
  }
}

TEST(DesiredState, HeadingIsCourseMinusDrift) {
  const VesselParams p;
  PathKinematics k;
  k.vel_mps = Eigen::Vector2d(0.0, 1.0);                       // course east
  k.acc_mps2 = Eigen::Vector2d(-0.04, 0.0);                    // turning left (toward north)
  const DesiredState d = desired_state_at(p, k, -0.05, Disturbance::Zero(), 0.0, {});
  EXPECT_NEAR(d.course_rad, std::acos(0.0), 1e-12);
  EXPECT_NEAR(d.chi[kPsi], d.course_rad - std::atan2(-0.05, d.chi[kU]), 1e-12);
  // The velocity direction of the plant in that state is the course.
  const Eigen::Vector2d vel = earth_velocity_mps(d.chi);
  EXPECT_NEAR(std::atan2(vel.y(), vel.x()), d.course_rad, 1e-12);
  EXPECT_NEAR(vel.norm(), 1.0, 1e-12);
}

TEST(DesiredState, InverseDynamicsBalancesTheActuatedDegreesOfFreedom) {
  // On a steady circle with a disturbance estimate, tau_d makes u' = r' = 0 and p' = 0 at phi = 0.
  const VesselParams p;
  const LeaderPath circle = LeaderPath::circle(Eigen::Vector2d::Zero(), 25.0, 0.04, 0.0);
  const Disturbance d_hat(1.0, -0.5, 0.2, 0.3);
  DesiredStateGenerator gen(p);
  const DesiredState d = gen.reset(evaluate_path(circle, 3.0), d_hat, 0.0);
  const State chi_dot = vessel_dynamics(p, d.chi, d.tau, d_hat);
  EXPECT_NEAR(chi_dot[kU], 0.0, 1e-9);
  EXPECT_NEAR(chi_dot[kV], 0.0, 1e-9);
  EXPECT_NEAR(chi_dot[kP], 0.0, 1e-12);
  EXPECT_NEAR(chi_dot[kR], 0.0, 1e-9);
}

TEST(DesiredState, StandstillHoldsTheHeadingHint) {
  const VesselParams p;
  const DesiredState d = desired_state_at(p, PathKinematics{}, 0.0, Disturbance::Zero(), 0.7, {});
  EXPECT_TRUE(d.standstill);
  EXPECT_DOUBLE_EQ(d.chi[kPsi], 0.7);
  EXPECT_DOUBLE_EQ(d.chi[kU], 0.0);
}

}  // namespace
}  // namespace usv
