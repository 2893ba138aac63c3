#include "anvil/passes.hpp"

namespace anvil {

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
// The pair loop (and the shares) are pair_forces.cpp's, shared with the force and the
// energy equation.
template <int Dim>
void artificial_viscosity(Particles<Dim>& p, const NeighbourList<Dim>& nl,
                          const ArtificialViscosity& params, bool energy_equation) {
  plain_pair_terms(p, nl,
                   PlainPairTerms{.viscosity = &params, .viscous_heating_to_energy = energy_equation});
}

template void artificial_viscosity<2>(Particles<2>&, const NeighbourList<2>&,
                                      const ArtificialViscosity&, bool);
template void artificial_viscosity<3>(Particles<3>&, const NeighbourList<3>&,
                                      const ArtificialViscosity&, bool);

}  // namespace anvil
