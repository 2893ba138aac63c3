#include "anvil/passes.hpp"

#include <cmath>
#include <vector>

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
template <int Dim>
void artificial_viscosity(Particles<Dim>& p, const NeighbourList<Dim>& nl,
                          const ArtificialViscosity& params, bool energy_equation) {
  using Vec = typename Particles<Dim>::Vec;
  // The compression share of every particle a pair may read (ghosts included, whose
  // gradient is their owner's); all 1 without the switch.
  std::vector<double> share;
  if (params.compression_switch) {
    share.resize(p.size());
#pragma omp parallel for schedule(static) if (threaded(p.owned))
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double div = p.strain_rate[i].trace();
      const Mat3 deviatoric = p.strain_rate[i] - div / 3.0 * Mat3::Identity() + p.spin[i];
      share[i] = std::abs(div) / (std::abs(div) + deviatoric.norm() + 1e-4 * p.c[i] / p.h[i]);
    }
  }
  const bool switched = params.compression_switch;
#pragma omp parallel for schedule(static) if (threaded(p.owned))
  for (std::size_t i = 0; i < p.owned; ++i) {
    Vec acc = Vec::Zero();
    double heat = 0.0;
    for (std::size_t k = nl.begin(i); k < nl.end(i); ++k) {
      const std::size_t j = nl.j[k];
      const Vec xij = p.x[i] - p.x[j];
      const Vec vij = p.v[i] - p.v[j];
      const double vx = vij.dot(xij);
      if (vx >= 0.0) continue;
      const double h = 0.5 * (p.h[i] + p.h[j]);
      const double mu = h * vx / (xij.squaredNorm() + params.eta_squared * h * h);
      double pi = (-params.alpha * 0.5 * (p.c[i] + p.c[j]) * mu + params.beta * mu * mu) /
                  (0.5 * (p.rho[i] + p.rho[j]));
      if (switched) pi *= 0.5 * (share[i] + share[j]);
      const Vec grad = nl.f[k] * xij;
      acc -= p.m[j] * pi * grad;
      heat += p.m[j] * pi * vij.dot(grad);
    }
    p.a[i] += acc;
    p.viscous_heating[i] = 0.5 * heat;
    if (energy_equation) p.de[i] += 0.5 * heat;
  }
}

template void artificial_viscosity<2>(Particles<2>&, const NeighbourList<2>&,
                                      const ArtificialViscosity&, bool);
template void artificial_viscosity<3>(Particles<3>&, const NeighbourList<3>&,
                                      const ArtificialViscosity&, bool);

}  // namespace anvil
