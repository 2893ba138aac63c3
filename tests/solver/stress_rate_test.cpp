// The stress rate pass (stress_rate.cpp), which takes four particles at a time, against its
// oracle: jaumann_rate (strength.cpp) on each particle's 3x3 stress, strain rate and spin,
// the components taken as the particles store them. Every particle's rate must have the same
// bits, whichever lane, thread count and instruction set it falls to, for random states over
// a few thousand particles (threaded, the last block short) in two bodies of different shear
// modulus.
#include "anvil/isa.hpp"
#include "anvil/materials/strength.hpp"
#include "anvil/passes.hpp"
#include "support.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <vector>

namespace anvil {
namespace {

template <int Dim>
void rates_equal_jaumann_rate_to_the_bit() {
  auto p = test::lanes_lattice<Dim>(7850.0);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> stress(-1e9, 1e9), rate(-1e5, 1e5);
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (int c = 0; c < p.S[i].size(); ++c) p.S[i][c] = stress(rng);
    for (int c = 0; c < Dim * Dim; ++c) p.L[i](c) = rate(rng);
  }
  p.S[5].setZero();  // zeros too: a particle at rest
  p.L[6].setZero();
  const std::size_t split = p.size() / 3;
  Material soft = test::steel();
  soft.shear_modulus *= 0.3;
  const std::vector<Material> materials = {test::steel(), soft};
  p.bodies = {{0, split, 0}, {split, p.size(), 1}};

  std::vector<StressComponents<Dim>> expected(p.size());
  for (std::size_t i = 0; i < p.size(); ++i)
    expected[i] = stress_components<Dim>(jaumann_rate(stress_matrix<Dim>(p.S[i]), p.strain_rate(i), p.spin(i),
                                                      materials[i < split ? 0 : 1].shear_modulus));
  const int runs = test::on_each_isa_and_thread_count([&](Isa isa, int threads) {
    for (auto& d : p.dS) d.setConstant(-7.0);
    stress_rate(p, materials);
    int differing = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (std::memcmp(p.dS[i].data(), expected[i].data(), sizeof expected[i]) != 0 && ++differing <= 3)
        ADD_FAILURE() << "particle " << i << " (lane " << i % 4 << "), " << isa_name(isa) << ", " << threads
                      << " threads: " << p.dS[i].transpose() << " against " << expected[i].transpose();
    EXPECT_EQ(differing, 0);
  });
  EXPECT_GE(runs, 2);
}

TEST(StressRate, EqualsTheJaumannRateToTheBit2D) { rates_equal_jaumann_rate_to_the_bit<2>(); }
TEST(StressRate, EqualsTheJaumannRateToTheBit3D) { rates_equal_jaumann_rate_to_the_bit<3>(); }

}  // namespace
}  // namespace anvil
