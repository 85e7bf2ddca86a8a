#pragma once
#include "model/vessel_params.hpp"
#include "model/vessel_types.hpp"

namespace usv {

// q: the vessel's parameters, as in the model's equations (paper.md section 1).

/// Generalized forces of the kinetics without the disturbance, i.e. the right-hand sides
/// m11 u', m22 v', m33 p', m44 r' minus d (N, N, N m, N m). Shared by the model, the
/// observer and the inverse dynamics so the three can never disagree.
Disturbance kinetic_forces(const VesselParams& q, const State& chi, const Input& tau);

/// Earth-frame velocity [x', y'] of a vessel in state chi (the kinematics of Eq. 1).
Eigen::Vector2d earth_velocity_mps(const State& chi);

/// chi' = f(chi, tau, d): the 4-DOF model of paper.md section 1.
State vessel_dynamics(const VesselParams& q, const State& chi, const Input& tau, const Disturbance& d);

/// Analytic df/dchi at (chi, tau); independent of d. Non-smooth |.| terms use d|x|/dx = sign(x).
StateJacobian vessel_state_jacobian(const VesselParams& q, const State& chi);

/// Analytic df/dtau (constant: tau enters the kinetics linearly).
InputJacobian vessel_input_jacobian(const VesselParams& q);

/// Disturbance as a function of time, evaluated by the integrator at its stage times.
/// A plain function pointer plus context keeps RK4 allocation-free.
struct DisturbanceSource {
  Disturbance (*evaluate)(const void* context, double t_s) = nullptr;
  const void* context = nullptr;
  Disturbance at(double t_s) const { return evaluate == nullptr ? Disturbance::Zero() : evaluate(context, t_s); }
};

/// One classical RK4 step of length dt_s from time t_s, with tau held constant.
State rk4_step(const VesselParams& q, const State& chi, const Input& tau, const DisturbanceSource& disturbance,
               double t_s, double dt_s);

/// Diagonal inertia [m11, m22, m33, m44].
Disturbance inertia_diagonal(const VesselParams& params);

}  // namespace usv
