// The deviatoric stress as the particles store it (particles.hpp, StressComponents): its
// independent components, 4 in plane strain and 6 in 3-D. The conversions are exact both ways
// and the component index the pair passes use names the matrix's entry; a solver's stress
// output is symmetric to the bit, with the plane-strain shears exactly zero, in a sheared,
// yielding block.
#include "anvil/particles.hpp"
#include "block_on_plane.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <random>

namespace anvil {
namespace {

template <int Dim>
Mat3 random_symmetric(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1e9, 1e9);
  Mat3 S;
  for (int a = 0; a < 3; ++a)
    for (int b = a; b < 3; ++b) S(a, b) = S(b, a) = u(rng);
  if constexpr (Dim == 2) S(0, 2) = S(2, 0) = S(1, 2) = S(2, 1) = 0.0;  // plane strain
  return S;
}

bool same_bits(const Mat3& a, const Mat3& b) { return std::memcmp(a.data(), b.data(), sizeof(Mat3)) == 0; }

template <int Dim>
void components_are_exact() {
  std::mt19937 rng(Dim);
  for (int n = 0; n < 100; ++n) {
    const Mat3 S = random_symmetric<Dim>(rng);
    const StressComponents<Dim> s = stress_components<Dim>(S);
    ASSERT_TRUE(same_bits(stress_matrix<Dim>(s), S)) << S;
    for (int a = 0; a < Dim; ++a)
      for (int b = 0; b < Dim; ++b) ASSERT_EQ(s[stress_index<Dim>(a, b)], S(a, b)) << a << ", " << b;
  }
  static_assert(sizeof(StressComponents<Dim>) == (Dim == 2 ? 4 : 6) * sizeof(double));
}

TEST(StressStorage, ComponentsAreExact2D) { components_are_exact<2>(); }
TEST(StressStorage, ComponentsAreExact3D) { components_are_exact<3>(); }

// The block pressed onto the plane while it slides (friction shears it) for 40 steps: it
// yields, so the return map has written the stress back too.
void solver_stress_is_symmetric(int dim) {
  SimulationConfig c = test::block_on_plane(dim, 50.0, true);
  c.bodies[0].velocity = Vec3(20, -50, 10 * (dim - 2));
  c.effects.contact->friction = Friction{0.3};
  const auto s = Solver::create(c);
  for (int n = 0; n < 40; ++n) s->step();
  const auto fields = s->fields();
  const auto& sigma = test::field(fields, "stress").values;
  const auto& plastic = test::field(fields, "plastic_strain").values;
  double max_shear = 0, max_plastic = 0;
  for (std::size_t i = 0; i < plastic.size(); ++i) {
    const double* t = sigma.data() + 9 * i;  // row-major 3x3
    for (int a = 0; a < 3; ++a)
      for (int b = a + 1; b < 3; ++b)
        ASSERT_EQ(std::memcmp(&t[3 * a + b], &t[3 * b + a], sizeof(double)), 0)
            << "particle " << i << ": sigma(" << a << ", " << b << ") = " << t[3 * a + b] << ", sigma(" << b
            << ", " << a << ") = " << t[3 * b + a];
    if (dim == 2) {
      EXPECT_EQ(t[2], 0.0) << "particle " << i;
      EXPECT_EQ(t[5], 0.0) << "particle " << i;
    }
    max_shear = std::max(max_shear, std::abs(t[1]));
    max_plastic = std::max(max_plastic, plastic[i]);
  }
  EXPECT_GT(max_shear, 1e6) << "the block should be sheared";
  EXPECT_GT(max_plastic, 0.0) << "the block should yield";
}

TEST(StressStorage, SolverStressIsSymmetric2D) { solver_stress_is_symmetric(2); }
TEST(StressStorage, SolverStressIsSymmetric3D) { solver_stress_is_symmetric(3); }

}  // namespace
}  // namespace anvil
