// The stable step (time_step.cpp) against its two limits, each derived here: the CFL limit
// h / (c_L + |v|) with the longitudinal speed c_L^2 = (K + 4G/3) / rho of an elastic solid,
// and the limit of the penalty spring and dashpot of eq (24) on one particle, checked both
// against the closed form of the central-difference limit of a damped oscillator and by
// integrating that oscillator with the solver's kick-drift-kick leapfrog just under and just
// over the step returned.
#include "anvil/isa.hpp"
#include "anvil/passes.hpp"
#include "support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace anvil {
namespace {

constexpr double dx = 1e-3;
constexpr double cfl = 0.3;

// Steel (Table 1): K = rho0 c0^2, the bulk speed at the reference state is c0.
constexpr double rho0 = 7850.0, c0 = 4580.0, G = 77e9;
constexpr double K = rho0 * c0 * c0;

template <int Dim>
Particles<Dim> lattice_at_rest(double rho) {
  const Vec3 hi = Dim == 2 ? Vec3(8e-3, 6e-3, 0) : Vec3(5e-3, 4e-3, 3e-3);
  auto p = test::particles_from<Dim>(test::box_body(Dim, Vec3::Zero(), hi, dx), rho0);
  p.rho.assign(p.size(), rho);
  p.c.assign(p.size(), c0);
  return p;
}

// Round-off: a handful of operations on each side, each good to 1e-16.
constexpr double rounding = 1e-14;

template <int Dim>
void lattice_at_rest_gives_cfl_h_over_cl() {
  const auto p = lattice_at_rest<Dim>(rho0);
  const double cl = std::sqrt((K + 4.0 / 3.0 * G) / rho0);
  const double expected = cfl * 1.5 * dx / cl;
  EXPECT_NEAR(stable_time_step(p, {test::steel()}, cfl, nullptr), expected, rounding * expected);
}

TEST(TimeStep, LatticeAtRestGivesCflTimesHOverLongitudinalSpeed2D) {
  lattice_at_rest_gives_cfl_h_over_cl<2>();
}
TEST(TimeStep, LatticeAtRestGivesCflTimesHOverLongitudinalSpeed3D) {
  lattice_at_rest_gives_cfl_h_over_cl<3>();
}

// One particle's bound, written as the plain expressions of time_step.cpp's header: the
// oracle of the pass, which takes four particles at a time.
template <int Dim>
double one_particle_bound(const Particles<Dim>& p, std::size_t i, const Material& mat,
                          const PenaltyContact& contact, const std::vector<double>& mass_scale) {
  const double slower = std::sqrt(mass_scale[i]);
  const double cl = std::sqrt(p.c[i] * p.c[i] + 4.0 * mat.shear_modulus / (3.0 * p.rho[i])) / slower;
  double dt = p.h[i] / (cl + p.v[i].norm());
  PenaltyOscillator o = penalty_oscillator(p, i, youngs_modulus(mat), contact);
  o.omega /= slower;
  o.zeta /= slower;
  if (o.omega > 0.0) dt = std::min(dt, 2.0 / o.omega * (std::sqrt(1.0 + o.zeta * o.zeta) - o.zeta));
  return dt;
}

// Every particle's bound, to the bit, whichever lane of four, thread and instruction set it
// falls to: over 4096 particles (threaded; the last block short) in two bodies of different
// stiffness, each state, smoothing length and inertia scale drawn at random. Particle k is
// made the least bounded twice: by its speed (the CFL limit), and by a small mass (the
// penalty's limit); the pass must return cfl times the oracle's bound, with contact and
// without.
template <int Dim>
void every_particle_bound_to_the_bit() {
  auto p = test::lanes_lattice<Dim>(rho0);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> mass_scale(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.rho[i] = rho0 * (0.9 + 0.2 * u(rng));
    p.c[i] = c0 * (0.8 + 0.4 * u(rng));
    p.h[i] = dx * (1.2 + 0.8 * u(rng));
    for (int d = 0; d < Dim; ++d) p.v[i][d] = 200.0 * (u(rng) - 0.5);
    mass_scale[i] = 1.0 + 99.0 * u(rng);
  }
  const std::vector<double> unscaled(p.size(), 1.0);
  const std::size_t split = p.size() / 3;
  Material soft = test::steel();
  soft.shear_modulus = 0.3 * G;
  const std::vector<Material> materials = {test::steel(), soft};
  p.bodies = {{0, split, 0}, {split, p.size(), 1}};
  const auto material = [&](std::size_t i) -> const Material& { return materials[i < split ? 0 : 1]; };
  PenaltyContact contact;
  contact.rate_factor = 3.0;
  PenaltyContact no_penalty;  // the oracle without contact: no spring, no dashpot
  no_penalty.rate_factor = 0.0;
  no_penalty.depth_factor = 0.0;
  const auto least_bound = [&](const PenaltyContact& c) {
    double least = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < p.size(); ++i)
      least = std::min(least, one_particle_bound(p, i, material(i), c, mass_scale));
    return least;
  };

