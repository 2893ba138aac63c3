#pragma once
// The viscosity's Pi_ij terms (artificial_viscosity.hpp) four pairs at a time (lanes.hpp),
// for the passes that carry them: the plain-kernel pair pass (pair_forces.cpp) and the
// consistent force (momentum.cpp). The terms are summed apart from the pass's other sums and
// added to a and de after them, so a pass that carries the viscosity gives the bits of the
// passes run one after the other. The gradient is the plain kernel's, f_ij x_ij, in both.

#include "anvil/artificial_viscosity.hpp"
#include "anvil/isa.hpp"
#include "anvil/lanes.hpp"
#include "anvil/particles.hpp"

#include <array>
#include <vector>

namespace anvil {

template <int Dim>
class ViscosityLanes {
 public:
  // The per-particle inputs, once per pass: m, h, c and rho side by side (a lane reads a
  // neighbour's four with one load) and the switch's share.
  ViscosityLanes(const Particles<Dim>& p, const ArtificialViscosity& params)
      : av_(params), scalars_(p.scratch.viscosity_scalars), share_(p.scratch.viscosity_share) {
    const std::size_t n = p.size();
    scalars_.resize(n);
#pragma omp parallel for schedule(static) if (threaded(p.owned))
    for (std::size_t i = 0; i < n; ++i) scalars_[i] = {p.m[i], p.h[i], p.c[i], p.rho[i]};
    if (!av_.compression_switch) return;
    share_.resize(n);
#pragma omp parallel for schedule(static) if (threaded(p.owned))
    for (std::size_t i = 0; i < n; ++i) share_[i] = compression_share(p.strain_rate(i), p.spin(i), p.c[i], p.h[i]);
  }

  struct Sums {
    std::array<lanes::D4, Dim> force{};
    lanes::D4 heat{};
  };

  // m_j, h_j, c_j, rho_j of a block's neighbours.
  ANVIL_INLINE std::array<lanes::D4, 4> neighbours(const lanes::Block& bl) const {
    return lanes::gather_rows<4>(scalars_.data()->data(), bl.j, 4);
  }

  // The block's approaching pairs: sj4 from neighbours(), grad = f_ij x_ij.
  ANVIL_INLINE void add(Sums& s, const Particles<Dim>& p, std::size_t i, const lanes::Block& bl,
                        const std::array<lanes::D4, Dim>& xij, const std::array<lanes::D4, Dim>& vij,
                        const std::array<lanes::D4, Dim>& grad, const std::array<lanes::D4, 4>& sj4) const {
    using namespace lanes;
    D4 vx = vij[0] * xij[0], r2 = xij[0] * xij[0];
    for (int d = 1; d < Dim; ++d) {
      vx += vij[d] * xij[d];
      r2 += xij[d] * xij[d];
    }
    const M4 approaching = bl.valid & (vx < 0.0);
    if (!any(approaching)) return;
    const D4 mj = sj4[0];
    const D4 h = 0.5 * (p.h[i] + sj4[1]);
    const D4 mu = h * vx / (r2 + av_.eta_squared * h * h);
    D4 pi = (-av_.alpha * (0.5 * (p.c[i] + sj4[2])) * mu + av_.beta * mu * mu) / (0.5 * (p.rho[i] + sj4[3]));
    if (av_.compression_switch) pi *= 0.5 * (share_[i] + gather(share_.data(), bl.j));
    pi = where(approaching, pi);
    D4 vg = vij[0] * grad[0];
    for (int d = 1; d < Dim; ++d) vg += vij[d] * grad[d];
    for (int d = 0; d < Dim; ++d) s.force[d] -= mj * pi * grad[d];
    s.heat += mj * pi * vg;
  }

  // a_i and the heating (to de_i as well with the energy equation) from particle i's sums.
  ANVIL_INLINE void finish(Particles<Dim>& p, std::size_t i, const Sums& s, std::vector<double>& heating,
                           bool heating_to_energy) const {
    const double h = 0.5 * lanes::fold(s.heat);
    heating[i] = h;
    for (int d = 0; d < Dim; ++d) p.a[i][d] += lanes::fold(s.force[d]);
    if (heating_to_energy) p.de[i] += h;
  }

 private:
  const ArtificialViscosity& av_;
  std::vector<std::array<double, 4>>& scalars_;  // the particles' scratch
  std::vector<double>& share_;
};

}  // namespace anvil
