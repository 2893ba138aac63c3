// Eq (3) against eq (2): the heating of the energy equation is the negative of the work of the
// internal forces pair by pair, so sum m (v^2/2 + e) is conserved by the right-hand sides
// whatever the stresses, velocities and densities (the kernel correction, which changes
// the strain rate, does not enter this balance: both sides are plain-kernel pair sums). With correction.momentum: consistent the
// force is the adjoint of the corrected velocity gradient and eq (3) is sigma : L / rho: the
// same balance holds, and the force still conserves linear momentum.
#include "anvil/passes.hpp"
#include "anvil/rk_correction.hpp"
#include "support.hpp"

#include <gtest/gtest.h>

#include <random>

namespace anvil {
namespace {

// A disordered lattice with random velocities, densities, pressures and deviatoric stresses;
// the step's start equal to its end, so the mean stress of the step is sigma itself.
template <int Dim>
Particles<Dim> random_state(unsigned seed) {
  const double dx = 1e-3;
  const Vec3 hi = Dim == 2 ? Vec3(12e-3, 8e-3, 0) : Vec3(6e-3, 5e-3, 4e-3);
  auto p = test::particles_from<Dim>(test::box_body(Dim, Vec3::Zero(), hi, dx), 7850.0);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (std::size_t i = 0; i < p.owned; ++i) {
    for (int d = 0; d < Dim; ++d) p.x[i][d] += 0.2 * dx * u(rng);
    for (int d = 0; d < Dim; ++d) p.v[i][d] = 50.0 * u(rng);
    p.rho[i] = 7850.0 * (1 + 0.05 * u(rng));
    p.p[i] = 1e9 * u(rng);
    Mat3 a;
    for (int k = 0; k < 9; ++k) a(k / 3, k % 3) = 5e8 * u(rng);
    Mat3 S = a + a.transpose();
    if constexpr (Dim == 2) S(0, 2) = S(2, 0) = S(1, 2) = S(2, 1) = 0.0;  // plane strain
    S -= S.trace() / 3.0 * Mat3::Identity();
    p.S[i] = stress_components<Dim>(S);
  }
  test::sigma_start(p).resize(p.size());
  test::rho_start(p) = p.rho;
  for (std::size_t i = 0; i < p.size(); ++i)
    test::sigma_start(p)[i] = p.total_stress(i);
  return p;
}

struct Balance {
  double work = 0, heating = 0, scale = 0, momentum = 0, momentum_scale = 0;
};
template <int Dim>
Balance balance(const Particles<Dim>& p) {
  Balance b;
  typename Particles<Dim>::Vec total = Particles<Dim>::Vec::Zero();
  for (std::size_t i = 0; i < p.owned; ++i) {
    b.work += p.m[i] * p.v[i].dot(p.a[i]);
    b.heating += p.m[i] * p.de[i];
    b.scale += std::abs(p.m[i] * p.v[i].dot(p.a[i]));
    total += p.m[i] * p.a[i];
    b.momentum_scale += p.m[i] * p.a[i].norm();
  }
  b.momentum = total.norm();
  return b;
}

template <int Dim>
void heating_balances_force_work() {
  auto p = random_state<Dim>(3);
  NeighbourList<Dim> nl;
  nl.build(p.x, p.h, p.owned, 2.0);
  nl.evaluate_kernel(p.x, p.h, KernelType::cubic_spline);
  plain_pair_terms(p, nl, PlainPairTerms<Dim>{.momentum = true});
  plain_pair_terms(p, nl, PlainPairTerms<Dim>{.rho_start = &test::rho_start(p), .sigma_start = &test::sigma_start(p)});
  const Balance b = balance(p);
  ASSERT_GT(b.scale, 0.0);
  // Round-off of sums over a few thousand pair terms.
  EXPECT_LT(std::abs(b.work + b.heating), 1e-12 * b.scale) << "work " << b.work << ", heating " << b.heating;
}

// The consistent force against the corrected velocity gradient: the heating sigma : L / rho
// is minus the force's work to round-off, and the pair terms cancel in the total force, on
// a disordered lattice whose every particle near the faces has a one-sided neighbourhood.
// With the paper's plain-kernel force (eq (19)) and the same corrected L the two differ by
// tens of percent (checked below, so the test can tell the two apart).
template <int Dim>
void consistent_force_balances_stress_power() {
  auto p = random_state<Dim>(5);
  NeighbourList<Dim> nl;
  nl.build(p.x, p.h, p.owned, 2.0);
  nl.evaluate_kernel(p.x, p.h, KernelType::cubic_spline);
  CorrectionCoefficients<Dim> rk;
  compute_kernel_correction(p, nl, 1e8, rk);
  ASSERT_EQ(rk.fallbacks, 0u);
  velocity_gradient_and_continuity(p, CorrectedKernel<Dim>{nl, rk});
  momentum_consistent(p, nl, rk);
  energy_equation_consistent(p, test::step_start(p));
  const Balance b = balance(p);
  ASSERT_GT(b.scale, 0.0);
  EXPECT_LT(std::abs(b.work + b.heating), 1e-12 * b.scale) << "work " << b.work << ", heating " << b.heating;
  EXPECT_LT(b.momentum, 1e-12 * b.momentum_scale);

  for (auto& a : p.a) a.setZero();
  plain_pair_terms(p, nl, PlainPairTerms<Dim>{.momentum = true});  // the paper's force with the same corrected heating: no balance
  const Balance plain = balance(p);
  EXPECT_GT(std::abs(plain.work + b.heating), 0.05 * b.scale);
}

// A disordered state with sound speeds, velocity gradients and accelerations, for the
// viscosity and its compression switch.
template <int Dim>
Particles<Dim> viscous_state() {
  auto q = random_state<Dim>(7);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  q.c.assign(q.size(), 0.0);
  test::viscous_heating(q).assign(q.size(), 0.0);
  for (std::size_t i = 0; i < q.size(); ++i) {
    q.c[i] = 5000.0 * (1 + 0.1 * u(rng));
    for (int k = 0; k < Dim * Dim; ++k) q.L[i](k / Dim, k % Dim) = 1e5 * u(rng);
    // What earlier stages added: the order of the additions to a then shows in its bits.
    for (int d = 0; d < Dim; ++d) q.a[i][d] = 1e7 * u(rng);
  }
  return q;
}

// The solver runs the plain force, the viscosity (with its compression switch) and the energy
// equation's pair work in one pass over the pairs (pair_forces.cpp): it must give the same
// bits as the three passes one after the other, which the rest of this file tests.
template <int Dim>
void fused_pass_equals_separate_passes() {
  auto p = viscous_state<Dim>();
  auto separate = viscous_state<Dim>();
  NeighbourList<Dim> nl;
  nl.build(p.x, p.h, p.owned, 2.0);
  nl.evaluate_kernel(p.x, p.h, KernelType::cubic_spline);
  ArtificialViscosity av;
  av.compression_switch = true;
  plain_pair_terms(separate, nl, PlainPairTerms<Dim>{.momentum = true});
  plain_pair_terms(separate, nl,
                   PlainPairTerms<Dim>{.viscosity = &av,
                                       .viscous_heating = &test::viscous_heating(separate),
                                       .viscous_heating_to_energy = true});
  plain_pair_terms(separate, nl,
                   PlainPairTerms<Dim>{.rho_start = &test::rho_start(separate), .sigma_start = &test::sigma_start(separate)});
  plain_pair_terms(p, nl,
                   PlainPairTerms<Dim>{.momentum = true,
                                       .viscosity = &av,
                                       .viscous_heating = &test::viscous_heating(p),
                                       .viscous_heating_to_energy = true,
                                       .rho_start = &test::rho_start(p),
                                       .sigma_start = &test::sigma_start(p)});
  std::size_t heated = 0;
  for (std::size_t i = 0; i < p.owned; ++i) {
    for (int d = 0; d < Dim; ++d) ASSERT_EQ(p.a[i][d], separate.a[i][d]) << i;
    ASSERT_EQ(p.de[i], separate.de[i]) << i;
    ASSERT_EQ(test::viscous_heating(p)[i], test::viscous_heating(separate)[i]) << i;
    heated += test::viscous_heating(p)[i] > 0.0;
  }
  EXPECT_GT(heated, p.owned / 2);  // the viscosity did act: random velocities approach
}

// The consistent force carries the viscosity in its pass over the pairs (momentum.cpp): the
// same bits as the force and then the viscosity's own pass.
template <int Dim>
void consistent_pass_carries_the_viscosity_bit_for_bit() {
  auto p = viscous_state<Dim>();
  auto separate = viscous_state<Dim>();
  NeighbourList<Dim> nl;
  nl.build(p.x, p.h, p.owned, 2.0);
  nl.evaluate_kernel(p.x, p.h, KernelType::cubic_spline);
  CorrectionCoefficients<Dim> rk;
  compute_kernel_correction(p, nl, 1e8, rk);
  ArtificialViscosity av;
  av.compression_switch = true;
  momentum_consistent(separate, nl, rk);
  plain_pair_terms(separate, nl,
                   PlainPairTerms<Dim>{.viscosity = &av,
                                       .viscous_heating = &test::viscous_heating(separate),
                                       .viscous_heating_to_energy = true});
  momentum_consistent(p, nl, rk,
                      PlainPairTerms<Dim>{.viscosity = &av,
                                          .viscous_heating = &test::viscous_heating(p),
                                          .viscous_heating_to_energy = true});
  std::size_t heated = 0, moved = 0;
  for (std::size_t i = 0; i < p.owned; ++i) {
    for (int d = 0; d < Dim; ++d) ASSERT_EQ(p.a[i][d], separate.a[i][d]) << i;
    ASSERT_EQ(p.de[i], separate.de[i]) << i;
    ASSERT_EQ(test::viscous_heating(p)[i], test::viscous_heating(separate)[i]) << i;
    heated += test::viscous_heating(p)[i] > 0.0;
    moved += p.a[i].norm() > 0.0;
  }
  EXPECT_GT(heated, p.owned / 2);  // the viscosity did act: random velocities approach
  EXPECT_GT(moved, p.owned / 2);   // and so did the force
}

TEST(EnergyEquation, ConsistentPassCarriesTheViscosity2D) { consistent_pass_carries_the_viscosity_bit_for_bit<2>(); }
TEST(EnergyEquation, ConsistentPassCarriesTheViscosity3D) { consistent_pass_carries_the_viscosity_bit_for_bit<3>(); }
TEST(EnergyEquation, FusedPassEqualsSeparatePasses2D) { fused_pass_equals_separate_passes<2>(); }
TEST(EnergyEquation, FusedPassEqualsSeparatePasses3D) { fused_pass_equals_separate_passes<3>(); }
TEST(EnergyEquation, HeatingBalancesInternalForceWork2D) { heating_balances_force_work<2>(); }
TEST(EnergyEquation, HeatingBalancesInternalForceWork3D) { heating_balances_force_work<3>(); }
TEST(EnergyEquation, ConsistentForceBalancesCorrectedStressPower2D) {
  consistent_force_balances_stress_power<2>();
}
TEST(EnergyEquation, ConsistentForceBalancesCorrectedStressPower3D) {
  consistent_force_balances_stress_power<3>();
}

}  // namespace
}  // namespace anvil
