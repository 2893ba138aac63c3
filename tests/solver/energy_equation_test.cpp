// Eq (3) against eq (2): the heating of the energy equation is the negative of the work of the
// internal forces pair by pair, so sum m (v^2/2 + e) is conserved by the right-hand sides
// whatever the stresses, velocities and densities (the kernel correction, which changes
// the strain rate, no longer enters this balance).
#include "anvil/passes.hpp"
#include "support.hpp"

#include <gtest/gtest.h>

#include <random>

namespace anvil {
namespace {

template <int Dim>
void heating_balances_force_work() {
  const double dx = 1e-3;
  const Vec3 hi = Dim == 2 ? Vec3(12e-3, 8e-3, 0) : Vec3(6e-3, 5e-3, 4e-3);
  auto p = test::particles_from<Dim>(test::box_body(Dim, Vec3::Zero(), hi, dx), 7850.0);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (std::size_t i = 0; i < p.owned; ++i) {
    for (int d = 0; d < Dim; ++d) p.x[i][d] += 0.2 * dx * u(rng);  // a disordered lattice
    for (int d = 0; d < Dim; ++d) p.v[i][d] = 50.0 * u(rng);
    p.rho[i] = 7850.0 * (1 + 0.05 * u(rng));
    p.p[i] = 1e9 * u(rng);
    Mat3 a;
    for (int k = 0; k < 9; ++k) a(k / 3, k % 3) = 5e8 * u(rng);
    p.S[i] = a + a.transpose();
    p.S[i] -= p.S[i].trace() / 3.0 * Mat3::Identity();
  }
  // The step's start equal to its end, so the mean stress of the step is sigma itself.
  p.stress_at_start.resize(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    using Mat = typename Particles<Dim>::Mat;
    p.stress_at_start[i] = (p.S[i].template topLeftCorner<Dim, Dim>() - p.p[i] * Mat::Identity()) /
                           (p.rho[i] * p.rho[i]);
  }
  NeighbourList<Dim> nl;
  nl.build(p.x, p.h, p.owned, 2.0);
  nl.evaluate_kernel(p.x, p.h, KernelType::cubic_spline);
  momentum(p, nl);
  energy_equation(p, nl);
  double work = 0, heating = 0, scale = 0;
  for (std::size_t i = 0; i < p.owned; ++i) {
    work += p.m[i] * p.v[i].dot(p.a[i]);
    heating += p.m[i] * p.de[i];
    scale += std::abs(p.m[i] * p.v[i].dot(p.a[i]));
  }
  ASSERT_GT(scale, 0.0);
  // Round-off of sums over a few thousand pair terms.
  EXPECT_LT(std::abs(work + heating), 1e-12 * scale) << "work " << work << ", heating " << heating;
}

TEST(EnergyEquation, HeatingBalancesInternalForceWork2D) { heating_balances_force_work<2>(); }
TEST(EnergyEquation, HeatingBalancesInternalForceWork3D) { heating_balances_force_work<3>(); }

}  // namespace
}  // namespace anvil
