#include "anvil/isa.hpp"
#include "anvil/lanes.hpp"
#include "anvil/passes.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace anvil {

template <int Dim>
PenaltyOscillator penalty_oscillator(const Particles<Dim>& p, std::size_t i, double E, const PenaltyContact& contact) {
  const double area = Dim == 2 ? p.spacing[i] : p.spacing[i] * p.spacing[i];
  const double k = contact.depth_factor * E * area / p.h[i];
  const double d = contact.rate_factor * p.rho[i] * std::sqrt(E / p.rho[i]) * area;
  const double omega = std::sqrt(k / p.m[i]);
  return {omega, d / (2.0 * p.m[i] * omega)};
}

// dt = cfl * min(h / (c_L + |v|), contact bound). c_L^2 = c^2 + 4G/(3 rho) is the longitudinal
// (fastest) wave speed of an elastic solid. Penalty contact puts on a boundary particle a
// spring k = depth_factor E A / h0 and a dashpot d = rate_factor rho c A (eq (24)); the
// explicit central-difference limit of that damped oscillator, with omega^2 = k/m and
// zeta = d / (2 m omega), is dt < 2/omega (sqrt(1 + zeta^2) - zeta). Bounding dt by it
// (times the same safety factor) keeps the penalty from ever destabilising the step,
// whatever factors the scene chooses. A particle's inertia scaled by s (mass scaling) has
// c_L / sqrt(s), omega / sqrt(s) and zeta / sqrt(s).
//
// Four particles at a time, each lane one particle, with the operations of penalty_oscillator
// and of these formulas in the same order: each particle's bound has the bits it has computed
// alone (the oracle of time_step_test.cpp), and their minimum is exact in any order.
namespace {

// A thread's least bound, on a cache line of its own.
struct alignas(64) Least {
  double value = std::numeric_limits<double>::infinity();
};

struct Bounds {
  double G, E;
  const PenaltyContact* contact;
  const std::vector<double>* mass_scale;
};

template <int Dim>
ANVIL_LANE lanes::D4 particle_bounds(const Particles<Dim>& p, lanes::U4 i, const Bounds& b) {
  using namespace lanes;
  const D4 c = gather(p.c.data(), i), rho = gather(p.rho.data(), i), h = gather(p.h.data(), i);
  const auto v = gather_rows<Dim>(p.v.data()->data(), i, Dim);
  D4 v2 = v[0] * v[0];
  for (int d = 1; d < Dim; ++d) v2 += v[d] * v[d];
  // A scale of 1 divides by 1, which changes no bit: skipped.
  const D4 slower = b.mass_scale ? lanes::sqrt(gather(b.mass_scale->data(), i)) : splat(1.0);
  D4 cl = lanes::sqrt(c * c + (4.0 * b.G) / (3.0 * rho));
  if (b.mass_scale) cl /= slower;
  D4 dt = h / (cl + lanes::sqrt(v2));
  if (b.contact) {
    const D4 spacing = gather(p.spacing.data(), i), m = gather(p.m.data(), i);
    const D4 area = Dim == 2 ? spacing : spacing * spacing;
    const D4 k = b.contact->depth_factor * b.E * area / h;
    const D4 damping = b.contact->rate_factor * rho * lanes::sqrt(b.E / rho) * area;
    D4 omega = lanes::sqrt(k / m);
    D4 zeta = damping / (2.0 * m * omega);
    if (b.mass_scale) {
      omega /= slower;
      zeta /= slower;
    }
    const D4 bound = 2.0 / omega * (lanes::sqrt(1.0 + zeta * zeta) - zeta);
    dt = select((omega > 0.0) & (bound < dt), bound, dt);
  }
  return dt;
}

}  // namespace

template <int Dim>
double stable_time_step(const Particles<Dim>& p, const std::vector<Material>& materials,
                        double cfl, const PenaltyContact* contact, const std::vector<double>* mass_scale) {
  std::vector<Least> least(static_cast<std::size_t>(omp_get_max_threads()));
  for (const auto& body : p.bodies) {
    const Material& mat = materials[static_cast<std::size_t>(body.material)];
    const Bounds bounds{mat.shear_modulus, youngs_modulus(mat), contact, mass_scale};
    for_each_block_of_four(body.begin, body.end, threaded(p.owned),
                           [&](std::size_t first, std::size_t n, int thread) ANVIL_INLINE {
                             // The lanes past n repeat the last particle: the minimum is the same.
                             const lanes::D4 bound = particle_bounds(p, lanes::particles_from(first, n), bounds);
                             double& low = least[static_cast<std::size_t>(thread)].value;
                             for (int l = 0; l < lanes::width; ++l) low = bound[l] < low ? bound[l] : low;
                           });
  }
  double dt = std::numeric_limits<double>::infinity();
  for (const Least& l : least) dt = std::min(dt, l.value);
  return cfl * dt;
}

template double stable_time_step<2>(const Particles<2>&, const std::vector<Material>&, double,
                                    const PenaltyContact*, const std::vector<double>*);
template double stable_time_step<3>(const Particles<3>&, const std::vector<Material>&, double,
                                    const PenaltyContact*, const std::vector<double>*);
template PenaltyOscillator penalty_oscillator<2>(const Particles<2>&, std::size_t, double, const PenaltyContact&);
template PenaltyOscillator penalty_oscillator<3>(const Particles<3>&, std::size_t, double, const PenaltyContact&);

}  // namespace anvil
