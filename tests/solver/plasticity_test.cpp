// The return map pass (plasticity.cpp) of an elastic-perfectly plastic body, which takes four
// particles at a time, against its oracle: the model's own return map (strength.cpp) on each
// particle's 3x3 stress, with the strain, its rate and the plastic work V Y dep as the pass
// defines them. Every particle's stress, strain and rate must have the same bits, and the
// work the same exact sum, whichever lane, thread count and instruction set it falls to, for
// random states (about half of them yielding, some exactly at rest) over a few thousand
// particles (threaded, the last block short) in two bodies of different strength.
#include "anvil/exact_sum.hpp"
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

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

template <int Dim>
void return_map_equals_the_models_to_the_bit() {
  const double dt = 3e-8;
  auto p = test::lanes_lattice<Dim>(7850.0);
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> stress(-250e6, 250e6), u(0.0, 1.0);
  std::vector<double> strain(p.size()), rate(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (int c = 0; c < p.S[i].size(); ++c) p.S[i][c] = stress(rng);
    p.rho[i] *= 0.95 + 0.1 * u(rng);
    strain[i] = 0.1 * u(rng);
    rate[i] = 1e3 * u(rng);
  }
  p.S[5].setZero();
  const std::size_t split = p.size() / 3;
  Material weak = test::steel();
  weak.strength = PerfectPlasticStrength{300e6};
  weak.shear_modulus *= 0.5;
  const std::vector<Material> materials = {test::steel(), weak};
  p.bodies = {{0, split, 0}, {split, p.size(), 1}};

  const auto trial = p.S;
  // The oracle, one particle at a time.
  std::vector<StressComponents<Dim>> S(p.size());
  std::vector<double> strain_after(p.size()), rate_after(p.size());
  ExactSum work;
  int yielding = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Material& mat = materials[i < split ? 0 : 1];
    const auto& model = std::get<PerfectPlasticStrength>(mat.strength);
    Mat3 s = stress_matrix<Dim>(p.S[i]);
    const double dep = anvil::return_map(model, s, mat.shear_modulus, FlowState{strain[i], rate[i], 293.0}, dt);
    S[i] = stress_components<Dim>(s);
    strain_after[i] = strain[i] + dep;
    rate_after[i] = dep / dt;
    if (dep > 0.0) work.add(p.m[i] / p.rho[i] * model.yield_stress * dep), ++yielding;
  }
  EXPECT_GT(yielding, static_cast<int>(p.size()) / 4);
  EXPECT_LT(yielding, static_cast<int>(p.size()) * 3 / 4);

  const int runs = test::on_each_isa_and_thread_count([&](Isa isa, int threads) {
    p.S = trial;
    std::vector<double> e = strain, r = rate;
    const double w = return_map(p, materials, dt, PlasticFields{e, r}, nullptr);
    EXPECT_TRUE(same_bits(w, work.value())) << w << " against " << work.value();
    int differing = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const bool same = std::memcmp(p.S[i].data(), S[i].data(), sizeof S[i]) == 0 &&
                        same_bits(e[i], strain_after[i]) && same_bits(r[i], rate_after[i]);
      if (!same && ++differing <= 3)
        ADD_FAILURE() << "particle " << i << " (lane " << i % 4 << "), " << isa_name(isa) << ", " << threads
                      << " threads: S " << p.S[i].transpose() << " against " << S[i].transpose() << ", strain "
                      << e[i] << " against " << strain_after[i] << ", rate " << r[i] << " against "
                      << rate_after[i];
    }
    EXPECT_EQ(differing, 0);
  });
  EXPECT_GE(runs, 2);
}

TEST(Plasticity, PerfectPlasticReturnMapEqualsTheModelsToTheBit2D) { return_map_equals_the_models_to_the_bit<2>(); }
TEST(Plasticity, PerfectPlasticReturnMapEqualsTheModelsToTheBit3D) { return_map_equals_the_models_to_the_bit<3>(); }

}  // namespace
}  // namespace anvil
