// Eq (25): the colour sum flags a body's outer layer of particles and nothing inside, and
// separates two bodies that touch.
#include "anvil/passes.hpp"
#include "support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <random>
#include <vector>

namespace anvil {
namespace {

template <int Dim>
void outer_layer_only(double threshold) {
  const double dx = 1e-3;
  const Vec3 hi = Dim == 2 ? Vec3(20e-3, 10e-3, 0) : Vec3(10e-3, 8e-3, 6e-3);
  auto p = test::particles_from<Dim>(test::box_body(Dim, Vec3::Zero(), hi, dx), 7850.0);
  test::colour_ratio(p).assign(p.owned, 0.0);
  test::is_boundary(p).assign(p.owned, 0);
  NeighbourList<Dim> nl;
  nl.build(p.x, p.h, p.owned, 2.0);
  nl.evaluate_kernel(p.x, p.h, KernelType::cubic_spline);
  detect_boundary(p, nl, BoundaryPart{threshold, test::boundary_fields(p), test::find<double>(p, "penetration")});
  double inner_min = 2.0, outer_max = 0.0;
  for (std::size_t i = 0; i < p.owned; ++i) {
    bool outer = false;
    for (int d = 0; d < Dim; ++d) outer = outer || p.x[i][d] < dx || p.x[i][d] > hi[d] - dx;
    EXPECT_EQ(static_cast<bool>(test::is_boundary(p)[i]), outer)
        << "particle at " << p.x[i].transpose() << " ratio " << test::colour_ratio(p)[i];
    if (outer) outer_max = std::max(outer_max, test::colour_ratio(p)[i]);
    else inner_min = std::min(inner_min, test::colour_ratio(p)[i]);
  }
  std::printf("%d-D, threshold %.2f: outer layer ratio <= %.3f, inside >= %.3f\n", Dim, threshold,
              outer_max, inner_min);
}

// The paper's range 0.85-0.9 (section 2.2.5) picks exactly the outer layer, in 2-D and 3-D.
TEST(BoundaryDetection, FlagsOuterLayer2D) {
  outer_layer_only<2>(0.85);
  outer_layer_only<2>(0.9);
}
TEST(BoundaryDetection, FlagsOuterLayer3D) {
  outer_layer_only<3>(0.85);
  outer_layer_only<3>(0.9);
}

// Two bodies side by side: each body's colour sum drops along the shared face, so both faces
// of the interface are flagged and the layers behind them are not.
TEST(BoundaryDetection, SeparatesTouchingBodies) {
  const double dx = 1e-3;
  BodyParticles a = test::box_body(2, Vec3::Zero(), Vec3(10e-3, 10e-3, 0), dx);
  const BodyParticles b = test::box_body(2, Vec3(10e-3, 0, 0), Vec3(20e-3, 10e-3, 0), dx);
  const std::size_t na = a.positions.size();
  a.positions.insert(a.positions.end(), b.positions.begin(), b.positions.end());
  a.volumes.insert(a.volumes.end(), b.volumes.begin(), b.volumes.end());
  auto p = test::particles_from<2>(a, 7850.0);
  for (std::size_t i = na; i < p.owned; ++i) p.body[i] = 1;
  test::colour_ratio(p).assign(p.owned, 0.0);
  test::is_boundary(p).assign(p.owned, 0);
  NeighbourList<2> nl;
  nl.build(p.x, p.h, p.owned, 2.0);
  nl.evaluate_kernel(p.x, p.h, KernelType::cubic_spline);
  detect_boundary(p, nl, BoundaryPart{0.85, test::boundary_fields(p), test::find<double>(p, "penetration")});
  for (std::size_t i = 0; i < p.owned; ++i) {
    const double x = p.x[i].x(), y = p.x[i].y();
    const bool interface = std::abs(x - 10e-3) < dx;
    if (y > 2 * dx && y < 8e-3 && std::abs(x - 10e-3) < 3 * dx) {
      EXPECT_EQ(static_cast<bool>(test::is_boundary(p)[i]), interface)
          << "x " << x << " ratio " << test::colour_ratio(p)[i];
    }
  }
}

// A target narrower than the kernel (a knife edge) lowers no colour sum below the threshold:
// the particles next to one that touches it are flagged from its penetration, so they can
// touch it too; without contact, or without a penetration, they are not.
TEST(BoundaryDetection, FlagsTheNeighboursOfAParticleInContact) {
  const double dx = 1e-3;
  auto p = test::particles_from<2>(test::box_body(2, Vec3::Zero(), Vec3(20e-3, 10e-3, 0), dx), 7850.0);
  test::colour_ratio(p).assign(p.owned, 0.0);
  test::is_boundary(p).assign(p.owned, 0);
  NeighbourList<2> nl;
  nl.build(p.x, p.h, p.owned, 2.0);
  nl.evaluate_kernel(p.x, p.h, KernelType::cubic_spline);
  const auto count = [&] {
    detect_boundary(p, nl, BoundaryPart{0.85, test::boundary_fields(p), test::find<double>(p, "penetration")});
    return std::count(test::is_boundary(p).begin(), test::is_boundary(p).end(), char(1));
  };
  const auto outer_layer = count();
  test::penetration(p).assign(p.owned, 0.0);
  EXPECT_EQ(count(), outer_layer);  // contact on, nothing touching: eq (25) alone
  std::size_t touching = 0;  // the bottom particle in the middle
  for (std::size_t i = 0; i < p.owned; ++i)
    if (std::abs(p.x[i].x() - 10.5e-3) < 1e-9 && p.x[i].y() < dx) touching = i;
  test::penetration(p)[touching] = 1e-6;
  count();
  int interior_flagged = 0;
  for (std::size_t i = 0; i < p.owned; ++i) {
    const double r = (p.x[i] - p.x[touching]).norm();
    const bool outer = p.x[i].x() < dx || p.x[i].x() > 19e-3 || p.x[i].y() < dx || p.x[i].y() > 9e-3;
    // Within the kernel's support (2h = 3 dx) of the touching particle: flagged; beyond it,
    // not (the lattice points at exactly 2h, where W = 0, are left out either way).
    const double support = 2.0 * p.h[i];
    if (r > 0 && r < support * (1 - 1e-9)) {
      EXPECT_TRUE(test::is_boundary(p)[i]) << p.x[i].transpose();
    }
    if (r > support * (1 + 1e-9) && !outer) {
      EXPECT_FALSE(test::is_boundary(p)[i]) << p.x[i].transpose();
    }
    if (r > 0 && r < support * (1 - 1e-9) && !outer) ++interior_flagged;
  }
  EXPECT_GT(interior_flagged, 0);
}

// The solver runs the detection inside the rates' pass over the pairs, each particle's just
// before its velocity gradient (plain kernel, or corrected with the coefficients computed in
// the same pass). Either must give the colour ratios and flags of the pass of its own byte for
// byte, and leave the rates as they are without it: two bodies (a face between them),
// jittered, some particles penetrating a target.
template <class T>
bool same_bytes(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

template <int Dim>
void rates_pass_carries_the_detection() {
  const double dx = 1e-3;
  const Vec3 hi = Dim == 2 ? Vec3(10e-3, 6e-3, 0) : Vec3(6e-3, 5e-3, 4e-3);
  BodyParticles a = test::box_body(Dim, Vec3::Zero(), hi, dx);
  const BodyParticles b = test::box_body(Dim, Vec3(hi.x(), 0, 0), Vec3(2 * hi.x(), hi.y(), hi.z()), dx);
  const std::size_t na = a.positions.size();
  a.positions.insert(a.positions.end(), b.positions.begin(), b.positions.end());
  a.volumes.insert(a.volumes.end(), b.volumes.begin(), b.volumes.end());
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (auto& x : a.positions)
    for (int d = 0; d < Dim; ++d) x[d] += 0.15 * dx * u(rng);
  auto p = test::particles_from<Dim>(a, 7850.0);
  for (std::size_t i = na; i < p.owned; ++i) p.body[i] = 1;
  for (std::size_t i = 0; i < p.owned; ++i) {
    p.rho[i] *= 1.0 + 0.02 * u(rng);
    for (int d = 0; d < Dim; ++d) p.v[i][d] = 10.0 * u(rng);
  }
  test::colour_ratio(p).assign(p.owned, 0.0);
  test::is_boundary(p).assign(p.owned, 0);
  test::penetration(p).assign(p.owned, 0.0);
  for (std::size_t i = 0; i < p.owned; i += 17) test::penetration(p)[i] = 1e-7;
  NeighbourList<Dim> nl;
  nl.build(p.x, p.h, p.owned, 2.0);
  nl.evaluate_kernel(p.x, p.h, KernelType::cubic_spline);
  const BoundaryPart part{0.85, test::boundary_fields(p), test::find<double>(p, "penetration")};
  detect_boundary(p, nl, part);
  const auto ratio = test::colour_ratio(p);
  const auto flag = test::is_boundary(p);
  ASSERT_GT(std::count(flag.begin(), flag.end(), char(1)), 0);
  const auto forget = [&] {
    test::colour_ratio(p).assign(p.owned, 0.0);
    test::is_boundary(p).assign(p.owned, 0);
  };

  velocity_gradient_and_continuity(p, PlainKernel<Dim>{nl});
  const auto L_plain = p.L;
  forget();
  velocity_gradient_and_continuity(p, PlainKernel<Dim>{nl}, &part);
  EXPECT_TRUE(same_bytes(ratio, test::colour_ratio(p)));
  EXPECT_TRUE(same_bytes(flag, test::is_boundary(p)));
  EXPECT_TRUE(same_bytes(L_plain, p.L));

  CorrectionCoefficients<Dim> rk;
  kernel_correction_and_rates(p, nl, 1e8, rk);
  const auto L_corrected = p.L;
  forget();
  kernel_correction_and_rates(p, nl, 1e8, rk, &part);
  EXPECT_TRUE(same_bytes(ratio, test::colour_ratio(p)));
  EXPECT_TRUE(same_bytes(flag, test::is_boundary(p)));
  EXPECT_TRUE(same_bytes(L_corrected, p.L));
}

TEST(BoundaryDetection, TheRatesPassCarriesItBitForBit2D) { rates_pass_carries_the_detection<2>(); }
TEST(BoundaryDetection, TheRatesPassCarriesItBitForBit3D) { rates_pass_carries_the_detection<3>(); }

}  // namespace
}  // namespace anvil
