#include "anvil/boundary_particle.hpp"
#include "anvil/isa.hpp"
#include "anvil/pair_kernel.hpp"
#include "anvil/passes.hpp"

#include <vector>

namespace anvil {

// Eq (25) in a pass of its own (boundary_particle.hpp).
template <int Dim>
void detect_boundary(Particles<Dim>& p, const NeighbourList<Dim>& nl, const BoundaryPart& part) {
  const std::vector<double>& volume = volumes(p);
  const auto scan = boundary_detail::scan(p, nl, part);
  for_each_particle(p.owned, [&](std::size_t i) ANVIL_INLINE {
    boundary_detail::detect_particle(p, nl, pairs_of(nl, i), volume.data(), part, scan, i);
  });
}

template void detect_boundary<2>(Particles<2>&, const NeighbourList<2>&, const BoundaryPart&);
template void detect_boundary<3>(Particles<3>&, const NeighbourList<3>&, const BoundaryPart&);

}  // namespace anvil
