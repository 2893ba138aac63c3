#include "anvil/isa.hpp"
#include "anvil/lanes.hpp"
#include "anvil/momentum.hpp"
#include "anvil/pair_kernel.hpp"
#include "anvil/passes.hpp"
#include "anvil/viscosity_lanes.hpp"

#include <optional>
#include <vector>

namespace anvil {

// The internal force as the exact adjoint of the corrected velocity gradient of eq (20),
// L_i = sum_j V_j (v_j - v_i) (x) gt_ij with gt_ij = grad_i Wt_ij (rk_correction.hpp): with the
// stress power P = sum_i V_i sigma_i : L_i, the force f_k = -dP/dv_k is
//   m_i a_i = sum_j V_i V_j (sigma_i gt_ij - sigma_j gt_ji),  i.e.
//   a_i = 1/rho_i sum_j V_j (sigma_i gt_ij - sigma_j gt_ji),
// gt_ji being particle j's corrected gradient of the pair (its own coefficients, evaluated
// here rather than looked up in j's list). The pair term is antisymmetric in i and j, so
// linear momentum is conserved to round-off, and sum_i v_i . f_i = -P exactly, so with the
// energy equation de_i = sigma_i : L_i / rho_i (energy_equation.cpp) the scheme conserves
// energy pair by pair. The paper's eq (19) keeps the plain kernel here instead; with the
// corrected gradient in the stress update that pairing is not an adjoint one, and without
// viscosity its errors grow (cases/validation/README.md). With the plain kernel (A = 1,
// b = 0) gt_ji = -gt_ij and this is eq (2) with sigma_i/(rho_i rho_j) for sigma_i/rho_i^2.
//
// The viscosity, when it is on, rides along (viscosity_lanes.hpp): its terms read the
// positions, velocities and plain-kernel gradients this pass has at hand, and are added
// after the force, as its own pass would add them.
namespace {

template <int Dim, bool Viscosity>
void consistent_loop(Particles<Dim>& p, const NeighbourList<Dim>& nl, const CorrectionCoefficients<Dim>& rk,
                     const PlainPairTerms<Dim>& joined) {
  using Mat = typename Particles<Dim>::Mat;
  using Vec = typename Particles<Dim>::Vec;
  // V_j once per particle; sigma_j = S_j - p_j I from S and p as the pass reads them (the
  // arithmetic of Particles::total_stress, so the same bits, without an array of it).
  const std::vector<double>& volume = volumes(p);
  const double* xs = p.x.data()->data();
  const double* ss = p.S.data()->data();  // StressComponents: stress_index(a, b)
  const double* bs = rk.b.data()->data();
  const double* dAs = rk.dA.data()->data();
  const double* dbs = rk.db.data()->data();
  std::optional<ViscosityLanes<Dim>> viscosity;
  if constexpr (Viscosity) viscosity.emplace(p, *joined.viscosity);
  const double* vs = p.v.data()->data();
  for_each_particle(p.owned, [&](std::size_t i) ANVIL_INLINE {
    using namespace lanes;
    const auto kernel_i = CorrectedKernel<Dim>{nl, rk}.row(i);
    const Mat sigma_i = p.total_stress(i);
    // Four pairs at a time (lanes.hpp), each component of the sum in its lanes.
    std::array<D4, Dim> acc{};
    typename ViscosityLanes<Dim>::Sums viscous;
    const auto pairs = pairs_of(nl, i);
    const std::size_t end = pairs.n;
    for (std::size_t k = 0; k < end; k += width) {
      // j may be a ghost of a distributed run: the halo sends it its coefficients.
      const Block bl = block(pairs.j + k, end - k, static_cast<std::uint32_t>(i));
      const auto xj = gather_rows<Dim>(xs, bl.j, Dim);
      std::array<D4, Dim> xij, xji;
      for (int d = 0; d < Dim; ++d) {
        xij[d] = p.x[i][d] - xj[d];
        xji[d] = -xij[d];
      }
      const D4 w = load(pairs.w + k, end - k), f = load(pairs.f + k, end - k);
      const std::array<D4, Dim> gij = kernel_i.gradient(w, f, xij);
      // grad_j Wt_ji from j's coefficients, with W_ji = W_ij and grad_j W_ji = f x_ji.
      const auto bj = gather_rows<Dim>(bs, bl.j, Dim);
      const auto dAj = gather_rows<Dim>(dAs, bl.j, Dim);
      const auto dbj = gather_rows<Dim * Dim>(dbs, bl.j, Dim * Dim);  // db(c, a) at a * Dim + c
      D4 C = gather(rk.A.data(), bl.j);
      for (int c = 0; c < Dim; ++c) C += bj[c] * xji[c];
      const D4 Cf = C * f;
      std::array<D4, Dim> gji;
      for (int a = 0; a < Dim; ++a) {
        D4 t = dAj[a] + bj[a];
        for (int c = 0; c < Dim; ++c) t += dbj[a * Dim + c] * xji[c];
        gji[a] = t * w + Cf * xji[a];
      }
      const D4 Vj = where(bl.valid, gather(volume.data(), bl.j));
      // sigma_j(a, b) = S_j(a, b) - p_j I(a, b), I(a, b) = 1 or 0; the in-plane components of
      // S_j come first (2-D: xx, yy, xy of four).
      constexpr int in_plane = Dim == 2 ? 3 : 6, stored = Particles<Dim>::Stress::SizeAtCompileTime;
      const auto Sj = gather_rows<in_plane>(ss, bl.j, stored);
      const D4 pj = gather(p.p.data(), bl.j);
      const auto sigma_j = [&](int a, int b) { return Sj[stress_index<Dim>(a, b)] - pj * (a == b ? 1.0 : 0.0); };
      for (int a = 0; a < Dim; ++a) {
        D4 si = sigma_i(a, 0) * gij[0];
        D4 sj = sigma_j(a, 0) * gji[0];
        for (int b = 1; b < Dim; ++b) {
          si += sigma_i(a, b) * gij[b];
          sj += sigma_j(a, b) * gji[b];
        }
        acc[a] += Vj * (si - sj);
      }
      if constexpr (Viscosity) {
        const auto vj = gather_rows<Dim>(vs, bl.j, Dim);
        std::array<D4, Dim> vij, grad;
        for (int d = 0; d < Dim; ++d) {
          vij[d] = p.v[i][d] - vj[d];
          grad[d] = f * xij[d];
        }
        viscosity->add(viscous, p, i, bl, xij, vij, grad, viscosity->neighbours(bl));
      }
    }
    Vec sum;
    for (int a = 0; a < Dim; ++a) sum[a] = fold(acc[a]);
    p.a[i] += sum / p.rho[i];  // V_i / m_i
    if constexpr (Viscosity)
      viscosity->finish(p, i, viscous, *joined.viscous_heating, joined.viscous_heating_to_energy);
  });
}

}  // namespace

template <int Dim>
void momentum_consistent(Particles<Dim>& p, const NeighbourList<Dim>& nl, const CorrectionCoefficients<Dim>& rk,
                         const PlainPairTerms<Dim>& joined) {
  if (joined.viscosity != nullptr)
    consistent_loop<Dim, true>(p, nl, rk, joined);
  else
    consistent_loop<Dim, false>(p, nl, rk, joined);
}

template void momentum_consistent<2>(Particles<2>&, const NeighbourList<2>&, const CorrectionCoefficients<2>&,
                                     const PlainPairTerms<2>&);
template void momentum_consistent<3>(Particles<3>&, const NeighbourList<3>&, const CorrectionCoefficients<3>&,
                                     const PlainPairTerms<3>&);

}  // namespace anvil
