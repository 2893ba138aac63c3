// Monaghan's artificial stress (artificial_stress.cpp): R_i = Q diag(r) Q^T with
// r = -eps sigma'/rho^2 on the tensile principal stresses sigma' and 0 on the others, checked
// on stresses built from known principal axes; nothing in compression; the pair term
// m_j (R_i + R_j) (W_ij / W(dx))^n grad W_ij against a pair at a hand-computed kernel value;
// and the pair terms cancelling in the total force (linear momentum) on a disordered lattice.
#include "anvil/passes.hpp"
#include "support.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace anvil {
namespace {

constexpr double dx = 1e-3;

template <int Dim>
Particles<Dim> particles_at(const std::vector<Vec3>& x) {
  BodyParticles b;
  b.material = 0;
  b.spacing = dx;
  b.positions = x;
  b.volumes.assign(x.size(), std::pow(dx, Dim));
  auto p = test::particles_from<Dim>(b, 7850.0);
  test::artificial_stress(p).assign(p.size(), Particles<Dim>::Mat::Zero());
  return p;
}

// Gives particle i the total stress sigma: p = -tr(sigma)/Dim, S's plane block sigma + p I.
template <int Dim>
void set_stress(Particles<Dim>& p, std::size_t i, const typename Particles<Dim>::Mat& sigma) {
  p.p[i] = -sigma.trace() / Dim;
  p.S[i] = stress_components<Dim>(embed<Dim>(sigma + p.p[i] * Particles<Dim>::Mat::Identity()));
}

// The rotation of the principal axes: 30 degrees in 2-D, 0.7 rad about (1, 2, 3) in 3-D.
template <int Dim>
typename Particles<Dim>::Mat rotation() {
  if constexpr (Dim == 2) {
    return Eigen::Rotation2Dd(std::numbers::pi / 6).toRotationMatrix();
  } else {
    return Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  }
}

template <int Dim>
void check_r(const std::vector<double>& principal) {
  using Mat = typename Particles<Dim>::Mat;
  using Vec = typename Particles<Dim>::Vec;
  auto p = particles_at<Dim>({Vec3::Zero()});
  const double rho = 8000.0;
  p.rho[0] = rho;
  const Mat Q = rotation<Dim>();
  const Vec s = Eigen::Map<const Vec>(principal.data());
  set_stress(p, 0, (Q * s.asDiagonal() * Q.transpose()).eval());
  const ArtificialStress params{0.3, 4.0};
  artificial_stress(p, test::neighbours(p), params, KernelType::cubic_spline, test::artificial_stress(p));

  Vec r = Vec::Zero();
  for (int d = 0; d < Dim; ++d)
    if (s[d] > 0.0) r[d] = -params.epsilon * s[d] / (rho * rho);
  const Mat expected = Q * r.asDiagonal() * Q.transpose();
  // The eigen-decomposition is backward stable: errors of 1e-15 of the largest principal
  // stress, which reach R through eps / rho^2.
  const double tolerance = 1e-12 * params.epsilon * s.cwiseAbs().maxCoeff() / (rho * rho);
  for (int a = 0; a < Dim; ++a)
    for (int b = 0; b < Dim; ++b)
      EXPECT_NEAR(test::artificial_stress(p)[0](a, b), expected(a, b), tolerance);
  EXPECT_GT(expected.norm(), 0.0);
  EXPECT_EQ(p.a[0], Vec::Zero());  // alone: no neighbour, no force
}

// One tensile and one compressive axis in 2-D; two tensile, one compressive in 3-D.
TEST(ArtificialStress, PrincipalAxesOfTension2D) { check_r<2>({200e6, -300e6}); }
TEST(ArtificialStress, PrincipalAxesOfTension3D) { check_r<3>({250e6, -400e6, 100e6}); }
// Equal principal stresses (any axes are principal): R = r I.
TEST(ArtificialStress, HydrostaticTension2D) { check_r<2>({150e6, 150e6}); }
TEST(ArtificialStress, HydrostaticTension3D) { check_r<3>({150e6, 150e6, 150e6}); }

// In compression, hydrostatic or not, R = 0 and no force is added, exactly.
template <int Dim>
void nothing_in_compression() {
  using Mat = typename Particles<Dim>::Mat;
  auto p = particles_at<Dim>({Vec3::Zero(), Vec3(dx, 0.3 * dx, 0.0)});
  const Mat Q = rotation<Dim>();
  Mat s = Mat::Zero();
  for (int d = 0; d < Dim; ++d) s(d, d) = -100e6 * (d + 1);
  set_stress(p, 0, (Q * s * Q.transpose()).eval());
  p.p[1] = 2e9;  // hydrostatic
  artificial_stress(p, test::neighbours(p), ArtificialStress{}, KernelType::cubic_spline, test::artificial_stress(p));
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(test::artificial_stress(p)[i], Mat::Zero()) << i;
    EXPECT_EQ(p.a[i], Particles<Dim>::Vec::Zero()) << i;
  }
}

TEST(ArtificialStress, NothingInCompression2D) { nothing_in_compression<2>(); }
TEST(ArtificialStress, NothingInCompression3D) { nothing_in_compression<3>(); }

