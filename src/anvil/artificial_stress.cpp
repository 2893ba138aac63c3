#include "anvil/isa.hpp"
#include "anvil/pair_kernel.hpp"
#include "anvil/passes.hpp"

#include <Eigen/Eigenvalues>

#include <cmath>

namespace anvil {

// Monaghan (2000), Gray, Monaghan & Swift (2001): against the tensile instability, each
// particle gets R_i = Q diag(r) Q^T from its principal stresses, r = -eps sigma'/rho^2 where
// sigma' > 0 (tension) and 0 elsewhere, and the momentum equation gains
//   sum_j m_j (R_i + R_j) (W_ij / W(dx))^n grad W_ij,
// symmetric in i and j like the rest of eq (2).
template <int Dim>
void artificial_stress(Particles<Dim>& p, const NeighbourList<Dim>& nl,
                       const ArtificialStress& params, KernelType kernel,
                       std::vector<typename Particles<Dim>::Mat>& R) {
  using Mat = typename Particles<Dim>::Mat;
  using Vec = typename Particles<Dim>::Vec;
  const std::size_t n = p.size();
  std::vector<double> w_ref(n);
#pragma omp parallel for schedule(static) if (threaded(p.owned))
  for (std::size_t i = 0; i < n; ++i) {
    const Mat sigma = p.total_stress(i);
    const Eigen::SelfAdjointEigenSolver<Mat> eig(sigma);
    Vec r = Vec::Zero();
    for (int d = 0; d < Dim; ++d) {
      const double s = eig.eigenvalues()[d];
      if (s > 0.0) r[d] = -params.epsilon * s / (p.rho[i] * p.rho[i]);
    }
    R[i] = eig.eigenvectors() * r.asDiagonal() * eig.eigenvectors().transpose();
    w_ref[i] = kernel_value(kernel, Dim, p.spacing[i], p.h[i]);
  }
  for_each_particle(p.owned, [&](std::size_t i) ANVIL_INLINE {  // compiled per instruction set
    Vec acc = Vec::Zero();
    const auto pairs = pairs_of(nl, i);
    for (std::size_t k = 0; k < pairs.n; ++k) {
      const std::size_t j = pairs.j[k];
      const double f = std::pow(pairs.w[k] / (0.5 * (w_ref[i] + w_ref[j])), params.exponent);
      acc += p.m[j] * f * (R[i] + R[j]) * (pairs.f[k] * (p.x[i] - p.x[j]));
    }
    p.a[i] += acc;
  });
}

template void artificial_stress<2>(Particles<2>&, const NeighbourList<2>&, const ArtificialStress&,
                                   KernelType, std::vector<Particles<2>::Mat>&);
template void artificial_stress<3>(Particles<3>&, const NeighbourList<3>&, const ArtificialStress&,
                                   KernelType, std::vector<Particles<3>::Mat>&);

}  // namespace anvil
