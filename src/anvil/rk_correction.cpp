#include "anvil/rk_correction.hpp"

#include "anvil/isa.hpp"
#include "anvil/pair_kernel.hpp"
#include "anvil/rk_particle.hpp"

#include <vector>

namespace anvil {

template <int Dim>
void compute_kernel_correction(const Particles<Dim>& p, const NeighbourList<Dim>& nl,
                               double max_condition, CorrectionCoefficients<Dim>& out) {
  rk_detail::prepare(out, p.owned);
  const std::vector<double>& volume = volumes(p);
  for_each_particle(p.owned, [&](std::size_t i) ANVIL_INLINE {
    rk_detail::correct_particle(i, p, nl, pairs_of(nl, i), volume.data(), max_condition, out);
  });
  rk_detail::count_fallbacks(out);
}

template void compute_kernel_correction<2>(const Particles<2>&, const NeighbourList<2>&, double,
                                           CorrectionCoefficients<2>&);
template void compute_kernel_correction<3>(const Particles<3>&, const NeighbourList<3>&, double,
                                           CorrectionCoefficients<3>&);

}  // namespace anvil