// Two particles 2 dx apart, h = 1.5 dx: q = 4/3, where the cubic spline's shape
// (2-q)^3/4 - (1-q)_+^3 is 2/27 and its slope -3/4 (2-q)^2 = -1/3; at the reference
// spacing, q = 2/3, the shape is 5/9. So W_ij / W(dx) = 2/15 and
// grad_0 W_01 = sigma/h^(Dim+1) (-1/3) (x_0 - x_1)/r, sigma = 10/(7 pi) or 1/pi.
// Particle 0 is in uniaxial tension along x, particle 1 in tension along the diagonal of
// the x-y plane and compression across it.
template <int Dim>
void pair_force_is_exact(double exponent) {
  using Mat = typename Particles<Dim>::Mat;
  using Vec = typename Particles<Dim>::Vec;
  const double h = 1.5 * dx, r = 2.0 * dx;
  auto p = particles_at<Dim>({Vec3::Zero(), Vec3(r, 0, 0)});
  p.m = {0.008, 0.0095};
  p.rho = {7800.0, 8100.0};
  const double s0 = 300e6, s1 = 200e6;
  Vec n = Vec::Zero();
  n[0] = n[1] = std::sqrt(0.5);
  Vec t = Vec::Zero();
  t[0] = -n[1];
  t[1] = n[0];
  set_stress(p, 0, (s0 * Vec::Unit(0) * Vec::Unit(0).transpose()).eval());
  set_stress(p, 1, (s1 * n * n.transpose() - 500e6 * t * t.transpose()).eval());
  const ArtificialStress params{0.3, exponent};
  artificial_stress(p, test::neighbours(p), params, KernelType::cubic_spline, test::artificial_stress(p));

  const Mat R0 =
      -params.epsilon * s0 / (p.rho[0] * p.rho[0]) * Vec::Unit(0) * Vec::Unit(0).transpose();
  const Mat R1 = -params.epsilon * s1 / (p.rho[1] * p.rho[1]) * n * n.transpose();
  const double sigma = Dim == 2 ? 10.0 / (7.0 * std::numbers::pi) : 1.0 / std::numbers::pi;
  const double F = sigma / std::pow(h, Dim + 1) * (-1.0 / 3.0) / r;  // (dW/dr) / r
  const double f = std::pow(2.0 / 15.0, exponent);
  const Vec x01 = p.x[0] - p.x[1];
  const Vec a0 = p.m[1] * f * (R0 + R1) * (F * x01);
  const Vec a1 = -p.m[0] * f * (R0 + R1) * (F * x01);
  // Kernel values at q = 4/3 and 2/3 from positions exact in binary up to 1e-16; the power
  // amplifies their relative error by n: a few 1e-15.
  for (int d = 0; d < Dim; ++d) {
    EXPECT_NEAR(p.a[0][d], a0[d], 1e-13 * a0.norm()) << d;
    EXPECT_NEAR(p.a[1][d], a1[d], 1e-13 * a1.norm()) << d;
  }
  EXPECT_GT(a0.norm(), 0.0);
}

TEST(ArtificialStress, PairForceIsExact2D) { pair_force_is_exact<2>(4.0); }
TEST(ArtificialStress, PairForceIsExact3D) { pair_force_is_exact<3>(4.0); }
TEST(ArtificialStress, PairForceIsExactWithExponentTwo) { pair_force_is_exact<3>(2.0); }

// Random stresses (tensile and compressive), masses, densities and smoothing lengths on a
// disordered lattice: sum_i m_i a_i = 0, since each pair's m_i m_j (R_i + R_j) f_ij F_ij x_ij
// changes sign with i <-> j.
template <int Dim>
void conserves_linear_momentum() {
  const Vec3 hi = Dim == 2 ? Vec3(12e-3, 10e-3, 0) : Vec3(6e-3, 5e-3, 5e-3);
  BodyParticles b = test::box_body(Dim, Vec3::Zero(), hi, dx);
  auto p = test::particles_from<Dim>(b, 7850.0);
  test::artificial_stress(p).assign(p.size(), Particles<Dim>::Mat::Zero());
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  using Mat = typename Particles<Dim>::Mat;
  using Vec = typename Particles<Dim>::Vec;
  std::size_t tensile = 0;
  for (std::size_t i = 0; i < p.owned; ++i) {
    for (int d = 0; d < Dim; ++d) p.x[i][d] += 0.2 * dx * u(rng);
    p.m[i] *= 1.0 + 0.3 * u(rng);
    p.rho[i] = 7850.0 * (1.0 + 0.05 * u(rng));
    p.h[i] *= 1.0 + 0.1 * u(rng);
    Mat a;
    for (int k = 0; k < Dim * Dim; ++k) a(k / Dim, k % Dim) = 3e8 * u(rng);
    const Mat sigma = a + a.transpose();
    set_stress(p, i, sigma);
    tensile += Eigen::SelfAdjointEigenSolver<Mat>(sigma).eigenvalues().maxCoeff() > 0.0;
  }
  ASSERT_GT(tensile, p.owned / 2);
  artificial_stress(p, test::neighbours(p), ArtificialStress{}, KernelType::cubic_spline, test::artificial_stress(p));
  Vec total = Vec::Zero();
  double scale = 0.0;
  for (std::size_t i = 0; i < p.owned; ++i) {
    total += p.m[i] * p.a[i];
    scale += p.m[i] * p.a[i].norm();
  }
  ASSERT_GT(scale, 0.0);
  // Round-off of the pair terms summed over every particle.
  EXPECT_LT(total.norm(), 1e-13 * scale);
}

TEST(ArtificialStress, ConservesLinearMomentum2D) { conserves_linear_momentum<2>(); }
TEST(ArtificialStress, ConservesLinearMomentum3D) { conserves_linear_momentum<3>(); }

}  // namespace
}  // namespace anvil
