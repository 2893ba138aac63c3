#pragma once
// Shared fixtures for the solver tests: lattices of particles, the paper's steel and two
// other materials, and Particles<Dim> filled directly for the unit tests of single passes.

#include "anvil/config.hpp"
#include "anvil/isa.hpp"
#include "anvil/neighbour_search.hpp"
#include "anvil/particles.hpp"
#include "anvil/passes.hpp"

#include <omp.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace anvil::test {

// Cell-centred lattice filling the box [lo, hi] (z ignored in 2-D), spacing dx.
inline BodyParticles box_body(int dim, const Vec3& lo, const Vec3& hi, double dx, int material = 0) {
  BodyParticles b;
  b.name = "box";
  b.material = material;
  b.spacing = dx;
  const int nx = static_cast<int>(std::lround((hi.x() - lo.x()) / dx));
  const int ny = static_cast<int>(std::lround((hi.y() - lo.y()) / dx));
  const int nz = dim == 3 ? static_cast<int>(std::lround((hi.z() - lo.z()) / dx)) : 1;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        b.positions.emplace_back(lo.x() + (i + 0.5) * dx, lo.y() + (j + 0.5) * dx,
                                 dim == 3 ? lo.z() + (k + 0.5) * dx : 0.0);
        b.volumes.push_back(dim == 3 ? dx * dx * dx : dx * dx);
      }
  return b;
}

// Table 1 of the paper: steel, elastic-perfectly plastic, Mie-Gruneisen.
inline Material steel(bool plastic = true) {
  Material m;
  m.name = "steel";
  m.density = 7850;
  m.shear_modulus = 77e9;
  m.eos = MieGruneisenEos{4580, 1.49, 2.02};
  if (plastic)
    m.strength = PerfectPlasticStrength{600e6};
  else
    m.strength = ElasticStrength{};
  return m;
}

// OFHC copper: Johnson and Cook's (1983) strength, Steinberg's Mie-Gruneisen constants.
inline Material copper() {
  return {.name = "copper",
          .density = 8930,
          .shear_modulus = 47.7e9,
          .eos = MieGruneisenEos{3940, 1.489, 2.02},
          .strength = JohnsonCookStrength{90e6, 292e6, 0.31, 0.025, 1.09, 1.0, 1356.0, 293.15},
          .specific_heat = 383.0};
}

// An elastic aluminium with a linear equation of state.
inline Material aluminium() {
  return {.name = "aluminium",
          .density = 2700,
          .shear_modulus = 26e9,
          .eos = LinearEos{70e9},
          .strength = ElasticStrength{},
          .specific_heat = 900.0};
}

// The neighbours within 2h with the cubic spline evaluated, for single-pass tests.
template <int Dim>
NeighbourList<Dim> neighbours(const Particles<Dim>& p) {
  NeighbourList<Dim> nl;
  nl.build(p.x, p.h, p.owned, 2.0);
  nl.evaluate_kernel(p.x, p.h, KernelType::cubic_spline);
  return nl;
}

// Particles of several bodies at rest, body k stored after body k-1 with density rho0[k],
// for single-pass tests of the per-body dispatch.
template <int Dim>
Particles<Dim> particles_from(const std::vector<BodyParticles>& bodies,
                              const std::vector<double>& rho0) {
  Particles<Dim> p;
  std::size_t n = 0;
  for (const auto& b : bodies) n += b.positions.size();
  p.x.reserve(n);
  p.v.assign(n, Particles<Dim>::Vec::Zero());
  p.a.assign(n, Particles<Dim>::Vec::Zero());
  p.e.assign(n, 0.0);
  p.p.assign(n, 0.0);
  p.c.assign(n, 0.0);
  p.drho.assign(n, 0.0);
  p.de.assign(n, 0.0);
  p.S.assign(n, Particles<Dim>::Stress::Zero());
  p.dS.assign(n, Particles<Dim>::Stress::Zero());
  p.L.assign(n, Particles<Dim>::Mat::Zero());
  for (std::size_t k = 0; k < bodies.size(); ++k) {
    const BodyParticles& b = bodies[k];
    const std::size_t begin = p.x.size();
    for (std::size_t i = 0; i < b.positions.size(); ++i) {
      p.x.push_back(b.positions[i].template head<Dim>());
      p.m.push_back(rho0[k] * b.volumes[i]);
      p.rho.push_back(rho0[k]);
      p.h.push_back(b.h_over_spacing * b.spacing);
      p.spacing.push_back(b.spacing);
      p.body.push_back(static_cast<int>(k));
    }
    p.bodies.push_back({begin, p.x.size(), b.material});
  }
  p.owned = n;
  return p;
}

// Particles of one body at rest with density rho0, for single-pass tests.
template <int Dim>
Particles<Dim> particles_from(const BodyParticles& b, double rho0) {
  return particles_from<Dim>(std::vector<BodyParticles>{b}, std::vector<double>{rho0});
}

