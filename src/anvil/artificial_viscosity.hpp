#pragma once
// Monaghan's viscosity (method.md section 1), the Pi_ij terms of eqs (2) and (3):
//   Pi_ij = (-alpha cbar mu_ij + beta mu_ij^2) / rhobar  when v_ij . x_ij < 0, else 0,
//   mu_ij = h v_ij . x_ij / (|x_ij|^2 + eta^2).
// Pi_ij is symmetric, so the force it adds conserves momentum; its heating is >= 0.
//
// The compression switch (switch: compression) multiplies Pi_ij by (f_i + f_j)/2 with
//   f_i = |div v_i| / (|div v_i| + |L_i - (div v_i / 3) I| + 1e-4 c_i / h_i),
// the share of particle i's velocity gradient L (velocity_gradient.cpp; 3x3, Frobenius norm)
// that changes volume: about 1 in a pure compression, 0.55 in the uniaxial strain of a
// shock front, 0 in a shear and in isochoric plastic flow. Monaghan's Pi_ij acts on every
// approaching pair, so in plastic flow, which keeps the volume, it adds a viscous stress of
// order rho alpha c h epsdot: in a copper Taylor bar it took 43 % of the kinetic energy at
// every resolution (cases/validation/README.md). The switch is Balsara's (1995), with the
// whole deviatoric gradient where his has only the curl, since an isochoric straining has
// none. The 1e-4 c/h keeps f finite at rest.
// viscosity_lanes.hpp has it four pairs at a time, for the pass over the pairs of the force
// (pair_forces.cpp with the plain kernel, momentum.cpp with the consistent one).

#include "anvil/config.hpp"

#include <Eigen/Core>

#include <cmath>

namespace anvil {

// The compression share f_i of the switch, from particle i's strain rate and spin.
inline double compression_share(const Eigen::Matrix3d& strain_rate, const Eigen::Matrix3d& spin, double c,
                                double h) {
  const double div = strain_rate.trace();
  const Eigen::Matrix3d deviatoric = strain_rate - div / 3.0 * Eigen::Matrix3d::Identity() + spin;
  return std::abs(div) / (std::abs(div) + deviatoric.norm() + 1e-4 * c / h);
}

// Pi_ij of an approaching pair (v_ij . x_ij < 0); false, and no viscosity, otherwise.
// The switch's factor is the caller's.
template <class Vec>
bool viscosity_pi(const ArtificialViscosity& av, const Vec& x_ij, const Vec& v_ij, double h_i, double h_j,
                  double c_i, double c_j, double rho_i, double rho_j, double& pi) {
  const double vx = v_ij.dot(x_ij);
  if (vx >= 0.0) return false;
  const double h = 0.5 * (h_i + h_j);
  const double mu = h * vx / (x_ij.squaredNorm() + av.eta_squared * h * h);
  pi = (-av.alpha * 0.5 * (c_i + c_j) * mu + av.beta * mu * mu) / (0.5 * (rho_i + rho_j));
  return true;
}

}  // namespace anvil
