#include "anvil/passes.hpp"

#include <vector>

namespace anvil {

// Eq (3) without the viscous term (artificial_viscosity.cpp adds it), with the work of the
// whole stress written as the same plain-kernel pair sum as the momentum equation (2):
//   de_i/dt = -1/2 sum_j m_j (v_i - v_j) . (sigma_i/rho_i^2 + sigma_j/rho_j^2) grad_i W_ij
// (the pressure part is eq (3)'s first term as printed). So every internal force and this
// heating balance pair by pair and sum m (v^2/2 + e) is conserved. The deviatoric part
// used to be S_i : epsdot_i / rho_i with the strain rate of velocity_gradient.cpp: with the
// kernel correction on, that strain rate comes from the corrected kernel (eq (20)) while
// the force stays plain (eq (19)), and the two works differ by up to 40 % of the energy in
// a thin 3-D body (cases/hard/: tiny_triangles 43 %, long_run 62 %). The stress update still
// uses the corrected strain rate.
// In time (integrator.cpp) the stress is the mean of the step's two ends, sigma^n (saved by
// advance_state with rho^n) and sigma^{n+1}, and v is v^{n+1/2}: the forces a^n and
// a^{n+1} that the two half kicks apply do, pair by pair, the work this heating takes (up to
// the move of the kernel gradient over the step, O(dt^2)), so the energy balance does not drift.
// The pair loop is pair_forces.cpp's, shared with the force and the viscosity.
template <int Dim>
void energy_equation(Particles<Dim>& p, const NeighbourList<Dim>& nl) {
  plain_pair_terms(p, nl, PlainPairTerms{.energy_equation = true});
}

// With the consistent momentum (momentum.cpp) the force is the adjoint of the corrected
// velocity gradient L_i of velocity_gradient.cpp, and eq (3) takes its plain form
//   de_i/dt = sigma_i : L_i / rho_i,
// the step's mean of sigma/rho with the L of v^{n+1/2}; sum m de is then minus the work of
// that force, pair by pair.
template <int Dim>
void energy_equation_consistent(Particles<Dim>& p) {
  using Mat = typename Particles<Dim>::Mat;
#pragma omp parallel for schedule(static) if (threaded(p.owned))
  for (std::size_t i = 0; i < p.owned; ++i) {
    const Mat sigma = p.total_stress(i);
    const Mat t = 0.5 * (p.sigma_start[i] / p.rho_start[i] + sigma / p.rho[i]);
    p.de[i] += (t.array() * p.L[i].array()).sum();
  }
}

template void energy_equation_consistent<2>(Particles<2>&);
template void energy_equation_consistent<3>(Particles<3>&);
template void energy_equation<2>(Particles<2>&, const NeighbourList<2>&);
template void energy_equation<3>(Particles<3>&, const NeighbourList<3>&);

}  // namespace anvil
