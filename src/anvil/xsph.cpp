#include "anvil/isa.hpp"
#include "anvil/pair_kernel.hpp"
#include "anvil/passes.hpp"

namespace anvil {

// XSPH (Monaghan 1989): particles drift with v_i + eps sum_j 2 m_j/(rho_i + rho_j) (v_j - v_i) W_ij,
// which keeps neighbours moving together; the momentum equation still advances v_i itself.
template <int Dim>
void xsph(Particles<Dim>& p, const NeighbourList<Dim>& nl, const Xsph& params,
          std::vector<typename Particles<Dim>::Vec>& xsph_velocity) {
  using Vec = typename Particles<Dim>::Vec;
  // In the loop compiled per instruction set (isa.hpp): a list that does not store its pairs
  // evaluates them there.
  for_each_particle(p.owned, [&](std::size_t i) ANVIL_INLINE {
    Vec sum = Vec::Zero();
    const auto pairs = pairs_of(nl, i);
    for (std::size_t k = 0; k < pairs.n; ++k) {
      const std::size_t j = pairs.j[k];
      sum += (2.0 * p.m[j] / (p.rho[i] + p.rho[j]) * pairs.w[k]) * (p.v[j] - p.v[i]);
    }
    xsph_velocity[i] = params.epsilon * sum;
  });
}

template void xsph<2>(Particles<2>&, const NeighbourList<2>&, const Xsph&, std::vector<Particles<2>::Vec>&);
template void xsph<3>(Particles<3>&, const NeighbourList<3>&, const Xsph&, std::vector<Particles<3>::Vec>&);

}  // namespace anvil
