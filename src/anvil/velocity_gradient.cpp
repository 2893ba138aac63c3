#include "anvil/isa.hpp"
#include "anvil/lanes.hpp"
#include "anvil/passes.hpp"

#include <vector>

namespace anvil {

// One pair loop for the two rates that read the same data (v_j - v_i and the kernel gradient):
//   L_i^ab     = sum_j V_j (v_j^a - v_i^a) dW_ij/dx_i^b   (method.md section 1; corrected: eq (20)),
//   drho_i/dt  = sum_j m_j (v_i - v_j) . grad W_ij        (eq (1); corrected: eq (19)),
// the corrected gradient evaluated once per pair for both. In 2-D the 3x3 strain rate and spin
// have no out-of-plane components (plane strain).
template <int Dim, class K>
void velocity_gradient_and_continuity(Particles<Dim>& p, const K& kernel) {
  using Mat = typename Particles<Dim>::Mat;
  const auto& nl = kernel.nl;
  std::vector<double> volume(p.size());  // V_j once per particle, not once per pair
#pragma omp parallel for schedule(static) if (threaded(p.owned))
  for (std::size_t i = 0; i < p.size(); ++i) volume[i] = p.m[i] / p.rho[i];
  for_each_particle(p.owned, [&](std::size_t i) ANVIL_INLINE {
    using namespace lanes;
    const auto kernel_i = kernel.row(i);
    // Four pairs at a time (lanes.hpp), each sum in its lanes.
    D4 L_lanes[Dim][Dim] = {};
    D4 drho_lanes = zero();
    const std::size_t end = nl.end(i);
    for (std::size_t k = nl.begin(i); k < end; k += width) {
      const Block bl = block(&nl.j[k], end - k, static_cast<std::uint32_t>(i));
      const auto xj = gather_rows<Dim>(p.x.data()->data(), bl.j, Dim);
      const auto vj = gather_rows<Dim>(p.v.data()->data(), bl.j, Dim);
      std::array<D4, Dim> xij;
      for (int d = 0; d < Dim; ++d) xij[d] = p.x[i][d] - xj[d];
      const std::array<D4, Dim> g = kernel_i.gradient(load(&nl.w[k], end - k), load(&nl.f[k], end - k), xij);
      const D4 mj = where(bl.valid, gather(p.m.data(), bl.j));
      const D4 Vj = where(bl.valid, gather(volume.data(), bl.j));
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
    const Mat3 L3 = embed<Dim>(Li);
    p.strain_rate[i] = 0.5 * (L3 + L3.transpose());
    p.spin[i] = 0.5 * (L3 - L3.transpose());
  });
}

template void velocity_gradient_and_continuity<2, PlainKernel<2>>(Particles<2>&, const PlainKernel<2>&);
template void velocity_gradient_and_continuity<3, PlainKernel<3>>(Particles<3>&, const PlainKernel<3>&);
template void velocity_gradient_and_continuity<2, CorrectedKernel<2>>(Particles<2>&,
                                                                      const CorrectedKernel<2>&);
template void velocity_gradient_and_continuity<3, CorrectedKernel<3>>(Particles<3>&,
                                                                      const CorrectedKernel<3>&);

}  // namespace anvil
