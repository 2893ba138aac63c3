#include "anvil/boundary_particle.hpp"
#include "anvil/isa.hpp"
#include "anvil/passes.hpp"

#include <vector>

namespace anvil {

// Eq (25) in a pass of its own (boundary_particle.hpp).
template <int Dim>
void detect_boundary(Particles<Dim>& p, const NeighbourList<Dim>& nl, const BoundaryPart& part) {
  std::vector<double> volume(p.size());  // V_j once per particle, not once per pair
#pragma omp parallel for schedule(static) if (threaded(p.owned))
  for (std::size_t i = 0; i < p.size(); ++i) volume[i] = p.m[i] / p.rho[i];
  for_each_particle(p.owned, [&](std::size_t i) ANVIL_INLINE {
    boundary_detail::detect_particle(p, nl, volume.data(), part, i);
  });
}

template void detect_boundary<2>(Particles<2>&, const NeighbourList<2>&, const BoundaryPart&);
template void detect_boundary<3>(Particles<3>&, const NeighbourList<3>&, const BoundaryPart&);

}  // namespace anvil