  int checked = 0;
  const int runs = test::on_each_isa_and_thread_count([&](Isa isa, int threads) {
    for (std::size_t k = 0; k < p.size(); k += k + 8 < p.size() ? 61 : 1) {
      const auto v = p.v[k];
      const double m = p.m[k];
      p.v[k] = Particles<Dim>::Vec::Constant(1e6);
      ASSERT_EQ(least_bound(contact), one_particle_bound(p, k, material(k), contact, mass_scale));
      EXPECT_EQ(stable_time_step(p, materials, cfl, &contact, &mass_scale), cfl * least_bound(contact))
          << "particle " << k << " by its speed, " << isa_name(isa) << ", " << threads << " threads";
      EXPECT_EQ(stable_time_step(p, materials, cfl, nullptr, &mass_scale), cfl * least_bound(no_penalty))
          << "particle " << k << " without contact, " << isa_name(isa) << ", " << threads << " threads";
      // Without mass scaling the pass skips the division by 1: the same bits as a scale of 1.
      EXPECT_EQ(stable_time_step(p, materials, cfl, &contact, nullptr),
                stable_time_step(p, materials, cfl, &contact, &unscaled))
          << "particle " << k << " without mass scaling, " << isa_name(isa) << ", " << threads << " threads";
      p.v[k] = v;
      p.m[k] = 1e-8 * m;
      ASSERT_EQ(least_bound(contact), one_particle_bound(p, k, material(k), contact, mass_scale));
      EXPECT_EQ(stable_time_step(p, materials, cfl, &contact, &mass_scale), cfl * least_bound(contact))
          << "particle " << k << " by its penalty, " << isa_name(isa) << ", " << threads << " threads";
      p.m[k] = m;
      ++checked;
    }
  });
  EXPECT_GE(runs, 2);
  EXPECT_GE(checked, runs * 70);
}

TEST(TimeStep, EveryParticlesBoundToTheBitIn2D) { every_particle_bound_to_the_bit<2>(); }
TEST(TimeStep, EveryParticlesBoundToTheBitIn3D) { every_particle_bound_to_the_bit<3>(); }

// One particle moving at 300 m/s (components 180, -240) sets the step; so does, at rest, one
// compressed particle with the faster sound speed of its state.
template <int Dim>
void moving_particle_lowers_the_step() {
  auto p = lattice_at_rest<Dim>(rho0);
  const std::size_t fast = p.size() / 2;
  p.v[fast][0] = 180.0;
  p.v[fast][1] = -240.0;
  const double cl = std::sqrt((K + 4.0 / 3.0 * G) / rho0);
  const double expected = cfl * 1.5 * dx / (cl + 300.0);
  EXPECT_NEAR(stable_time_step(p, {test::steel()}, cfl, nullptr), expected, rounding * expected);

  // Compressed 5 % with the sound speed of that state: c_L follows the particle's rho and c.
  p.v[fast].setZero();
  const double rho = 1.05 * rho0, c = 5100.0;
  p.rho[fast] = rho;
  p.c[fast] = c;
  const double cl_fast = std::sqrt(c * c + 4.0 / 3.0 * G / rho);
  ASSERT_GT(cl_fast, cl);
  const double compressed = cfl * 1.5 * dx / cl_fast;
  EXPECT_NEAR(stable_time_step(p, {test::steel()}, cfl, nullptr), compressed,
              rounding * compressed);
}

TEST(TimeStep, MovingParticleLowersTheStepByItsSpeed2D) { moving_particle_lowers_the_step<2>(); }
TEST(TimeStep, MovingParticleLowersTheStepByItsSpeed3D) { moving_particle_lowers_the_step<3>(); }

// The penalty on one boundary particle of spacing dx, smoothing length h = 1.5 dx, mass
// rho0 dx^Dim and density rho: m x'' = -k x - d x' with k = depth_factor E A / h and
// d = rate_factor rho c A, A = dx^(Dim-1), c = sqrt(E / rho), E = 9KG / (3K + G).
struct Oscillator {
  double m, k, d;
};
template <int Dim>
Oscillator contact_oscillator(const PenaltyContact& contact, double rho) {
  const double E = 9.0 * K * G / (3.0 * K + G);
  const double area = std::pow(dx, Dim - 1);
  return {rho0 * std::pow(dx, Dim), contact.depth_factor * E * area / (1.5 * dx),
          contact.rate_factor * rho * std::sqrt(E / rho) * area};
}

