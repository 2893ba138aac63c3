#include "anvil/artificial_viscosity.hpp"
#include "anvil/isa.hpp"
#include "anvil/lanes.hpp"
#include "anvil/energy_equation.hpp"
#include "anvil/momentum.hpp"
#include "anvil/pair_kernel.hpp"
#include "anvil/passes.hpp"
#include "anvil/viscosity_lanes.hpp"

#include <algorithm>
#include <array>
#include <optional>
#include <stdexcept>
#include <vector>

namespace anvil {

namespace {

// One pass over the pairs for the parts that are on, each part's pair term taken from its
// own header (momentum.hpp, artificial_viscosity.hpp, energy_equation.hpp). Each part keeps
// its own accumulator, and they are added to a and de in a fixed order (the force, then the
// viscosity's force and heating, then the energy equation's work), so the fused pass gives
// the same bits as the parts run one by one. XSPH's sum is added pair by pair in the list's
// order, the order of its own pass (xsph.cpp), not per lane: the same bits as that pass.
template <int Dim, bool Momentum, bool Viscosity, bool Energy, bool Drift>
void pair_loop(Particles<Dim>& p, const NeighbourList<Dim>& nl, const PlainPairTerms<Dim>& terms) {
  using Mat = typename Particles<Dim>::Mat;
  // Per particle, not per pair: sigma/rho^2 at t^{n+1} for the force, the step's mean of
  // sigma/rho^2 for the energy equation (the viscosity's: viscosity_lanes.hpp).
  std::vector<Mat>& s = p.scratch.s;
  std::vector<Mat>& s_mean = p.scratch.s_mean;
  if constexpr (Momentum || Energy) {
    if constexpr (Momentum) s.resize(p.size());
    if constexpr (Energy) s_mean.resize(p.size());
#pragma omp parallel for schedule(static) if (threaded(p.owned))
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Mat sigma = p.total_stress(i);
      if constexpr (Momentum) s[i] = momentum_stress(sigma, p.rho[i]);
      if constexpr (Energy)
        s_mean[i] = energy_mean_stress((*terms.sigma_start)[i], (*terms.rho_start)[i], sigma, p.rho[i]);
    }
  }
  std::optional<ViscosityLanes<Dim>> viscosity;
  if constexpr (Viscosity) viscosity.emplace(p, *terms.viscosity);
  const bool heat_to_de = terms.viscous_heating_to_energy;
  const double xsph_epsilon = Drift ? terms.xsph->epsilon : 0.0;
  const double* xs = p.x.data()->data();
  const double* vs = p.v.data()->data();
  const double* ss = Momentum ? s.data()->data() : nullptr;
  const double* sms = Energy ? s_mean.data()->data() : nullptr;
  for_each_particle(p.owned, [&](std::size_t i) ANVIL_INLINE {
    using namespace lanes;
    // Four pairs at a time (lanes.hpp); each part's sums in their own lanes.
    std::array<D4, Dim> acc{};
    typename ViscosityLanes<Dim>::Sums viscous;
    D4 work = zero();
    typename Particles<Dim>::Vec drift = Particles<Dim>::Vec::Zero();
    const auto pairs = pairs_of(nl, i);
    const std::size_t end = pairs.n;
    for (std::size_t k = 0; k < end; k += width) {
      const Block bl = block(pairs.j + k, end - k, static_cast<std::uint32_t>(i));
      const auto xj = gather_rows<Dim>(xs, bl.j, Dim);
      const auto vj = gather_rows<Dim>(vs, bl.j, Dim);
      std::array<D4, Dim> xij, vij;
      for (int d = 0; d < Dim; ++d) {
        xij[d] = p.x[i][d] - xj[d];
        vij[d] = p.v[i][d] - vj[d];
      }
      const D4 f = load(pairs.f + k, end - k);  // +0 past the list's end: no term there
      std::array<D4, 4> sj4;  // m, h, c, rho of the neighbours (with the viscosity)
      if constexpr (Viscosity)
        sj4 = viscosity->neighbours(bl);
      else
        sj4[0] = gather(p.m.data(), bl.j);
      const D4 mj = sj4[0];
      std::array<D4, Dim> grad;
      for (int d = 0; d < Dim; ++d) grad[d] = f * xij[d];
      if constexpr (Momentum) {
        // m_j (s_i + s_j) grad_i W_ij (momentum.hpp), s column-major.
        const auto sj = gather_rows<Dim * Dim>(ss, bl.j, Dim * Dim);
        for (int a = 0; a < Dim; ++a) {
          D4 t = (mj * (s[i](a, 0) + sj[a])) * grad[0];
          for (int c = 1; c < Dim; ++c) t += (mj * (s[i](a, c) + sj[c * Dim + a])) * grad[c];
          acc[a] += t;
        }
      }
      if constexpr (Energy) {
        // m_j f_ij v_ij . (sm_i + sm_j) x_ij (energy_equation.hpp).
        const auto smj = gather_rows<Dim * Dim>(sms, bl.j, Dim * Dim);
        D4 dot = zero();
        for (int a = 0; a < Dim; ++a) {
          D4 t = (s_mean[i](a, 0) + smj[a]) * xij[0];
          for (int c = 1; c < Dim; ++c) t += (s_mean[i](a, c) + smj[c * Dim + a]) * xij[c];
          dot = a == 0 ? vij[0] * t : dot + vij[a] * t;
        }
        work += mj * f * dot;
      }
      if constexpr (Viscosity) viscosity->add(viscous, p, i, bl, xij, vij, grad, sj4);
      if constexpr (Drift) {
        // 2 m_j / (rho_i + rho_j) W_ij (v_j - v_i), the arithmetic of xsph.cpp.
        const D4 rhoj = Viscosity ? sj4[3] : gather(p.rho.data(), bl.j);
        const D4 weight = (2.0 * mj) / (p.rho[i] + rhoj) * load(pairs.w + k, end - k);
        const std::size_t real = std::min<std::size_t>(width, end - k);
        for (int d = 0; d < Dim; ++d) {
          const D4 term = weight * (vj[d] - p.v[i][d]);
          for (std::size_t l = 0; l < real; ++l) drift[d] += term[l];
        }
      }
    }
    if constexpr (Momentum)
      for (int d = 0; d < Dim; ++d) p.a[i][d] += fold(acc[d]);
    if constexpr (Viscosity) viscosity->finish(p, i, viscous, *terms.viscous_heating, heat_to_de);
    if constexpr (Energy) p.de[i] -= 0.5 * fold(work);
    if constexpr (Drift) (*terms.xsph_velocity)[i] = xsph_epsilon * drift;
  });
}

template <int Dim, bool Momentum, bool Viscosity, bool Drift>
void with_energy(Particles<Dim>& p, const NeighbourList<Dim>& nl, const PlainPairTerms<Dim>& t) {
  if (t.energy_equation())
    pair_loop<Dim, Momentum, Viscosity, true, Drift>(p, nl, t);
  else
    pair_loop<Dim, Momentum, Viscosity, false, Drift>(p, nl, t);
}

template <int Dim, bool Momentum, bool Drift>
void with_viscosity(Particles<Dim>& p, const NeighbourList<Dim>& nl, const PlainPairTerms<Dim>& t) {
  if (t.viscosity != nullptr)
    with_energy<Dim, Momentum, true, Drift>(p, nl, t);
  else
    with_energy<Dim, Momentum, false, Drift>(p, nl, t);
}

}  // namespace

template <int Dim>
void plain_pair_terms(Particles<Dim>& p, const NeighbourList<Dim>& nl, const PlainPairTerms<Dim>& terms) {
  // XSPH rides with the force only (the solver's pass always has it): fewer variants to compile.
  if ((terms.xsph != nullptr) != (terms.xsph_velocity != nullptr) || (terms.xsph != nullptr && !terms.momentum))
    throw std::logic_error("plain_pair_terms: XSPH joins the pass with the force and its velocity array");
  if (!terms.momentum && terms.viscosity == nullptr && !terms.energy_equation()) return;
  if (terms.xsph != nullptr)
    with_viscosity<Dim, true, true>(p, nl, terms);
  else if (terms.momentum)
    with_viscosity<Dim, true, false>(p, nl, terms);
  else
    with_viscosity<Dim, false, false>(p, nl, terms);
}

template void plain_pair_terms<2>(Particles<2>&, const NeighbourList<2>&, const PlainPairTerms<2>&);
template void plain_pair_terms<3>(Particles<3>&, const NeighbourList<3>&, const PlainPairTerms<3>&);

}  // namespace anvil
