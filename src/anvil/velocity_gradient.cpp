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
  using Vec = typename Particles<Dim>::Vec;
  const auto& nl = kernel.nl;
  std::vector<double> volume(p.size());  // V_j once per particle, not once per pair
#pragma omp parallel for schedule(static) if (threaded(p.owned))
  for (std::size_t i = 0; i < p.size(); ++i) volume[i] = p.m[i] / p.rho[i];
#pragma omp parallel for schedule(static) if (threaded(p.owned))
  for (std::size_t i = 0; i < p.owned; ++i) {
    const auto kernel_i = kernel.row(i);
    // Plain arrays, entry by entry: Eigen's outer-product update here spilled half-vectors to
    // the stack and reloaded them whole (a store-forwarding stall; this loop was 1.4x slower
    // in 3-D with it).
    double L[Dim][Dim] = {};
    double drho = 0.0;
    for (std::size_t k = nl.begin(i); k < nl.end(i); ++k) {
      const std::size_t j = nl.j[k];
      const auto xij = (p.x[i] - p.x[j]).eval();
      const Vec g = kernel_i.gradient(k, xij);
      for (int a = 0; a < Dim; ++a) {
        const double vji = p.v[j][a] - p.v[i][a];
        drho -= p.m[j] * (vji * g[a]);
        for (int b = 0; b < Dim; ++b) L[a][b] += volume[j] * vji * g[b];
      }
    }
    p.drho[i] = drho;
    Mat& Li = p.L[i];
    for (int a = 0; a < Dim; ++a)
      for (int b = 0; b < Dim; ++b) Li(a, b) = L[a][b];
    const Mat3 L3 = embed<Dim>(Li);
    p.strain_rate[i] = 0.5 * (L3 + L3.transpose());
    p.spin[i] = 0.5 * (L3 - L3.transpose());
  }
}

template void velocity_gradient_and_continuity<2, PlainKernel<2>>(Particles<2>&, const PlainKernel<2>&);
template void velocity_gradient_and_continuity<3, PlainKernel<3>>(Particles<3>&, const PlainKernel<3>&);
template void velocity_gradient_and_continuity<2, CorrectedKernel<2>>(Particles<2>&,
                                                                      const CorrectedKernel<2>&);
template void velocity_gradient_and_continuity<3, CorrectedKernel<3>>(Particles<3>&,
                                                                      const CorrectedKernel<3>&);

}  // namespace anvil