// The solver's leapfrog on the oscillator: the contact force is evaluated at x^{n+1} with
// the half-step velocity v^{n+1/2} (integrator.cpp: kick_drift, forces, kick). Returns the
// largest |x| over the last 100 of `steps` steps, starting from x = 1, v = 0.
double leapfrog_amplitude(const Oscillator& o, double dt, int steps) {
  double x = 1.0, v = 0.0, a = -o.k * x / o.m, late = 0.0;
  for (int n = 0; n < steps; ++n) {
    v += 0.5 * dt * a;  // kick_drift
    x += dt * v;
    a = -(o.k * x + o.d * v) / o.m;  // the penalty at x^{n+1}, v^{n+1/2}
    v += 0.5 * dt * a;               // kick
    if (n >= steps - 100) late = std::max(late, std::abs(x));
  }
  return late;
}

// With the factors so large that the penalty, not the CFL limit, sets the step, the step at
// cfl 1 is the oscillator's central-difference limit 2/omega (sqrt(1 + zeta^2) - zeta),
// omega^2 = k/m, zeta = d / (2 m omega). Integrated at 0.95 of it the oscillator decays;
// at 1.05 of it, it grows without bound.
template <int Dim>
void contact_step_is_the_leapfrog_limit(const PenaltyContact& contact) {
  const double rho = 7900.0;  // slightly compressed: the dashpot reads rho, the mass rho0
  const auto p = lattice_at_rest<Dim>(rho);
  const Oscillator o = contact_oscillator<Dim>(contact, rho);
  const double omega = std::sqrt(o.k / o.m);
  const double zeta = o.d / (2.0 * o.m * omega);
  const double limit = 2.0 / omega * (std::sqrt(1.0 + zeta * zeta) - zeta);
  const double cl = std::sqrt((K + 4.0 / 3.0 * G) / rho);
  ASSERT_LT(limit, 0.5 * 1.5 * dx / cl) << "the penalty must set the step";

  const double dt = stable_time_step(p, {test::steel()}, 1.0, &contact);
  EXPECT_NEAR(dt, limit, rounding * limit);
  EXPECT_NEAR(stable_time_step(p, {test::steel()}, cfl, &contact), cfl * limit, rounding * limit);

  // 400 steps: at 1.05 dt the amplification matrix of the two cases below has a root below
  // -1.10 (growth over 1e16), at 0.95 dt both its roots have modulus under 0.988 (the
  // dashpot's slow root: decay to 0.006).
  EXPECT_LT(leapfrog_amplitude(o, 0.95 * dt, 400), 0.1);
  EXPECT_GT(leapfrog_amplitude(o, 1.05 * dt, 400), 1e6);
}

PenaltyContact stiff_spring() {
  PenaltyContact c;
  c.depth_factor = 20.0;  // zeta 0.14: the spring sets the limit
  return c;
}
PenaltyContact strong_dashpot() {
  PenaltyContact c;
  c.rate_factor = 10.0;  // zeta 6: the dashpot sets the limit, about 1/(zeta omega)
  return c;
}

TEST(TimeStep, StiffPenaltySpringStepIsTheLeapfrogLimit2D) {
  contact_step_is_the_leapfrog_limit<2>(stiff_spring());
}
TEST(TimeStep, StiffPenaltySpringStepIsTheLeapfrogLimit3D) {
  contact_step_is_the_leapfrog_limit<3>(stiff_spring());
}
TEST(TimeStep, StrongPenaltyDashpotStepIsTheLeapfrogLimit2D) {
  contact_step_is_the_leapfrog_limit<2>(strong_dashpot());
}
TEST(TimeStep, StrongPenaltyDashpotStepIsTheLeapfrogLimit3D) {
  contact_step_is_the_leapfrog_limit<3>(strong_dashpot());
}

// With the paper's factors (1, 1) the penalty's limit, 1.37 dx / sqrt(E/rho), lies above the
// CFL limit 1.5 dx / c_L: contact leaves the step alone, and the oscillator is stable at it.
TEST(TimeStep, PaperPenaltyLeavesTheCflStep) {
  const auto p = lattice_at_rest<3>(rho0);
  const PenaltyContact paper;
  const double cl = std::sqrt((K + 4.0 / 3.0 * G) / rho0);
  const double expected = cfl * 1.5 * dx / cl;
  const double dt = stable_time_step(p, {test::steel()}, cfl, &paper);
  EXPECT_NEAR(dt, expected, rounding * expected);
  EXPECT_LT(leapfrog_amplitude(contact_oscillator<3>(paper, rho0), dt / cfl, 400), 1.0);
}

}  // namespace
}  // namespace anvil
