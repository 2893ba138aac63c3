// The XSPH drift correction (xsph.cpp), eps sum_j 2 m_j / (rho_i + rho_j) (v_j - v_i) W_ij:
// exact on a pair at a hand-computed kernel value, zero where the velocity is uniform or,
// on a regular lattice's interior, linear (the kernel's first moment vanishes there),
// antisymmetric pair by pair so that sum_i m_i dv_i = 0, and equal to an all-pairs sum on a
// disordered lattice with unequal smoothing lengths.
#include "anvil/kernels.hpp"
#include "anvil/passes.hpp"
#include "support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

namespace anvil {
namespace {

constexpr double dx = 1e-3;

template <int Dim>
Particles<Dim> lattice(double jitter, unsigned seed) {
  const Vec3 hi = Dim == 2 ? Vec3(12e-3, 10e-3, 0) : Vec3(8e-3, 8e-3, 8e-3);
  auto p = test::particles_from<Dim>(test::box_body(Dim, Vec3::Zero(), hi, dx), 7850.0);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (auto& x : p.x)
    for (int d = 0; d < Dim; ++d) x[d] += jitter * dx * u(rng);
  test::xsph_velocity(p).assign(p.size(), Particles<Dim>::Vec::Zero());
  return p;
}

// Two particles one smoothing length apart, q = 1: the cubic spline's shape
// (2-q)^3/4 - (1-q)^3 is 1/4 there, so W = sigma / (4 h^Dim) with sigma = 10/(7 pi) in 2-D
// and 1/pi in 3-D.
template <int Dim>
void pair_is_exact() {
  const double h = 1.5 * dx;
  BodyParticles b;
  b.material = 0;
  b.spacing = dx;
  b.positions = {Vec3::Zero(), h * Vec3(0.6, 0.8, 0.0)};
  b.volumes = {std::pow(dx, Dim), std::pow(dx, Dim)};
  auto p = test::particles_from<Dim>(b, 7850.0);
  p.m = {0.008, 0.011};
  p.rho = {7800.0, 8100.0};
  p.v[0][0] = 3.0;
  p.v[1][1] = -5.0;
  test::xsph_velocity(p).assign(2, Particles<Dim>::Vec::Zero());
  const Xsph params{0.4};
  xsph(p, test::neighbours(p), params, test::xsph_velocity(p));

  const double sigma = Dim == 2 ? 10.0 / (7.0 * std::numbers::pi) : 1.0 / std::numbers::pi;
  const double W = sigma / (4.0 * std::pow(h, Dim));
  const auto dv = (p.v[1] - p.v[0]).eval();
  const auto expected0 = (params.epsilon * 2.0 * p.m[1] / (p.rho[0] + p.rho[1]) * W * dv).eval();
  const auto expected1 = (-params.epsilon * 2.0 * p.m[0] / (p.rho[0] + p.rho[1]) * W * dv).eval();
  // The kernel is evaluated at r = |0.6 h, 0.8 h|, h to round-off (1e-16 relative), where
  // the shape's slope is -3/4: the value is good to a few 1e-16.
  for (int d = 0; d < Dim; ++d) {
    EXPECT_NEAR(test::xsph_velocity(p)[0][d], expected0[d], 1e-13 * expected0.norm());
    EXPECT_NEAR(test::xsph_velocity(p)[1][d], expected1[d], 1e-13 * expected1.norm());
  }
  EXPECT_GT(expected0.norm(), 0.0);
}

TEST(Xsph, PairIsExact2D) { pair_is_exact<2>(); }
TEST(Xsph, PairIsExact3D) { pair_is_exact<3>(); }

// A uniform velocity: every v_j - v_i is exactly zero, so is the correction.
template <int Dim>
void uniform_velocity_gives_no_correction() {
  auto p = lattice<Dim>(0.2, 1);
  for (auto& v : p.v)
    for (int d = 0; d < Dim; ++d) v[d] = 40.0 - 25.0 * d;
  xsph(p, test::neighbours(p), Xsph{}, test::xsph_velocity(p));
  for (std::size_t i = 0; i < p.owned; ++i) ASSERT_EQ(test::xsph_velocity(p)[i].norm(), 0.0) << i;
}

TEST(Xsph, UniformVelocityGivesNoCorrection2D) { uniform_velocity_gives_no_correction<2>(); }
TEST(Xsph, UniformVelocityGivesNoCorrection3D) { uniform_velocity_gives_no_correction<3>(); }

// v = v0 + G x on a regular lattice of uniform density: the correction is eps G sum_j V_j
// W_ij (x_j - x_i), which the lattice's point symmetry makes zero wherever the full support
// (2h = 3 dx) lies inside the body; at a corner it points into the body.
template <int Dim>
void linear_velocity_interior_gives_no_correction() {
  auto p = lattice<Dim>(0.0, 0);
  using Mat = typename Particles<Dim>::Mat;
  Mat G = Mat::Zero();
  for (int a = 0; a < Dim; ++a)  // diagonally dominant, so invertible
    for (int c = 0; c < Dim; ++c) G(a, c) = 1e4 * ((a == c) * (4 + a) + (a - c) + 0.3 * (a + c));
  for (std::size_t i = 0; i < p.owned; ++i)
    p.v[i] = G * p.x[i] + Particles<Dim>::Vec::Constant(30.0);
  xsph(p, test::neighbours(p), Xsph{}, test::xsph_velocity(p));
  // Scale: eps |G| dx, the size of the one-sided sum at a face; the interior cancellation is
  // exact but for the round-off of the positions (1e-15 dx) and of the sum.
  const double scale = 0.5 * G.norm() * dx;
  std::size_t interior = 0;
  typename Particles<Dim>::Vec lo, hi;
  lo.setConstant(3.0 * dx);
  hi = p.x[0];
  for (const auto& x : p.x) hi = hi.cwiseMax(x);
  hi.array() -= 2.5 * dx;
  for (std::size_t i = 0; i < p.owned; ++i) {
    if ((p.x[i].array() > lo.array()).all() && (p.x[i].array() < hi.array()).all()) {
      ++interior;
      EXPECT_LT(test::xsph_velocity(p)[i].norm(), 1e-12 * scale) << i;
    }
  }
  EXPECT_GT(interior, 0u);
  // Particle 0 sits at the corner (dx/2, ..): its neighbours lie in the positive directions,
  // so G^-1 times its correction, the kernel's first moment, has positive components.
  const auto moment = (G.inverse() * test::xsph_velocity(p)[0]).eval();
  for (int d = 0; d < Dim; ++d) EXPECT_GT(moment[d], 1e-3 * scale / G.norm()) << d;
}

TEST(Xsph, LinearVelocityInteriorGivesNoCorrection2D) {
  linear_velocity_interior_gives_no_correction<2>();
}
TEST(Xsph, LinearVelocityInteriorGivesNoCorrection3D) {
  linear_velocity_interior_gives_no_correction<3>();
}

// Random masses, densities, smoothing lengths and velocities on a disordered lattice: each
// particle's correction equals the sum over all other particles within 2 h_ij, and the mass
// weighted corrections cancel pair by pair (2 m_i m_j / (rho_i + rho_j) W_ij is symmetric,
// v_j - v_i antisymmetric).
template <int Dim>
void matches_all_pairs_and_conserves_drift_momentum() {
  auto p = lattice<Dim>(0.25, 7);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (std::size_t i = 0; i < p.owned; ++i) {
    p.m[i] *= 1.0 + 0.3 * u(rng);
    p.rho[i] = 7850.0 * (1.0 + 0.05 * u(rng));
    p.h[i] *= 1.0 + 0.1 * u(rng);
    for (int d = 0; d < Dim; ++d) p.v[i][d] = 100.0 * u(rng);
  }
  const Xsph params{0.5};
  xsph(p, test::neighbours(p), params, test::xsph_velocity(p));

  using Vec = typename Particles<Dim>::Vec;
  Vec total = Vec::Zero();
  double total_scale = 0.0;
  for (std::size_t i = 0; i < p.owned; ++i) {
    Vec sum = Vec::Zero();
    double scale = 0.0;
    for (std::size_t j = 0; j < p.size(); ++j) {
      const double hij = 0.5 * (p.h[i] + p.h[j]);
      const double r = (p.x[i] - p.x[j]).norm();
      if (j == i || r >= 2.0 * hij) continue;
      const Vec term = 2.0 * p.m[j] / (p.rho[i] + p.rho[j]) *
                       CubicSplineKernel<Dim>::value(r, hij) * (p.v[j] - p.v[i]);
      sum += term;
      scale += term.norm();
    }
    // Round-off of a sum of some 20-60 terms, the kernel value to a few 1e-16 each.
    EXPECT_LT((test::xsph_velocity(p)[i] - params.epsilon * sum).norm(), 1e-13 * params.epsilon * scale)
        << i;
    total += p.m[i] * test::xsph_velocity(p)[i];
    total_scale += p.m[i] * test::xsph_velocity(p)[i].norm();
  }
  ASSERT_GT(total_scale, 0.0);
  // Round-off of the pair terms summed over every particle.
  EXPECT_LT(total.norm(), 1e-13 * total_scale);
}

TEST(Xsph, MatchesAllPairsAndConservesDriftMomentum2D) {
  matches_all_pairs_and_conserves_drift_momentum<2>();
}
TEST(Xsph, MatchesAllPairsAndConservesDriftMomentum3D) {
  matches_all_pairs_and_conserves_drift_momentum<3>();
}

// With the plain-kernel force XSPH joins that pass over the pairs (pair_forces.cpp): its
// correction must have the bits of its own pass (xsph()), and the force and the viscosity's
// terms those of the pass without it, for both kernels, with the viscosity (whose gathers
// the pass shares) and without, from a list that stores its pairs and from one that
// evaluates them in the pass.
template <int Dim>
Particles<Dim> moving_state(unsigned seed) {
  auto p = lattice<Dim>(0.25, seed);
  std::mt19937 rng(seed + 1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  p.c.assign(p.size(), 0.0);
  test::viscous_heating(p).assign(p.size(), 0.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.m[i] *= 1.0 + 0.3 * u(rng);
    p.rho[i] = 7850.0 * (1.0 + 0.05 * u(rng));
    p.h[i] *= 1.0 + 0.1 * u(rng);
    p.p[i] = 1e9 * u(rng);
    p.c[i] = 5000.0 * (1.0 + 0.1 * u(rng));
    for (int d = 0; d < Dim; ++d) p.v[i][d] = 100.0 * u(rng);
    for (int k = 0; k < p.S[i].size(); ++k) p.S[i][k] = 1e8 * u(rng);
    for (int k = 0; k < Dim * Dim; ++k) p.L[i](k / Dim, k % Dim) = 1e5 * u(rng);
  }
  return p;
}

template <int Dim>
void joins_the_force_pass_bit_for_bit() {
  const Xsph params{0.3};
  ArtificialViscosity av;
  av.compression_switch = true;
  for (const KernelType kernel : {KernelType::cubic_spline, KernelType::wendland_c2})
    for (const bool viscous : {false, true})
      for (const bool store : {true, false}) {
        SCOPED_TRACE(testing::Message() << "kernel " << static_cast<int>(kernel) << ", viscosity " << viscous
                                        << ", pairs stored " << store);
        auto joined = moving_state<Dim>(3);
        auto alone = moving_state<Dim>(3);
        NeighbourList<Dim> nl;
        nl.store_pairs = store;
        nl.build(joined.x, joined.h, joined.owned, 2.0);
        nl.evaluate_kernel(joined.x, joined.h, kernel);
        PlainPairTerms<Dim> with{.momentum = true};
        PlainPairTerms<Dim> without{.momentum = true};
        if (viscous) {
          with.viscosity = without.viscosity = &av;
          with.viscous_heating = &test::viscous_heating(joined);
          without.viscous_heating = &test::viscous_heating(alone);
        }
        with.xsph = &params;
        with.xsph_velocity = &test::xsph_velocity(joined);
        plain_pair_terms(joined, nl, with);
        plain_pair_terms(alone, nl, without);
        xsph(alone, nl, params, test::xsph_velocity(alone));
        std::size_t drifting = 0;
        for (std::size_t i = 0; i < joined.owned; ++i) {
          for (int d = 0; d < Dim; ++d) {
            ASSERT_EQ(test::xsph_velocity(joined)[i][d], test::xsph_velocity(alone)[i][d]) << i;
            ASSERT_EQ(joined.a[i][d], alone.a[i][d]) << i;
          }
          ASSERT_EQ(test::viscous_heating(joined)[i], test::viscous_heating(alone)[i]) << i;
          drifting += test::xsph_velocity(joined)[i].norm() > 0.0;
        }
        EXPECT_EQ(drifting, joined.owned);  // random velocities: every particle drifts
      }
  // XSPH joins the pass only with the force, and only with its array.
  auto p = moving_state<Dim>(3);
  const auto nl = test::neighbours(p);
  EXPECT_THROW(plain_pair_terms(p, nl, PlainPairTerms<Dim>{.momentum = true, .xsph = &params}), std::logic_error);
  EXPECT_THROW(plain_pair_terms(p, nl, PlainPairTerms<Dim>{.xsph = &params, .xsph_velocity = &test::xsph_velocity(p)}),
               std::logic_error);
}

TEST(Xsph, JoinsTheForcePassBitForBit2D) { joins_the_force_pass_bit_for_bit<2>(); }
TEST(Xsph, JoinsTheForcePassBitForBit3D) { joins_the_force_pass_bit_for_bit<3>(); }

}  // namespace
}  // namespace anvil
