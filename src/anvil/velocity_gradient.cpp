#include "anvil/boundary_particle.hpp"
#include "anvil/isa.hpp"
#include "anvil/lanes.hpp"
#include "anvil/pair_kernel.hpp"
#include "anvil/passes.hpp"
#include "anvil/rk_particle.hpp"

#include <vector>

namespace anvil {

// One pair loop for the two rates that read the same data (v_j - v_i and the kernel gradient):
//   L_i^ab     = sum_j V_j (v_j^a - v_i^a) dW_ij/dx_i^b   (method.md section 1; corrected: eq (20)),
//   drho_i/dt  = sum_j m_j (v_i - v_j) . grad W_ij        (eq (1); corrected: eq (19)),
// the corrected gradient evaluated once per pair for both. The strain rate and the spin are
// L's parts (Particles::strain_rate, spin).
namespace {

// Particle i's rates from the kernel as i sees it (K::Row) and V_j = volume[j].
template <int Dim, class Row>
ANVIL_LANE void rates_of_particle(Particles<Dim>& p, const typename NeighbourList<Dim>::Pairs& pairs,
                                  const double* volume, const Row& kernel_i, std::size_t i) {
  using namespace lanes;
  using Mat = typename Particles<Dim>::Mat;
  // Four pairs at a time (lanes.hpp), each sum in its lanes.
  D4 L_lanes[Dim][Dim] = {};
  D4 drho_lanes = zero();
  const std::size_t end = pairs.n;
  for (std::size_t k = 0; k < end; k += width) {
    const Block bl = block(pairs.j + k, end - k, static_cast<std::uint32_t>(i));
    const auto xj = gather_rows<Dim>(p.x.data()->data(), bl.j, Dim);
    const auto vj = gather_rows<Dim>(p.v.data()->data(), bl.j, Dim);
    std::array<D4, Dim> xij;
    for (int d = 0; d < Dim; ++d) xij[d] = p.x[i][d] - xj[d];
    const std::array<D4, Dim> g = kernel_i.gradient(load(pairs.w + k, end - k), load(pairs.f + k, end - k), xij);
    const D4 mj = where(bl.valid, gather(p.m.data(), bl.j));
    const D4 Vj = where(bl.valid, gather(volume, bl.j));
    for (int a = 0; a < Dim; ++a) {
      const D4 vji = vj[a] - p.v[i][a];
      drho_lanes -= mj * (vji * g[a]);
      for (int b = 0; b < Dim; ++b) L_lanes[a][b] += Vj * vji * g[b];
    }
  }
  double L[Dim][Dim];
  for (int a = 0; a < Dim; ++a)
    for (int b = 0; b < Dim; ++b) L[a][b] = fold(L_lanes[a][b]);
  const double drho = fold(drho_lanes);
  p.drho[i] = drho;
  Mat& Li = p.L[i];
  for (int a = 0; a < Dim; ++a)
    for (int b = 0; b < Dim; ++b) Li(a, b) = L[a][b];
}

}  // namespace

template <int Dim, class K>
void velocity_gradient_and_continuity(Particles<Dim>& p, const K& kernel, const BoundaryPart* boundary) {
  const std::vector<double>& volume = volumes(p);
  boundary_detail::Scan<Dim> scan;
  if (boundary) scan = boundary_detail::scan(p, kernel.nl, *boundary);
  for_each_particle(p.owned, [&](std::size_t i) ANVIL_INLINE {
    const auto pairs = pairs_of(kernel.nl, i);
    if (boundary) boundary_detail::detect_particle(p, kernel.nl, pairs, volume.data(), *boundary, scan, i);
    rates_of_particle(p, pairs, volume.data(), kernel.row(i), i);
  });
}

// Each particle's correction coefficients (rk_particle.hpp), then at once its rates with them:
// i's neighbours are read from the caches the second time. The same bits as the two passes
// one after the other (the rates of i read only i's coefficients). The boundary detection,
// when carried, reads nothing the pass writes.
template <int Dim>
void kernel_correction_and_rates(Particles<Dim>& p, const NeighbourList<Dim>& nl, double max_condition,
                                 CorrectionCoefficients<Dim>& rk, const BoundaryPart* boundary) {
  rk_detail::prepare(rk, p.owned);
  const std::vector<double>& volume = volumes(p);
  const CorrectedKernel<Dim> kernel{nl, rk};
  boundary_detail::Scan<Dim> scan;
  if (boundary) scan = boundary_detail::scan(p, nl, *boundary);
  for_each_particle(p.owned, [&](std::size_t i) ANVIL_INLINE {
    const auto pairs = pairs_of(nl, i);  // evaluated once for the three loops over them
    rk_detail::correct_particle(i, p, nl, pairs, volume.data(), max_condition, rk);
    if (boundary) boundary_detail::detect_particle(p, nl, pairs, volume.data(), *boundary, scan, i);
    rates_of_particle(p, pairs, volume.data(), kernel.row(i), i);
  });
  rk_detail::count_fallbacks(rk);
}

template void velocity_gradient_and_continuity<2, PlainKernel<2>>(Particles<2>&, const PlainKernel<2>&,
                                                                      const BoundaryPart*);
template void velocity_gradient_and_continuity<3, PlainKernel<3>>(Particles<3>&, const PlainKernel<3>&,
                                                                      const BoundaryPart*);
template void velocity_gradient_and_continuity<2, CorrectedKernel<2>>(Particles<2>&, const CorrectedKernel<2>&,
                                                                      const BoundaryPart*);
template void velocity_gradient_and_continuity<3, CorrectedKernel<3>>(Particles<3>&, const CorrectedKernel<3>&,
                                                                      const BoundaryPart*);

template void kernel_correction_and_rates<2>(Particles<2>&, const NeighbourList<2>&, double,
                                             CorrectionCoefficients<2>&, const BoundaryPart*);
template void kernel_correction_and_rates<3>(Particles<3>&, const NeighbourList<3>&, double,
                                             CorrectionCoefficients<3>&, const BoundaryPart*);

}  // namespace anvil
