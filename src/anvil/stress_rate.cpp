#include "anvil/isa.hpp"
#include "anvil/lanes.hpp"
#include "anvil/materials/strength.hpp"
#include "anvil/passes.hpp"

#include <array>

namespace anvil {

// dS/dt = 2G (epsdot - tr(epsdot)/3 I) + S Omega^T + Omega S (method.md section 1). In 2-D the
// 3x3 epsdot has a zero zz entry, so dS_zz = -2G tr(epsdot)/3 is carried automatically.
//
// Four particles at a time, each lane one particle, with the operations of jaumann_rate
// (strength.cpp) on the 3x3 matrices of Particles::strain_rate and spin in the same order,
// the zero entries of a 2-D state included: each particle's rate has the bits jaumann_rate
// gives it (the oracle of stress_rate_test.cpp).
namespace {

template <int Dim>
ANVIL_LANE void rates_of_four(Particles<Dim>& p, std::size_t first, std::size_t n, double G) {
  using namespace lanes;
  constexpr int components = Dim == 2 ? 4 : 6;
  const U4 lane = particles_from(first, n);
  const auto s = gather_rows<components>(p.S.data()->data(), lane, components);
  const auto Lc = gather_rows<Dim * Dim>(p.L.data()->data(), lane, Dim * Dim);  // column-major
  // S and L as 3x3 matrices (stress_matrix, embed): lanes of zeros where a 2-D state has none.
  std::array<std::array<D4, 3>, 3> S, L;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) {
      L[a][b] = a < Dim && b < Dim ? Lc[b * Dim + a] : zero();
      S[a][b] = a == b ? (Dim == 2 && a == 2 ? s[3] : s[a])
                       : (Dim == 2 ? (a + b == 1 ? s[2] : zero()) : s[stress_index<3>(a, b)]);
    }
  std::array<std::array<D4, 3>, 3> eps, spin;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) {
      eps[a][b] = 0.5 * (L[a][b] + L[b][a]);
      spin[a][b] = 0.5 * (L[a][b] - L[b][a]);
    }
  // The trace as Eigen sums three entries: the first, plus the sum of the other two.
  const D4 third = (eps[0][0] + (eps[1][1] + eps[2][2])) / 3.0;
  const double two_G = 2.0 * G;
  // One entry of the rate: 2G dev(epsdot) + (S Omega^T) + (Omega S), each product's terms
  // added in k's order.
  const auto rate = [&](int a, int b) ANVIL_INLINE {
    const D4 dev = eps[a][b] - third * (a == b ? 1.0 : 0.0);
    const D4 s_spin_t = S[a][0] * spin[b][0] + S[a][1] * spin[b][1] + S[a][2] * spin[b][2];
    const D4 spin_s = spin[a][0] * S[0][b] + spin[a][1] * S[1][b] + spin[a][2] * S[2][b];
    return two_G * dev + s_spin_t + spin_s;
  };
  // The components from the upper triangle (stress_components).
  std::array<D4, components> out;
  if constexpr (Dim == 2) {
    out = {rate(0, 0), rate(1, 1), rate(0, 1), rate(2, 2)};
  } else {
    out = {rate(0, 0), rate(1, 1), rate(2, 2), rate(0, 1), rate(1, 2), rate(0, 2)};
  }
  for (std::size_t l = 0; l < n; ++l)
    for (int c = 0; c < components; ++c) p.dS[first + l][c] = out[static_cast<std::size_t>(c)][l];
}

}  // namespace

template <int Dim>
void stress_rate(Particles<Dim>& p, const std::vector<Material>& materials) {
  for (const auto& body : p.bodies) {
    const double G = materials[static_cast<std::size_t>(body.material)].shear_modulus;
    for_each_block_of_four(body.begin, body.end, threaded(p.owned),
                           [&](std::size_t first, std::size_t n, int) ANVIL_INLINE { rates_of_four(p, first, n, G); });
  }
}

template void stress_rate<2>(Particles<2>&, const std::vector<Material>&);
template void stress_rate<3>(Particles<3>&, const std::vector<Material>&);

}  // namespace anvil
