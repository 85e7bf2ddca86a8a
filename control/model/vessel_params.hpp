#pragma once

namespace usv {

/// Hydrodynamic parameters of the 4-DOF vessel (paper.md section 1, Table 1), SI units.
/// Added-mass derivatives are negative; damping coefficients are positive magnitudes.
struct VesselParams {
  double mass_kg = 30.48;
  double x_udot_kg = -0.93;
  double y_vdot_kg = -35.3;
  double k_pdot_kgm2 = -0.00141;
  double n_rdot_kgm2 = -4.88;
  double inertia_x_kgm2 = 0.177;
  double inertia_z_kgm2 = 3.45;
  double x_u_kgps = 13.5;     ///< linear surge damping
  double x_uu_kgpm = 3.9;     ///< quadratic surge damping
  double y_v_kgps = 66.6;     ///< linear sway damping
  double y_vv_kgpm = 131.0;   ///< quadratic sway damping
  double k_p_kgm2ps = 0.0006; ///< linear roll damping
  double k_pp_kgm2 = 0.0013;  ///< quadratic roll damping
  double n_r_kgm2ps = 6.87;   ///< linear yaw damping
  double n_rr_kgm2 = 9.4;     ///< quadratic yaw damping
  double weight_n = 306.0;
  double z_g_m = 0.0;
  double z_b_m = 0.0196;

  /// Inertia terms including added mass.
  constexpr double m11() const { return mass_kg - x_udot_kg; }
  constexpr double m22() const { return mass_kg - y_vdot_kg; }
  constexpr double m33() const { return inertia_x_kgm2 - k_pdot_kgm2; }
  constexpr double m44() const { return inertia_z_kgm2 - n_rdot_kgm2; }
  /// (z_g - z_b) W (N m); negative, so the roll moment it makes is restoring.
  constexpr double roll_restoring_nm() const { return (z_g_m - z_b_m) * weight_n; }
};

}  // namespace usv
