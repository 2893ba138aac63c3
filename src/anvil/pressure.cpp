#include "anvil/isa.hpp"
#include "anvil/lanes.hpp"
#include "anvil/materials/equation_of_state.hpp"
#include "anvil/passes.hpp"

#include <type_traits>
#include <variant>

namespace anvil {

namespace {

// Mie-Gruneisen's pressure and sound speed (equation_of_state.cpp) four particles at a time,
// each lane one particle, with the same operations in the same order, the two branches of
// the Hugoniot selected per lane: each particle's p and c have the bits pressure() and
// sound_speed() give it (the oracle of pressure_test.cpp).
template <int Dim>
ANVIL_LANE void mie_gruneisen_of_four(Particles<Dim>& p, const MieGruneisenEos& eos, double rho0,
                                      std::size_t first, std::size_t n) {
  using namespace lanes;
  const U4 lane = particles_from(first, n);
  const D4 rho = gather(p.rho.data(), lane), e = gather(p.e.data(), lane);
  const D4 mu = rho / rho0 - 1.0;
  const double k = rho0 * eos.c0 * eos.c0;
  const double a = 1.0 - 0.5 * eos.gamma0;
  const double b = eos.s - 1.0;
  const D4 d = 1.0 - b * mu;
  const M4 tension = mu <= 0.0;  // a NaN takes the compression branch, as in hugoniot()
  const D4 hugoniot = select(tension, k * mu, k * mu * (1.0 + a * mu) / (d * d));
  const D4 slope = select(tension, splat(k), k * (1.0 + (2.0 * a + b) * mu) / (d * d * d));
  const D4 pressure = hugoniot + eos.gamma0 * rho0 * e;
  const D4 c_squared = slope / rho0 + pressure / (rho * rho) * eos.gamma0 * rho0;
  const double floor = eos.c0 * eos.c0;
  const D4 c = lanes::sqrt(select(c_squared < floor, splat(floor), c_squared));  // std::max's choice
  for (std::size_t l = 0; l < n; ++l) {
    p.p[first + l] = pressure[l];
    p.c[first + l] = c[l];
  }
}

}  // namespace

// The model is chosen once per body (std::visit), outside the particle loop.
template <int Dim>
void update_pressure(Particles<Dim>& p, const std::vector<Material>& materials) {
  for (const auto& body : p.bodies) {
    const Material& mat = materials[static_cast<std::size_t>(body.material)];
    std::visit(
        [&](const auto& eos) {
          if constexpr (std::is_same_v<std::decay_t<decltype(eos)>, MieGruneisenEos>) {
            for_each_block_of_four(body.begin, body.end, threaded(p.owned),
                                   [&](std::size_t first, std::size_t n, int) ANVIL_INLINE {
                                     mie_gruneisen_of_four(p, eos, mat.density, first, n);
                                   });
          } else {
#pragma omp parallel for schedule(static) if (threaded(p.owned))
            for (std::size_t i = body.begin; i < body.end; ++i) {
              p.p[i] = pressure(eos, mat.density, p.rho[i], p.e[i]);
              p.c[i] = sound_speed(eos, mat.density, p.rho[i], p.e[i]);
            }
          }
        },
        mat.eos);
  }
}

template void update_pressure<2>(Particles<2>&, const std::vector<Material>&);
template void update_pressure<3>(Particles<3>&, const std::vector<Material>&);

}  // namespace anvil
