#include "anvil/passes.hpp"

#include <cmath>
#include <vector>

namespace anvil {

namespace {

// The compression share f_i of the viscosity's switch (artificial_viscosity.cpp) for every
// particle a pair may read (ghosts included, whose gradient is their owner's).
template <int Dim>
std::vector<double> compression_share(const Particles<Dim>& p) {
  std::vector<double> share(p.size());
#pragma omp parallel for schedule(static) if (threaded(p.owned))
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double div = p.strain_rate[i].trace();
    const Mat3 deviatoric = p.strain_rate[i] - div / 3.0 * Mat3::Identity() + p.spin[i];
    share[i] = std::abs(div) / (std::abs(div) + deviatoric.norm() + 1e-4 * p.c[i] / p.h[i]);
  }
  return share;
}

// One pass over the pairs for the parts that are on. Each part keeps its own accumulator,
// and they are added to a and de in the order the separate passes used (momentum, then the
// viscosity's force and heating, then the energy equation's work), with the arithmetic of
// each written as it was, so a fused pass gives the same bits as the parts run one by one.
template <int Dim, bool Momentum, bool Viscosity, bool Energy>
void pair_loop(Particles<Dim>& p, const NeighbourList<Dim>& nl, const PlainPairTerms& terms) {
  using Mat = typename Particles<Dim>::Mat;
  using Vec = typename Particles<Dim>::Vec;
  // Per particle, not per pair: sigma/rho^2 at t^{n+1} for the force, the step's mean of
  // sigma/rho^2 for the energy equation (energy_equation.cpp), the compression share.
  std::vector<Mat> s, s_mean;
  if constexpr (Momentum || Energy) {
    if constexpr (Momentum) s.resize(p.size());
    if constexpr (Energy) s_mean.resize(p.size());
#pragma omp parallel for schedule(static) if (threaded(p.owned))
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Mat sigma = p.total_stress(i);
      if constexpr (Momentum) s[i] = sigma / (p.rho[i] * p.rho[i]);
      if constexpr (Energy)
        s_mean[i] = 0.5 * (p.sigma_start[i] / (p.rho_start[i] * p.rho_start[i]) +
                           sigma / (p.rho[i] * p.rho[i]));
    }
  }
  const ArtificialViscosity* av = terms.viscosity;
  const bool switched = Viscosity && av->compression_switch;
  const std::vector<double> share = switched ? compression_share(p) : std::vector<double>{};
  const bool heat_to_de = terms.viscous_heating_to_energy;

#pragma omp parallel for schedule(static) if (threaded(p.owned))
  for (std::size_t i = 0; i < p.owned; ++i) {
    Vec acc = Vec::Zero(), acc_viscous = Vec::Zero();
    double heat = 0.0, work = 0.0;
    for (std::size_t k = nl.begin(i); k < nl.end(i); ++k) {
      const std::size_t j = nl.j[k];
      if constexpr (Momentum) acc += p.m[j] * (s[i] + s[j]) * (nl.f[k] * (p.x[i] - p.x[j]));
      if constexpr (Energy) {
        const Vec vij = p.v[i] - p.v[j];
        work += p.m[j] * nl.f[k] * vij.dot((s_mean[i] + s_mean[j]) * (p.x[i] - p.x[j]));
      }
      if constexpr (Viscosity) {
        const Vec xij = p.x[i] - p.x[j];
        const Vec vij = p.v[i] - p.v[j];
        const double vx = vij.dot(xij);
        if (vx >= 0.0) continue;  // last in the loop body: the other parts are done
        const double h = 0.5 * (p.h[i] + p.h[j]);
        const double mu = h * vx / (xij.squaredNorm() + av->eta_squared * h * h);
        double pi = (-av->alpha * 0.5 * (p.c[i] + p.c[j]) * mu + av->beta * mu * mu) /
                    (0.5 * (p.rho[i] + p.rho[j]));
        if (switched) pi *= 0.5 * (share[i] + share[j]);
        const Vec grad = nl.f[k] * xij;
        acc_viscous -= p.m[j] * pi * grad;
        heat += p.m[j] * pi * vij.dot(grad);
      }
    }
    if constexpr (Momentum) p.a[i] += acc;
    if constexpr (Viscosity) {
      p.a[i] += acc_viscous;
      p.viscous_heating[i] = 0.5 * heat;
      if (heat_to_de) p.de[i] += 0.5 * heat;
    }
    if constexpr (Energy) p.de[i] -= 0.5 * work;
  }
}

template <int Dim, bool Momentum, bool Viscosity>
void with_energy(Particles<Dim>& p, const NeighbourList<Dim>& nl, const PlainPairTerms& t) {
  if (t.energy_equation)
    pair_loop<Dim, Momentum, Viscosity, true>(p, nl, t);
  else
    pair_loop<Dim, Momentum, Viscosity, false>(p, nl, t);
}

template <int Dim, bool Momentum>
void with_viscosity(Particles<Dim>& p, const NeighbourList<Dim>& nl, const PlainPairTerms& t) {
  if (t.viscosity != nullptr)
    with_energy<Dim, Momentum, true>(p, nl, t);
  else
    with_energy<Dim, Momentum, false>(p, nl, t);
}

}  // namespace

template <int Dim>
void plain_pair_terms(Particles<Dim>& p, const NeighbourList<Dim>& nl, const PlainPairTerms& terms) {
  if (!terms.momentum && terms.viscosity == nullptr && !terms.energy_equation) return;
  if (terms.momentum)
    with_viscosity<Dim, true>(p, nl, terms);
  else
    with_viscosity<Dim, false>(p, nl, terms);
}

template void plain_pair_terms<2>(Particles<2>&, const NeighbourList<2>&, const PlainPairTerms&);
template void plain_pair_terms<3>(Particles<3>&, const NeighbourList<3>&, const PlainPairTerms&);

}  // namespace anvil