// ---- Effect arrays, for single-pass tests that stand in for the effects' modules ----
// The array `name` of p's field registry, registered with p.size() copies of `init` on first
// use (as the effect's module would register it).
template <class T, int Dim>
std::vector<T>& field(Particles<Dim>& p, const std::string& name, const T& init) {
  if (auto* a = p.fields.template find<T>(name)) return *a;
  return p.fields.add(name, p.size(), init);
}
template <int Dim>
using VecOf = typename Particles<Dim>::Vec;
template <int Dim>
using MatOf = typename Particles<Dim>::Mat;

#define ANVIL_TEST_FIELD(NAME, TYPE, INIT)                                 \
  template <int Dim>                                                       \
  std::vector<TYPE>& NAME(Particles<Dim>& p) {                             \
    return field<TYPE>(p, #NAME, INIT);                                    \
  }
ANVIL_TEST_FIELD(plastic_strain, double, 0.0)
ANVIL_TEST_FIELD(plastic_strain_rate, double, 0.0)
ANVIL_TEST_FIELD(temperature, double, 0.0)
ANVIL_TEST_FIELD(colour_ratio, double, 1.0)
ANVIL_TEST_FIELD(is_boundary, char, char{0})
ANVIL_TEST_FIELD(contact_force, VecOf<Dim>, VecOf<Dim>::Zero().eval())
ANVIL_TEST_FIELD(penetration, double, 0.0)
ANVIL_TEST_FIELD(contact_clearance, double, -std::numeric_limits<double>::infinity())
ANVIL_TEST_FIELD(x_at_contact_query, VecOf<Dim>, VecOf<Dim>::Zero().eval())
ANVIL_TEST_FIELD(travel_at_contact_query, double, 0.0)
ANVIL_TEST_FIELD(contact_allowance, double, -1.0)
ANVIL_TEST_FIELD(friction_traction, VecOf<Dim>, VecOf<Dim>::Zero().eval())
ANVIL_TEST_FIELD(xsph_velocity, VecOf<Dim>, VecOf<Dim>::Zero().eval())
ANVIL_TEST_FIELD(artificial_stress, MatOf<Dim>, MatOf<Dim>::Zero().eval())
ANVIL_TEST_FIELD(viscous_heating, double, 0.0)
ANVIL_TEST_FIELD(e_start, double, 0.0)
ANVIL_TEST_FIELD(rho_start, double, 0.0)
ANVIL_TEST_FIELD(sigma_start, MatOf<Dim>, MatOf<Dim>::Zero().eval())
#undef ANVIL_TEST_FIELD

// An effect's array if it is registered, else null (the effect is off).
template <class T, int Dim>
const std::vector<T>* find(const Particles<Dim>& p, const std::string& name) {
  return p.fields.template find<T>(name);
}

template <int Dim>
PlasticFields plastic_fields(Particles<Dim>& p) {
  return {plastic_strain(p), plastic_strain_rate(p)};
}
template <int Dim>
BoundaryFields boundary_fields(Particles<Dim>& p) {
  return {colour_ratio(p), is_boundary(p)};
}
template <int Dim>
StepStart<Dim> step_start(Particles<Dim>& p) {
  return {e_start(p), rho_start(p), sigma_start(p)};
}
// The contact's arrays as its module registers them for `params`.
template <int Dim>
ContactFields<Dim> contact_fields(Particles<Dim>& p, const PenaltyContact& params) {
  ContactFields<Dim> f{contact_force(p), penetration(p), contact_clearance(p), x_at_contact_query(p),
                       travel_at_contact_query(p)};
  if (params.allow_initial_penetration) f.allowance = &contact_allowance(p);
  if (params.friction) f.friction_traction = &friction_traction(p);
  return f;
}

// ---- Passes that take four particles at a time in lanes ----
// A lattice of one body at rest, spacing 1 mm, density rho0, of more particles than a pass
// needs to fork threads (threaded(), particles.hpp) and not a multiple of four, so that a
// thread's last block is short: 65 x 65 in 2-D, 17^3 in 3-D.
template <int Dim>
Particles<Dim> lanes_lattice(double rho0) {
  const Vec3 hi = Dim == 2 ? Vec3(65e-3, 65e-3, 0) : Vec3(17e-3, 17e-3, 17e-3);
  return particles_from<Dim>(box_body(Dim, Vec3::Zero(), hi, 1e-3), rho0);
}

// Runs f(isa, threads) on every instruction set this CPU supports (the baseline first) and
// on 1 and 2 threads, and restores the instruction set and thread count; returns how many
// runs it made.
template <class F>
int on_each_isa_and_thread_count(F&& f) {
  const Isa isa_before = active_isa();
  const int threads_before = omp_get_max_threads();
  int runs = 0;
  for (const Isa isa : {Isa::generic, Isa::avx2, Isa::avx512}) {
    if (!cpu_supports(isa)) continue;
    use_isa(isa);
    for (const int threads : {1, 2}) {
      omp_set_num_threads(threads);
      f(isa, threads);
      ++runs;
    }
  }
  use_isa(isa_before);
  omp_set_num_threads(threads_before);
  return runs;
}

}  // namespace anvil::test
