#include "anvil/materials/strength.hpp"
#include "anvil/passes.hpp"

namespace anvil {

// dS/dt = 2G (epsdot - tr(epsdot)/3 I) + S Omega^T + Omega S (method.md section 1). In 2-D the
// 3x3 epsdot has a zero zz entry, so dS_zz = -2G tr(epsdot)/3 is carried automatically.
template <int Dim>
void stress_rate(Particles<Dim>& p, const std::vector<Material>& materials) {
  for (const auto& body : p.bodies) {
    const double G = materials[static_cast<std::size_t>(body.material)].shear_modulus;
#pragma omp parallel for schedule(static) if (threaded(p.owned))
    for (std::size_t i = body.begin; i < body.end; ++i)
      p.dS[i] = stress_components<Dim>(jaumann_rate(stress_matrix<Dim>(p.S[i]), p.strain_rate(i), p.spin(i), G));
  }
}

template void stress_rate<2>(Particles<2>&, const std::vector<Material>&);
template void stress_rate<3>(Particles<3>&, const std::vector<Material>&);

}  // namespace anvil
