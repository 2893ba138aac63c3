// The compression switch of the artificial viscosity (artificial_viscosity.hpp) against the
// share of the velocity gradient that changes volume, on the interior of a regular 3-D
// lattice moving with a linear velocity field v = G x, whose SPH gradient there is G to
// about 1e-4 (the plain kernel's first moment on a lattice at h = 1.5 dx, sum_j V_j x_ji
// grad W_ij, is the identity to that). Compared is each interior particle's viscous heating
// with and without the switch: their ratio is the pair mean of the share, the same for
// every particle.
#include "anvil/passes.hpp"
#include "support.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace anvil {
namespace {

// Heating with the switch over heating without it, summed over the particles at least 6 mm
// (two kernel supports, 2h = 3 mm) inside the 18 mm cube: their neighbours' neighbourhoods
// are full too, so every pair they have sees the exact gradient.
double switched_over_plain(const Mat3& G) {
  const double dx = 1e-3;
  auto p = test::particles_from<3>(test::box_body(3, Vec3::Zero(), Vec3::Constant(18e-3), dx), 7850.0);
  for (std::size_t i = 0; i < p.owned; ++i) {
    p.v[i] = G * p.x[i];
    p.c[i] = 5000.0;
  }
  NeighbourList<3> nl;
  nl.build(p.x, p.h, p.owned, 2.0);
  nl.evaluate_kernel(p.x, p.h, KernelType::cubic_spline);
  velocity_gradient_and_continuity(p, PlainKernel<3>{nl});
  const auto heating = [&](bool switched) {
    ArtificialViscosity av;
    av.compression_switch = switched;
    test::viscous_heating(p).assign(p.size(), 0.0);
    for (auto& a : p.a) a.setZero();
    plain_pair_terms(p, nl, PlainPairTerms<3>{.viscosity = &av, .viscous_heating = &test::viscous_heating(p)});
    double sum = 0.0;
    for (std::size_t i = 0; i < p.owned; ++i)
      if ((p.x[i].array() > 6e-3).all() && (p.x[i].array() < 12e-3).all()) sum += test::viscous_heating(p)[i];
    return sum;
  };
  const double plain = heating(false);
  EXPECT_GT(plain, 0.0);
  return heating(true) / plain;
}

constexpr double rate = 1e4;  // 1/s, a Taylor bar's plastic zone

// The floor term 1e-4 c/h (h = 1.5 mm, c = 5000 m/s: 333/s) against the gradient's norm.
double expected_share(double div, double deviatoric_norm) {
  return std::abs(div) / (std::abs(div) + deviatoric_norm + 1e-4 * 5000.0 / 1.5e-3);
}

// Isochoric straining (axial compression, radial spreading: a plastic zone): no viscosity.
TEST(ArtificialViscositySwitch, OffInIsochoricStraining) {
  const Mat3 G = rate * Eigen::Vector3d(0.5, 0.5, -1.0).asDiagonal().toDenseMatrix();
  EXPECT_LT(switched_over_plain(G), 1e-9);
}

// Simple shear: no viscosity either.
TEST(ArtificialViscositySwitch, OffInShear) {
  Mat3 G = Mat3::Zero();
  G(0, 2) = rate;
  EXPECT_LT(switched_over_plain(G), 1e-9);
}

// Uniform compression: the viscosity stays, less the floor's 1 %.
TEST(ArtificialViscositySwitch, OnInUniformCompression) {
  const Mat3 G = -rate * Mat3::Identity();
  // 1e-3: the gradient's 1e-4 error, with a margin (measured 1.1e-4).
  EXPECT_NEAR(switched_over_plain(G), expected_share(3 * rate, 0.0), 1e-3);
}

// Uniaxial strain, the state behind a plane shock front: div = -rate, deviatoric norm
// rate sqrt(6)/3, share 0.55.
TEST(ArtificialViscositySwitch, HalfOnInUniaxialStrain) {
  const Mat3 G = -rate * Eigen::Vector3d(0.0, 0.0, 1.0).asDiagonal().toDenseMatrix();
  const double share = expected_share(rate, rate * std::sqrt(6.0) / 3.0);
  EXPECT_GT(share, 0.54);
  EXPECT_NEAR(switched_over_plain(G), share, 1e-3);
}

}  // namespace
}  // namespace anvil
